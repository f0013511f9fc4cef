# Retractor pressure against cargo weight around the Tustin drop: which pressure soft-lands
# which weight, and from what height (optimal and robust activation heights per case).
base: ../scenarios/tustin-1994-04-20.yaml
grid:
  retractor.initial_pressure: {from: 160 psi, to: 300 psi, steps: 8}
  payload.weight: {from: 40 lbf, to: 90 lbf, steps: 6}
