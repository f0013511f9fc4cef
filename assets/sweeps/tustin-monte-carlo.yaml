# The Tustin drop fired at 14 ft by an altimeter good to +/-1 ft, with 5 % scatter (one
# standard deviation) in the canopy's drag coefficient: the spread of impact speeds. The normal
# law is truncated at 8 standard deviations either side (a drag coefficient must be positive):
# no draw of these 1000 comes near it, so the truncation changes none of them.
base: ../scenarios/tustin-1994-04-20.yaml
monte_carlo:
  samples: 1000
  seed: 1
  vary:
    parachute.drag_coefficient: {normal: [0.75, 0.0375], min: 0.45, max: 1.05}
    simulation.activation_height: {uniform: [13 ft, 15 ft]}
