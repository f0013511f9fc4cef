# The 2000 lbf pallet on honeycomb (../scenarios/heavy-pallet-2000lbf-honeycomb.yaml), fired by
# an altimeter good to +/-1 ft, with 10 % scatter (one standard deviation) in the honeycomb's
# crush stress and 5 % in the canopy's drag coefficient: the share of landings over the g limit
# (`--g-limit`, default 10 g) and of pads that bottom out.
base: ../scenarios/heavy-pallet-2000lbf-honeycomb.yaml
monte_carlo:
  samples: 500
  seed: 1
  vary:
    landing.crush_stress: {normal: [40 psi, 4 psi], min: 20 psi, max: 60 psi}
    parachute.drag_coefficient: {normal: [0.7, 0.035], min: 0.5, max: 0.9}
    simulation.activation_height: {uniform: [21.46 ft, 23.46 ft]}
