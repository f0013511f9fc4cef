# The Tustin case of assets/scenarios/tustin-1994-04-20.yaml, every value in SI units
# (17 significant digits), with the report's environment spelled out.
name: Tustin in SI units
retractor:
  initial_pressure: 1516.8466044970394 kPa
  tank_volume: 0.003474057568 m^3
  piston_radius: 0.03175 m
  stroke: 0.6095999999999999 m
  mechanical_advantage: 10
  piston_weight: 4.4482216152605 N
payload:
  weight: 278.01385095378123 N
parachute:
  diameter: 4.2672 m
  drag_coefficient: 0.75
gas:
  process: adiabatic
  specific_heat_ratio: 1.4
environment:
  ambient_pressure: 101.35293220957489 kPa
  air_density: 1.225093927727719 kg/m^3
  gravity: 9.8066352 m/s^2
simulation:
  piston_step: 2.54 mm
  max_time: 4000 ms
  formulation: report
  scheme: listing
