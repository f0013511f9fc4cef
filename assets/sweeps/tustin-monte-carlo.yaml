# The Tustin drop fired at 14 ft by an altimeter good to +/-1 ft, with 5 % scatter (one
# standard deviation) in the canopy's drag coefficient: the spread of impact speeds.
base: ../scenarios/tustin-1994-04-20.yaml
monte_carlo:
  samples: 1000
  seed: 1
  vary:
    parachute.drag_coefficient: {normal: [0.75, 0.0375]}
    simulation.activation_height: {uniform: [13 ft, 15 ft]}
