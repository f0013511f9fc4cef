# The Tustin retractor (prsls's bundled tustin-1994-04-20.yaml) under a cluster of two 10 ft
# canopies instead of one 14 ft canopy: about the same drag area (2 × 78.5 vs 153.9 ft²), so
# about the same descent, but less air carried along (the apparent mass grows as the cube of a
# canopy's diameter: 2 × 10³ vs 14³). The model is models/cluster.urdf; each entry names its link.
name: Tustin retractor under a cluster of two 10 ft canopies
model: models/cluster.urdf
retractor:
  initial_pressure: 220 psi        # gauge
  tank_volume: 212 in^3
  piston_radius: 1.25 in
  stroke: 24 in
  mechanical_advantage: 10         # even integer (two symmetric pulley banks)
  piston_weight: 1 lbf             # piston, cross member, top pulleys
payload:
  weight: 62.5 lbf                 # suspended weight: payload + retractor, piston included
parachutes:
  - link: canopy_a
    diameter: 10 ft
    drag_coefficient: 0.75
    canopy_weight: 1 lbf
  - link: canopy_b
    diameter: 10 ft
    drag_coefficient: 0.75
    canopy_weight: 1 lbf
gas:
  process: adiabatic
  specific_heat_ratio: 1.4
simulation:
  max_time: 4 s
