// prsls compare SCENARIO: the analytic engine in both formulations and the Simbody engine,
// side by side, saying which differences are numerical, which the seed's defect, and which
// physics (a different verdict, a stall).

#include <cmath>
#include <cstdio>
#include <memory>
#include <ostream>

#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/cli/command.hpp"
#include "prsls/cli/options.hpp"
#include "prsls/compare/comparison.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/output/comparison_files.hpp"
#include "prsls/output/output_folder.hpp"
#include "prsls/output/report.hpp"
#include "prsls/output/run_table.hpp"

namespace prsls::cli {

namespace {

struct CompareOptions {
  ScenarioOptions scenario;
  EngineOptions engine;
};

int compareEngines(const CompareOptions& options, const Invocation& io) {
  if (!options.scenario.formulation.empty())
    io.err << "prsls: warning: --formulation does not apply to compare, which runs both formulations; ignored\n";
  const Scenario scenario = options.scenario.load(io.err);
  OutputFolder folder(options.scenario.outputDirectory(), options.scenario.force, inputsOf(scenario));
  // The analytic engines solve the three-mass model: they run the scenario without what only
  // the multibody model has, and the comparison says what that is.
  Scenario threeMass = threeMassReduction(scenario);
  std::vector<EngineRun> runs;
  threeMass.simulation.formulation = Formulation::Report;
  runs.push_back({"analytic-report", runAnalytic(threeMass)});
  threeMass.simulation.formulation = Formulation::Consistent;
  runs.push_back({"analytic-consistent", runAnalytic(threeMass)});
  const ModelDescription model = loadModelDescription(scenario.modelFile);
  runs.push_back({"simbody", SimbodyEngine(scenario, model, options.engine.settings()).run()});
  Comparison comparison = compareRuns(std::move(runs));
  comparison.modelExtensions = modelExtensions(scenario, model);
  const std::string& directory = folder.staging();
  writeComparisonFiles(directory, comparison);

  ReportContent report;
  report.title = "PRSLS comparison: " + scenario.name;
  report.command = io.commandText;
  const Summary consistent = summarize(comparison.runs[1].run);
  report.headline.subject = scenario.name + ": the analytic engine (report and consistent formulations) and the Simbody engine";
  // The same end, each at its own time (the report formulation's defect moves it).
  std::string ends;
  for (const auto& r : comparison.runs) ends += (ends.empty() ? "" : "; ") + r.label + ": " + verdictInWords(summarize(r.run));
  report.headline.verdict = comparison.physicsDifference.empty()
                                ? "The same end in all three (" + std::string(toString(consistent.endReason)) + "): " + ends
                                : "The engines differ in what happens: " + comparison.physicsDifference;
  const std::string kind = !comparison.physicsDifference.empty() ? "physics"
                           : comparison.modelExtensions.empty()  ? "numerical"
                                                                 : "model and numerical";
  ReportTable metrics{"Engines side by side",
                      {"result", "analytic report", "analytic consistent", "simbody",
                       kind + " difference (simbody relative to consistent)", "report's defect (report relative to consistent)"},
                      {}};
  double largestNumerical = 0, largestDefect = 0;
  for (const auto& m : comparison.metrics) {
    if (!std::isfinite(m.values[0]) || !std::isfinite(m.values[1]) || !std::isfinite(m.values[2])) continue;
    const double numerical = relativeDifference(m.values[1], m.values[2]), defect = relativeDifference(m.values[1], m.values[0]);
    // The ledger's residual measures the integration, not the physics: its relative change says nothing.
    const bool diagnostic = m.name == "max_abs_energy_residual_inlbf" || m.name == "energy_residual_share";
    if (!diagnostic) {
      largestNumerical = std::max(largestNumerical, std::abs(numerical));
      largestDefect = std::max(largestDefect, std::abs(defect));
    }
    metrics.rows.push_back({summaryLabel(m.name), formatForPeople(m.values[0], 6), formatForPeople(m.values[1], 6),
                            formatForPeople(m.values[2], 6), diagnostic ? "—" : relativeForPeople(numerical),
                            diagnostic ? "—" : relativeForPeople(defect)});
  }
  report.headline.numbers = {{"largest " + kind + " difference (relative)", relativeForPeople(largestNumerical)},
                             {"largest difference from the report's defect (relative)", relativeForPeople(largestDefect)}};
  ReportTable verdicts{"How each engine ended", {"engine", "verdict"}, {}};
  for (const auto& r : comparison.runs) verdicts.rows.push_back({r.label, verdictInWords(summarize(r.run))});
  report.tables = {verdicts, metrics};
  if (!comparison.modelExtensions.empty()) {
    ReportTable extensions{"What the Simbody model adds to the three masses", {"extension"}, {}};
    for (const auto& e : comparison.modelExtensions) extensions.rows.push_back({e});
    report.tables.push_back(extensions);
  }
  report.appendix = {inputsTable(scenario)};
  std::vector<RunTable> tables;
  for (const auto& r : comparison.runs) {
    const Summary summary = summarize(r.run);
    tables.push_back(tableFromRun(r.run, summary));
    for (const auto& warning : warningsOf(summary)) report.warnings.push_back(warning);
  }
  io.out << comparisonTable(comparison);
  report.figures = drawPlots(runPlots(tables), directory, folder.path(), report, io);
  publish(folder, report, io, "comparison.json, report.html and a folder per engine");
  return kSuccess;
}

}  // namespace

Command compareCommand() {
  return {"compare", "Run both analytic formulations and the Simbody engine; say where they differ",
          [](CLI::App& command) {
            auto options = std::make_shared<CompareOptions>();
            options->scenario.addTo(command, "-compare");
            options->engine.addTo(command, /*choosesEngine=*/false);
            return Action([options](const Invocation& io) { return compareEngines(*options, io); });
          }};
}

}  // namespace prsls::cli
