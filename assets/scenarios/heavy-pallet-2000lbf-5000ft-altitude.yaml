# heavy-pallet-2000lbf-5000ft.yaml with the air read at each body's altitude instead of held at
# the drop zone's (environment.density: altitude; both engines integrate it), fired
# at the robust height `prsls activation` gives with the density held (18.22 ft for a ±1 ft
# altimeter). The canopy hangs 8 m above the pallet, 0.1 % thinner air there: the steady
# descent is 30.25 ft/s against 30.23 held, and the pallet lands at 9.04 ft/s against 9.00.
name: Heavy pallet, 2000 lbf, 64 ft canopy, 5000 ft drop zone on a hot day, air read at altitude
retractor:
  initial_pressure: 2450 psi       # gauge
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
environment:
  atmosphere: standard             # U.S. Standard Atmosphere 1976
  drop_zone_elevation: 5000 ft     # above mean sea level
  temperature_offset: 15 K         # ISA + 15 K
  density: altitude                # the canopy's drag and air, the cylinder's back pressure at their heights
simulation:
  max_time: 6 s
  activation_height: 18.22 ft      # the robust firing height with the density held (prsls activation)
