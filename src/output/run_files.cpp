#include "output/run_files.hpp"

#include <cmath>
#include <functional>
#include <sstream>

#include "output/atomic_file.hpp"
#include "output/number_format.hpp"
#include "output/report_units.hpp"

namespace prsls {
namespace {

using report_units::inches;
using report_units::inchPounds;
using report_units::poundsForce;

struct Column {
  std::string name;
  std::function<double(const Station&)> value;  ///< in output units
};

const std::vector<Column>& columns() {
  static const std::vector<Column> table = {
      {"step", [](const Station& s) { return static_cast<double>(s.step); }},
      {"time_s", [](const Station& s) { return s.time; }},
      {"dt_s", [](const Station& s) { return s.timeStep; }},
      {"piston_force_lbf", [](const Station& s) { return poundsForce(s.gasForce); }},
      {"piston_disp_in", [](const Station& s) { return inches(s.motion.pistonDisplacement); }},
      {"confluence_disp_in", [](const Station& s) { return inches(s.motion.confluenceDisplacement); }},
      {"payload_disp_in", [](const Station& s) { return inches(s.motion.payloadDisplacement); }},
      {"piston_acc_in_s2", [](const Station& s) { return inches(s.motion.pistonAcceleration); }},
      {"confluence_acc_in_s2", [](const Station& s) { return inches(s.motion.confluenceAcceleration); }},
      {"payload_acc_in_s2", [](const Station& s) { return inches(s.motion.payloadAcceleration); }},
      {"piston_vel_in_s", [](const Station& s) { return inches(s.motion.pistonVelocity); }},
      {"confluence_vel_in_s", [](const Station& s) { return inches(s.motion.confluenceVelocity); }},
      {"payload_vel_in_s", [](const Station& s) { return inches(s.motion.payloadVelocity); }},
      {"piston_work_inlbf", [](const Station& s) { return inchPounds(s.pistonWork); }},
      {"line_tension_lbf", [](const Station& s) { return poundsForce(s.lineTension); }},
      {"parachute_force_lbf", [](const Station& s) { return poundsForce(s.parachuteForce); }},
      {"retraction_in", [](const Station& s) { return inches(s.retraction); }},
      {"retraction_vel_in_s", [](const Station& s) { return inches(s.retractionRate); }},
      {"retraction_acc_in_s2", [](const Station& s) { return inches(s.retractionAcceleration); }},
      {"gas_pressure_psia", [](const Station& s) { return report_units::psi(s.gasPressure); }},
      {"gas_temperature_ratio", [](const Station& s) { return s.gasTemperatureRatio; }},
      {"kinetic_energy_inlbf", [](const Station& s) { return inchPounds(s.kineticEnergy); }},
      {"gas_work_inlbf", [](const Station& s) { return inchPounds(s.gasWork); }},
      {"gravity_work_inlbf", [](const Station& s) { return inchPounds(s.gravityWork); }},
      {"drag_work_inlbf", [](const Station& s) { return inchPounds(s.dragWork); }},
      {"line_elastic_work_inlbf", [](const Station& s) { return inchPounds(s.elasticWork); }},
      {"line_damping_work_inlbf", [](const Station& s) { return inchPounds(s.dampingWork); }},
      {"retractor_friction_work_inlbf", [](const Station& s) { return inchPounds(s.frictionWork); }},
      {"impact_work_inlbf", [](const Station& s) { return inchPounds(s.impactWork); }},
      {"energy_residual_inlbf", [](const Station& s) { return inchPounds(s.energyResidual); }},
      {"piston_locked", [](const Station& s) { return s.pistonLocked ? 1.0 : 0.0; }},
      {"suspension_tension_lbf", [](const Station& s) { return poundsForce(s.suspensionLoad()); }},
  };
  return table;
}

std::string finite(double value, const std::string& what) { return formatRoundTrip(value, what.c_str()); }

}  // namespace

const std::vector<std::string>& historyColumns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> result;
    for (const auto& column : columns()) result.push_back(column.name);
    return result;
  }();
  return names;
}

double historyValue(const Station& station, std::size_t column) { return columns().at(column).value(station); }

std::string historyCsv(const RunResult& run) {
  std::string text;
  const auto& table = columns();
  for (std::size_t i = 0; i < table.size(); ++i) text += (i ? "," : "") + table[i].name;
  text += '\n';
  for (const Station& station : run.history) {
    text += std::to_string(station.step);
    for (std::size_t i = 1; i < table.size(); ++i) {
      text += ',';
      text += finite(table[i].value(station), table[i].name + " at step " + std::to_string(station.step));
    }
    text += '\n';
  }
  return text;
}

nlohmann::ordered_json summaryJson(const Summary& s) {
  const auto checked = [](double value, const char* what) {
    if (!std::isfinite(value)) throw NonFiniteOutput(std::string("non-finite value for ") + what);
    return value;
  };
  nlohmann::ordered_json j;
  j["scenario"] = s.scenario;
  j["engine"] = s.engine;
  j["formulation"] = s.formulation;
  j["gas_process"] = s.gasProcess;
  j["terminal_velocity_in_s"] = checked(inches(s.terminalVelocity), "terminal_velocity_in_s");
  j["initial_line_tension_lbf"] = checked(poundsForce(s.initialLineTension), "initial_line_tension_lbf");
  j["peak_line_tension_lbf"] = checked(poundsForce(s.peakLineTension), "peak_line_tension_lbf");
  j["final_line_tension_lbf"] = checked(poundsForce(s.finalLineTension), "final_line_tension_lbf");
  j["peak_suspension_tension_lbf"] = checked(poundsForce(s.peakSuspensionTension), "peak_suspension_tension_lbf");
  j["min_payload_speed_in_s"] = checked(inches(s.minPayloadSpeed), "min_payload_speed_in_s");
  j["time_of_min_payload_speed_s"] = checked(s.timeOfMinPayloadSpeed, "time_of_min_payload_speed_s");
  j["payload_drop_at_min_speed_in"] = checked(inches(s.payloadDropAtMinSpeed), "payload_drop_at_min_speed_in");
  j["stroke_time_s"] = s.strokeTime ? nlohmann::ordered_json(checked(*s.strokeTime, "stroke_time_s")) : nullptr;
  j["full_stroke"] = s.fullStroke;
  j["end_reason"] = toString(s.endReason);
  j["payload_speed_at_end_in_s"] = checked(inches(s.payloadSpeedAtEnd), "payload_speed_at_end_in_s");
  j["steps"] = s.steps;
  j["end_time_s"] = checked(s.endTime, "end_time_s");
  j["final_piston_disp_in"] = checked(inches(s.finalPistonDisplacement), "final_piston_disp_in");
  j["max_piston_disp_in"] = checked(inches(s.maxPistonDisplacement), "max_piston_disp_in");
  j["payload_thrown_upward"] = s.payloadThrownUpward;
  j["gas_work_at_end_inlbf"] = checked(inchPounds(s.finalGasWork), "gas_work_at_end_inlbf");
  j["max_abs_energy_residual_inlbf"] = checked(inchPounds(s.maxEnergyResidual), "max_abs_energy_residual_inlbf");
  j["impact_speed_in_s"] = s.impact ? nlohmann::ordered_json(checked(inches(s.impact->speed), "impact_speed")) : nullptr;
  j["impact_time_s"] = s.impact ? nlohmann::ordered_json(checked(s.impact->time, "impact_time")) : nullptr;
  j["impact_phase"] = s.impact ? nlohmann::ordered_json(toString(s.impact->phase)) : nullptr;
  j["speed_after_lock_in_s"] =
      s.lock ? nlohmann::ordered_json(checked(inches(s.lock->payloadSpeedAfter), "speed_after_lock")) : nullptr;
  j["speed_before_lock_in_s"] =
      s.lock ? nlohmann::ordered_json(checked(inches(s.lock->payloadSpeedBefore), "speed_before_lock")) : nullptr;
  j["lock_energy_loss_inlbf"] =
      s.lock ? nlohmann::ordered_json(checked(inchPounds(s.lock->energyLoss), "lock_energy_loss")) : nullptr;
  if (s.stall) {
    j["stall"] = {{"time_s", checked(s.stall->time, "stall.time_s")},
                  {"piston_disp_in", checked(inches(s.stall->pistonDisplacement), "stall.piston_disp_in")},
                  {"target_piston_disp_in", checked(inches(s.stall->targetDisplacement), "stall.target")},
                  {"piston_force_lbf", checked(poundsForce(s.stall->pistonForce), "stall.piston_force_lbf")},
                  {"line_tension_lbf", checked(poundsForce(s.stall->lineTension), "stall.line_tension_lbf")},
                  {"time_step_trials", s.stall->iterations},
                  {"established_by", s.stall->establishedBy}};
  } else {
    j["stall"] = nullptr;
  }
  if (s.iterationLimit) {
    j["iteration_limit"] = {{"iteration", s.iterationLimit->iteration},
                            {"budget", s.iterationLimit->budget},
                            {"time_s", checked(s.iterationLimit->time, "iteration_limit.time_s")},
                            {"piston_disp_in", checked(inches(s.iterationLimit->pistonDisplacement),
                                                       "iteration_limit.piston_disp_in")},
                            {"why", s.iterationLimit->why}};
  } else {
    j["iteration_limit"] = nullptr;
  }
  return j;
}

std::string stallDescription(const Summary& s) {
  if (!s.stall) return "";
  return "piston stalled at " + formatFixed(inches(s.stall->pistonDisplacement), 3) + " in (t = " +
         formatFixed(s.stall->time, 4) + " s), short of " + formatFixed(inches(s.stall->targetDisplacement), 3) +
         " in: the gas pushes with " + formatFixed(poundsForce(s.stall->pistonForce), 1) +
         " lbf there against a line load of " + formatFixed(poundsForce(s.stall->lineTension), 1) + " lbf (" +
         s.stall->establishedBy + ")";
}

std::string iterationLimitDescription(const Summary& s) {
  if (!s.iterationLimit) return "";
  return s.iterationLimit->iteration + " gave up at t = " + formatFixed(s.iterationLimit->time, 4) +
         " s, piston at " + formatFixed(inches(s.iterationLimit->pistonDisplacement), 3) + " in: " +
         s.iterationLimit->why + " (budget " + std::to_string(s.iterationLimit->budget) + ")";
}

std::string summaryTable(const Summary& s) {
  std::ostringstream out;
  const auto row = [&out](const std::string& label, const std::string& value) {
    out << "  " << label << std::string(label.size() < 30 ? 30 - label.size() : 1, ' ') << value << '\n';
  };
  out << s.scenario << '\n';
  out << "  engine " << s.engine << ", formulation " << s.formulation << ", gas " << s.gasProcess << "\n";
  row("terminal velocity", formatFixed(inches(s.terminalVelocity), 1) + " in/s (" +
                               formatFixed(inches(s.terminalVelocity) / 12.0, 2) + " ft/s)");
  row("initial line tension", formatFixed(poundsForce(s.initialLineTension), 1) + " lbf");
  row("peak line tension", formatFixed(poundsForce(s.peakLineTension), 1) + " lbf");
  if (std::abs(s.peakSuspensionTension - s.peakLineTension) > 1e-9 * s.peakLineTension)
    row("peak suspension line load", formatFixed(poundsForce(s.peakSuspensionTension), 1) + " lbf");
  row("minimum payload speed", formatFixed(inches(s.minPayloadSpeed), 1) + " in/s at " +
                                   formatFixed(s.timeOfMinPayloadSpeed, 3) + " s, after a drop of " +
                                   formatFixed(inches(s.payloadDropAtMinSpeed), 1) + " in");
  row("final line tension", formatFixed(poundsForce(s.finalLineTension), 1) + " lbf");
  row("payload speed at end", formatFixed(inches(s.payloadSpeedAtEnd), 1) + " in/s");
  if (s.fullStroke)
    row("full stroke at", formatFixed(*s.strokeTime, 3) + " s");
  else
    row("piston travel", "at most " + formatFixed(inches(s.maxPistonDisplacement), 2) + " in; " +
                             formatFixed(inches(s.finalPistonDisplacement), 2) + " in at " + formatFixed(s.endTime, 3) +
                             " s (no full stroke)");
  if (s.lock)
    row("piston locks at full stroke", "payload " + formatFixed(inches(s.lock->payloadSpeedBefore), 1) + " -> " +
                                           formatFixed(inches(s.lock->payloadSpeedAfter), 1) + " in/s");
  if (s.impact)
    row("ground impact", formatFixed(inches(s.impact->speed), 1) + " in/s (" +
                             formatFixed(inches(s.impact->speed) / 12.0, 2) + " ft/s) at " +
                             formatFixed(s.impact->time, 3) + " s, " + toString(s.impact->phase));
  row("end", std::string(toString(s.endReason)) + " after " + std::to_string(s.steps) + " steps");
  row("energy residual (max)", formatFixed(inchPounds(s.maxEnergyResidual), 3) + " in-lbf of " +
                                   formatFixed(inchPounds(s.finalGasWork), 1) + " in-lbf gas work");
  if (s.payloadThrownUpward) out << "  warning: the payload is thrown upward (over-pressure)\n";
  if (s.stall) out << "  warning: " << stallDescription(s) << '\n';
  if (s.iterationLimit) out << "  warning: " << iterationLimitDescription(s) << '\n';
  if (s.impact && s.impact->phase == ImpactPhase::AfterStroke)
    out << "  warning: landed after the piston locked at full stroke; fire lower to land during the retraction\n";
  return out.str();
}

void writeRunFiles(const std::string& directory, const RunResult& run, const Summary& summary) {
  // Format everything first: a non-finite value stops the run before any file is touched.
  const std::string history = historyCsv(run);
  const std::string json = summaryJson(summary).dump(2) + "\n";
  writeFileAtomically(directory + "/history.csv", history);
  writeFileAtomically(directory + "/summary.json", json);
}

}  // namespace prsls
