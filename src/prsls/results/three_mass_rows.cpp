#include "prsls/results/detail/three_mass_rows.hpp"

namespace prsls {

RunResult beginRun(const Scenario& scenario, const ThreeMassSystem& system, const std::string& engine,
                   Formulation formulation) {
  RunResult run;
  run.scenarioName = scenario.name;
  run.engine = engine;
  run.formulation = formulation;
  run.gasProcess = scenario.gas.process;
  run.terminalVelocity = system.terminalVelocity();
  run.airDensity = scenario.environment.airDensity;
  run.suspendedMass = system.pistonMass() + system.payloadMass();
  if (system.verticalWind() != 0) run.extensionChannels.push_back("wind");
  return run;
}

void fillMotionColumns(const ThreeMassSystem& system, double gasAt, Station& s) {
  fillMotionColumns(system, system.gas().stateAt(gasAt), s);
}

void fillMotionColumns(const ThreeMassSystem& system, const GasState& gas, Station& s) {
  const ThreeMassMotion& m = s.motion;
  s.gasForce = gas.force;
  s.pistonWork = gas.work;
  s.gasPressure = gas.absolutePressure;
  s.gasTemperatureRatio = gas.temperatureRatio;
  s.parachuteForce = system.canopyDrag(m.confluenceVelocity);
  s.retraction = m.confluenceDisplacement + m.payloadDisplacement;
  s.retractionRate = m.confluenceVelocity + m.payloadVelocity;
  s.retractionAcceleration = m.confluenceAcceleration + m.payloadAcceleration;
}

void setWindWork(const ThreeMassSystem& system, double windWork, Station& station) {
  if (system.verticalWind() == 0) return;
  if (station.extensionWork.size() <= kWindChannel) station.extensionWork.resize(kWindChannel + 1, 0.0);
  station.extensionWork[kWindChannel] = windWork;
}

double windWorkOf(const ThreeMassSystem& system, const Station& station) {
  return system.verticalWind() == 0 || station.extensionWork.size() <= kWindChannel ? 0.0
                                                                                     : station.extensionWork[kWindChannel];
}

void addAirWorkOverStep(const ThreeMassSystem& system, const Station& from, double dt, Station& to) {
  const double v0 = from.motion.confluenceVelocity, v1 = to.motion.confluenceVelocity;
  to.dragWork = from.dragWork + dt / 2.0 * (system.canopyDragPower(v0) + system.canopyDragPower(v1));
  setWindWork(system, windWorkOf(system, from) + dt / 2.0 * (system.windPower(v0) + system.windPower(v1)), to);
}

void closeEnergyLedger(const ThreeMassSystem& system, double initialKineticEnergy, Station& station) {
  closeEnergyLedger(system, initialKineticEnergy, station, system.kineticEnergy(station.motion));
}

void closeEnergyLedger(const ThreeMassSystem& system, double initialKineticEnergy, Station& station, double kineticEnergy) {
  station.kineticEnergy = kineticEnergy;
  station.gravityWork = system.gravityWork(station.motion);
  station.frictionWork = system.frictionWork(station.motion.pistonDisplacement);
  station.energyResidual = (station.kineticEnergy - initialKineticEnergy) - totalWork(station);
}

}  // namespace prsls
