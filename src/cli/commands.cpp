#include "cli/commands.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <optional>
#include <ostream>

#include "analytic/linear_acceleration_scheme.hpp"
#include "compare/comparison.hpp"
#include "multibody/simbody_engine.hpp"
#include "output/activation_files.hpp"
#include "output/comparison_files.hpp"
#include "touchdown/activation_study.hpp"
#include "output/number_format.hpp"
#include "output/run_files.hpp"
#include "results/summary.hpp"
#include "scenario/input_error.hpp"
#include "scenario/scenario_loader.hpp"

namespace prsls::cli {
namespace {

namespace fs = std::filesystem;

/// Options shared by the commands that simulate one scenario.
struct ScenarioOptions {
  std::string scenarioPath;
  std::string formulation;
  std::string pistonStep;
  std::string scheme;
  std::string outDirectory;

  void addTo(CLI::App& command) {
    command.add_option("scenario", scenarioPath, "Scenario file (YAML)")->required();
    command.add_option("--formulation", formulation, "Override simulation.formulation: seed or consistent")
        ->check(CLI::IsMember({"seed", "consistent"}));
    command.add_option("--scheme", scheme, "Override simulation.scheme: listing or refined")
        ->check(CLI::IsMember({"listing", "refined"}));
    command.add_option("--piston-step", pistonStep, "Override simulation.piston_step, e.g. '0.01 in'");
    command.add_option("--out", outDirectory, "Output folder (default results/<scenario file stem>/)");
  }

  Scenario load() const {
    Scenario scenario = loadScenarioFile(scenarioPath);
    if (!formulation.empty())
      scenario.simulation.formulation = formulation == "seed" ? Formulation::Seed : Formulation::Consistent;
    if (!scheme.empty()) scenario.simulation.scheme = scheme == "listing" ? Scheme::Listing : Scheme::Refined;
    if (!pistonStep.empty()) {
      const double step = parseLength(pistonStep, "--piston-step");
      if (step > scenario.retractor.stroke || scenario.retractor.stroke / step > 1e6)
        throw InputError("", 0, "--piston-step", "expected a length between stroke/1e6 and the stroke");
      scenario.simulation.pistonStep = step;
    }
    return scenario;
  }

  std::string outputDirectory() const {
    if (!outDirectory.empty()) return outDirectory;
    return (fs::path("results") / fs::path(scenarioPath).stem()).string();
  }
};

/// Options of the multibody engine.
struct SimbodyOptions {
  std::string outputInterval;
  double accuracy = SimbodySettings{}.accuracy;

  void addTo(CLI::App& command) {
    command.add_option("--output-interval", outputInterval,
                       "Simbody engine: time between history rows, e.g. '1 ms' (default); 0 = one per step");
    command.add_option("--accuracy", accuracy, "Simbody engine: integrator's relative accuracy (default 1e-6)")
        ->check(CLI::Range(1e-12, 1e-2));
  }

  SimbodySettings settings() const {
    SimbodySettings s;
    s.accuracy = accuracy;
    if (!outputInterval.empty()) s.outputInterval = parseDuration(outputInterval, "--output-interval");
    return s;
  }
};

int runOne(const ScenarioOptions& options, const SimbodyOptions& simbody, const std::string& engine,
           std::ostream& out) {
  const Scenario scenario = options.load();
  const RunResult run = engine == "simbody" ? runSimbody(scenario, simbody.settings()) : runAnalytic(scenario);
  const Summary summary = summarize(run);
  const std::string directory = options.outputDirectory();
  writeRunFiles(directory, run, summary);
  out << summaryTable(summary);
  out << "  wrote " << directory << "/history.csv and summary.json\n";
  return kSuccess;
}

int compareEngines(const ScenarioOptions& options, const SimbodyOptions& simbody, std::ostream& out) {
  Scenario scenario = options.load();
  std::vector<EngineRun> runs;
  scenario.simulation.formulation = Formulation::Seed;
  runs.push_back({"analytic-seed", runAnalytic(scenario)});
  scenario.simulation.formulation = Formulation::Consistent;
  runs.push_back({"analytic-consistent", runAnalytic(scenario)});
  runs.push_back({"simbody", runSimbody(scenario, simbody.settings())});
  const Comparison comparison = compareRuns(std::move(runs));
  const std::string directory = options.outputDirectory();
  writeComparisonFiles(directory, comparison);
  out << comparisonTable(comparison);
  out << "  wrote " << directory << "/comparison.json and a folder per engine\n";
  return kSuccess;
}

/// Options of `prsls activation`.
struct ActivationOptions {
  std::string from, to, step, altimeterError, targetSpeed;
  std::string engine = "analytic";

  void addTo(CLI::App& command) {
    command.add_option("--from", from, "Lowest activation height, e.g. '1 ft' (default 1 ft)");
    command.add_option("--to", to, "Highest activation height (default: drop at full stroke + 5 ft)");
    command.add_option("--step", step, "Grid step (default 1 in)");
    command.add_option("--altimeter-error", altimeterError, "± error of the height reading (default 1 ft)");
    command.add_option("--target-speed", targetSpeed, "Soft-landing goal (default 10 ft/s)");
    command.add_option("--engine", engine, "analytic (default) or simbody")->check(CLI::IsMember({"analytic", "simbody"}));
  }
};

int studyActivationHeights(const ScenarioOptions& options, const SimbodyOptions& simbody,
                           const ActivationOptions& activation, std::ostream& out) {
  Scenario scenario = options.load();
  // One run that never meets the ground serves every height (touchdown/impact_curve.hpp).
  scenario.simulation.activationHeight = 1e9;
  const RunResult run = activation.engine == "simbody" ? runSimbody(scenario, simbody.settings()) : runAnalytic(scenario);
  const ImpactCurve curve(run);
  const double inch = 0.0254, foot = 0.3048;
  ActivationRequest request;
  request.from = activation.from.empty() ? foot : parseHeight(activation.from, "--from");
  request.to = activation.to.empty() ? curve.dropAtFullStroke().value_or(curve.reach()) + 5 * foot
                                     : parseHeight(activation.to, "--to");
  request.step = activation.step.empty() ? inch : parseHeight(activation.step, "--step");
  request.altimeterError = activation.altimeterError.empty() ? foot : parseHeight(activation.altimeterError, "--altimeter-error");
  request.targetSpeed = activation.targetSpeed.empty() ? 10 * foot : parseSpeed(activation.targetSpeed, "--target-speed");
  if (!(request.step > 0)) throw InputError("", 0, "--step", "expected a positive length");
  if (!(request.to > request.from)) throw InputError("", 0, "--to", "expected a height above --from");
  if ((request.to - request.from) / request.step > 1e6)
    throw InputError("", 0, "--step", "expected at most a million heights between --from and --to");
  ActivationStudy study;
  try {
    study = studyActivation(curve, request);
  } catch (const std::invalid_argument& error) {
    throw InputError("", 0, "--from", error.what());
  }
  const std::string directory = options.outputDirectory();
  const std::string formulation = activation.engine == "simbody" ? "consistent" : toString(scenario.simulation.formulation);
  writeActivationFiles(directory, study, scenario.name, activation.engine, formulation);
  out << activationTable(study, scenario.name);
  out << "  wrote " << directory << "/activation.csv and activation.json\n";
  return kSuccess;
}

}  // namespace

int runCommandLine(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"prsls: parachute retraction soft landing simulator", "prsls"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("prsls ") + PRSLS_VERSION);

  ScenarioOptions runOptions;
  std::string engine = "analytic";
  CLI::App* run = app.add_subcommand("run", "Simulate one scenario; write history.csv and summary.json");
  runOptions.addTo(*run);
  SimbodyOptions runSimbodyOptions;
  runSimbodyOptions.addTo(*run);
  run->add_option("--engine", engine, "analytic (default) or simbody")->check(CLI::IsMember({"analytic", "simbody"}));

  ScenarioOptions compareOptions;
  CLI::App* compare =
      app.add_subcommand("compare", "Run both analytic formulations and the Simbody engine; say where they differ");
  compareOptions.addTo(*compare);
  SimbodyOptions compareSimbodyOptions;
  compareSimbodyOptions.addTo(*compare);

  ScenarioOptions activationScenario;
  SimbodyOptions activationSimbody;
  ActivationOptions activationOptions;
  CLI::App* activation = app.add_subcommand(
      "activation", "Impact speed against activation height: the optimum, the soft-landing window, the robust height");
  activationScenario.addTo(*activation);
  activationSimbody.addTo(*activation);
  activationOptions.addTo(*activation);

  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return kSuccess;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kSuccess;
  } catch (const CLI::CallForVersion&) {
    out << "prsls " << PRSLS_VERSION << '\n';
    return kSuccess;
  } catch (const CLI::ParseError& error) {
    err << "prsls: " << error.what() << " (see prsls --help)\n";
    return kBadInput;
  }

  try {
    if (run->parsed()) return runOne(runOptions, runSimbodyOptions, engine, out);
    if (compare->parsed()) return compareEngines(compareOptions, compareSimbodyOptions, out);
    if (activation->parsed())
      return studyActivationHeights(activationScenario, activationSimbody, activationOptions, out);
  } catch (const InputError& error) {
    err << "prsls: " << error.what() << '\n';
    return kBadInput;
  } catch (const std::exception& error) {
    err << "prsls: " << error.what() << '\n';
    return kRunFailure;
  }
  return kSuccess;
}

}  // namespace prsls::cli
