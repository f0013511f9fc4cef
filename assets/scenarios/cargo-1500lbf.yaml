# A 1500 lbf cargo under a 60 ft canopy, with a retractor like the heavy pallet's (not a tested
# system): the question a new user asked of prsls design, "what pressure soft-lands it within
# +-2 ft of altimeter error?" (README, "Questions, answered"). The basis of each figure:
#  - payload 1500 lbf suspended (cargo, platform and retractor);
#  - canopy 60 ft nominal diameter, drag coefficient 0.75 (the report's), so a terminal
#    velocity of about 25 ft/s;
#  - retractor: N = 8 (two banks of four), a 30 in stroke, a 2.0 in piston radius, a 900 in^3
#    tank and a 10 lbf piston, as the heavy pallet's; the pressure below is only where a
#    design starts from (prsls design scans a quarter to four times it unless told).
name: Cargo, 1500 lbf, 60 ft canopy
retractor:
  initial_pressure: 2000 psi       # gauge; a starting point for prsls design
  tank_volume: 900 in^3
  piston_radius: 2.0 in
  stroke: 30 in
  mechanical_advantage: 8
  piston_weight: 10 lbf
payload:
  weight: 1500 lbf
parachute:
  diameter: 60 ft
  drag_coefficient: 0.75
gas:
  process: adiabatic
  specific_heat_ratio: 1.4
simulation:
  max_time: 6 s
