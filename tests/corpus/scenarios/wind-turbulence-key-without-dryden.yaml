# The drop test at Tustin MCAS, 20 April 1994, as modelled in the Natick report
# "Predictive Model of a Parachute Retraction Soft Landing System" (docs/theory.md §11).
name: Tustin MCAS drop test, 20 April 1994
retractor:
  initial_pressure: 220 psi        # gauge
  tank_volume: 212 in^3
  piston_radius: 1.25 in
  stroke: 24 in
  mechanical_advantage: 10         # even integer (two symmetric pulley banks)
  piston_weight: 1 lbf             # piston, cross member, top pulleys
payload:
  weight: 62.5 lbf                 # suspended weight: payload + retractor, piston included
parachute:
  diameter: 14 ft
  drag_coefficient: 0.75
gas:
  process: adiabatic
  specific_heat_ratio: 1.4
# environment: omitted, so the report's values apply: 14.7 psi ambient, air of 0.07648 lbf/ft^3
# specific weight at g = 32.174 ft/s^2 (the listing's density), gravity 32.174 ft/s^2.
wind:
  speed: 10 kn
  turbulence_wind_20ft: 15 kn
simulation:
  max_time: 4 s
  activation_height: 14 ft
