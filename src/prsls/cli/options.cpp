#include "prsls/cli/options.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <chrono>

#include <filesystem>
#include <ostream>

#include "prsls/util/number_format.hpp"
#include "prsls/output/run_files.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/scenario_loader.hpp"

namespace prsls::cli {

namespace fs = std::filesystem;

std::string plural(long count, const std::string& one, const std::string& many) {
  return std::to_string(count) + " " + (count == 1 ? one : many.empty() ? one + "s" : many);
}

double quantityOption(const std::string& text, const std::string& option, units::Dimension dimension,
                      const std::string& unit, double lowerExclusive, double upperInclusive, const Invocation& io) {
  const double value = parseQuantity(text, option, dimension, unit, lowerExclusive, upperInclusive);
  const auto parts = splitNumberAndUnit(text);
  if (parts && parts->second.empty())
    io.err << "prsls: " << option << " " << text << " is " << text << " " << unit << " (a bare number is in " << unit
           << ")\n";
  return value;
}

CLI::Validator finiteNumberIn(double lowest, double highest) {
  return CLI::Validator(
      [lowest, highest](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(value))
          return "expected a finite number, got '" + text + "'";
        if (value < lowest || value > highest)
          return "expected a number from " + formatForPeople(lowest) + " to " + formatForPeople(highest) + ", got '" + text + "'";
        return "";
      },
      "NUMBER");
}

void warnDeprecations(const Scenario& scenario, std::ostream& warnings) {
  for (const std::string& line : scenario.deprecations) warnings << "prsls: warning: " << line << '\n';
}

void ScenarioOptions::addTo(CLI::App& command, const std::string& folderSuffix) {
  folderSuffix_ = folderSuffix;
  command.add_flag("--force", force, "Replace --out even if it holds files that are not prsls results");
  command.add_option("scenario", scenarioPath, "Scenario file (YAML)")->required();
  formulationOption = command.add_option("--formulation", formulation, "Override simulation.formulation: report or consistent")
                          ->check(CLI::IsMember(formulationWords()));
  command.add_option("--scheme", scheme, "Override simulation.scheme: listing, refined or adaptive")
      ->check(CLI::IsMember({"listing", "refined", "adaptive"}));
  command.add_option("--piston-step", pistonStep, "Override simulation.piston_step, e.g. '0.01 in' (bare: in)");
  outOption = command.add_option("--out", outDirectory,
                                 "Output folder (default results/<scenario file stem>" + folderSuffix + "/)");
}

Scenario ScenarioOptions::load(std::ostream& warnings) const {
  Scenario scenario = loadScenarioFile(scenarioPath);
  warnDeprecations(scenario, warnings);
  applySimulationOverrides(scenario, {formulation, scheme, pistonStep}, warnings);
  return scenario;
}

std::string ScenarioOptions::outputDirectory() const {
  if (outOption && outOption->count() > 0 && outDirectory.empty())
    throw InputError("", 0, "--out", "expected a folder, got an empty path");
  if (!outDirectory.empty()) return outDirectory;
  return (fs::path("results") / (fs::path(scenarioPath).stem().string() + folderSuffix_)).string();
}

void EngineOptions::addTo(CLI::App& command, bool choosesEngine) {
  if (choosesEngine)
    command.add_option("--engine", engine, "auto (default), analytic or simbody")
        ->check(CLI::IsMember({"auto", "analytic", "simbody"}));
  command.add_option("--output-interval", outputInterval,
                     "Simbody engine: time between history rows, e.g. '1 ms' (default; bare: s); 0 = one per step");
  command.add_option("--accuracy", accuracy,
                     "Simbody engine: integrator's relative accuracy (default 1e-6 for rkf, 1e-8 for bdf)")
      ->check(finiteNumberIn(1e-12, 1e-2));
  command.add_option("--integrator", integrator,
                     "Simbody engine: auto (default: bdf for models with elastic elements, else rkf), rkf "
                     "(Runge-Kutta-Fehlberg) or bdf (CPodes)")
      ->check(CLI::IsMember({"auto", "rkf", "bdf"}));
  command.add_option("--solver", solver,
                     "Simbody engine: auto (default: direct where the model allows it), direct (the slider "
                     "model's equations solved directly) or simbody (Simbody's integrators)")
      ->check(CLI::IsMember({"auto", "direct", "simbody"}));
}

Engine EngineOptions::engineFor(const Scenario& scenario) const {
  if (engine == "analytic") return Engine::Analytic;
  if (engine == "simbody") return Engine::Simbody;
  return automaticEngine(scenario);
}

SimbodySettings EngineOptions::settings() const {
  SimbodySettings s;
  if (accuracy) s.accuracy = s.bdfAccuracy = *accuracy;
  // CLI11 has checked the words.
  s.integrator = integratorNamed(integrator).value_or(SimbodySettings::Integrator::Automatic);
  s.solver = solverNamed(solver).value_or(SimbodySettings::Solver::Automatic);
  if (!outputInterval.empty()) s.outputInterval = parseDuration(outputInterval, "--output-interval");
  return s;
}

std::string EngineOptions::unusedOptions(Engine chosen, const ScenarioOptions& overrides) const {
  std::vector<std::string> unused;
  if (chosen == Engine::Analytic) {
    if (!outputInterval.empty()) unused.push_back("--output-interval");
    if (accuracy) unused.push_back("--accuracy");
    if (!integrator.empty()) unused.push_back("--integrator");
    if (!solver.empty()) unused.push_back("--solver");
  } else {
    if (formulationNamed(overrides.formulation) == Formulation::Report)
      unused.push_back("--formulation report (the multibody model is consistent)");
    if (!overrides.scheme.empty()) unused.push_back("--scheme");
    if (!overrides.pistonStep.empty()) unused.push_back("--piston-step");
  }
  if (unused.empty()) return "";
  std::string list;
  for (const auto& option : unused) list += (list.empty() ? "" : ", ") + option;
  return list + (unused.size() == 1 ? " does" : " do") + " not apply to the " + toString(chosen) + " engine; ignored";
}

RunResult EngineOptions::run(const Scenario& scenario, const ScenarioOptions& overrides, const Invocation& io) const {
  const Engine chosen = engineFor(scenario);
  if (const std::string warning = unusedOptions(chosen, overrides); !warning.empty())
    io.err << "prsls: warning: " << warning << "\n";
  SimbodySettings simbody = settings();
  // A slow model (elastic lines, seconds a run) shows how far it has got, on a terminal only
  // and only once it has taken a second; the line is cleared when the run ends.
  bool shown = false;
  if (io.terminal && chosen == Engine::Simbody) {
    const auto started = std::chrono::steady_clock::now();
    simbody.progress = [&io, &shown, started, last = started](double time, double maxTime) mutable {
      const auto now = std::chrono::steady_clock::now();
      if (now - started < std::chrono::seconds(1) || now - last < std::chrono::milliseconds(200)) return;
      last = now;
      shown = true;
      char text[96];
      std::snprintf(text, sizeof text, "\r  simulated %.3f of %.3g s (%.0f s so far)   ", time, maxTime,
                    std::chrono::duration<double>(now - started).count());
      io.err << text << std::flush;
    };
  }
  boundHistoryRows(chosen, scenario, simbody, !outputInterval.empty());
  RunResult run = runEngine(chosen, scenario, simbody);
  if (shown) io.err << "\r" << std::string(60, ' ') << "\r" << std::flush;
  return run;
}

std::vector<std::string> warningsOf(const Summary& s) {
  std::vector<std::string> warnings;
  for (const std::string& warning : summaryWarnings(s)) warnings.push_back(s.engine + " " + s.formulation + ": " + warning);
  return warnings;
}

std::vector<ReportFigure> drawPlots(const std::vector<PlotSpec>& plots, const std::string& directory,
                                    const std::string& shown, ReportContent& report, const Invocation& io) {
  std::string problem;
  const std::string folder = directory + "/plots";
  const auto stems = renderPlots(plots, folder, &problem);
  std::vector<ReportFigure> figures;
  if (!stems) {
    io.out << "  " << problem << '\n';
    report.notes.push_back(problem);
    return figures;
  }
  for (std::size_t i = 0; i < stems->size(); ++i) figures.push_back({folder + "/" + (*stems)[i] + ".png", captionOf(plots[i])});
  io.out << "  drew " << plural(static_cast<long>(stems->size()), "plot") << " (PNG and SVG) in " << shown << "/plots\n";
  return figures;
}

void publish(OutputFolder& folder, const ReportContent& report, const Invocation& io, const std::string& files,
             const std::string& summary) {
  writeReport(folder.staging(), report);
  folder.commit();
  io.out << summary << "  wrote " << folder.path() << "/" << files << "\n";
}

}  // namespace prsls::cli
