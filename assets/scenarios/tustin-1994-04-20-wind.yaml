# The Tustin retractor and canopy (docs: README "The drop zone") dropped in a 15 kn wind with
# Dryden turbulence and a gust, on the planar model: the payload drifts and the line swings.
# The wind blows along +x; the canopy is 30 ft above the payload's attachment at valve opening.
name: Tustin retractor in a 15 kn wind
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
simulation:
  max_time: 4 s
  activation_height: 14 ft
