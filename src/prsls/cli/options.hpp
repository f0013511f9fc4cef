#pragma once
/// @file
/// What several subcommands share: the scenario and its overrides, the engine and its
/// options, quantities given on the command line, the result folder, plots, warnings.

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "prsls/cli/command.hpp"
#include "prsls/engines/run_engine.hpp"
#include "prsls/output/output_folder.hpp"
#include "prsls/output/plots.hpp"
#include "prsls/output/report.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/scenario.hpp"
#include "prsls/scenario/units.hpp"

namespace prsls::cli {

/// "1 plot", "2 plots": `many` defaults to `one` + "s".
std::string plural(long count, const std::string& one, const std::string& many = "");

/// A quantity option's value: "<number> <unit>" in any unit of its dimension, or a bare number
/// in `unit` (the one its help states), converted to SI. A bare number is echoed on the terminal
/// as understood ("--from 10 is 10 ft"). Throws InputError naming the option.
double quantityOption(const std::string& text, const std::string& option, units::Dimension dimension,
                      const std::string& unit, double lowerExclusive, double upperInclusive, const Invocation& io);

/// A validator of a number CLI11 parses itself, in [lowest, highest]: NaN passes CLI::Range
/// (every comparison with NaN is false), so this refuses it, and the infinities, by name.
CLI::Validator finiteNumberIn(double lowest, double highest);

/// Prints the scenario file's deprecated words as warnings.
void warnDeprecations(const Scenario& scenario, std::ostream& warnings);

/// The scenario a command simulates, and the keys its options override.
struct ScenarioOptions {
  std::string scenarioPath, formulation, pistonStep, scheme, outDirectory;
  bool force = false;
  CLI::Option* outOption = nullptr;
  CLI::Option* formulationOption = nullptr;

  /// `folderSuffix` names the default result folder: results/<scenario stem><suffix>/.
  void addTo(CLI::App& command, const std::string& folderSuffix);
  /// Reads the scenario and applies the overrides, deprecated words told to `warnings`. Throws InputError.
  Scenario load(std::ostream& warnings) const;
  /// --out, or the command's default folder; an empty --out is refused.
  std::string outputDirectory() const;

private:
  std::string folderSuffix_;
};

/// Which engine runs, and the multibody engine's options. `--engine auto` (the default) runs
/// the analytic engine on scenarios of the report's three-mass model and the multibody
/// engine on any other (prsls::automaticEngine).
struct EngineOptions {
  std::string engine = "auto";
  std::string outputInterval, integrator, solver;
  std::optional<double> accuracy;

  void addTo(CLI::App& command, bool choosesEngine = true);
  Engine engineFor(const Scenario& scenario) const;
  SimbodySettings settings() const;
  /// Runs the scenario on its engine; says once on stderr which options do not apply to it.
  RunResult run(const Scenario& scenario, const ScenarioOptions& overrides, const Invocation& io) const;
  /// The warning, for options of the Simbody engine given to an analytic run and the other way
  /// round; "" when all apply.
  std::string unusedOptions(Engine engine, const ScenarioOptions& overrides) const;
};

/// What a reader of a run should not miss, in words.
std::vector<std::string> warningsOf(const Summary& summary);

/// Draws `plots` into DIR/plots (DIR the staging folder, `shown` the folder as the user named
/// it); the PNGs to embed, or a note in the report on why there are none.
std::vector<ReportFigure> drawPlots(const std::vector<PlotSpec>& plots, const std::string& directory,
                                    const std::string& shown, ReportContent& report, const Invocation& io);

/// A command's last step: its report into the folder, the folder committed (every file
/// appears at once, whole), then `summary` (a table for the terminal, or nothing) and the line
/// "  wrote OUT/<files>".
void publish(OutputFolder& folder, const ReportContent& report, const Invocation& io, const std::string& files,
             const std::string& summary = "");

}  // namespace prsls::cli
