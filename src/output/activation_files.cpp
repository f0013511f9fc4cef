#include "prsls/output/activation_files.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "prsls/output/atomic_file.hpp"
#include "prsls/output/number_format.hpp"
#include "prsls/scenario/output_units.hpp"

namespace prsls {
namespace {

using report_units::inches;

std::string number(double value, const char* what) { return formatRoundTrip(value, what); }

}  // namespace

std::string retractionWarning(const ActivationStudy& s) {
  switch (s.retraction) {
    case EndReason::FullStroke: return "";
    case EndReason::Stalled:
      return "the retractor never finishes its stroke: the piston stalls at " +
             formatFixed(inches(s.stall ? s.stall->pistonDisplacement : 0), 2) + " in, so every height lands with "
             "the retraction stalled (no height reaches the cliff)";
    case EndReason::IterationLimit:
      return "the run ended at an iteration limit before the stroke (" +
             (s.iterationLimit ? s.iterationLimit->iteration : std::string("?")) + "): heights beyond it are unknown";
    default: return "max_time came before full stroke: heights beyond the drop reached are unknown";
  }
}

/// A grid height in inches as the grid's own decimal (120, not 119.99999999999999): the grid is
/// made in SI from decimals of inches or feet, so its values are those to within rounding.
std::string gridHeight(double meters) {
  const double in = inches(meters);
  return number(std::round(in * 1e9) / 1e9, "activation height");
}

Headline activationHeadline(const ActivationStudy& s, const std::string& scenario, const std::string& engine,
                            const std::string& formulation) {
  Headline h;
  h.subject = scenario + ": impact speed against activation height (" + engine + " engine, " + formulation + ")";
  h.verdict = s.retraction != EndReason::FullStroke ? retractionWarning(s)
              : s.window.empty() ? "No height lands at or under " + speedForPeople(s.request.targetSpeed)
                                 : "Fire at " + formatForPeople(inches(s.robust.activationHeight), 4) + " in (" +
                                       formatForPeople(report_units::feet(s.robust.activationHeight), 4) + " ft) for at most " +
                                       speedForPeople(s.robust.speed) + " within ±" +
                                       formatForPeople(inches(s.request.altimeterError), 3) + " in of altimeter error";
  h.numbers.push_back({"best height", formatForPeople(inches(s.optimal.activationHeight), 4) + " in (" +
                                          formatForPeople(report_units::feet(s.optimal.activationHeight), 4) + " ft)"});
  h.numbers.push_back({"impact at the best height", speedForPeople(s.optimal.speed)});
  for (const auto& [lo, hi] : s.window)
    h.numbers.push_back({"window at or under " + speedForPeople(s.request.targetSpeed),
                         formatForPeople(inches(lo), 4) + " to " + formatForPeople(inches(hi), 4) + " in"});
  if (s.dropAtFullStroke)
    h.numbers.push_back({"the cliff (full stroke)", "above " + formatForPeople(inches(*s.dropAtFullStroke), 4) + " in"});
  return h;
}

ReportTable activationResultsTable(const ActivationStudy& s) {
  ReportTable t{"Activation study", {"result", "value"}, {}};
  const auto add = [&t](const std::string& label, const std::string& value) { t.rows.push_back({label, value}); };
  const auto height = [](double m) { return formatForPeople(inches(m), 5) + " in"; };
  add("heights studied", height(s.request.from) + " to " + height(s.request.to) + " in steps of " + height(s.request.step));
  add("target impact speed", speedForPeople(s.request.targetSpeed));
  add("altimeter error", "±" + height(s.request.altimeterError));
  add("best height", height(s.optimal.activationHeight));
  add("impact at the best height", speedForPeople(s.optimal.speed) + ", " +
                                       (s.optimal.phase == ImpactPhase::Retracting ? "during the retraction"
                                                                                   : "after the piston locks"));
  if (s.window.empty()) add("soft-landing window", "none");
  for (const auto& [lo, hi] : s.window) add("soft-landing window", height(lo) + " to " + height(hi));
  add("robust height", height(s.robust.activationHeight));
  add("worst impact within the altimeter error", speedForPeople(s.robust.speed) + " (fired at " +
                                                     height(s.robustWorstHeight) + ")");
  if (s.dropAtFullStroke) add("drop at full stroke (the cliff)", height(*s.dropAtFullStroke));
  add("retraction", s.retraction == EndReason::FullStroke ? "reaches full stroke" : retractionWarning(s));
  return t;
}

std::string activationCsv(const ActivationStudy& study) {
  std::string text = "activation_height_in,impact_speed_in_s,impact_phase,impact_time_s\n";
  for (const ImpactPoint& p : study.grid)
    text += gridHeight(p.activationHeight) + "," + number(inches(p.speed), "impact speed") +
            "," + toString(p.phase) + "," + number(p.time, "impact time") + "\n";
  return text;
}

nlohmann::ordered_json activationJson(const ActivationStudy& s, const std::string& scenario, const std::string& engine,
                                      const std::string& formulation) {
  const auto finite = [](double value, const char* what) {
    if (!std::isfinite(value)) throw NonFiniteOutput(std::string("non-finite value for ") + what);
    return value;
  };
  nlohmann::ordered_json j;
  j["scenario"] = scenario;
  j["engine"] = engine;
  j["formulation"] = formulation;
  j["from_in"] = inches(s.request.from);
  j["to_in"] = inches(s.request.to);
  j["step_in"] = inches(s.request.step);
  j["target_speed_in_s"] = report_units::asEntered(inches(s.request.targetSpeed));
  j["altimeter_error_in"] = inches(s.request.altimeterError);
  j["optimal_activation_height_in"] = finite(inches(s.optimal.activationHeight), "optimal height");
  j["min_impact_speed_in_s"] = finite(inches(s.optimal.speed), "minimum impact speed");
  j["optimal_impact_phase"] = toString(s.optimal.phase);
  j["window_in"] = nlohmann::ordered_json::array();
  for (const auto& [lo, hi] : s.window) j["window_in"].push_back({inches(lo), inches(hi)});
  j["robust_activation_height_in"] = finite(inches(s.robust.activationHeight), "robust height");
  j["robust_worst_impact_speed_in_s"] = finite(inches(s.robust.speed), "robust worst speed");
  j["robust_worst_at_height_in"] = inches(s.robustWorstHeight);
  j["drop_at_full_stroke_in"] =
      s.dropAtFullStroke ? nlohmann::ordered_json(inches(*s.dropAtFullStroke)) : nlohmann::ordered_json(nullptr);
  j["reach_in"] = inches(s.reach);
  j["end_reason"] = toString(s.retraction);
  j["full_stroke"] = s.retraction == EndReason::FullStroke;
  return j;
}

std::string activationTable(const ActivationStudy& s, const std::string& scenario) {
  std::ostringstream out;
  char line[200];
  out << scenario << ": impact speed against activation height\n";
  if (const std::string warning = retractionWarning(s); !warning.empty()) out << "  warning: " << warning << "\n";
  out << "  height (in)   impact (in/s)   (ft/s)   phase\n";
  const std::size_t every = std::max<std::size_t>(1, s.grid.size() / 24);
  for (std::size_t i = 0; i < s.grid.size(); i += every) {
    const ImpactPoint& p = s.grid[i];
    std::snprintf(line, sizeof line, "  %11.1f   %13.1f   %6.2f   %s\n", inches(p.activationHeight), inches(p.speed),
                  report_units::feet(p.speed), toString(p.phase));
    out << line;
  }
  std::snprintf(line, sizeof line, "  optimum: fire at %.1f in (%.2f ft): lands at %.2f in/s (%.2f ft/s), %s\n",
                inches(s.optimal.activationHeight), report_units::feet(s.optimal.activationHeight), inches(s.optimal.speed),
                report_units::feet(s.optimal.speed), toString(s.optimal.phase));
  out << line;
  if (s.dropAtFullStroke) {
    std::snprintf(line, sizeof line,
                  "  cliff: above %.1f in the piston locks before touchdown and the payload speeds up\n",
                  inches(*s.dropAtFullStroke));
    out << line;
  }
  if (s.window.empty()) {
    std::snprintf(line, sizeof line, "  no height lands at or under %.1f in/s (%.1f ft/s)\n",
                  inches(s.request.targetSpeed), report_units::feet(s.request.targetSpeed));
    out << line;
  }
  for (const auto& [lo, hi] : s.window) {
    std::snprintf(line, sizeof line, "  window (impact <= %.1f in/s): %.1f to %.1f in\n", inches(s.request.targetSpeed),
                  inches(lo), inches(hi));
    out << line;
  }
  std::snprintf(line, sizeof line,
                "  robust with +/-%.1f in of altimeter error: fire at %.1f in; worst impact %.2f in/s (at %.1f in)\n",
                inches(s.request.altimeterError), inches(s.robust.activationHeight), inches(s.robust.speed),
                inches(s.robustWorstHeight));
  out << line;
  return out.str();
}

void writeActivationFiles(const std::string& directory, const ActivationStudy& study, const std::string& scenario,
                          const std::string& engine, const std::string& formulation) {
  const std::string csv = activationCsv(study);
  const std::string json = activationJson(study, scenario, engine, formulation).dump(2) + "\n";
  writeFileAtomically(directory + "/activation.csv", csv);
  writeFileAtomically(directory + "/activation.json", json);
}

}  // namespace prsls
