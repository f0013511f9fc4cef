// prsls design SCENARIO --target-speed V: the smallest value of a key (by default the tank
// pressure) that soft-lands the cargo, and the height to fire at; design.json, design.yaml
// (the designed scenario, ready for prsls run) and report.html.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>

#include "prsls/cli/command.hpp"
#include "prsls/cli/options.hpp"
#include "prsls/output/design_files.hpp"
#include "prsls/output/number_format.hpp"
#include "prsls/output/output_folder.hpp"
#include "prsls/output/report.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/scenario/quantities.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/sweep/design.hpp"

namespace prsls::cli {

namespace {

namespace fs = std::filesystem;
using report_units::inches;

struct DesignOptions {
  std::string scenario, targetSpeed, key = "retractor.initial_pressure", engine = "analytic", out, formulation,
                                     altimeterError;
  std::vector<std::string> range;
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

int designRetractor(const DesignOptions& options, const Invocation& io) {
  const Scenario scenario = loadScenarioFile(options.scenario);  // a bad scenario is refused before any search
  if (options.outOption->count() > 0 && options.out.empty())
    throw InputError("", 0, "--out", "expected a folder, got an empty path");
  OutputFolder folder(options.out.empty() ? (fs::path("results") / (fs::path(options.scenario).stem().string() + "-design")).string()
                                          : options.out,
                      options.force, inputsOf(scenario));
  const YAML::Node base = YAML::LoadFile(options.scenario);
  DesignRequest request;
  request.key = options.key;
  request.engine = options.engine;
  request.targetSpeed = quantityOption(options.targetSpeed, "--target-speed", units::Dimension::Velocity, "ft/s", 0, 1e4, io);
  if (!options.altimeterError.empty())
    request.altimeterError =
        quantityOption(options.altimeterError, "--altimeter-error", units::Dimension::Length, "in", -1e-300, 1.2e5, io);
  if (!options.formulation.empty())
    request.formulation = options.formulation == "seed" ? Formulation::Seed : Formulation::Consistent;
  if (request.engine == "simbody" && request.formulation == Formulation::Seed)
    io.err << "prsls: warning: --formulation seed does not apply to the simbody engine (its model is consistent); ignored\n";
  if (!options.range.empty()) {
    // The range in the key's own dimension, converted to the unit the scenario gives it in.
    const std::string unit = unitOfKey(base, options.key);
    const QuantityDeclaration* declaration = findQuantity(options.key);
    double bounds[2];
    for (int i = 0; i < 2; ++i) {
      if (declaration && declaration->dimension) {
        const double si = parseQuantity(options.range[static_cast<std::size_t>(i)], "--range", *declaration->dimension,
                                        unit, -1e300, 1e300);
        bounds[i] = units::fromSI(si, unit, *declaration->dimension);
      } else {
        const auto parts = splitNumberAndUnit(options.range[static_cast<std::size_t>(i)]);
        if (!parts || !parts->second.empty())
          throw InputError("", 0, "--range", "expected plain numbers for " + options.key + ", got '" +
                                                 options.range[static_cast<std::size_t>(i)] + "'");
        bounds[i] = parts->first;
      }
    }
    // Each bound within what the key accepts at all: a search may not start from a value no
    // scenario could have (a negative pressure).
    for (int i = 0; i < 2; ++i) {
      const std::string text = formatRoundTrip(bounds[i], "range") + (unit.empty() ? "" : " " + unit);
      if (declaration) {
        try {
          declaredValueFromText(*declaration, text, "", 0);
        } catch (const InputError&) {
          throw InputError("", 0, "--range", "expected values " + rangeText(*declaration) + " (" + options.key +
                                                 "'s range), got " + text);
        }
      } else if (!(bounds[i] >= 2 && bounds[i] <= 1000)) {
        throw InputError("", 0, "--range", "expected values from 2 to 1000 for " + options.key + ", got " + text);
      }
    }
    if (!(bounds[1] > bounds[0]))
      throw InputError("", 0, "--range", "expected LO < HI, got " + formatForPeople(bounds[0]) + " and " + formatForPeople(bounds[1]));
    request.range = std::make_pair(bounds[0], bounds[1]);
    io.err << "prsls: --range is " << formatForPeople(bounds[0]) << " to " << formatForPeople(bounds[1])
           << (unit.empty() ? "" : " " + unit) << "\n";
  }
  const fs::path parent = fs::path(options.scenario).parent_path();
  const DesignAnswer answer = designFor(base, options.scenario, parent.empty() ? "." : parent.string(), request);
  writeDesignFiles(folder.staging(), answer, request, fs::absolute(scenario.modelFile).string());

  ReportContent report;
  report.title = "PRSLS design: " + scenario.name;
  report.command = io.commandText;
  report.headline.subject = scenario.name + ": the smallest " + answer.key + " that lands at or under " +
                            speedForPeople(request.targetSpeed) +
                            (request.altimeterError > 0 ? " within ±" + formatForPeople(inches(request.altimeterError), 3) +
                                                              " in of altimeter error"
                                                        : "");
  if (answer.value && answer.study) {
    const ImpactPoint& fire = request.altimeterError > 0 ? answer.study->robust : answer.study->optimal;
    report.headline.verdict = answer.key + " = " + formatForPeople(*answer.value, 5) + " " + answer.unit + ", fired at " +
                              formatForPeople(inches(fire.activationHeight), 4) + " in";
    report.headline.numbers = {{"impact at the best height", speedForPeople(answer.study->optimal.speed)},
                               {"worst impact within the altimeter error", speedForPeople(answer.study->robust.speed)}};
  } else {
    report.headline.verdict = "No " + answer.key + " from " + formatForPeople(answer.low) + " to " +
                              formatForPeople(answer.high) + " " + answer.unit + " lands at or under the target";
  }
  ReportTable tried{"Values tried", {answer.key + (answer.unit.empty() ? "" : " (" + answer.unit + ")"), "impact speed"}, {}};
  for (const auto& [value, speed] : answer.tried)
    tried.rows.push_back({formatForPeople(value, 6), std::isfinite(speed) ? speedForPeople(speed) : "does not land (no full stroke)"});
  report.tables = {tried};
  report.appendix = {inputsTable(scenario)};
  writeReport(folder.staging(), report);
  folder.commit();

  char line[400];
  if (answer.value && answer.study) {
    std::snprintf(line, sizeof line,
                  "  %s = %.4g %s is the smallest that lands at or under %.1f in/s (%.1f ft/s):\n"
                  "  fire at %.1f in (%.2f ft) for %.2f in/s; with altimeter error, fire at %.1f in (worst %.2f in/s)\n",
                  answer.key.c_str(), *answer.value, answer.unit.c_str(), inches(request.targetSpeed),
                  report_units::feet(request.targetSpeed), inches(answer.study->optimal.activationHeight),
                  report_units::feet(answer.study->optimal.activationHeight), inches(answer.study->optimal.speed),
                  inches(answer.study->robust.activationHeight), inches(answer.study->robust.speed));
  } else {
    std::snprintf(line, sizeof line, "  no %s in [%.4g, %.4g] %s lands at or under %.1f in/s\n", answer.key.c_str(),
                  answer.low, answer.high, answer.unit.c_str(), inches(request.targetSpeed));
  }
  io.out << line << "  wrote " << folder.path() << "/design.json" << (answer.value ? ", design.yaml" : "")
         << ", report.html (" << plural(static_cast<long>(answer.tried.size()), "evaluation") << ")\n";
  return kSuccess;
}

}  // namespace

Command designCommand() {
  return {"design", "Smallest value of a key (default the tank pressure) that soft-lands", [](CLI::App& command) {
            auto o = std::make_shared<DesignOptions>();
            command.add_option("scenario", o->scenario, "Scenario file (YAML)")->required();
            command.add_option("--target-speed", o->targetSpeed, "Impact speed to land at or under, e.g. '10 ft/s' (bare: ft/s)")
                ->required();
            command.add_option("--vary", o->key, "Dotted scenario key (default retractor.initial_pressure)");
            command.add_option("--range", o->range,
                               "LO HI, quantities such as '10 L' '50 L' (bare: the scenario's unit for the key; default a "
                               "quarter to four times the scenario's value)")
                ->expected(2);
            command.add_option("--altimeter-error", o->altimeterError,
                               "Design for the robust height: the worst impact within ± this stays under the target (bare: in)");
            command.add_option("--formulation", o->formulation, "Override simulation.formulation: seed or consistent")
                ->check(CLI::IsMember({"seed", "consistent"}));
            command.add_option("--engine", o->engine, "analytic (default) or simbody")->check(CLI::IsMember({"analytic", "simbody"}));
            o->outOption = command.add_option("--out", o->out, "Output folder (default results/<scenario stem>-design/)");
            command.add_flag("--force", o->force, "Replace --out even if it holds files that are not prsls results");
            return Action([o](const Invocation& io) { return designRetractor(*o, io); });
          }};
}

}  // namespace prsls::cli
