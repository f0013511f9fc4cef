// Speed of one Tustin run for each engine and scheme. Quote these in closing notes.
#include <benchmark/benchmark.h>

#include "prsls/engines/run_engine.hpp"
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/sweep/case_study.hpp"
#include "prsls/sweep/sweep_plan.hpp"
#include "prsls/sweep/sweep_runner.hpp"
#include "prsls/sweep/sweep_statistics.hpp"

namespace {

prsls::Scenario tustin() {
  return prsls::loadScenarioFile(std::string(PRSLS_SOURCE_DIR) + "/assets/scenarios/tustin-1994-04-20.yaml");
}

void AnalyticListing(benchmark::State& state, prsls::Formulation formulation) {
  prsls::Scenario scenario = tustin();
  scenario.simulation.formulation = formulation;
  for (auto _ : state) benchmark::DoNotOptimize(prsls::runAnalytic(scenario));
}
BENCHMARK_CAPTURE(AnalyticListing, seed, prsls::Formulation::Report)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(AnalyticListing, consistent, prsls::Formulation::Consistent)->Unit(benchmark::kMicrosecond);

void AnalyticRefined(benchmark::State& state) {
  prsls::Scenario scenario = tustin();
  scenario.simulation.formulation = prsls::Formulation::Consistent;
  scenario.simulation.scheme = prsls::Scheme::Refined;
  for (auto _ : state) benchmark::DoNotOptimize(prsls::runAnalytic(scenario));
}
BENCHMARK(AnalyticRefined)->Unit(benchmark::kMicrosecond);

void AnalyticAdaptive(benchmark::State& state, prsls::Formulation formulation) {
  prsls::Scenario scenario = tustin();
  scenario.simulation.formulation = formulation;
  scenario.simulation.scheme = prsls::Scheme::Adaptive;
  for (auto _ : state) benchmark::DoNotOptimize(prsls::runAnalytic(scenario));
}
BENCHMARK_CAPTURE(AnalyticAdaptive, seed, prsls::Formulation::Report)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(AnalyticAdaptive, consistent, prsls::Formulation::Consistent)->Unit(benchmark::kMicrosecond);

/// One case of a sweep, as `prsls sweep` computes it (its run, summary and activation study,
/// the row formatted): on the Tustin scenario with the listing scheme (as shipped) and with the
/// defaults (consistent formulation, adaptive scheme). Issue 13's floors: adaptive ≤ 100 µs,
/// listing ≤ one run of the compiled FORTRAN listing.
prsls::SweepPlan oneCasePlan(const std::string& scheme) {
  const std::string directory = "/tmp/prsls-bench-case-" + scheme;
  std::system(("mkdir -p " + directory).c_str());
  {
    std::ofstream base(directory + "/base.yaml");
    std::ifstream tustinFile(std::string(PRSLS_SOURCE_DIR) + "/assets/scenarios/tustin-1994-04-20.yaml");
    for (std::string line; std::getline(tustinFile, line);) {
      if (scheme == "adaptive" && (line.find("formulation:") != std::string::npos || line.find("scheme:") != std::string::npos))
        continue;  // the defaults
      if (line.find("model:") != std::string::npos) line = "  model: " + std::string(PRSLS_SOURCE_DIR) + "/models/three_mass.urdf";
      base << line << "\n";
    }
  }
  std::ofstream(directory + "/sweep.yaml") << "base: base.yaml\ngrid:\n  payload.weight: [70 lbf]\n";
  return prsls::loadSweepPlan(directory + "/sweep.yaml");
}

void SweepCase(benchmark::State& state, const std::string& scheme) {
  const prsls::SweepPlan plan = oneCasePlan(scheme);
  for (auto _ : state) benchmark::DoNotOptimize(prsls::sweepRow(plan, 0));
}
BENCHMARK_CAPTURE(SweepCase, adaptive, std::string("adaptive"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(SweepCase, listing, std::string("listing"))->Unit(benchmark::kMicrosecond);

/// A case of the million-case Monte Carlo (adaptive Tustin, drag coefficient, activation height
/// and pressure drawn): its own run to the ground and the run past it from one integration, the
/// study and the row; averaged over the plan's first 256 cases.
void SweepCaseMonteCarlo(benchmark::State& state) {
  const std::string directory = "/tmp/prsls-bench-case-adaptive";
  oneCasePlan("adaptive");  // writes the adaptive base
  std::ofstream(directory + "/monte-carlo.yaml")
      << "base: base.yaml\nmonte_carlo:\n  samples: 1000000\n  seed: 7\n  vary:\n"
         "    parachute.drag_coefficient: {normal: [0.75, 0.0375], min: 0.45, max: 1.05}\n"
         "    simulation.activation_height: {uniform: [10 ft, 16 ft]}\n"
         "    retractor.initial_pressure: {normal: [220 psi, 11 psi], min: 150 psi, max: 300 psi}\n";
  const prsls::SweepPlan plan = prsls::loadSweepPlan(directory + "/monte-carlo.yaml");
  long index = 0;
  for (auto _ : state) benchmark::DoNotOptimize(prsls::sweepRow(plan, index++ % 256));
}
BENCHMARK(SweepCaseMonteCarlo)->Unit(benchmark::kMicrosecond);

/// The runs of a multibody sweep case (Tustin on Simbody, one row per step): state.range(0)
/// 1 with the Monte Carlo's activation height (14 ft), 0 without; state.range(1) 1 as a sweep
/// does it (one run past the ground, the case's own forked from it), 0 as before (the study's
/// run and the case's own integrated apart).
void SweepCaseSimbody(benchmark::State& state) {
  prsls::Scenario scenario = tustin();
  if (state.range(0)) scenario.simulation.activationHeight = 14 * 0.3048;
  prsls::SimbodySettings settings;
  settings.outputInterval = 0;
  for (auto _ : state) {
    if (state.range(1)) {
      benchmark::DoNotOptimize(prsls::caseRuns(prsls::Engine::Simbody, scenario));
    } else {
      benchmark::DoNotOptimize(prsls::caseDescent(prsls::Engine::Simbody, scenario));
      benchmark::DoNotOptimize(prsls::runSimbody(scenario, settings));
    }
  }
}
BENCHMARK(SweepCaseSimbody)->Args({1, 0})->Args({1, 1})->Args({0, 0})->Args({0, 1})->Unit(benchmark::kMillisecond);

/// The adaptive case's parts: the case's scenario read from the plan, its run (with the locked
/// descent in closed form), the activation study and the summary.
void SweepCaseScenario(benchmark::State& state) {
  const prsls::SweepPlan plan = oneCasePlan("adaptive");
  for (auto _ : state)
    benchmark::DoNotOptimize(plan.scenarioOf(0));
}
BENCHMARK(SweepCaseScenario)->Unit(benchmark::kMicrosecond);
void SweepCaseRun(benchmark::State& state) {
  const prsls::SweepPlan plan = oneCasePlan("adaptive");
  const prsls::Scenario scenario = plan.scenarioOf(0);
  for (auto _ : state) benchmark::DoNotOptimize(prsls::caseDescent(prsls::Engine::Analytic, scenario));
}
BENCHMARK(SweepCaseRun)->Unit(benchmark::kMicrosecond);
void SweepCaseStudy(benchmark::State& state) {
  const prsls::SweepPlan plan = oneCasePlan("adaptive");
  const auto descent =
      prsls::caseDescent(prsls::Engine::Analytic, plan.scenarioOf(0));
  for (auto _ : state) benchmark::DoNotOptimize(prsls::activationStudyOf(descent));
}
BENCHMARK(SweepCaseStudy)->Unit(benchmark::kMicrosecond);
void SweepCaseSummary(benchmark::State& state) {
  const prsls::SweepPlan plan = oneCasePlan("adaptive");
  const auto descent =
      prsls::caseDescent(prsls::Engine::Analytic, plan.scenarioOf(0));
  for (auto _ : state) benchmark::DoNotOptimize(prsls::summarize(descent.run));
}
BENCHMARK(SweepCaseSummary)->Unit(benchmark::kMicrosecond);

/// Sweep throughput of a shipped sweep file, the sweep alone (no statistics or plots), on
/// state.range(0) threads.
void SweepThroughput(benchmark::State& state, const std::string& sweep) {
  const prsls::SweepPlan plan = prsls::loadSweepPlan(std::string(PRSLS_SOURCE_DIR) + "/assets/sweeps/" + sweep);
  const std::string directory = "/tmp/prsls-bench-" + sweep + "-" + std::to_string(state.range(0));
  for (auto _ : state) prsls::runSweep(plan, {directory, static_cast<int>(state.range(0)), false, {}});
  state.SetItemsProcessed(state.iterations() * plan.caseCount());
}
/// The pressure × weight grid (48 cases, no activation height: one run and a study a case).
void SweepGrid(benchmark::State& state) { SweepThroughput(state, "tustin-pressure-weight-grid.yaml"); }
BENCHMARK(SweepGrid)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
/// The Monte Carlo (1000 cases, each with its own activation height: one pass gives its run to
/// the ground and the run its study reads).
void SweepMonteCarlo(benchmark::State& state) { SweepThroughput(state, "tustin-monte-carlo.yaml"); }
BENCHMARK(SweepMonteCarlo)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Memory as the number of cases grows: a Monte Carlo sweep of N cases in a child process,
/// whose peak resident set is reported (counter max_rss_kB). Flat means rows are streamed.
void SweepMemory(benchmark::State& state) {
  prsls::SweepPlan plan =
      prsls::loadSweepPlan(std::string(PRSLS_SOURCE_DIR) + "/assets/sweeps/tustin-monte-carlo.yaml");
  plan.samples = state.range(0);
  for (auto _ : state) {
    const pid_t child = ::fork();
    if (child == 0) {
      prsls::runSweep(plan, {"/tmp/prsls-bench-memory", 2, false, {}});
      std::_Exit(0);
    }
    int status = 0;
    struct rusage usage {};
    ::wait4(child, &status, 0, &usage);
    state.counters["max_rss_kB"] = static_cast<double>(usage.ru_maxrss);
  }
}
BENCHMARK(SweepMemory)->Arg(100)->Arg(400)->Arg(1600)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

/// The statistics of a finished sweep of N cases (a synthetic sweep.csv: three varied keys, ten
/// results, a few hundred bytes a row, written once per size) on two threads, in a child
/// process whose peak resident set is reported (max_rss_kB): flat in N means no column is ever
/// held whole.
void SweepStatisticsMemory(benchmark::State& state) {
  const std::filesystem::path folder = "/tmp/prsls-bench-statistics-" + std::to_string(state.range(0));
  std::filesystem::create_directories(folder);
  const std::string csv = (folder / "sweep.csv").string();
  {
    std::mt19937_64 draw(1);
    std::normal_distribution<double> noise(0, 1);
    std::FILE* out = std::fopen(csv.c_str(), "w");
    std::fputs("case,payload.weight [lbf],retractor.initial_pressure [psi],simulation.activation_height [ft],"
               "peak_line_tension_lbf,min_payload_speed_in_s,stroke_time_s,end_time_s,gas_work_at_end_inlbf,"
               "impact_speed_in_s,impact_phase,peak_payload_deceleration_g,optimal_activation_height_in,"
               "min_impact_speed_in_s,robust_activation_height_in,verdict\n", out);
    for (long i = 0; i < state.range(0); ++i) {
      std::fprintf(out, "%ld,%.17g,%.17g,%.17g", i, 60 + 5 * noise(draw), 220 + 11 * noise(draw), 13 + noise(draw));
      for (int k = 0; k < 5; ++k) std::fprintf(out, ",%.17g", 100 + noise(draw));
      std::fprintf(out, ",%.17g,%s", 80 + 5 * noise(draw), i % 3 ? "retracting" : "after_stroke");
      for (int k = 0; k < 4; ++k) std::fprintf(out, ",%.17g", 100 + noise(draw));
      std::fputs(",touchdown\n", out);
    }
    std::fclose(out);
  }
  for (auto _ : state) {
    const pid_t child = ::fork();
    if (child == 0) {
      prsls::sweepStatistics(csv, 3, 84.0, (folder / "scratch").string(), 2);
      std::_Exit(0);
    }
    int status = 0;
    struct rusage usage {};
    ::wait4(child, &status, 0, &usage);
    state.counters["max_rss_kB"] = static_cast<double>(usage.ru_maxrss);
  }
  std::filesystem::remove_all(folder);
}
BENCHMARK(SweepStatisticsMemory)->Arg(100000)->Arg(1000000)->Arg(4000000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

/// The system built once and reused, as in a sweep. First argument: history rows every
/// millisecond (1) or one per integrator step (0, what a sweep needs); second: the pulleys as
/// our linear coupling (0) or Simbody's CoordinateCoupler (1, on Simbody's integrator); third:
/// the solver the engine picks (0: the direct one) or Simbody's integrator (1).
void SimbodyRun(benchmark::State& state) {
  const prsls::Scenario scenario = tustin();
  prsls::SimbodySettings settings;
  settings.outputInterval = state.range(0) ? 1e-3 : 0.0;
  settings.coupling = state.range(1) ? prsls::SimbodySettings::Coupling::SimbodyCoordinateCoupler
                                     : prsls::SimbodySettings::Coupling::LinearCoupling;
  if (state.range(2)) settings.solver = prsls::SimbodySettings::Solver::Simbody;
  const prsls::SimbodyEngine engine(scenario, prsls::loadModelDescription(scenario.modelFile), settings);
  for (auto _ : state) benchmark::DoNotOptimize(engine.run());
}
BENCHMARK(SimbodyRun)
    ->Args({1, 0, 0})->Args({0, 0, 0})->Args({1, 0, 1})->Args({0, 0, 1})->Args({1, 1, 1})->Args({0, 1, 1})
    ->Unit(benchmark::kMillisecond);

/// The elastic Tustin (canopy, 4-segment lines, valve opening) by M segments (range 0), on
/// Simbody's BDF (range 1 = 0) or RKF (1), or the direct solver's BDF (2, what the engine picks),
/// 1 ms history.
void SimbodyElastic(benchmark::State& state) {
  prsls::Scenario scenario =
      prsls::loadScenarioFile(std::string(PRSLS_SOURCE_DIR) + "/assets/scenarios/tustin-1994-04-20-elastic.yaml");
  scenario.suspensionLines->segments = static_cast<int>(state.range(0));
  prsls::SimbodySettings settings;
  if (state.range(1) < 2)
    settings.integrator = state.range(1) ? prsls::SimbodySettings::Integrator::RungeKuttaFehlberg
                                         : prsls::SimbodySettings::Integrator::CPodesBdf;
  const prsls::SimbodyEngine engine(scenario, prsls::loadModelDescription(scenario.modelFile), settings);
  for (auto _ : state) benchmark::DoNotOptimize(engine.run());
}
BENCHMARK(SimbodyElastic)
    ->Args({1, 0})->Args({4, 0})->Args({16, 0})->Args({4, 1})->Args({1, 2})->Args({4, 2})->Args({16, 2})
    ->Unit(benchmark::kMillisecond);

/// The planar model (the payload swings under the canopy on a line): the shipped 15 kn wind
/// scenario with Dryden turbulence and a gust (range 0 = 0), or Tustin on the planar model in
/// still air (1); on the solver the engine picks (range 1 = 0: the direct one) or Simbody's (1).
void SimbodyPlanar(benchmark::State& state) {
  prsls::Scenario scenario =
      prsls::loadScenarioFile(std::string(PRSLS_SOURCE_DIR) + "/assets/scenarios/tustin-1994-04-20-wind.yaml");
  if (state.range(0)) {
    scenario.wind = prsls::environment::WindSpec{};
    scenario.simulation.activationHeight.reset();
  }
  prsls::SimbodySettings settings;
  if (state.range(1)) settings.solver = prsls::SimbodySettings::Solver::Simbody;
  const prsls::SimbodyEngine engine(scenario, prsls::loadModelDescription(scenario.modelFile), settings);
  for (auto _ : state) benchmark::DoNotOptimize(engine.run());
}
BENCHMARK(SimbodyPlanar)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMillisecond);

/// The runs of a sweep case of the shipped elastic scenario (lines in 4 segments, a riser, 0.1 s
/// opening: stiff), as a sweep runs them on the multibody engine.
void SweepCaseElastic(benchmark::State& state) {
  const prsls::Scenario scenario =
      prsls::loadScenarioFile(std::string(PRSLS_SOURCE_DIR) + "/assets/scenarios/tustin-1994-04-20-elastic.yaml");
  for (auto _ : state) benchmark::DoNotOptimize(prsls::caseRuns(prsls::Engine::Simbody, scenario));
}
BENCHMARK(SweepCaseElastic)->Unit(benchmark::kMillisecond);

/// The three-mass Tustin with an orifice valve (0.25 in, Cd 0.6, 2 in^3 dead volume, 50 ms).
void SimbodyOrifice(benchmark::State& state) {
  prsls::Scenario scenario = tustin();
  scenario.retractor.valveModel = prsls::ValveModel::Orifice;
  scenario.retractor.valveFlowDiameter = 0.25 * 0.0254;
  scenario.retractor.valveDischargeCoefficient = 0.6;
  scenario.retractor.cylinderDeadVolume = 2 * 0.0254 * 0.0254 * 0.0254;
  scenario.retractor.valveOpeningTime = 0.05;
  const prsls::SimbodyEngine engine(scenario, prsls::loadModelDescription(scenario.modelFile));
  for (auto _ : state) benchmark::DoNotOptimize(engine.run());
}
BENCHMARK(SimbodyOrifice)->Unit(benchmark::kMillisecond);

/// The three-mass Tustin with the friction scenario's seal and sheave friction, 1 ms history.
void SimbodyFriction(benchmark::State& state) {
  const prsls::Scenario scenario =
      prsls::loadScenarioFile(std::string(PRSLS_SOURCE_DIR) + "/assets/scenarios/tustin-1994-04-20-friction.yaml");
  const prsls::SimbodyEngine engine(scenario, prsls::loadModelDescription(scenario.modelFile));
  for (auto _ : state) benchmark::DoNotOptimize(engine.run());
}
BENCHMARK(SimbodyFriction)->Unit(benchmark::kMillisecond);

void SimbodyBuild(benchmark::State& state) {
  const prsls::Scenario scenario = tustin();
  const auto model = prsls::loadModelDescription(scenario.modelFile);
  for (auto _ : state) {
    prsls::SimbodyEngine engine(scenario, model);
    benchmark::DoNotOptimize(&engine);
  }
}
BENCHMARK(SimbodyBuild)->Unit(benchmark::kMillisecond);

}  // namespace

/// What prsls.run (Python) does in C++: the engines' dispatcher and the summary, on the Tustin
/// scenario with the consistent formulation and the adaptive scheme (0) or on Simbody (1), the
/// system built in the run as Python's is. tests/benchmarks/bench_python.py times the same
/// calls from Python: the difference is the module's overhead.
void EngineRunAndSummary(benchmark::State& state) {
  prsls::Scenario scenario = tustin();
  scenario.simulation.formulation = prsls::Formulation::Consistent;
  scenario.simulation.scheme = prsls::Scheme::Adaptive;
  const prsls::Engine engine = state.range(0) ? prsls::Engine::Simbody : prsls::Engine::Analytic;
  for (auto _ : state) benchmark::DoNotOptimize(prsls::summarize(prsls::runEngine(engine, scenario)));
}
BENCHMARK(EngineRunAndSummary)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

/// The landing on a pad: the bundled pallet on honeycomb (0) and the Tustin drop onto an airbag
/// (1, 1 ft², 18 in, 3 in² vent bursting at 1 psi, followed for 1 s), on the analytic engine (range
/// 1 = 0) or Simbody (1); a run past valve opening and its landing, against the same run without
/// the pad (range 2 = 0): the difference is the landing's cost.
void Landing(benchmark::State& state) {
  prsls::Scenario scenario =
      state.range(0) ? tustin()
                     : prsls::loadScenarioFile(std::string(PRSLS_SOURCE_DIR) + "/assets/scenarios/heavy-pallet-2000lbf-honeycomb.yaml");
  if (state.range(0)) {
    scenario.simulation.formulation = prsls::Formulation::Consistent;
    scenario.simulation.scheme = prsls::Scheme::Adaptive;
    scenario.simulation.activationHeight = 14 * 0.3048;
    prsls::Scenario::Landing& l = scenario.landing;
    l.pad = prsls::LandingPad::Airbag;
    l.bagArea = 0.09290304;
    l.bagHeight = 18 * 0.0254;
    l.ventArea = 3 * 0.0254 * 0.0254;
    l.ventBurstPressure = 6894.757293168361;
    l.usableStrokeFraction = 0.95;
    l.followFor = 1;
  }
  if (!state.range(2)) scenario.landing = prsls::Scenario::Landing{};
  const prsls::Engine engine = state.range(1) ? prsls::Engine::Simbody : prsls::Engine::Analytic;
  prsls::SimbodySettings settings;
  settings.outputInterval = 0;
  for (auto _ : state) benchmark::DoNotOptimize(prsls::runEngine(engine, scenario, settings));
}
BENCHMARK(Landing)
    ->Args({0, 0, 1})->Args({0, 0, 0})->Args({1, 0, 1})->Args({1, 0, 0})
    ->Args({0, 1, 1})->Args({0, 1, 0})->Args({1, 1, 1})->Args({1, 1, 0})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
