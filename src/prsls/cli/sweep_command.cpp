// prsls sweep SWEEP.yaml: every case of a grid or Monte Carlo plan, one row each in sweep.csv,
// with the statistics (sweep.json), the pictures and a report; across MPI ranks under mpirun.

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <thread>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>

#include "prsls/cli/command.hpp"
#include "prsls/cli/options.hpp"
#include "prsls/output/output_folder.hpp"
#include "prsls/output/sweep_files.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/sweep/distributed.hpp"
#include "prsls/sweep/sweep_plan.hpp"
#include "prsls/sweep/sweep_runner.hpp"

namespace prsls::cli {

namespace {

namespace fs = std::filesystem;

struct SweepCommandOptions {
  std::string file, out, targetSpeed, engine, formulation, scheme, altimeterError, cliffMargin;
  std::optional<double> gLimit;
  int threads = 0;  // 0: the cores this process may use
  bool resume = false, force = false, quiet = false;
  CLI::Option* outOption = nullptr;
};

/// The cores this process may run on (its affinity mask): the default thread count. Under
/// mpirun, which binds each rank to a core of its own, one.
int coresAvailable() {
  cpu_set_t mask;
  CPU_ZERO(&mask);
  if (sched_getaffinity(0, sizeof mask, &mask) == 0 && CPU_COUNT(&mask) > 0) return std::min(256, CPU_COUNT(&mask));
  return static_cast<int>(std::max(1u, std::min(256u, std::thread::hardware_concurrency())));
}

/// "12 s", "4 min 10 s", "2 h 05 min".
std::string duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char text[40];
  if (s < 120)
    std::snprintf(text, sizeof text, "%ld s", s);
  else if (s < 7200)
    std::snprintf(text, sizeof text, "%ld min %02ld s", s / 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%ld h %02ld min", s / 3600, (s / 60) % 60);
  return text;
}

int sweepCases(const SweepCommandOptions& options, const Invocation& io) {
  if (options.outOption->count() > 0 && options.out.empty())
    throw InputError("", 0, "--out", "expected a folder, got an empty path");
  SweepOverrides overrides;
  if (!options.engine.empty()) overrides.engine = options.engine;
  if (!options.formulation.empty())
    overrides.formulation = formulationOptionValue(options.formulation, io.err);
  if (!options.scheme.empty())
    overrides.scheme = options.scheme == "listing" ? Scheme::Listing : options.scheme == "refined" ? Scheme::Refined : Scheme::Adaptive;
  if (!options.targetSpeed.empty())
    overrides.targetSpeed = quantityOption(options.targetSpeed, "--target-speed", units::Dimension::Velocity, "ft/s", 0, 1e4, io);
  if (!options.altimeterError.empty())
    overrides.altimeterError =
        quantityOption(options.altimeterError, "--altimeter-error", units::Dimension::Length, "ft", -1e-300, 1000, io);
  overrides.loadFactorLimit = options.gLimit;
  if (!options.cliffMargin.empty())
    overrides.cliffMargin = quantityOption(options.cliffMargin, "--cliff-margin", units::Dimension::Length, "ft", -1e-300, 1000, io);
  const SweepPlan plan = loadSweepPlan(options.file, overrides);
  const std::string directory =
      options.out.empty() ? (fs::path("results") / fs::path(options.file).stem()).string() : options.out;
  const bool distributed = launchedByMpi();
  const bool writer = !distributed || mpiRankFromEnvironment() == 0;
  // The writer's folder: resumable, so that an interrupted sweep's rows wait for --resume.
  std::unique_ptr<OutputFolder> folder;
  if (writer) {
    // Under mpirun the other ranks are already waiting in the sweep: whatever ends it here
    // must tell them, or they wait for ever.
    try {
      folder = std::make_unique<OutputFolder>(
          directory, OutputFolder::Options{options.force, true, options.resume,
                                           {options.file, plan.baseFile, plan.baseScenario->modelFile}});
      // Nothing interrupted to resume: the folder may hold this plan's finished sweep already.
      const fs::path finished = fs::path(directory) / "sweep.csv";
      if (options.resume && !folder->resumed() && fs::exists(finished)) {
        std::ifstream planFile(fs::path(directory) / "sweep.plan");
        std::string line;
        std::getline(planFile, line);
        if (line != "prsls sweep plan " + plan.fingerprint)
          throw InputError(finished.string(), 0, "--resume",
                           "the finished result of another plan (the sweep file, its base scenario, the model or prsls "
                           "changed); run without --resume to replace it");
        if (distributed) endDistributedSweepBeforeItStarts();
        io.out << "  " << finished.string() << " is this plan's finished sweep already; nothing to do\n";
        return kSuccess;
      }
    } catch (...) {
      if (distributed) endDistributedSweepBeforeItStarts();
      throw;
    }
  }
  SweepOptions run;
  run.directory = writer ? folder->staging() : std::string();
  run.threads = options.threads > 0 ? options.threads : distributed ? 1 : coresAvailable();
  if (writer && !options.quiet) {
    const std::string formulation = plan.settings.formulation
                                        ? std::string(toString(*plan.settings.formulation))
                                        : std::string(toString(plan.baseScenario->simulation.formulation)) + " (the base scenario's)";
    io.out << "  " << plural(plan.caseCount(), "case") << " of " << plan.baseFile << " on the " << plan.settings.engine
           << " engine, " << formulation << " formulation: " << describePlan(plan) << "\n  "
           << (distributed ? std::string("across MPI ranks") : "on " + plural(run.threads, "thread")) << ", into "
           << directory << "\n";
  }
  run.resume = options.resume;
  const auto started = std::chrono::steady_clock::now();
  // Progress with an estimate of the time left, on a terminal only: a pipe gets nothing extra.
  if (writer && io.terminal && !options.quiet)
    run.progress = [&io, started, last = std::chrono::steady_clock::time_point{}](long done, long total) mutable {
      const auto now = std::chrono::steady_clock::now();
      if (done != total && now - last < std::chrono::milliseconds(200)) return;
      last = now;
      const double elapsed = std::chrono::duration<double>(now - started).count();
      const double eta = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0;
      io.err << "\r  " << done << "/" << total << " cases, " << duration(eta) << " left   " << (done == total ? "\n" : "")
             << std::flush;
    };
  bool isWriter = writer;
  const SweepOutcome outcome = distributed ? runDistributedSweep(plan, run, &isWriter) : runSweep(plan, run);
  if (!isWriter) return kSuccess;  // another MPI rank reports
  SweepFigures figures;
  // The statistics on this process's threads, or under MPI on the cores this machine's ranks had.
  const int statisticsThreads = distributed ? mpiLocalRanksFromEnvironment() : run.threads;
  const SweepStatistics statistics = writeSweepResults(folder->staging(), plan, io.commandText, &figures, statisticsThreads);
  folder->commit();
  if (!options.quiet) {
    io.out << "  " << plural(outcome.cases, "case");
    if (outcome.resumedFrom > 0) io.out << ", " << outcome.resumedFrom << " kept from the interrupted run";
    if (outcome.failed > 0) io.out << ", " << outcome.failed << " failed (see their verdicts)";
    io.out << "\n";
  }
  io.out << sweepStatisticsText(statistics, plan);
  if (!figures.problem.empty()) io.out << "  " << figures.problem << "\n";
  io.out << "  wrote " << folder->path() << "/sweep.csv, sweep.json, report.html"
         << (figures.count > 0 ? " and " + plural(figures.count, "plot") : std::string()) << "\n";
  return kSuccess;
}

}  // namespace

Command sweepCommand() {
  return {"sweep", "Run every case of a sweep file (grid, Monte Carlo) into one CSV, with statistics and a report",
          [](CLI::App& command) {
            auto o = std::make_shared<SweepCommandOptions>();
            command.add_option("sweep", o->file, "Sweep file (YAML)")->required();
            o->outOption = command.add_option("--out", o->out, "Output folder (default results/<sweep file stem>/)");
            command.add_option("--threads", o->threads,
                               "Worker threads (default: the cores this process may use; one a rank under mpirun); the "
                               "same bytes for any count")
                ->check(CLI::Range(1, 256));
            command.add_flag("--resume", o->resume, "Continue an interrupted sweep without recomputing its rows");
            command.add_flag("--force", o->force, "Replace --out even if it holds files that are not prsls results");
            command.add_flag("--quiet", o->quiet, "Print neither the plan nor the progress");
            command.add_option("--target-speed", o->targetSpeed,
                               "Soft-landing goal the outcomes and statistics judge by (default 10 ft/s; bare: ft/s)");
            command.add_option("--engine", o->engine, "auto (default: each case as prsls run chooses), analytic or simbody; "
                                                      "overrides the sweep file's")
                ->check(CLI::IsMember({"auto", "analytic", "simbody"}));
            command.add_option("--formulation", o->formulation, "Every case in this formulation: consistent or report")
                ->check(CLI::IsMember(formulationWords()));
            command.add_option("--scheme", o->scheme, "Every case on this analytic scheme: adaptive, listing or refined")
                ->check(CLI::IsMember({"adaptive", "listing", "refined"}));
            command.add_option("--altimeter-error", o->altimeterError,
                               "± error the activation study's robust height allows for (default 1 ft; bare: ft)");
            command.add_option("--g-limit", o->gLimit, "A landing on a pad over this peak load factor is over_g (default 10)")
                ->check(finiteNumberIn(1, 1000));
            command.add_option("--cliff-margin", o->cliffMargin,
                               "How far below the cliff the robust band must stay (default 1 ft; bare: ft)");
            return Action([o](const Invocation& io) { return sweepCases(*o, io); });
          }};
}

}  // namespace prsls::cli
