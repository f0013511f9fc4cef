#include "results/summary.hpp"

#include <algorithm>
#include <cmath>

namespace prsls {

Summary summarize(const RunResult& run) {
  Summary s;
  s.scenario = run.scenarioName;
  s.engine = run.engine;
  s.formulation = toString(run.formulation);
  s.gasProcess = toString(run.gasProcess);
  s.terminalVelocity = run.terminalVelocity;
  s.endReason = run.endReason;
  s.stall = run.stall;
  s.iterationLimit = run.iterationLimit;
  s.fullStroke = run.endReason == EndReason::FullStroke || run.lock.has_value();
  s.lock = run.lock;
  s.impact = run.impact;
  if (run.history.empty()) return s;

  const Station& first = run.history.front();
  const Station& last = run.history.back();
  s.initialLineTension = first.lineTension;
  s.finalLineTension = last.lineTension;
  s.payloadSpeedAtEnd = std::abs(last.motion.payloadVelocity);
  s.endTime = last.time;
  s.finalPistonDisplacement = last.motion.pistonDisplacement;
  s.finalGasWork = last.gasWork;
  s.steps = last.step;
  if (run.lock)
    s.strokeTime = run.lock->time;
  else if (s.fullStroke)
    s.strokeTime = last.time;

  s.peakLineTension = first.lineTension;
  s.peakSuspensionTension = first.suspensionLoad();
  s.minPayloadSpeed = std::abs(first.motion.payloadVelocity);
  for (const Station& station : run.history) {
    s.peakLineTension = std::max(s.peakLineTension, station.lineTension);
    s.peakSuspensionTension = std::max(s.peakSuspensionTension, station.suspensionLoad());
    s.maxPistonDisplacement = std::max(s.maxPistonDisplacement, station.motion.pistonDisplacement);
    const double speed = std::abs(station.motion.payloadVelocity);
    if (speed < s.minPayloadSpeed) {
      s.minPayloadSpeed = speed;
      s.timeOfMinPayloadSpeed = station.time;
      s.payloadDropAtMinSpeed = -station.motion.payloadDisplacement;
    }
    // Payload velocity is positive up.
    if (station.motion.payloadVelocity > 0) s.payloadThrownUpward = true;
    s.maxEnergyResidual = std::max(s.maxEnergyResidual, std::abs(station.energyResidual));
  }
  if (run.leastPayloadSpeed && run.leastPayloadSpeed->speed < s.minPayloadSpeed) {
    s.minPayloadSpeed = run.leastPayloadSpeed->speed;
    s.timeOfMinPayloadSpeed = run.leastPayloadSpeed->time;
    s.payloadDropAtMinSpeed = run.leastPayloadSpeed->drop;
  }
  return s;
}

}  // namespace prsls
