# The Tustin drop (tustin-1994-04-20.yaml) with the model's extension bodies: a canopy apart
# from the confluence point, elastic suspension lines, an elastic riser and a valve that takes
# time to open.
# The retractor, payload, parachute and gas are the report's; what the report does not give
# is assumed, with the reasoning stated, and none of it is fitted to the drop's measurements.
name: Tustin MCAS drop test, 20 April 1994 (canopy, elastic lines and riser, valve opening)
model: models/canopy-riser.urdf
retractor:
  initial_pressure: 220 psi
  tank_volume: 212 in^3
  piston_radius: 1.25 in
  stroke: 24 in
  mechanical_advantage: 10
  piston_weight: 1 lbf
  # Assumed: a quarter-turn valve actuated at the activation signal opens in 0.05-0.2 s;
  # 0.1 s is the middle of that range. The report opens it instantaneously.
  valve_opening_time: 0.1 s
payload:
  weight: 62.5 lbf
parachute:
  diameter: 14 ft
  drag_coefficient: 0.75
  apparent_mass: hemisphere        # the report's
  # Assumed: 154 ft^2 of 1.1 oz/yd^2 nylon cloth (MIL-C-7020 type I) is 1.2 lbf; radial and
  # skirt tapes bring a 14 ft flat circular canopy to about 2 lbf.
  canopy_weight: 2 lbf
suspension_lines:
  # Assumed: 16 lines of type III nylon cord (MIL-C-5040: 550 lbf rated, at least 30 %
  # elongation at break), one nominal diameter (14 ft) long; linear to the rated load.
  length: 14 ft
  rated_load: 8800 lbf             # 16 x 550 lbf
  elongation_at_rated_load: 0.30
  damping_ratio: 0.05              # nylon's internal damping; the canopy's drag damps more
  weight: 1.3 lbf                  # 16 x 14 ft at about 0.006 lbf/ft
  segments: 4
risers:
  # Assumed: the report does not describe the riser between the retractor's line and the
  # confluence point. Taken as 3 ft of nylon webbing rated 2500 lbf, 25 % elongation at that
  # load and 0.05 lbf/ft: values typical of parachute nylon webbing, not any one
  # specification's. Two segments, so the riser has a node of its own.
  length: 3 ft
  rated_load: 2500 lbf
  elongation_at_rated_load: 0.25
  damping_ratio: 0.05
  weight: 0.15 lbf
  segments: 2
gas:
  process: adiabatic
  specific_heat_ratio: 1.4
simulation:
  piston_step: 0.1 in
  max_time: 4 s
  formulation: consistent
