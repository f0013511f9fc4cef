#include "prsls/results/summary.hpp"

#include <algorithm>
#include <cmath>

#include "prsls/scenario/output_units.hpp"

namespace prsls {

namespace {

/// The time the payload spent within kHoverHeight of where it touched down (the last row)
/// under kHoverSpeed, from the rows before it.
double slowTimeInLastFoot(const std::vector<Station>& rows, std::size_t flightRows) {
  const double ground = rows[flightRows - 1].motion.payloadDisplacement;
  double time = 0;
  for (std::size_t i = flightRows - 1; i > 0; --i) {
    const Station &later = rows[i], &earlier = rows[i - 1];
    if (earlier.motion.payloadDisplacement - ground > kHoverHeight) break;
    if (std::abs(later.motion.payloadVelocity) < kHoverSpeed && std::abs(earlier.motion.payloadVelocity) < kHoverSpeed)
      time += later.time - earlier.time;
  }
  return time;
}

}  // namespace

Summary summarize(const RunResult& run, double targetSpeed) {
  Summary s;
  s.targetSpeed = targetSpeed;
  s.scenario = run.scenarioName;
  s.engine = run.engine;
  s.formulation = toString(run.formulation);
  s.gasProcess = toString(run.gasProcess);
  s.terminalVelocity = run.terminalVelocity;
  s.airDensity = run.airDensity;
  s.trigger = run.trigger;
  s.endReason = run.endReason;
  s.stall = run.stall;
  s.iterationLimit = run.iterationLimit;
  s.fullStroke = run.endReason == EndReason::FullStroke || run.lock.has_value();
  s.lock = run.lock;
  s.impact = run.impact;
  s.landing = run.landing;
  s.drift = run.drift;
  if (run.history.empty()) {
    s.outcome = landingOutcome(s.stall && !s.fullStroke, false, std::nullopt, 0, targetSpeed);
    return s;
  }

  // The flight's rows: up to first contact, where a landing follows (its own outputs are
  // RunResult::Landing's).
  const std::size_t flightRows = flightRowCount(run);
  const Station& first = run.history.front();
  const Station& last = run.history[flightRows - 1];
  s.initialLineTension = first.lineTension;
  s.finalLineTension = last.lineTension;
  s.payloadSpeedAtEnd = std::abs(last.motion.payloadVelocity);
  s.endTime = run.history.back().time;
  s.finalPistonDisplacement = last.motion.pistonDisplacement;
  s.finalGasWork = last.gasWork;
  s.steps = static_cast<int>(run.integratorSteps.value_or(last.step));
  s.integrator = run.integrator;
  if (run.lock)
    s.strokeTime = run.lock->time;
  else if (s.fullStroke)
    s.strokeTime = last.time;

  s.peakLineTension = first.lineTension;
  s.peakSuspensionTension = first.suspensionLoad();
  s.minPayloadSpeed = std::abs(first.motion.payloadVelocity);
  double ledgerScale = 0;
  for (std::size_t row = 0; row < flightRows; ++row) {
    const Station& station = run.history[row];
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
    s.peakPayloadDeceleration = std::max(s.peakPayloadDeceleration, station.motion.payloadAcceleration);
  }
  // The ledger runs through the landing too.
  for (const Station& station : run.history) {
    s.maxEnergyResidual = std::max(s.maxEnergyResidual, std::abs(station.energyResidual));
    for (double term : {station.gasWork, station.gravityWork, station.dragWork, station.elasticWork, station.dampingWork,
                        station.frictionWork, station.impactWork, station.kineticEnergy - first.kineticEnergy})
      ledgerScale = std::max(ledgerScale, std::abs(term));
    for (double term : station.extensionWork) ledgerScale = std::max(ledgerScale, std::abs(term));
  }
  s.energyResidualShare = ledgerScale > 0 ? s.maxEnergyResidual / ledgerScale : 0;
  if (run.impact) s.impactEnergy = 0.5 * run.suspendedMass * run.impact->speed * run.impact->speed;
  if (run.leastPayloadSpeed && run.leastPayloadSpeed->speed < s.minPayloadSpeed) {
    s.minPayloadSpeed = run.leastPayloadSpeed->speed;
    s.timeOfMinPayloadSpeed = run.leastPayloadSpeed->time;
    s.payloadDropAtMinSpeed = run.leastPayloadSpeed->drop;
  }
  if (run.impact) s.slowTimeInLastFoot = slowTimeInLastFoot(run.history, flightRows);
  s.outcome = landingOutcome(s.stall.has_value() && !s.fullStroke, s.payloadThrownUpward,
                             run.impact ? std::optional<double>(run.impact->speed) : std::nullopt, s.slowTimeInLastFoot,
                             targetSpeed);
  return s;
}

std::vector<SummaryField> summaryFields(const Summary& s) {
  using report_units::inchPounds;
  using report_units::inches;
  using report_units::poundsForce;
  const auto optional = [](const auto& present, double value) {
    return present ? SummaryField{"", value}.value : std::monostate{};
  };
  const double footPound = report_units::fromFeet(1) * report_units::factors().poundForce;
  return {
      {"scenario", s.scenario},
      {"engine", s.engine},
      {"formulation", s.formulation},
      {"gas_process", s.gasProcess},
      {"terminal_velocity_in_s", inches(s.terminalVelocity)},
      {"air_density_kg_m3", s.airDensity},
      {"initial_line_tension_lbf", poundsForce(s.initialLineTension)},
      {"peak_line_tension_lbf", poundsForce(s.peakLineTension)},
      {"final_line_tension_lbf", poundsForce(s.finalLineTension)},
      {"peak_suspension_tension_lbf", poundsForce(s.peakSuspensionTension)},
      {"min_payload_speed_in_s", inches(s.minPayloadSpeed)},
      {"time_of_min_payload_speed_s", s.timeOfMinPayloadSpeed},
      {"payload_drop_at_min_speed_in", inches(s.payloadDropAtMinSpeed)},
      {"stroke_time_s", optional(s.strokeTime, s.strokeTime.value_or(0))},
      {"full_stroke", s.fullStroke},
      {"end_reason", std::string(toString(s.endReason))},
      {"payload_speed_at_end_in_s", inches(s.payloadSpeedAtEnd)},
      {"steps", static_cast<long>(s.steps)},
      {"end_time_s", s.endTime},
      {"final_piston_disp_in", inches(s.finalPistonDisplacement)},
      {"max_piston_disp_in", inches(s.maxPistonDisplacement)},
      {"payload_thrown_upward", s.payloadThrownUpward},
      {"gas_work_at_end_inlbf", inchPounds(s.finalGasWork)},
      {"max_abs_energy_residual_inlbf", inchPounds(s.maxEnergyResidual)},
      {"energy_residual_share", s.energyResidualShare},
      {"impact_speed_in_s", optional(s.impact, s.impact ? inches(s.impact->speed) : 0)},
      {"impact_time_s", optional(s.impact, s.impact ? s.impact->time : 0)},
      {"impact_phase", s.impact ? SummaryField{"", std::string(toString(s.impact->phase))}.value : std::monostate{}},
      {"speed_after_lock_in_s", optional(s.lock, s.lock ? inches(s.lock->payloadSpeedAfter) : 0)},
      {"speed_before_lock_in_s", optional(s.lock, s.lock ? inches(s.lock->payloadSpeedBefore) : 0)},
      {"lock_energy_loss_inlbf", optional(s.lock, s.lock ? inchPounds(s.lock->energyLoss) : 0)},
      {"peak_payload_deceleration_g", report_units::gees(s.peakPayloadDeceleration)},
      {"impact_energy_ftlbf", optional(s.impactEnergy, s.impactEnergy.value_or(0) / footPound)},
      {"target_speed_in_s", report_units::asEntered(inches(s.targetSpeed))},
      {"outcome", std::string(toString(s.outcome))},
  };
}

std::vector<std::string> numericSummaryKeys() {
  Summary every;  // with every optional quantity present
  every.strokeTime = 0;
  every.lock = RunResult::Lock{};
  every.impact = RunResult::Impact{};
  every.impactEnergy = 0;
  std::vector<std::string> keys;
  for (const SummaryField& field : summaryFields(every))
    if (field.number()) keys.push_back(field.key);
  return keys;
}

std::string summaryLabel(const std::string& key) {
  static const std::vector<std::pair<std::string, std::string>> labels = {
      {"terminal_velocity_in_s", "terminal velocity (in/s)"},
      {"air_density_kg_m3", "air density at the drop zone (kg/m³)"},
      {"initial_line_tension_lbf", "line tension at valve opening (lbf)"},
      {"peak_line_tension_lbf", "peak line tension (lbf)"},
      {"final_line_tension_lbf", "final line tension (lbf)"},
      {"peak_suspension_tension_lbf", "peak suspension line load (lbf)"},
      {"min_payload_speed_in_s", "minimum payload speed (in/s)"},
      {"time_of_min_payload_speed_s", "time of the minimum speed (s)"},
      {"payload_drop_at_min_speed_in", "drop at the minimum speed (in)"},
      {"stroke_time_s", "stroke time (s)"},
      {"payload_speed_at_end_in_s", "payload speed at the end (in/s)"},
      {"end_time_s", "end of the run (s)"},
      {"final_piston_disp_in", "final piston travel (in)"},
      {"max_piston_disp_in", "farthest piston travel (in)"},
      {"gas_work_at_end_inlbf", "gas work (in·lbf)"},
      {"max_abs_energy_residual_inlbf", "largest energy residual (in·lbf)"},
      {"energy_residual_share", "largest energy residual over the ledger's largest term (-)"},
      {"impact_speed_in_s", "impact speed (in/s)"},
      {"impact_time_s", "time of impact (s)"},
      {"speed_after_lock_in_s", "payload speed after the lock (in/s)"},
      {"speed_before_lock_in_s", "payload speed before the lock (in/s)"},
      {"lock_energy_loss_inlbf", "energy the lock takes (in·lbf)"},
      {"peak_payload_deceleration_g", "peak payload deceleration (g)"},
      {"impact_energy_ftlbf", "impact energy (ft·lbf)"},
      {"target_speed_in_s", "soft-landing goal (in/s)"},
      // A trade study's columns beside the summary's (sweep.csv, design.json).
      {"optimal_activation_height_in", "optimal activation height (in)"},
      {"min_impact_speed_in_s", "impact speed at the optimal height (in/s)"},
      {"robust_activation_height_in", "robust activation height (in)"},
      {"robust_worst_impact_speed_in_s", "worst impact at the robust height (in/s)"},
      {"drop_at_full_stroke_in", "drop at full stroke (in)"},
  };
  for (const auto& [name, label] : labels)
    if (name == key) return label;
  return key;
}

}  // namespace prsls
