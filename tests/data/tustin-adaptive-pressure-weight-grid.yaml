# The shipped pressure × weight grid (assets/sweeps/tustin-pressure-weight-grid.yaml) on the
# adaptive scheme: the rows every change to the adaptive sweep case is held to.
base: tustin-adaptive.yaml
grid:
  retractor.initial_pressure: {from: 160 psi, to: 300 psi, steps: 8}
  payload.weight: {from: 40 lbf, to: 90 lbf, steps: 6}
