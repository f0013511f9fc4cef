# A 2000 lbf pallet under one 64 ft canopy: the retractor sized with prsls itself, as an
# engineer would for a new load (not a tested system). The basis of each figure:
#  - payload 2000 lbf suspended (cargo, platform and retractor), near a G-12 canopy's rating;
#  - canopy 64 ft nominal diameter (the G-12's), drag coefficient 0.7 (a flat circular canopy's
#    usual figure), so a terminal velocity of about 27 ft/s;
#  - retractor scaled from the Tustin unit: N = 8 (two banks of four), a 36 in stroke (24 ft
#    of line taken in), a 2.0 in piston radius, a 900 in^3 tank, a 10 lbf piston;
#  - the pressure is what `prsls design heavy-pallet-2000lbf.yaml --target-speed "10 ft/s"
#    --altimeter-error "1 ft" --criterion smallest` finds (the smallest that keeps the worst impact within +-1 ft
#    of the robust activation height at or under 10 ft/s), rounded up to 50 psi.
name: Heavy pallet, 2000 lbf, 64 ft canopy
retractor:
  initial_pressure: 2150 psi       # gauge
  tank_volume: 900 in^3
  piston_radius: 2.0 in
  stroke: 36 in
  mechanical_advantage: 8
  piston_weight: 10 lbf
payload:
  weight: 2000 lbf
parachute:
  diameter: 64 ft
  drag_coefficient: 0.7
gas:
  process: adiabatic
  specific_heat_ratio: 1.4
simulation:
  max_time: 6 s
