// Speed of one Tustin run for each engine and scheme. Quote these in closing notes.
#include <benchmark/benchmark.h>


#include "analytic/linear_acceleration_scheme.hpp"
#include "multibody/simbody_engine.hpp"
#include "scenario/scenario_loader.hpp"

namespace {

prsls::Scenario tustin() {
  return prsls::loadScenarioFile(std::string(PRSLS_SOURCE_DIR) + "/assets/scenarios/tustin-1994-04-20.yaml");
}

void AnalyticListing(benchmark::State& state, prsls::Formulation formulation) {
  prsls::Scenario scenario = tustin();
  scenario.simulation.formulation = formulation;
  for (auto _ : state) benchmark::DoNotOptimize(prsls::runAnalytic(scenario));
}
BENCHMARK_CAPTURE(AnalyticListing, seed, prsls::Formulation::Seed)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(AnalyticListing, consistent, prsls::Formulation::Consistent)->Unit(benchmark::kMicrosecond);

void AnalyticRefined(benchmark::State& state) {
  prsls::Scenario scenario = tustin();
  scenario.simulation.formulation = prsls::Formulation::Consistent;
  scenario.simulation.scheme = prsls::Scheme::Refined;
  for (auto _ : state) benchmark::DoNotOptimize(prsls::runAnalytic(scenario));
}
BENCHMARK(AnalyticRefined)->Unit(benchmark::kMicrosecond);

/// The system built once and reused, as in a sweep. Argument: history rows every millisecond
/// (1) or one per integrator step (0, what a sweep needs).
void SimbodyRun(benchmark::State& state) {
  const prsls::Scenario scenario = tustin();
  prsls::SimbodySettings settings;
  settings.outputInterval = state.range(0) ? 1e-3 : 0.0;
  const prsls::SimbodyEngine engine(scenario, prsls::loadModelDescription(scenario.modelFile), settings);
  for (auto _ : state) benchmark::DoNotOptimize(engine.run());
}
BENCHMARK(SimbodyRun)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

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

BENCHMARK_MAIN();
