// prsls validate SCENARIO REFERENCE: a run against a drop's measured points, each with its
// source and uncertainty; --also adds more models, compared and drawn with the first.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>

#include "prsls/cli/command.hpp"
#include "prsls/cli/options.hpp"
#include "prsls/output/output_folder.hpp"
#include "prsls/output/report.hpp"
#include "prsls/output/run_files.hpp"
#include "prsls/output/run_table.hpp"
#include "prsls/output/validation_files.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/validation/validation.hpp"

namespace prsls::cli {

namespace {

struct ValidateOptions {
  ScenarioOptions scenario;
  EngineOptions engine;
  std::string reference;
  std::vector<std::string> also;
  bool noPlots = false;
};

/// The folder of the m-th model's run files: its scenario file's stem ("tustin-1994-04-20-elastic"),
/// with its place in the list added when two scenarios share a stem.
std::string folderOfModel(const std::vector<Scenario>& scenarios, std::size_t m) {
  const auto stem = [&](std::size_t i) { return std::filesystem::path(scenarios[i].sourceFile).stem().string(); };
  for (std::size_t i = 0; i < scenarios.size(); ++i)
    if (i != m && stem(i) == stem(m)) return stem(m) + "-" + std::to_string(m + 1);
  return stem(m);
}

int validateModel(const ValidateOptions& options, const Invocation& io) {
  std::vector<Scenario> scenarios{options.scenario.load(io.err)};
  for (const auto& path : options.also) {
    scenarios.push_back(loadScenarioFile(path));
    warnDeprecations(scenarios.back(), io.err);
  }
  const Reference reference = loadReference(options.reference);
  std::vector<std::string> inputs{options.reference};
  for (const Scenario& scenario : scenarios)
    for (const std::string& input : inputsOf(scenario)) inputs.push_back(input);
  OutputFolder folder(options.scenario.outputDirectory(), options.scenario.force, inputs);
  ReportContent report;
  report.title = "PRSLS validation against " + reference.name;
  report.command = io.commandText;
  std::vector<RunTable> tables;
  std::vector<std::vector<PointComparison>> compared;
  std::vector<ValidatedModel> models;
  char line[400];
  for (std::size_t m = 0; m < scenarios.size(); ++m) {
    const Scenario& scenario = scenarios[m];
    const RunResult run = options.engine.run(scenario, options.scenario, io);
    const Summary summary = summarize(run);
    const ValidatedModel model{scenario.name, scenario.sourceFile, summary, comparePoints(reference, summary)};
    // One folder of run files per model; the first model's are also at the top.
    writeRunFiles(folder.staging() + (m == 0 ? "" : "/" + folderOfModel(scenarios, m)), run, summary);
    ReportTable table{"Model against measurement: " + scenario.name + " (" + summary.engine + ")",
                      {"quantity", "measured", "±", "model", "model − measured", "in units of ±", "within", "source"},
                      {}};
    io.out << scenario.name << " against " << reference.name << " (" << summary.engine << ", " << summary.formulation << ")\n";
    for (const auto& p : model.points) {
      std::snprintf(line, sizeof line, "  %-28s measured %9.3f +/- %-7.3g model %9.3f  deviation %+9.3f  %s\n",
                    p.measured.quantity.c_str(), p.measured.value, p.measured.uncertainty, p.model, p.deviation,
                    p.withinUncertainty ? "within" : "OUTSIDE");
      io.out << line;
      table.rows.push_back({summaryLabel(p.measured.quantity), formatForPeople(p.measured.value, 4),
                            formatForPeople(p.measured.uncertainty, 3), formatForPeople(p.model, 5),
                            formatForPeople(p.deviation, 4), formatForPeople(p.deviation / p.measured.uncertainty, 3),
                            p.withinUncertainty ? "yes" : "no", p.measured.source});
    }
    io.out << "  " << model.within() << " of " << plural(static_cast<long>(model.points.size()), "point")
           << " within their uncertainty\n";
    report.headline.numbers.push_back({scenario.name + " (" + summary.engine + ")",
                                       std::to_string(model.within()) + " of " +
                                           plural(static_cast<long>(model.points.size()), "point") +
                                           " within their uncertainty"});
    report.tables.push_back(table);
    report.appendix.push_back(inputsTable(scenario));
    for (const auto& warning : warningsOf(summary)) report.warnings.push_back(warning);
    tables.push_back(tableFromRun(run, summary));
    compared.push_back(model.points);
    models.push_back(model);
  }
  report.headline.subject = "Against " + reference.name + ": " + plural(static_cast<long>(models.size()), "model");
  report.headline.verdict = std::to_string(models.front().within()) + " of " +
                            plural(static_cast<long>(models.front().points.size()), "measured point") + " within their "
                            "uncertainty for " + models.front().scenario;
  writeValidationFile(folder.staging(), reference, models);
  if (!options.noPlots) {
    std::vector<PlotSpec> drawn{validationPlot(compared, tables)};
    std::vector<PlotSpec> histories = runPlots(tables);
    addMeasuredPoints(histories, reference.points);
    for (PlotSpec& plot : histories) drawn.push_back(std::move(plot));
    report.figures = drawPlots(drawn, folder.staging(), folder.path(), report, io);
  }
  publish(folder, report, io, "validation.json, report.html");
  return kSuccess;
}

}  // namespace

Command validateCommand() {
  return {"validate", "Compare a run with measured points of a drop", [](CLI::App& command) {
            auto o = std::make_shared<ValidateOptions>();
            o->scenario.addTo(command, "-validate");
            o->engine.addTo(command);
            command.add_option("reference", o->reference, "Reference file of measured points (YAML)")->required();
            command.add_option("--also", o->also, "Another scenario to validate alongside (repeatable), e.g. a richer model");
            command.add_flag("--no-plots", o->noPlots, "Write the numbers and the report without drawing plots");
            return Action([o](const Invocation& io) { return validateModel(*o, io); });
          }};
}

}  // namespace prsls::cli
