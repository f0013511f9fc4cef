# The bundled 2000 lbf pallet (heavy-pallet-2000lbf.yaml) landing on paper honeycomb: the
# question the Natick report was written for, how much cushioning a retractor saves.
# `prsls cushion` keeps the crush stress and finds the area (10 g) and the thickness; `prsls run`
# lands on the pad given here, fired at 22.46 ft (the optimum of `prsls activation`).
name: Heavy pallet, 2000 lbf, 64 ft canopy, on honeycomb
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
landing:
  pad: honeycomb
  pad_area: 3.4 ft^2               # 40 psi over it: 19,584 lbf, 9.8 g of the pallet
  pad_thickness: 6 in              # two 3 in layers
  crush_stress: 40 psi             # paper honeycomb's plateau
  usable_stroke_fraction: 0.7
  follow_for: 2 s
simulation:
  max_time: 6 s
  activation_height: 22.46 ft
