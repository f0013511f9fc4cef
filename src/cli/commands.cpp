#include "prsls/cli/commands.hpp"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>

#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/compare/comparison.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/output/activation_files.hpp"
#include "prsls/output/comparison_files.hpp"
#include "prsls/output/output_folder.hpp"
#include "prsls/output/atomic_file.hpp"
#include "prsls/output/plots.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/output/report.hpp"
#include "prsls/output/run_table.hpp"
#include "prsls/sweep/design.hpp"
#include "prsls/validation/validation.hpp"
#include "prsls/sweep/distributed.hpp"
#include "prsls/sweep/sweep_plan.hpp"
#include "prsls/sweep/sweep_runner.hpp"
#include "prsls/touchdown/activation_study.hpp"
#include "prsls/output/number_format.hpp"
#include "prsls/output/run_files.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/scenario_loader.hpp"

namespace prsls::cli {
namespace {

namespace fs = std::filesystem;

/// The command as typed, for reports.
std::string commandText(const std::vector<std::string>& args) {
  std::string text = "prsls";
  for (const auto& arg : args) text += " " + (arg.find(' ') == std::string::npos ? arg : "'" + arg + "'");
  return text;
}

/// What people should not miss in a run, in words.
std::vector<std::string> warningsOf(const Summary& s) {
  std::vector<std::string> warnings;
  const std::string who = s.engine + " " + s.formulation + ": ";
  if (s.stall) warnings.push_back(who + stallDescription(s));
  if (s.iterationLimit) warnings.push_back(who + iterationLimitDescription(s));
  if (s.payloadThrownUpward) warnings.push_back(who + "the payload is thrown upward (over-pressure)");
  if (s.impact && s.impact->phase == ImpactPhase::AfterStroke)
    warnings.push_back(who + "landed after the piston locked at full stroke");
  if (s.endReason == EndReason::MaxTime && !s.fullStroke)
    warnings.push_back(who + "max_time came before full stroke");
  return warnings;
}

/// Draws `plots` into DIR/plots; the PNGs to embed, or a note on why there are none.
std::vector<std::string> drawPlots(const std::vector<PlotSpec>& plots, const std::string& directory,
                                   const std::string& shown, ReportContent& report, std::ostream& out) {
  std::string problem;
  const std::string folder = directory + "/plots";
  const auto stems = renderPlots(plots, folder, &problem);
  std::vector<std::string> images;
  if (!stems) {
    out << "  " << problem << '\n';
    report.notes.push_back(problem);
    return images;
  }
  for (const auto& stem : *stems) images.push_back(folder + "/" + stem + ".png");
  out << "  drew " << stems->size() << " plots (PNG and SVG) in " << shown << "/plots\n";
  return images;
}

ReportTable summaryTableOf(const Summary& summary) {
  ReportTable table{"Summary", {"metric", "value"}, {}};
  const nlohmann::ordered_json json = summaryJson(summary);
  for (const auto& [key, value] : json.items())
    if (!value.is_object()) table.rows.push_back({key, value.is_string() ? value.get<std::string>() : value.dump()});
  return table;
}

/// Options shared by the commands that simulate one scenario.
struct ScenarioOptions {
  std::string scenarioPath;
  std::string formulation;
  std::string pistonStep;
  std::string scheme;
  std::string outDirectory;
  bool force = false;

  void addTo(CLI::App& command) {
    command.add_flag("--force", force, "Replace --out even if it holds files that are not prsls results");
    command.add_option("scenario", scenarioPath, "Scenario file (YAML)")->required();
    command.add_option("--formulation", formulation, "Override simulation.formulation: seed or consistent")
        ->check(CLI::IsMember({"seed", "consistent"}));
    command.add_option("--scheme", scheme, "Override simulation.scheme: listing, refined or adaptive")
        ->check(CLI::IsMember({"listing", "refined", "adaptive"}));
    command.add_option("--piston-step", pistonStep, "Override simulation.piston_step, e.g. '0.01 in'");
    outOption = command.add_option("--out", outDirectory, "Output folder (default results/<scenario file stem>/)");
  }
  CLI::Option* outOption = nullptr;

  Scenario load() const {
    Scenario scenario = loadScenarioFile(scenarioPath);
    if (!formulation.empty())
      scenario.simulation.formulation = formulation == "seed" ? Formulation::Seed : Formulation::Consistent;
    if (!scheme.empty())
      scenario.simulation.scheme =
          scheme == "listing" ? Scheme::Listing : scheme == "refined" ? Scheme::Refined : Scheme::Adaptive;
    if (!pistonStep.empty()) {
      const double step = parseLength(pistonStep, "--piston-step");
      if (step > scenario.retractor.stroke || scenario.retractor.stroke / step > 1e6)
        throw InputError("", 0, "--piston-step", "expected a length between stroke/1e6 and the stroke");
      scenario.simulation.pistonStep = step;
    }
    return scenario;
  }

  std::string outputDirectory() const {
    if (outOption && outOption->count() > 0 && outDirectory.empty())
      throw InputError("", 0, "--out", "expected a folder, got an empty path");
    if (!outDirectory.empty()) return outDirectory;
    return (fs::path("results") / fs::path(scenarioPath).stem()).string();
  }
};

/// Which engine runs, and the multibody engine's options. `--engine auto` (the default) runs
/// the analytic engine on scenarios of the report's three-mass model and the multibody
/// engine on any other: one with a model of its own, or with physics only it has (a valve
/// opening time, a canopy weight).
struct EngineOptions {
  std::string engine = "auto";
  std::string outputInterval;
  std::optional<double> accuracy;
  std::string integrator = "auto";

  void addTo(CLI::App& command, bool choosesEngine = true) {
    if (choosesEngine)
      command.add_option("--engine", engine, "auto (default), analytic or simbody")
          ->check(CLI::IsMember({"auto", "analytic", "simbody"}));
    command.add_option("--output-interval", outputInterval,
                       "Simbody engine: time between history rows, e.g. '1 ms' (default); 0 = one per step");
    command.add_option("--accuracy", accuracy,
                       "Simbody engine: integrator's relative accuracy (default 1e-6 for rkf, 1e-8 for bdf)")
        ->check(CLI::Range(1e-12, 1e-2));
    command.add_option("--integrator", integrator,
                       "Simbody engine: auto (default: bdf for models with elastic elements, else rkf), rkf "
                       "(Runge-Kutta-Fehlberg) or bdf (CPodes)")
        ->check(CLI::IsMember({"auto", "rkf", "bdf"}));
  }

  SimbodySettings settings() const {
    SimbodySettings s;
    if (accuracy) s.accuracy = s.bdfAccuracy = *accuracy;
    using Choice = SimbodySettings::Integrator;
    s.integrator = integrator == "bdf" ? Choice::CPodesBdf : integrator == "rkf" ? Choice::RungeKuttaFehlberg : Choice::Automatic;
    if (!outputInterval.empty()) s.outputInterval = parseDuration(outputInterval, "--output-interval");
    return s;
  }

  /// "analytic" or "simbody" for this scenario.
  std::string engineFor(const Scenario& scenario) const {
    if (engine != "auto") return engine;
    std::error_code error;  // an unreadable path is not the built-in model
    const bool builtInModel = fs::weakly_canonical(scenario.modelFile, error) ==
                              fs::weakly_canonical(fs::path(builtInModelDirectory()) / "prsls.urdf", error);
    return builtInModel && beyondThreeMassModel(scenario).empty() ? "analytic" : "simbody";
  }

  RunResult run(const Scenario& scenario) const {
    return engineFor(scenario) == "simbody" ? runSimbody(scenario, settings()) : runAnalytic(scenario);
  }
};

int runOne(const ScenarioOptions& options, const EngineOptions& engines, bool plots, const std::string& command,
           std::ostream& out) {
  const Scenario scenario = options.load();
  const RunResult run = engines.run(scenario);
  const Summary summary = summarize(run);
  OutputFolder folder(options.outputDirectory(), options.force);
  const std::string& directory = folder.staging();
  writeRunFiles(directory, run, summary);
  out << summaryTable(summary);
  out << "  wrote " << folder.path() << "/history.csv, summary.json, report.html\n";
  ReportContent report{"PRSLS run: " + scenario.name, command, {inputsTable(scenario), summaryTableOf(summary)},
                       warningsOf(summary), {}, {}};
  if (plots) report.images = drawPlots(runPlots({tableFromRun(run, summary)}), directory, folder.path(), report, out);
  writeReport(directory, report);
  folder.commit();
  return kSuccess;
}

int plotResults(const std::vector<std::string>& directories, const std::string& outDirectory, bool force,
                const std::string& command, std::ostream& out) {
  std::vector<RunTable> tables;
  for (const auto& directory : directories) tables.push_back(readRunTable(directory));
  OutputFolder folder(outDirectory, force);
  ReportContent report{"PRSLS overlay of " + std::to_string(tables.size()) + " runs", command, {}, {}, {}, {}};
  for (const auto& table : tables) report.notes.push_back(table.label);
  report.images = drawPlots(runPlots(tables), folder.staging(), folder.path(), report, out);
  writeReport(folder.staging(), report);
  folder.commit();
  return kSuccess;
}

int compareEngines(const ScenarioOptions& options, const EngineOptions& simbody, const std::string& command,
                   std::ostream& out) {
  const Scenario scenario = options.load();
  // The analytic engines solve the three-mass model: they run the scenario without what only
  // the multibody model has, and the comparison says what that is.
  Scenario threeMass = threeMassReduction(scenario);
  std::vector<EngineRun> runs;
  threeMass.simulation.formulation = Formulation::Seed;
  runs.push_back({"analytic-seed", runAnalytic(threeMass)});
  threeMass.simulation.formulation = Formulation::Consistent;
  runs.push_back({"analytic-consistent", runAnalytic(threeMass)});
  const ModelDescription model = loadModelDescription(scenario.modelFile);
  runs.push_back({"simbody", SimbodyEngine(scenario, model, simbody.settings()).run()});
  Comparison comparison = compareRuns(std::move(runs));
  comparison.modelExtensions = modelExtensions(scenario, model);
  OutputFolder folder(options.outputDirectory(), options.force);
  const std::string& directory = folder.staging();
  writeComparisonFiles(directory, comparison);
  out << comparisonTable(comparison);
  out << "  wrote " << folder.path() << "/comparison.json, report.html and a folder per engine\n";
  ReportContent report{"PRSLS comparison: " + scenario.name, command, {inputsTable(scenario)}, {}, {}, {}};
  ReportTable metrics{"Engines side by side",
                      {"metric", "analytic seed", "analytic consistent", "simbody",
                       comparison.modelExtensions.empty() ? "numerical (rel.)" : "model and numerical (rel.)",
                       "seed defect (rel.)"},
                      {}};
  for (const auto& m : comparison.metrics) {
    if (!std::isfinite(m.values[0]) || !std::isfinite(m.values[1]) || !std::isfinite(m.values[2])) continue;
    char numerical[32], defect[32];
    std::snprintf(numerical, sizeof numerical, "%+.2e", relativeDifference(m.values[1], m.values[2]));
    std::snprintf(defect, sizeof defect, "%+.2e", relativeDifference(m.values[1], m.values[0]));
    const auto shown = [](double v) {
      char text[32];
      std::snprintf(text, sizeof text, "%.7g", v);
      return std::string(text);
    };
    metrics.rows.push_back({m.name, shown(m.values[0]), shown(m.values[1]), shown(m.values[2]), numerical, defect});
  }
  report.tables.push_back(metrics);
  report.notes.push_back(comparisonTable(comparison));
  std::vector<RunTable> tables;
  for (const auto& r : comparison.runs) {
    const Summary summary = summarize(r.run);
    tables.push_back(tableFromRun(r.run, summary));
    for (const auto& warning : warningsOf(summary)) report.warnings.push_back(warning);
  }
  report.images = drawPlots(runPlots(tables), directory, folder.path(), report, out);
  writeReport(directory, report);
  folder.commit();
  return kSuccess;
}

/// Options of `prsls activation`.
struct ActivationOptions {
  std::string from, to, step, altimeterError, targetSpeed;

  void addTo(CLI::App& command) {
    command.add_option("--from", from, "Lowest activation height, e.g. '1 ft' (default 1 ft)");
    command.add_option("--to", to, "Highest activation height (default: drop at full stroke + 5 ft)");
    command.add_option("--step", step, "Grid step (default 1 in)");
    command.add_option("--altimeter-error", altimeterError, "± error of the height reading (default 1 ft)");
    command.add_option("--target-speed", targetSpeed, "Soft-landing goal (default 10 ft/s)");
  }
};

int studyActivationHeights(const ScenarioOptions& options, const EngineOptions& simbody,
                           const ActivationOptions& activation, const std::string& command, std::ostream& out) {
  Scenario scenario = options.load();
  // One run that never meets the ground serves every height (touchdown/impact_curve.hpp).
  scenario.simulation.activationHeight = 1e9;
  const std::string engine = simbody.engineFor(scenario);
  const RunResult run = simbody.run(scenario);
  const ImpactCurve curve(run);
  const double inch = report_units::fromInches(1), foot = report_units::fromFeet(1);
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
  OutputFolder folder(options.outputDirectory(), options.force);
  const std::string& directory = folder.staging();
  const std::string formulation = engine == "simbody" ? "consistent" : toString(scenario.simulation.formulation);
  writeActivationFiles(directory, study, scenario.name, engine, formulation);
  out << activationTable(study, scenario.name);
  out << "  wrote " << folder.path() << "/activation.csv, activation.json, report.html\n";
  ReportContent report{"PRSLS activation height: " + scenario.name, command, {inputsTable(scenario)}, {}, {}, {}};
  ReportTable results{"Activation study", {"result", "value"}, {}};
  const nlohmann::ordered_json json = activationJson(study, scenario.name, engine, formulation);
  for (const auto& [key, value] : json.items())
    results.rows.push_back({key, value.is_string() ? value.get<std::string>() : value.dump()});
  report.tables.push_back(results);
  if (study.optimal.phase == ImpactPhase::AfterStroke)
    report.warnings.push_back("the best height lands after the piston locks at full stroke");
  if (const std::string warning = retractionWarning(study); !warning.empty()) report.warnings.push_back(warning);
  const Summary summary = summarize(run);
  report.images = drawPlots({activationPlot(study)}, directory, folder.path(), report, out);
  const auto runImages =
      drawPlots(runPlots({tableFromRun(run, summary)}), directory + "/descent", folder.path() + "/descent", report, out);
  report.images.insert(report.images.end(), runImages.begin(), runImages.end());
  writeReport(directory, report);
  folder.commit();
  return kSuccess;
}

int sweepCases(const std::string& sweepFile, std::string directory, int threads, bool resume, bool force,
               std::ostream& out, std::ostream& err) {
  const SweepPlan plan = loadSweepPlan(sweepFile);
  if (directory.empty()) directory = (fs::path("results") / fs::path(sweepFile).stem()).string();
  const bool distributed = launchedByMpi();
  const bool writer = !distributed || mpiRankFromEnvironment() == 0;
  // The writer's folder: resumable, so that an interrupted sweep's rows wait for --resume.
  std::unique_ptr<OutputFolder> folder;
  if (writer) {
    folder = std::make_unique<OutputFolder>(directory, OutputFolder::Options{force, true, resume});
    // Nothing interrupted to resume: the folder may hold this plan's finished sweep already.
    const fs::path finished = fs::path(directory) / "sweep.csv";
    if (resume && !folder->resumed() && fs::exists(finished)) {
      std::ifstream planFile(fs::path(directory) / "sweep.plan");
      std::string line;
      std::getline(planFile, line);
      if (line != "prsls sweep plan " + plan.fingerprint)
        throw InputError(finished.string(), 0, "--resume",
                         "the finished result of another plan (the sweep file, its base scenario, the model or prsls "
                         "changed); run without --resume to replace it");
      out << "  " << finished.string() << " is this plan's finished sweep already; nothing to do\n";
      return kSuccess;
    }
  }
  SweepOptions options;
  options.directory = writer ? folder->staging() : std::string();
  options.threads = threads;
  options.resume = resume;
  const auto started = std::chrono::steady_clock::now();
  if (writer && ::isatty(STDERR_FILENO))
    options.progress = [&err, started](long done, long total) {
      if (done % 10 != 0 && done != total) return;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      const double eta = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0;
      err << "\r  " << done << "/" << total << " cases, about " << static_cast<long>(eta) << " s left   "
          << (done == total ? "\n" : "") << std::flush;
    };
  bool isWriter = writer;
  const SweepOutcome outcome = distributed ? runDistributedSweep(plan, options, &isWriter) : runSweep(plan, options);
  if (!isWriter) return kSuccess;  // another MPI rank reports
  folder->commit();
  out << "  " << outcome.cases << " cases (" << plan.engine << " engine, "
      << (distributed ? std::string("MPI ranks") : std::to_string(threads) + " threads") << ")";
  if (outcome.resumedFrom > 0) out << ", " << outcome.resumedFrom << " kept from the interrupted run";
  if (outcome.failed > 0) out << ", " << outcome.failed << " failed (see their verdicts)";
  out << "\n  wrote " << folder->path() << "/sweep.csv\n";
  return kSuccess;
}

int designRetractor(const std::string& scenarioPath, const std::string& targetSpeed, const std::string& key,
                    const std::vector<std::string>& range, const std::string& engine, const std::string& outDirectory,
                    bool force, std::ostream& out) {
  loadScenarioFile(scenarioPath);  // a bad scenario is refused before any search
  YAML::Node base = YAML::LoadFile(scenarioPath);
  DesignRequest request;
  request.key = key;
  request.engine = engine;
  request.targetSpeed = parseSpeed(targetSpeed, "--target-speed");
  if (!range.empty()) {
    const auto lo = splitNumberAndUnit(range[0]), hi = splitNumberAndUnit(range[1]);
    if (!lo || !hi || !(hi->first > lo->first))
      throw InputError("", 0, "--range", "expected two numbers LO < HI in the key's unit, e.g. --range 100 400");
    request.range = std::make_pair(lo->first, hi->first);
  }
  const fs::path parent = fs::path(scenarioPath).parent_path();
  const DesignAnswer answer = designFor(base, scenarioPath, parent.empty() ? "." : parent.string(), request);
  OutputFolder folder(outDirectory.empty() ? (fs::path("results") / (fs::path(scenarioPath).stem().string() + "-design")).string()
                                           : outDirectory,
                      force);
  using report_units::inches;
  nlohmann::ordered_json j;
  j["key"] = answer.key;
  j["value"] = answer.value ? nlohmann::ordered_json(*answer.value) : nullptr;
  j["unit"] = answer.unit;
  j["found"] = answer.value.has_value();
  j["range"] = {answer.low, answer.high};
  j["target_speed_in_s"] = inches(request.targetSpeed);
  const auto& study = answer.study;
  j["min_impact_speed_in_s"] = study ? nlohmann::ordered_json(inches(study->optimal.speed)) : nullptr;
  j["optimal_activation_height_in"] = study ? nlohmann::ordered_json(inches(study->optimal.activationHeight)) : nullptr;
  j["robust_activation_height_in"] = study ? nlohmann::ordered_json(inches(study->robust.activationHeight)) : nullptr;
  j["robust_worst_impact_speed_in_s"] = study ? nlohmann::ordered_json(inches(study->robust.speed)) : nullptr;
  j["evaluations"] = answer.tried.size();
  writeFileAtomically(folder.staging() + "/design.json", j.dump(2) + "\n");
  folder.commit();
  char line[300];
  if (answer.value && study) {
    std::snprintf(line, sizeof line,
                  "  %s = %.4g %s is the smallest that lands at or under %.1f in/s (%.1f ft/s):\n"
                  "  fire at %.1f in (%.2f ft) for %.2f in/s; with altimeter error, fire at %.1f in (worst %.2f in/s)\n",
                  answer.key.c_str(), *answer.value, answer.unit.c_str(), inches(request.targetSpeed),
                  inches(request.targetSpeed) / 12, inches(study->optimal.activationHeight),
                  inches(study->optimal.activationHeight) / 12, inches(study->optimal.speed),
                  inches(study->robust.activationHeight), inches(study->robust.speed));
  } else {
    std::snprintf(line, sizeof line, "  no %s in [%.4g, %.4g] %s lands at or under %.1f in/s\n", answer.key.c_str(),
                  answer.low, answer.high, answer.unit.c_str(), inches(request.targetSpeed));
  }
  out << line << "  wrote " << folder.path() << "/design.json (" << answer.tried.size() << " evaluations)\n";
  return kSuccess;
}

int validateModel(const ScenarioOptions& options, const std::vector<std::string>& also, const EngineOptions& engines,
                  const std::string& referencePath, bool plots, const std::string& command, std::ostream& out) {
  std::vector<Scenario> scenarios{options.load()};
  for (const auto& path : also) scenarios.push_back(loadScenarioFile(path));
  const Reference reference = loadReference(referencePath);
  OutputFolder folder(options.outputDirectory(), options.force);
  nlohmann::ordered_json j;
  j["reference"] = reference.name;
  j["models"] = nlohmann::ordered_json::array();
  ReportContent report{"PRSLS validation against " + reference.name, command, {}, {}, {}, {}};
  std::vector<RunTable> tables;
  std::vector<std::vector<PointComparison>> compared;
  char line[400];
  for (std::size_t m = 0; m < scenarios.size(); ++m) {
    const Scenario& scenario = scenarios[m];
    const RunResult run = engines.run(scenario);
    const Summary summary = summarize(run);
    const auto points = comparePoints(reference, summaryJson(summary));
    // One folder of run files per model; the first model's are also at the top, as before.
    writeRunFiles(folder.staging() + (m == 0 ? "" : "/model-" + std::to_string(m + 1)), run, summary);
    nlohmann::ordered_json model;
    model["scenario"] = scenario.name;
    model["scenario_file"] = scenario.sourceFile;
    model["engine"] = summary.engine;
    model["formulation"] = summary.formulation;
    model["points"] = nlohmann::ordered_json::array();
    ReportTable table{"Model against measurement: " + scenario.name + " (" + summary.engine + ")",
                      {"quantity", "measured", "±", "model", "deviation", "in ±", "within", "source"}, {}};
    int within = 0;
    out << scenario.name << " against " << reference.name << " (" << summary.engine << ", " << summary.formulation << ")\n";
    for (const auto& p : points) {
      model["points"].push_back({{"quantity", p.measured.quantity},
                                 {"measured", p.measured.value},
                                 {"uncertainty", p.measured.uncertainty},
                                 {"model", p.model},
                                 {"deviation", p.deviation},
                                 {"within_uncertainty", p.withinUncertainty},
                                 {"source", p.measured.source}});
      within += p.withinUncertainty ? 1 : 0;
      std::snprintf(line, sizeof line, "  %-28s measured %9.3f +/- %-7.3g model %9.3f  deviation %+9.3f  %s\n",
                    p.measured.quantity.c_str(), p.measured.value, p.measured.uncertainty, p.model, p.deviation,
                    p.withinUncertainty ? "within" : "OUTSIDE");
      out << line;
      table.rows.push_back({p.measured.quantity, formatFixed(p.measured.value, 3), formatFixed(p.measured.uncertainty, 3),
                            formatFixed(p.model, 3), formatFixed(p.deviation, 3),
                            formatFixed(p.deviation / p.measured.uncertainty, 2), p.withinUncertainty ? "yes" : "no",
                            p.measured.source});
    }
    model["within_uncertainty"] = within;
    j["models"].push_back(model);
    out << "  " << within << " of " << points.size() << " points within their uncertainty\n";
    report.tables.push_back(inputsTable(scenario));
    report.tables.push_back(table);
    for (const auto& warning : warningsOf(summary)) report.warnings.push_back(warning);
    tables.push_back(tableFromRun(run, summary));
    compared.push_back(points);
  }
  writeFileAtomically(folder.staging() + "/validation.json", j.dump(2) + "\n");
  if (plots) {
    std::vector<PlotSpec> drawn{validationPlot(compared, tables)};
    for (PlotSpec& plot : runPlots(tables)) drawn.push_back(std::move(plot));
    report.images = drawPlots(drawn, folder.staging(), folder.path(), report, out);
  }
  writeReport(folder.staging(), report);
  folder.commit();
  out << "  wrote " << folder.path() << "/validation.json, report.html\n";
  return kSuccess;
}

}  // namespace

int runCommandLine(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"prsls: parachute retraction soft landing simulator", "prsls"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("prsls ") + PRSLS_VERSION);

  ScenarioOptions runOptions;
  CLI::App* run = app.add_subcommand("run", "Simulate one scenario; write history.csv and summary.json");
  runOptions.addTo(*run);
  EngineOptions runEngineOptions;
  runEngineOptions.addTo(*run);
  bool runPlotsWanted = false;
  run->add_flag("--plots", runPlotsWanted, "Draw the plots into DIR/plots (and the report)");

  ScenarioOptions compareOptions;
  CLI::App* compare =
      app.add_subcommand("compare", "Run both analytic formulations and the Simbody engine; say where they differ");
  compareOptions.addTo(*compare);
  EngineOptions compareEngineOptions;
  compareEngineOptions.addTo(*compare, /*choosesEngine=*/false);

  std::vector<std::string> plotDirectories;
  std::string plotOut = "results/plots";
  CLI::App* plot = app.add_subcommand("plot", "Overlay the runs in result folders (e.g. adiabatic vs isothermal)");
  plot->add_option("dirs", plotDirectories, "Result folders of prsls run")->required()->check(CLI::ExistingDirectory);
  plot->add_option("--out", plotOut, "Where to draw (default results/plots)");
  bool plotForce = false;
  plot->add_flag("--force", plotForce, "Replace --out even if it holds files that are not prsls results");

  std::string sweepFile, sweepOut;
  int sweepThreads = 1;
  bool sweepResume = false;
  CLI::App* sweep = app.add_subcommand("sweep", "Run every case of a sweep file (grid, Monte Carlo) into one CSV");
  sweep->add_option("sweep", sweepFile, "Sweep file (YAML)")->required();
  sweep->add_option("--out", sweepOut, "Output folder (default results/<sweep file stem>/)");
  sweep->add_option("--threads", sweepThreads, "Worker threads (default 1)")->check(CLI::Range(1, 256));
  sweep->add_flag("--resume", sweepResume, "Continue an interrupted sweep without recomputing its rows");
  bool sweepForce = false;
  sweep->add_flag("--force", sweepForce, "Replace --out even if it holds files that are not prsls results");

  std::string designScenario, designTarget, designKey = "retractor.initial_pressure", designEngine = "analytic",
                                            designOut;
  std::vector<std::string> designRange;
  bool designForce = false;
  CLI::App* design = app.add_subcommand("design", "Smallest value of a key (default the tank pressure) that soft-lands");
  design->add_option("scenario", designScenario, "Scenario file (YAML)")->required();
  design->add_option("--target-speed", designTarget, "Impact speed to land at or under, e.g. '10 ft/s'")->required();
  design->add_option("--vary", designKey, "Dotted scenario key (default retractor.initial_pressure)");
  design->add_option("--range", designRange, "LO HI in the key's unit (default a quarter to four times the scenario's)")
      ->expected(2);
  design->add_option("--engine", designEngine, "analytic (default) or simbody")->check(CLI::IsMember({"analytic", "simbody"}));
  design->add_option("--out", designOut, "Output folder (default results/<scenario stem>-design/)");
  design->add_flag("--force", designForce, "Replace --out even if it holds files that are not prsls results");

  ScenarioOptions validateScenario;
  EngineOptions validateSimbody;
  std::string validateReference;
  std::vector<std::string> validateAlso;
  bool validatePlots = true;
  CLI::App* validate = app.add_subcommand("validate", "Compare a run with measured points of a drop");
  validateScenario.addTo(*validate);
  validateSimbody.addTo(*validate);
  validate->add_option("reference", validateReference, "Reference file of measured points (YAML)")->required();
  validate->add_option("--also", validateAlso, "Another scenario to validate alongside (repeatable), e.g. a richer model");
  validate->add_flag("!--no-plots", validatePlots, "Skip the plots");

  ScenarioOptions activationScenario;
  EngineOptions activationSimbody;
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
    const std::string command = commandText(args);
    if (run->parsed()) return runOne(runOptions, runEngineOptions, runPlotsWanted, command, out);
    if (compare->parsed()) return compareEngines(compareOptions, compareEngineOptions, command, out);
    if (activation->parsed())
      return studyActivationHeights(activationScenario, activationSimbody, activationOptions, command, out);
    if (plot->parsed()) return plotResults(plotDirectories, plotOut, plotForce, command, out);
    if (sweep->parsed()) return sweepCases(sweepFile, sweepOut, sweepThreads, sweepResume, sweepForce, out, err);
    if (validate->parsed())
      return validateModel(validateScenario, validateAlso, validateSimbody, validateReference, validatePlots, command, out);
    if (design->parsed())
      return designRetractor(designScenario, designTarget, designKey, designRange, designEngine, designOut, designForce, out);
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
