# The Tustin drop (tustin-1994-04-20.yaml) without the report's first assumption, "(1) Piston
# and pulley movement is frictionless": the retractor's sheaves and the piston's seal take
# their share of the gas force (src/physics/retractor_friction.hpp). Everything else is the
# report's three-mass model. The two friction values are assumed, not measured or fitted.
name: Tustin MCAS drop test, 20 April 1994 (sheave and seal friction)
retractor:
  initial_pressure: 220 psi        # gauge
  tank_volume: 212 in^3
  piston_radius: 1.25 in
  stroke: 24 in
  mechanical_advantage: 10         # even integer (two symmetric pulley banks)
  piston_weight: 1 lbf             # piston, cross member, top pulleys
  # Assumed: a small sheave on rolling bearings passes on about 99 % of the tension it takes
  # (plain bearings less). Ten parts of line per cable make the reeving 94.6 % efficient.
  sheave_efficiency: 0.99
  # Assumed: the running friction of an elastomer seal on a 2.5 in bore, of the order of
  # 10 lbf; its rise with pressure is not modelled.
  seal_friction: 10 lbf
payload:
  weight: 62.5 lbf                 # suspended weight: payload + retractor, piston included
parachute:
  diameter: 14 ft
  drag_coefficient: 0.75
gas:
  process: adiabatic
  specific_heat_ratio: 1.4
simulation:
  piston_step: 0.1 in
  max_time: 4 s
  formulation: consistent
