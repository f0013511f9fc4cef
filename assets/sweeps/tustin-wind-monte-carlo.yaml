# The Tustin retractor in wind (../scenarios/tustin-1994-04-20-wind.yaml): 200 drops, each its
# own turbulence (wind.seed 1 to 200), a mean wind of 15 ± 3 kn and an altimeter good to ±1 ft.
# sweep.json answers what share land above 10 ft/s vertical (outcomes: hard) and what share tip
# over or land hard (tip_over).
base: ../scenarios/tustin-1994-04-20-wind.yaml
grid:
  wind.seed: {from: 1, to: 200, steps: 200}
monte_carlo:
  samples: 1
  seed: 3
  vary:
    wind.speed: {normal: [15 kn, 3 kn], min: 5 kn, max: 25 kn}
    simulation.activation_height: {uniform: [13 ft, 15 ft]}
