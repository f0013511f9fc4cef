# How much retractor friction the Tustin drop leaves room for: the friction scenario's sheave
# efficiency and seal friction over a grid (validate any row's scenario against
# assets/reference/tustin-1994-04-20-measured.yaml). Frictionless is e = 1, 0 lbf.
base: ../scenarios/tustin-1994-04-20-friction.yaml
engine: simbody
grid:
  retractor.sheave_efficiency: [1, 0.995, 0.99, 0.985]
  retractor.seal_friction: [0 lbf, 10 lbf, 20 lbf]
