#include "prsls/output/run_files.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <type_traits>
#include <variant>

#include "prsls/output/detail/history_rows.hpp"
#include "prsls/util/detail/atomic_file.hpp"
#include "prsls/util/number_format.hpp"
#include "prsls/scenario/output_units.hpp"

namespace prsls {
namespace {

using report_units::inches;
using report_units::inchPounds;
using report_units::poundsForce;

std::string finite(double value, const std::string& what) { return formatRoundTrip(value, what.c_str()); }

}  // namespace

std::vector<Station> descentBeforeOpening(const RunResult& run) {
  std::vector<Station> rows;
  if (!run.trigger || run.history.empty() || !(run.trigger->openingTime > 0)) return rows;
  const Station& opening = run.history.front();
  const auto column = [&](const char* name) {
    for (std::size_t i = 0; i < run.declaredColumns.size(); ++i)
      if (run.declaredColumns[i].name == name) return i;
    return run.declaredColumns.size();
  };
  const std::size_t drift = column("payload_drift"), sideways = column("payload_horizontal_velocity");
  const long count = static_cast<long>(std::ceil(run.trigger->openingTime / kDescentRowInterval - 1e-9));
  for (long k = 0; k < count; ++k) {
    const double t = -run.trigger->openingTime + static_cast<double>(k) * kDescentRowInterval;
    Station s = opening;
    s.step = static_cast<int>(k - count);
    s.time = t;
    s.timeStep = k == 0 ? 0 : kDescentRowInterval;
    ThreeMassMotion& m = s.motion;
    m = {0, 0, 0, opening.motion.payloadDisplacement + opening.motion.payloadVelocity * t, opening.motion.payloadVelocity, 0,
         opening.motion.confluenceDisplacement + opening.motion.confluenceVelocity * t, opening.motion.confluenceVelocity, 0};
    s.gasForce = 0;
    s.pistonWork = 0;
    s.gasTemperatureRatio = 1;
    s.lineTension = opening.parachuteForce;
    if (s.suspensionTension) s.suspensionTension = opening.parachuteForce;
    s.retractionAcceleration = 0;
    s.gasWork = s.gravityWork = s.dragWork = s.elasticWork = s.dampingWork = s.frictionWork = s.impactWork = 0;
    std::fill(s.extensionWork.begin(), s.extensionWork.end(), 0.0);
    s.energyResidual = 0;
    s.pistonLocked = false;
    if (drift < s.declaredValues.size() && sideways < s.declaredValues.size())
      s.declaredValues[drift] += opening.declaredValues[sideways] * t;
    rows.push_back(std::move(s));
  }
  return rows;
}


std::string historyCsv(const RunResult& run) {
  const std::vector<std::string> names = historyColumns(run);
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) text += (i ? "," : "") + names[i];
  text += '\n';
  forEachHistoryRow(run, [&](const Station& station) {
    text += std::to_string(station.step);
    for (std::size_t i = 1; i < names.size(); ++i) {
      text += ',';
      text += finite(historyValue(run, station, i), names[i] + " at step " + std::to_string(station.step));
    }
    text += '\n';
  });
  return text;
}

nlohmann::ordered_json summaryJson(const Summary& s) {
  const auto checked = [](double value, const std::string& what) {
    if (!std::isfinite(value)) throw NonFiniteOutput("non-finite value for " + what);
    return value;
  };
  nlohmann::ordered_json j;
  for (const SummaryField& field : summaryFields(s)) {
    nlohmann::ordered_json& entry = j[field.key];
    std::visit(
        [&](const auto& value) {
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, std::monostate>)
            entry = nullptr;
          else if constexpr (std::is_same_v<T, double>)
            entry = checked(value, field.key);
          else
            entry = value;
        },
        field.value);
  }
  if (s.stall) {
    j["stall"] = {{"time_s", checked(s.stall->time, "stall.time_s")},
                  {"piston_disp_in", checked(inches(s.stall->pistonDisplacement), "stall.piston_disp_in")},
                  {"target_piston_disp_in", checked(inches(s.stall->targetDisplacement), "stall.target")},
                  {"piston_force_lbf", checked(poundsForce(s.stall->pistonForce), "stall.piston_force_lbf")},
                  {"line_tension_lbf", checked(poundsForce(s.stall->lineTension), "stall.line_tension_lbf")},
                  {"holding_force_lbf", checked(poundsForce(s.stall->holdingForce), "stall.holding_force_lbf")},
                  {"time_step_trials", s.stall->iterations},
                  {"established_by", s.stall->establishedBy}};
  } else {
    j["stall"] = nullptr;
  }
  j["warnings"] = summaryWarnings(s);
  // Which body touched the ground first, and its own speed then (impact_speed_in_s is the
  // ground reference's): present when the run touched down.
  if (s.impact)
    j["first_contact"] = {{"body", s.impact->body},
                          {"speed_in_s", checked(inches(s.impact->bodySpeed), "first_contact.speed_in_s")}};
  // Where the sensor opened the valve (the activation height of the run), when the decision
  // was, relative to valve opening (negative), and the reading it took: with a sensor only.
  // A planar model's touchdown: the payload's speeds, the line's swing, the drift from valve
  // opening, and the tip-over margin (with the payload's base and centre of gravity given).
  if (s.drift) {
    const RunResult::Drift& d = *s.drift;
    const double footPound = report_units::fromFeet(1) * report_units::factors().poundForce;
    const double degree = 180 / M_PI;
    j["impact_vertical_speed_ft_s"] = checked(report_units::feet(d.verticalSpeed), "impact_vertical_speed_ft_s");
    j["impact_horizontal_speed_ft_s"] = checked(report_units::feet(d.horizontalSpeed), "impact_horizontal_speed_ft_s");
    j["impact_resultant_speed_ft_s"] =
        checked(report_units::feet(std::hypot(d.verticalSpeed, d.horizontalSpeed)), "impact_resultant_speed_ft_s");
    j["swing_angle_at_impact_deg"] = checked(d.swingAngle * degree, "swing_angle_at_impact_deg");
    j["swing_rate_at_impact_deg_s"] = checked(d.swingRate * degree, "swing_rate_at_impact_deg_s");
    j["drift_ft"] = checked(report_units::feet(d.distance), "drift_ft");
    if (d.tipOverMargin)
      j["tip_over_margin_ftlbf"] = checked(*d.tipOverMargin / footPound, "tip_over_margin_ftlbf");
    else
      j["tip_over_margin_ftlbf"] = nullptr;
  }
  if (s.landing) {
    const RunResult::Landing& l = *s.landing;
    const double footPound = report_units::fromFeet(1) * report_units::factors().poundForce;
    j["landing_peak_deceleration_g"] = checked(report_units::gees(l.peakDeceleration), "landing_peak_deceleration_g");
    j["landing_peak_load_factor"] = checked(l.peakLoadFactor, "landing_peak_load_factor");
    j["landing_peak_load_factor_filtered"] = checked(l.peakLoadFactorFiltered, "landing_peak_load_factor_filtered");
    j["landing_mean_deceleration_g"] = checked(report_units::gees(l.meanDeceleration), "landing_mean_deceleration_g");
    j["landing_contact_speed_ft_s"] = checked(report_units::feet(l.contactSpeed), "landing_contact_speed_ft_s");
    j["pad_stroke_used_in"] = checked(inches(l.strokeUsed), "pad_stroke_used_in");
    j["pad_bottomed_out"] = l.bottomedOut;
    j["rebound_height_in"] = checked(inches(l.reboundHeight), "rebound_height_in");
    if (l.timeToRest)
      j["landing_time_to_rest_s"] = checked(*l.timeToRest, "landing_time_to_rest_s");
    else
      j["landing_time_to_rest_s"] = nullptr;
    j["landing_energy_absorbed_ftlbf"] = checked(l.energyAbsorbed / footPound, "landing_energy_absorbed_ftlbf");
    j["landing_ended_by"] = l.endedBy;
  }
  if (s.trigger) {
    j["trigger_fired"] = s.trigger->fired;
    j["activation_height_ft"] = checked(report_units::feet(s.trigger->openingHeight), "activation_height_ft");
    j["trigger_time_s"] = checked(s.trigger->decisionTime - s.trigger->openingTime, "trigger_time_s");
    j["trigger_reading_ft"] = checked(report_units::feet(s.trigger->reading), "trigger_reading_ft");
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
         " in: the gas pushes the piston with " + formatFixed(poundsForce(s.stall->pistonForce), 1) +
         " lbf there, against " + formatFixed(poundsForce(s.stall->holdingForce), 1) +
         " lbf holding it back (the pulleys' N times the line's " + formatFixed(poundsForce(s.stall->lineTension), 1) +
         " lbf, and its own weight) (" + s.stall->establishedBy + ")";
}

std::string iterationLimitDescription(const Summary& s) {
  if (!s.iterationLimit) return "";
  return s.iterationLimit->iteration + " gave up at t = " + formatFixed(s.iterationLimit->time, 4) +
         " s, piston at " + formatFixed(inches(s.iterationLimit->pistonDisplacement), 3) + " in: " +
         s.iterationLimit->why + " (budget " + std::to_string(s.iterationLimit->budget) + ")";
}

std::vector<std::string> summaryWarnings(const Summary& s) {
  std::vector<std::string> warnings;
  if (s.stall) warnings.push_back(stallDescription(s));
  if (s.iterationLimit) warnings.push_back(iterationLimitDescription(s));
  if (s.payloadThrownUpward) warnings.push_back("the payload is thrown upward (over-pressure)");
  if (s.impact && s.impact->phase == ImpactPhase::AfterStroke)
    warnings.push_back("landed after the piston locked at full stroke; fire lower to land during the retraction");
  if (s.endReason == EndReason::MaxTime && !s.fullStroke) warnings.push_back("max_time came before full stroke");
  if (s.impact && s.impact->bodyIsCanopy)
    warnings.push_back("the canopy (" + s.impact->body + ") touched the ground before the " + s.impact->reference +
                       ": the retraction (N times the stroke) pulled it down past the " + s.impact->reference +
                       ", which no real line allows; check the mechanical advantage, the stroke and the canopy's distance "
                       "above the " + s.impact->reference);
  if (s.energyResidualShare > kLedgerWarningShare)
    warnings.push_back("the energy ledger does not close: its residual reaches " +
                       formatFixed(100 * s.energyResidualShare, 2) + " % of its largest term (" +
                       (s.formulation == "report" ? "the report formulation's piston-inertia defect, or " : "") +
                       "inputs beyond what the integration resolves)");
  return warnings;
}

std::string summaryTable(const Summary& s) {
  std::ostringstream out;
  const auto row = [&out](const std::string& label, const std::string& value) {
    out << "  " << label << std::string(label.size() < 30 ? 30 - label.size() : 1, ' ') << value << '\n';
  };
  out << s.scenario << '\n';
  out << "  engine " << s.engine << ", formulation " << s.formulation << ", gas " << s.gasProcess << "\n";
  // The report's numbers, as the report writes them: four significant digits, speeds in ft/s
  // (the goal's unit) with in/s beside.
  const auto force = [](double newtons) { return formatForPeople(poundsForce(newtons), 4) + " lbf"; };
  const auto seconds = [](double t) { return formatForPeople(t, 4) + " s"; };
  const auto length = [](double meters) { return formatForPeople(inches(meters), 4) + " in"; };
  row("terminal velocity", speedForPeople(s.terminalVelocity));
  row("initial line tension", force(s.initialLineTension));
  row("peak line tension", force(s.peakLineTension));
  if (std::abs(s.peakSuspensionTension - s.peakLineTension) > 1e-9 * s.peakLineTension)
    row("peak suspension line load", force(s.peakSuspensionTension));
  row("minimum payload speed", speedForPeople(s.minPayloadSpeed) + " at " + seconds(s.timeOfMinPayloadSpeed) +
                                   ", after a drop of " + length(s.payloadDropAtMinSpeed));
  row("final line tension", force(s.finalLineTension));
  row("payload speed at end", speedForPeople(s.payloadSpeedAtEnd));
  if (s.fullStroke)
    row("full stroke at", seconds(*s.strokeTime));
  else
    row("piston travel", "at most " + length(s.maxPistonDisplacement) + "; " + length(s.finalPistonDisplacement) + " at " +
                             seconds(s.landing ? s.landing->contactTime : s.endTime) + " (no full stroke)");  // the flight's
  if (s.lock)
    row("piston locks at full stroke", "payload " + speedForPeople(s.lock->payloadSpeedBefore) + " -> " +
                                           speedForPeople(s.lock->payloadSpeedAfter));
  if (s.impact)
    row("ground impact", speedForPeople(s.impact->speed) + " at " + seconds(s.impact->time) + ", " + toString(s.impact->phase));
  if (s.impact && s.impact->body != s.impact->reference)
    row("first contact", s.impact->body + " at " + speedForPeople(s.impact->bodySpeed) + ", before the " +
                             s.impact->reference + " (the impact speed is the " + s.impact->reference + "'s)");
  if (s.drift) {
    const RunResult::Drift& d = *s.drift;
    std::ostringstream swing;
    swing.precision(3);
    swing << d.swingAngle * 180 / M_PI << " deg";
    row("drift and swing", "horizontal " + speedForPeople(d.horizontalSpeed) + " at touchdown, drifted " + formatForPeople(report_units::feet(d.distance), 4) + " ft" +
                               ", line " + swing.str() + " from the vertical" +
                               (d.tipOverMargin ? (*d.tipOverMargin < 0 ? ", tips over" : ", stays upright") : ""));
  }
  if (s.landing) {
    const RunResult::Landing& l = *s.landing;
    row("landing", "peak load factor " + formatForPeople(l.peakLoadFactor, 4) + " g (CFC 60: " +
                       formatForPeople(l.peakLoadFactorFiltered, 4) + " g), pad crushed " + length(l.strokeUsed) +
                       (l.bottomedOut ? ", bottomed out" : "") +
                       (l.reboundHeight > 0 ? ", rebound " + length(l.reboundHeight) : "") +
                       (l.timeToRest ? ", at rest after " + seconds(*l.timeToRest) : ", not at rest by the end"));
  }
  row("outcome", std::string(toString(s.outcome)) +
                     (s.impact ? " (the goal: " + speedForPeople(s.targetSpeed) + ")"
                               : s.outcome == Outcome::NotLanded ? " (no ground: no activation height)" : ""));
  row("end", std::string(toString(s.endReason)) + " after " + std::to_string(s.steps) + " steps" +
                 (s.integrator.empty() ? "" : " (" + s.integrator + ")"));
  row("energy residual (max)", formatForPeople(inchPounds(s.maxEnergyResidual), 3) + " in-lbf of " +
                                   formatForPeople(inchPounds(s.finalGasWork), 5) + " in-lbf gas work");
  for (const std::string& warning : summaryWarnings(s)) out << "  warning: " << warning << '\n';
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
