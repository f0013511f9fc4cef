// prsls run SCENARIO: one scenario, from valve opening to full stroke (or the ground, max_time,
// a stall); history.csv, summary.json and report.html.

#include <memory>
#include <ostream>

#include "prsls/cli/command.hpp"
#include "prsls/touchdown/trigger.hpp"
#include "prsls/cli/options.hpp"
#include "prsls/output/output_folder.hpp"
#include "prsls/output/report.hpp"
#include "prsls/output/run_files.hpp"
#include "prsls/output/run_table.hpp"

namespace prsls::cli {

namespace {

struct RunOptions {
  ScenarioOptions scenario;
  EngineOptions engine;
  std::string targetSpeed;
  bool plots = false, noRetraction = false;
};

int runScenario(const RunOptions& options, const Invocation& io) {
  const Scenario loaded = options.scenario.load(io.err);
  const Scenario scenario = options.noRetraction ? withoutRetraction(loaded) : loaded;
  // The folder is checked before the run: a refusal costs nothing.
  OutputFolder folder(options.scenario.outputDirectory(), options.scenario.force, inputsOf(scenario));
  const double target = options.targetSpeed.empty()
                            ? kDefaultTargetSpeed
                            : quantityOption(options.targetSpeed, "--target-speed", units::Dimension::Velocity, "ft/s", 0, 1e4, io);
  const RunResult run = options.engine.run(scenario, options.scenario, io);
  const Summary summary = summarize(run, target);
  const std::string& directory = folder.staging();
  writeRunFiles(directory, run, summary);
  ReportContent report;
  report.title = "PRSLS run: " + scenario.name;
  report.command = io.commandText;
  report.headline = runHeadline(summary);
  report.warnings = warningsOf(summary);
  report.tables = {summaryTableOf(summary)};
  for (const ReportTable& table : touchdownTablesOf(summary)) report.tables.push_back(table);
  report.appendix = {inputsTable(scenario)};
  if (options.plots) report.figures = drawPlots(runPlots({tableFromRun(run, summary)}), directory, folder.path(), report, io);
  publish(folder, report, io, "history.csv, summary.json, report.html", summaryTable(summary));
  return kSuccess;
}

}  // namespace

Command runCommand() {
  return {"run", "Simulate one scenario; write history.csv, summary.json and report.html", [](CLI::App& command) {
            auto options = std::make_shared<RunOptions>();
            options->scenario.addTo(command, "");
            options->engine.addTo(command);
            command.add_flag("--plots", options->plots, "Draw the plots into DIR/plots (and the report)");
            command.add_flag("--no-retraction", options->noRetraction,
                             "The drop without retraction: the valve never fires (trigger.sensor none)");
            command.add_option("--target-speed", options->targetSpeed,
                               "Soft-landing goal the outcome judges the impact by (default 10 ft/s; bare: ft/s)");
            return Action([options](const Invocation& io) { return runScenario(*options, io); });
          }};
}

}  // namespace prsls::cli
