// prsls activation SCENARIO: impact speed against activation height from one run that goes on
// past full stroke; the optimum, the soft-landing window and the robust height.

#include <memory>
#include <optional>
#include <ostream>

#include "prsls/cli/command.hpp"
#include "prsls/cli/options.hpp"
#include "prsls/output/activation_files.hpp"
#include "prsls/output/output_folder.hpp"
#include "prsls/output/report.hpp"
#include "prsls/output/run_table.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/touchdown/activation_study.hpp"
#include "prsls/touchdown/impact_curve.hpp"
#include "prsls/sweep/case_study.hpp"
#include "prsls/touchdown/trigger.hpp"

namespace prsls::cli {

namespace {

using units::Dimension;

struct ActivationOptions {
  ScenarioOptions scenario;
  EngineOptions engine;
  std::string from, to, step, altimeterError, targetSpeed, cliffMargin, altimeterSd;
  long triggerDraws = 0;
  bool noPlots = false;
};

int studyActivationHeights(const ActivationOptions& options, const Invocation& io) {
  Scenario scenario = options.scenario.load(io.err);
  OutputFolder folder(options.scenario.outputDirectory(), options.scenario.force, inputsOf(scenario));
  // One rule for bare numbers: heights in ft, speeds in ft/s, wherever they appear.
  const auto height = [&](const std::string& text, const char* option, bool zero) {
    return quantityOption(text, option, Dimension::Length, "ft", zero ? -1e-300 : 0.0, 1e4, io);
  };
  // Every option is read before the run: a refusal costs nothing.
  const auto heightOption = [&](const std::string& text, const char* option, bool zero) {
    return text.empty() ? std::optional<double>() : std::optional<double>(height(text, option, zero));
  };
  ActivationOverrides asked;
  asked.from = heightOption(options.from, "--from", true);
  asked.to = heightOption(options.to, "--to", false);
  asked.step = heightOption(options.step, "--step", false);
  asked.altimeterError = heightOption(options.altimeterError, "--altimeter-error", true);
  asked.cliffMargin = heightOption(options.cliffMargin, "--cliff-margin", true);
  asked.altimeterSd = heightOption(options.altimeterSd, "--altimeter-sd", false);
  if (!options.targetSpeed.empty())
    asked.targetSpeed = quantityOption(options.targetSpeed, "--target-speed", Dimension::Velocity, "ft/s", 0, 1e4, io);
  if (options.triggerDraws > 0 && scenario.trigger.sensor != TriggerSensor::Probe && scenario.trigger.sensor != TriggerSensor::Altimeter)
    throw InputError(scenario.sourceFile, 0, "--trigger-draws",
                     "needs a sensor: expected trigger.sensor probe or altimeter in the scenario");
  // One run that never meets the ground serves every height (touchdown/impact_curve.hpp),
  // whatever opens the valve: the descent before it is the steady one. Unless the air depends
  // on where the ground is: then each height (each draw's) is a run of its own.
  const bool eachHeight = airDependsOnGround(scenario);
  std::optional<RunResult> past;
  std::optional<ImpactCurve> runs;
  const Engine engine = options.engine.engineFor(scenario);
  if (eachHeight) {
    runs.emplace(curveOfRunsAtEachHeight(engine, scenario, options.engine.settings()));
  } else {
    past = options.engine.run(pastAnyGround(scenario), options.scenario, io);
    runs.emplace(*past);
  }
  const ImpactCurve& curve = *runs;
  const RunResult& run = curve.run();
  const ActivationRequest request = activationRequest(curve, asked);
  ActivationStudy study;
  try {
    study = studyActivation(curve, request);
  } catch (const std::invalid_argument& error) {
    throw InputError("", 0, "--from", error.what());
  }
  std::optional<TriggerStudy> trigger;
  if (options.triggerDraws > 0) {
    try {
      trigger = studyTrigger(curve, scenario, run.terminalVelocity, request.from, request.to, request.step,
                             options.triggerDraws, request.targetSpeed);
    } catch (const std::invalid_argument& error) {
      throw InputError("", 0, "--trigger-draws", error.what());
    }
  }
  const std::string& directory = folder.staging();
  const std::string formulation = engine == Engine::Simbody ? "consistent" : toString(scenario.simulation.formulation);
  writeActivationFiles(directory, study, scenario.name, toString(engine), formulation, trigger ? &*trigger : nullptr);
  const Summary summary = summarize(run, request.targetSpeed);

  ReportContent report;
  report.title = "PRSLS activation height: " + scenario.name;
  report.command = io.commandText;
  report.headline = activationHeadline(study, scenario.name, toString(engine), formulation);
  if (study.optimal.phase == ImpactPhase::AfterStroke)
    report.warnings.push_back("the best height lands after the piston locks at full stroke");
  if (const std::string warning = retractionWarning(study); !warning.empty()) report.warnings.push_back(warning);
  if (eachHeight)
    report.warnings.push_back(
        "the air depends on where the ground is, so each height (and each trigger draw) is a run of its own fired there"
        " rather than read off one run past the ground; in turbulence each height flies its own draw of it, so the "
        "curve need not be smooth, and the cliff is that of a run fired just above it");
  report.tables = {activationResultsTable(study)};
  if (trigger) {
    report.headline.verdict += "; " + triggerVerdict(*trigger);
    report.tables.push_back(triggerTable(*trigger));
  }
  report.appendix = {inputsTable(scenario)};
  if (!options.noPlots) {
    std::vector<PlotSpec> plots = {activationPlot(study)};
    if (trigger) plots.push_back(triggerPlot(*trigger));
    report.figures = drawPlots(plots, directory, folder.path(), report, io);
    const auto runFigures =
        drawPlots(runPlots({tableFromRun(run, summary)}), directory + "/descent", folder.path() + "/descent", report, io);
    report.figures.insert(report.figures.end(), runFigures.begin(), runFigures.end());
  }
  publish(folder, report, io, trigger ? "activation.csv, activation.json, trigger.csv, report.html" : "activation.csv, activation.json, report.html",
          activationTable(study, scenario.name) + (trigger ? "  " + triggerVerdict(*trigger) + "\n" : ""));
  return kSuccess;
}

}  // namespace

Command activationCommand() {
  return {"activation",
          "Impact speed against activation height: the optimum, the soft-landing window, the robust height",
          [](CLI::App& command) {
            auto o = std::make_shared<ActivationOptions>();
            o->scenario.addTo(command, "-activation");
            o->engine.addTo(command);
            command.add_option("--from", o->from, "Lowest activation height, e.g. '12 in' (default 1 ft; bare: ft)");
            command.add_option("--to", o->to, "Highest activation height (default: drop at full stroke + 5 ft; bare: ft)");
            command.add_option("--step", o->step, "Grid step, e.g. '1 in' (default 1 in; bare: ft)");
            command.add_option("--altimeter-error", o->altimeterError, "± error of the height reading (default 1 ft; bare: ft)");
            command.add_option("--altimeter-sd", o->altimeterSd,
                               "σ of a normal altimeter error: the probability of a soft landing at each height (bare: ft)");
            command.add_option("--cliff-margin", o->cliffMargin,
                               "The robust band's top stays this far below the cliff (default 1 ft; bare: ft)");
            command.add_option("--target-speed", o->targetSpeed, "Soft-landing goal (default 10 ft/s; bare: ft/s)");
            command.add_option("--trigger-draws", o->triggerDraws,
                               "Draws of the scenario's trigger (probe or altimeter) at each height of the grid as its "
                               "setting: the probability of a soft landing; trigger.csv")
                ->check(CLI::Range(1, 1000000));
            command.add_flag("--no-plots", o->noPlots, "Write the numbers and the report without drawing plots");
            return Action([o](const Invocation& io) { return studyActivationHeights(*o, io); });
          }};
}

}  // namespace prsls::cli
