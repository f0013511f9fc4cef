#include "results/run_result.hpp"

namespace prsls {

const char* toString(EndReason reason) {
  switch (reason) {
    case EndReason::FullStroke: return "full_stroke";
    case EndReason::MaxTime: return "max_time";
    case EndReason::Stalled: return "stalled";
    case EndReason::Touchdown: return "touchdown";
    case EndReason::IterationLimit: return "iteration_limit";
  }
  return "";
}

const char* toString(ImpactPhase phase) { return phase == ImpactPhase::Retracting ? "retracting" : "after_stroke"; }

RunResult beginRun(const Scenario& scenario, const ThreeMassSystem& system, const std::string& engine,
                   Formulation formulation) {
  RunResult run;
  run.scenarioName = scenario.name;
  run.engine = engine;
  run.formulation = formulation;
  run.gasProcess = scenario.gas.process;
  run.terminalVelocity = system.terminalVelocity();
  return run;
}

void fillMotionColumns(const ThreeMassSystem& system, double gasAt, Station& s) {
  const ThreeMassMotion& m = s.motion;
  const GasState gas = system.gas().stateAt(gasAt);
  s.gasForce = gas.force;
  s.pistonWork = gas.work;
  s.gasPressure = gas.absolutePressure;
  s.gasTemperatureRatio = gas.temperatureRatio;
  s.parachuteForce = system.parachute().drag(m.confluenceVelocity);
  s.retraction = m.confluenceDisplacement + m.payloadDisplacement;
  s.retractionRate = m.confluenceVelocity + m.payloadVelocity;
  s.retractionAcceleration = m.confluenceAcceleration + m.payloadAcceleration;
}

void closeEnergyLedger(const ThreeMassSystem& system, double initialKineticEnergy, Station& station) {
  station.kineticEnergy = system.kineticEnergy(station.motion);
  station.gravityWork = system.gravityWork(station.motion);
  station.frictionWork = system.frictionWork(station.motion.pistonDisplacement);
  station.energyResidual = (station.kineticEnergy - initialKineticEnergy) - totalWork(station);
}

double totalWork(const Station& s) {
  return s.gasWork + s.gravityWork + s.dragWork + s.elasticWork + s.dampingWork + s.frictionWork + s.impactWork;
}

}  // namespace prsls
