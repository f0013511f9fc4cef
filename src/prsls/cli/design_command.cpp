// prsls design SCENARIO --target-speed V: the smallest value of a key (by default the tank
// pressure) that soft-lands the cargo, and the height to fire at; design.json, design.yaml
// (the designed scenario, ready for prsls run) and report.html.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <algorithm>
#include <memory>
#include <sstream>
#include <ostream>

#include "prsls/touchdown/trigger.hpp"
#include "prsls/cli/command.hpp"
#include "prsls/cli/options.hpp"
#include "prsls/output/design_files.hpp"
#include "prsls/util/number_format.hpp"
#include "prsls/output/output_folder.hpp"
#include "prsls/output/report.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/input_file.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/scenario/quantities.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/sweep/design.hpp"

namespace prsls::cli {

namespace {

namespace fs = std::filesystem;
using report_units::feet;
using report_units::inches;

struct DesignOptions {
  std::string scenario, targetSpeed, key = "retractor.initial_pressure", engine = "auto", out, formulation,
                                     altimeterError, cliffMargin, criterion, resolution, maximum, scheme;
  std::vector<std::string> range;
  std::optional<double> minProbability;
  long triggerDraws = 200;
  bool force = false;
  CLI::Option* outOption = nullptr;
};

/// The unit the base scenario gives `key` in ("220 psi": psi), or its declared default.
std::string unitOfKey(const YAML::Node& base, const std::string& key) {
  YAML::Node node = YAML::Clone(base);
  std::stringstream path(key);
  for (std::string part; std::getline(path, part, '.');) {
    if (!node.IsMap() || !node[part]) return "";
    YAML::Node next = node[part];
    node.reset(next);
  }
  const auto parts = node.IsScalar() ? splitNumberAndUnit(node.Scalar()) : std::nullopt;
  if (parts && !parts->second.empty()) return parts->second;
  const QuantityDeclaration* declaration = findQuantity(key);
  return declaration ? declaration->unit : "";
}

/// A value of `key` given on the command line (`option`), in the unit the scenario gives the key
/// in: a quantity in any unit of its dimension, a bare number in that unit; checked against
/// the key's range.
double keyValue(const std::string& text, const std::string& option, const std::string& key, const std::string& unit) {
  const QuantityDeclaration* declaration = findQuantity(key);
  double value = 0;
  if (declaration && declaration->dimension) {
    const double si = parseQuantity(text, option, *declaration->dimension, unit, -1e300, 1e300);
    value = units::fromSI(si, unit, *declaration->dimension);
  } else {
    const auto parts = splitNumberAndUnit(text);
    if (!parts || !parts->second.empty() || !std::isfinite(parts->first))
      throw InputError("", 0, option, "expected a plain number for " + key + ", got '" + text + "'");
    value = parts->first;
  }
  // Within what the key accepts at all: a search may not start from a value no scenario could
  // have (a negative pressure).
  const std::string written = formatRoundTrip(value, "value") + (unit.empty() ? "" : " " + unit);
  if (declaration) {
    try {
      declaredValueFromText(*declaration, written, "", 0);
    } catch (const InputError&) {
      throw InputError("", 0, option, "expected values " + rangeText(*declaration) + " (" + key + "'s range), got " + written);
    }
  } else if (!(value >= 2 && value <= 1000)) {
    throw InputError("", 0, option, "expected values from 2 to 1000 for " + key + ", got " + written);
  }
  return value;
}

/// The model path design.yaml gives: the base's own model (it names one), relative to the result
/// folder so that the folder can move; none for the bundled default.
std::string modelForDesign(const YAML::Node& base, const Scenario& scenario, const std::string& folder) {
  if (!base.IsMap() || !base["model"]) return "";
  std::error_code error;
  const fs::path relative = fs::relative(fs::absolute(scenario.modelFile), fs::absolute(folder), error);
  return error || relative.empty() ? fs::absolute(scenario.modelFile).string() : relative.string();
}

int designRetractor(const DesignOptions& options, const Invocation& io) {
  const Scenario scenario = loadScenarioFile(options.scenario);  // a bad scenario is refused before any search
  warnDeprecations(scenario, io.err);
  if (options.outOption->count() > 0 && options.out.empty())
    throw InputError("", 0, "--out", "expected a folder, got an empty path");
  const std::string folderName =
      options.out.empty() ? (fs::path("results") / (fs::path(options.scenario).stem().string() + "-design")).string() : options.out;
  const YAML::Node base = parseYamlDocument(readInputFile(options.scenario, "scenario", kMaxYamlInputBytes), options.scenario, "scenario");
  DesignRequest request;
  request.key = options.key;
  request.engine = options.engine;
  request.targetSpeed = quantityOption(options.targetSpeed, "--target-speed", units::Dimension::Velocity, "ft/s", 0, 1e4, io);
  if (!options.altimeterError.empty())
    request.altimeterError =
        quantityOption(options.altimeterError, "--altimeter-error", units::Dimension::Length, "ft", -1e-300, 1000, io);
  if (!options.cliffMargin.empty())
    request.cliffMargin = quantityOption(options.cliffMargin, "--cliff-margin", units::Dimension::Length, "ft", -1e-300, 1000, io);
  if (!options.formulation.empty())
    request.formulation = formulationOptionValue(options.formulation, io.err);
  if (!options.scheme.empty())
    request.scheme = options.scheme == "listing" ? Scheme::Listing : options.scheme == "refined" ? Scheme::Refined : Scheme::Adaptive;
  if (!options.criterion.empty())
    request.criterion = options.criterion == "smallest" ? DesignCriterion::Smallest
                        : options.criterion == "largest" ? DesignCriterion::Largest
                                                          : DesignCriterion::Margin;
  if (request.engine == "simbody" && request.formulation == Formulation::Report)
    io.err << "prsls: warning: --formulation report does not apply to the simbody engine (its model is consistent); ignored\n";
  const std::string unit = unitOfKey(base, options.key);
  if (!options.range.empty()) {
    const double lo = keyValue(options.range[0], "--range", options.key, unit);
    const double hi = keyValue(options.range[1], "--range", options.key, unit);
    if (!(hi > lo)) throw InputError("", 0, "--range", "expected LO < HI, got " + formatForPeople(lo) + " and " + formatForPeople(hi));
    request.range = std::make_pair(lo, hi);
    io.err << "prsls: --range is " << formatForPeople(lo) << " to " << formatForPeople(hi) << (unit.empty() ? "" : " " + unit) << "\n";
  }
  if (!options.maximum.empty()) request.maximum = keyValue(options.maximum, "--max", options.key, unit);
  if (!options.resolution.empty()) {
    const auto parts = splitNumberAndUnit(options.resolution);
    double resolution = parts && parts->second.empty() ? parts->first : 0;
    if (parts && !parts->second.empty()) {
      const QuantityDeclaration* declaration = findQuantity(options.key);
      if (!declaration || !declaration->dimension)
        throw InputError("", 0, "--resolution", "expected a plain number for " + options.key);
      resolution = units::fromSI(parseQuantity(options.resolution, "--resolution", *declaration->dimension, unit, 0, 1e300),
                                 unit, *declaration->dimension);
    }
    if (!(resolution > 0) || !std::isfinite(resolution))
      throw InputError("", 0, "--resolution", "expected a positive step of " + options.key + ", got '" + options.resolution + "'");
    request.resolution = resolution;
  }
  request.minProbability = options.minProbability;
  request.triggerDraws = options.triggerDraws;
  OutputFolder folder(folderName, options.force, inputsOf(scenario));
  const fs::path parent = fs::path(options.scenario).parent_path();
  const DesignAnswer answer = designFor(base, options.scenario, parent.empty() ? "." : parent.string(), request);
  writeDesignFiles(folder.staging(), answer, request, modelForDesign(base, scenario, folder.path()));

  const std::string unitText = answer.unit.empty() ? "" : " " + answer.unit;
  const std::string within = request.altimeterError > 0
                                 ? " anywhere within ±" + formatForPeople(feet(request.altimeterError), 3) + " ft of altimeter error"
                                 : "";
  ReportContent report;
  report.title = "PRSLS design: " + scenario.name;
  report.command = io.commandText;
  report.headline.subject = scenario.name + ": " + answer.key + " to land at or under " + speedForPeople(request.targetSpeed) +
                            within + " (" + toString(answer.criterion) + "; " + request.engine + " engine, " +
                            (answer.formulation.empty() ? "the scenario's formulation" : answer.formulation + " formulation") + ")";
  std::ostringstream out;
  char line[600];
  if (answer.value && answer.study) {
    const ActivationStudy& s = *answer.study;
    report.headline.verdict = answer.key + " = " + formatForPeople(*answer.value, 6) + unitText + ", fired at " +
                              formatForPeople(feet(s.robust.activationHeight), 4) + " ft (" +
                              formatForPeople(inches(s.robust.activationHeight), 4) + " in)";
    report.headline.numbers = {{"worst impact" + within, speedForPeople(s.robust.speed)},
                               {"speed margin (target − worst impact)", formatForPeople(feet(s.speedMargin), 3) + " ft/s"},
                               {"cliff margin (band top to the cliff)",
                                s.cliffMargin ? formatForPeople(feet(*s.cliffMargin), 3) + " ft" : std::string("no cliff")},
                               {"why this value", answer.why}};
    for (const auto& [from, to] : answer.bands)
      report.headline.numbers.push_back({"lands from", formatForPeople(from, 6) + " to " + formatForPeople(to, 6) + unitText});
    std::snprintf(line, sizeof line, "  %s = %s%s: %s\n", answer.key.c_str(), formatForPeople(*answer.value, 6).c_str(),
                  unitText.c_str(), answer.why.c_str());
    out << line;
    out << "  fire at " << formatForPeople(feet(s.robust.activationHeight), 4) << " ft ("
        << formatForPeople(inches(s.robust.activationHeight), 4) << " in): worst impact " << speedForPeople(s.robust.speed)
        << within << "\n  speed margin " << formatForPeople(feet(s.speedMargin), 3) << " ft/s, cliff margin "
        << (s.cliffMargin ? formatForPeople(feet(*s.cliffMargin), 3) + " ft" : std::string("none (no cliff)")) << "\n";
    if (answer.trigger) {
      const std::string sensor = scenario.trigger.sensor == TriggerSensor::Probe ? "probe length" : "altimeter set to";
      const std::string share = formatForPeople(100 * answer.trigger->probability, 3) + " % of " +
                                std::to_string(answer.trigger->draws) + " draws soft (95 % CI " +
                                formatForPeople(100 * answer.trigger->ciLow, 3) + " to " +
                                formatForPeople(100 * answer.trigger->ciHigh, 3) + " %)";
      report.headline.numbers.insert(report.headline.numbers.begin(),
                                     {sensor, formatForPeople(answer.trigger->feet(), 4) + " ft: " + share});
      out << "  " << sensor << " " << formatForPeople(answer.trigger->feet(), 4) << " ft: " << share << "\n";
    }
    out << "  " << (answer.bands.size() == 1 ? "it lands" : "values land") << " from ";
    for (std::size_t b = 0; b < answer.bands.size(); ++b)
      out << (b ? ", " : "") << formatForPeople(answer.bands[b].first, 6) << " to " << formatForPeople(answer.bands[b].second, 6);
    out << unitText << "\n";
  } else {
    const bool probable = answer.nearest && answer.nearest->trigger && request.minProbability;
    const std::string nearest =
        probable ? "; the most probable: " + formatForPeople(answer.nearest->value, 6) + unitText + ", " +
                       formatForPeople(100 * answer.nearest->trigger->probability, 3) + " % of draws soft (under the " +
                       formatForPeople(100 * *request.minProbability, 3) + " % asked)"
        : answer.nearest && std::isfinite(answer.nearest->worstImpact)
            ? "; nearest: " + formatForPeople(answer.nearest->value, 6) + unitText + ", worst impact " +
                  speedForPeople(answer.nearest->worstImpact)
            : answer.nearest ? "; nearest: " + formatForPeople(answer.nearest->value, 6) + unitText + " (" + answer.nearest->verdict + ")"
                             : "";
    report.headline.verdict = "No " + answer.key + " from " + formatForPeople(answer.low) + " to " + formatForPeople(answer.high) +
                              unitText + " lands at or under the target" + within + nearest;
    out << "  no " << answer.key << " from " << formatForPeople(answer.low) << " to " << formatForPeople(answer.high) << unitText
        << " lands at or under " << speedForPeople(request.targetSpeed) << within << nearest << "\n";
    if (request.cliffMargin > 0)
      out << "  (each robust band kept " << formatForPeople(feet(request.cliffMargin), 3)
          << " ft below the cliff, where the impact jumps; --cliff-margin sets how far)\n";
  }
  ReportTable tried{"Values tried", {answer.key + (answer.unit.empty() ? "" : " (" + answer.unit + ")"), "verdict"}, {}};
  std::vector<DesignEvaluation> sorted = answer.tried;
  std::sort(sorted.begin(), sorted.end(), [](const DesignEvaluation& a, const DesignEvaluation& b) { return a.value < b.value; });
  const std::size_t every = std::max<std::size_t>(1, sorted.size() / 60);
  for (std::size_t i = 0; i < sorted.size(); i += every) tried.rows.push_back({formatForPeople(sorted[i].value, 6), sorted[i].verdict});
  report.tables = {tried};
  report.appendix = {inputsTable(scenario)};
  writeReport(folder.staging(), report);
  folder.commit();
  io.out << out.str() << "  wrote " << folder.path() << "/design.json" << (answer.value ? ", design.yaml" : "")
         << ", report.html (" << plural(static_cast<long>(answer.tried.size()), "evaluation") << ")\n";
  return kSuccess;
}

}  // namespace

Command designCommand() {
  return {"design", "The value of a key (default the tank pressure) that soft-lands, found by a scan that cannot miss a band",
          [](CLI::App& command) {
            auto o = std::make_shared<DesignOptions>();
            command.add_option("scenario", o->scenario, "Scenario file (YAML)")->required();
            command.add_option("--target-speed", o->targetSpeed, "Impact speed to land at or under, e.g. '10 ft/s' (bare: ft/s)")
                ->required();
            command.add_option("--vary", o->key, "Dotted scenario key (default retractor.initial_pressure)");
            command.add_option("--range", o->range,
                               "LO HI, quantities such as '10 L' '50 L' (bare: the scenario's unit for the key; default a "
                               "quarter to four times the scenario's value)")
                ->expected(2);
            command.add_option("--min-probability", o->minProbability,
                               "With a probe or altimeter in the scenario: a value lands only where the sensor's best setting "
                               "soft-lands at least this share of --trigger-draws draws (e.g. 0.95)")
                ->check(CLI::Range(1e-9, 1.0));
            command.add_option("--trigger-draws", o->triggerDraws, "Draws of the sensor's randomness per value (default 200)")
                ->check(CLI::Range(1L, 100000L));
            command.add_option("--max", o->maximum, "The key may not exceed this (a tank's rated pressure; bare: the key's unit)");
            command.add_option("--resolution", o->resolution, "The scan's spacing (default the range / 1000; bare: the key's unit)");
            command.add_option("--criterion", o->criterion,
                               "margin (default: the largest speed margin), smallest or largest (the default for payload.weight)")
                ->check(CLI::IsMember({"margin", "smallest", "largest"}));
            command.add_option("--altimeter-error", o->altimeterError,
                               "Design for the robust height: the worst impact within ± this stays under the target (default 0; bare: ft)");
            command.add_option("--cliff-margin", o->cliffMargin,
                               "The robust band's top stays this far below the cliff (default 1 ft; bare: ft)");
            command.add_option("--formulation", o->formulation, "Override simulation.formulation: report or consistent")
                ->check(CLI::IsMember(formulationWords()));
            command.add_option("--scheme", o->scheme, "Override simulation.scheme: adaptive, listing or refined")
                ->check(CLI::IsMember({"adaptive", "listing", "refined"}));
            command.add_option("--engine", o->engine, "auto (default: as prsls run chooses), analytic or simbody")
                ->check(CLI::IsMember({"auto", "analytic", "simbody"}));
            o->outOption = command.add_option("--out", o->out, "Output folder (default results/<scenario stem>-design/)");
            command.add_flag("--force", o->force, "Write into --out beside files that are not prsls results (keeping them)");
            return Action([o](const Invocation& io) { return designRetractor(*o, io); });
          }};
}

}  // namespace prsls::cli
