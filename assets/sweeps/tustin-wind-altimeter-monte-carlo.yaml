# The test director's question: with a real altimeter (its noise, sampling, latency and firing
# delay: tustin-1994-04-20-altimeter.yaml) in a 15 kn wind with Dryden turbulence, what share of
# drops land above 10 ft/s, and how many tip over? 20 turbulence draws times 10 altimeter draws,
# each case's mean wind drawn as well: every case fires its own draw of the sensor in its own
# wind and runs on its own (the wind depends on the height, so no run stands for another).
base: ../scenarios/tustin-1994-04-20-wind-altimeter.yaml
grid:
  wind.seed: {from: 1, to: 20, steps: 20}
  trigger.seed: {from: 1, to: 10, steps: 10}
monte_carlo:
  samples: 1
  seed: 5
  vary:
    wind.speed: {normal: [15 kn, 3 kn], min: 5 kn, max: 25 kn}
