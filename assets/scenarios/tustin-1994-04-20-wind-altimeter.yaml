# The Tustin retractor and canopy in the 15 kn wind of tustin-1994-04-20-wind.yaml (Dryden
# turbulence, a gust, the planar model), fired by the altimeter of
# tustin-1994-04-20-altimeter.yaml instead of at a given height: what a real drop sees
# (README "The drop zone"; assets/sweeps/tustin-wind-altimeter-monte-carlo.yaml draws both).
name: Tustin retractor in a 15 kn wind, fired by an altimeter
# No model: a horizontal wind takes the bundled planar model, models/prsls-planar.urdf.
retractor:
  initial_pressure: 220 psi        # gauge
  tank_volume: 212 in^3
  piston_radius: 1.25 in
  stroke: 24 in
  mechanical_advantage: 10
  piston_weight: 1 lbf
payload:
  weight: 62.5 lbf
  drag_area: 2 ft^2                # the payload's own CD·S
  base_half_width: 1 ft            # for the tip-over margin
  cg_height: 0.75 ft
  inertia: 0.8 slug*ft^2           # pitch, about its centre of gravity
parachute:
  diameter: 14 ft
  drag_coefficient: 0.75
  distance_from_payload: 30 ft
gas:
  process: adiabatic
  specific_heat_ratio: 1.4
wind:
  speed: 15 kn
  reference_height: 33 ft
  profile: power_law               # exponent 1/7
  turbulence: dryden
  turbulence_wind_20ft: 15 kn
  gust: {amplitude: 8 ft/s, duration: 1 s, start_time: 0.2 s, axis: horizontal}
  seed: 7
trigger:
  sensor: altimeter
  threshold: 14 ft                 # fire at the first confirmed reading at or below it
  sample_rate: 20 Hz
  latency: 30 ms                   # measurement to decision
  noise: 0.5 ft                    # white, per sample
  correlated_noise: 0.3 ft         # first-order Gauss-Markov
  correlation_time: 0.5 s
  resolution: 0.1 ft
  dropout_probability: 0.01
  confirm: 2                       # consecutive readings at or below the threshold
  firing_delay: 20 ms              # decision to valve opening (a pyrotechnic valve)
  firing_delay_sd: 5 ms
  seed: 1
simulation:
  max_time: 4 s
