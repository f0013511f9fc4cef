#include "results/run_result.hpp"

namespace prsls {

const char* toString(EndReason reason) {
  switch (reason) {
    case EndReason::FullStroke: return "full_stroke";
    case EndReason::MaxTime: return "max_time";
    case EndReason::Stalled: return "stalled";
    case EndReason::Touchdown: return "touchdown";
  }
  return "";
}

const char* toString(ImpactPhase phase) { return phase == ImpactPhase::Retracting ? "retracting" : "after_stroke"; }

void closeEnergyLedger(const ThreeMassSystem& system, double initialKineticEnergy, Station& station) {
  station.kineticEnergy = system.kineticEnergy(station.motion);
  station.gravityWork = system.gravityWork(station.motion);
  station.energyResidual =
      (station.kineticEnergy - initialKineticEnergy) -
      (station.gasWork + station.gravityWork + station.dragWork + station.impactWork);
}

}  // namespace prsls
