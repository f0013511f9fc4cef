#include "prsls/engines/run_engine.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "prsls/analytic/adaptive_scheme.hpp"
#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/physics/three_mass_system.hpp"
#include "prsls/touchdown/detail/ground_dependence.hpp"
#include "prsls/touchdown/trigger.hpp"
#include "prsls/scenario/data_directory.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/util/number_format.hpp"

namespace prsls {

const char* toString(Engine engine) { return engine == Engine::Analytic ? "analytic" : "simbody"; }

namespace {

/// Whether `file` is the bundled three-mass model. Its canonical path once, and the last file's
/// per thread: a sweep asks of one file thousands of times, and each canonical path costs a
/// readlink a component.
bool isBundledModel(const std::string& file) {
  namespace fs = std::filesystem;
  static const std::string bundled = [] {
    std::error_code error;  // an unreadable path is not the bundled model
    return dataDirectory().empty() ? std::string()
                                   : fs::weakly_canonical(fs::path(dataDirectory()) / "models" / "prsls.urdf", error).string();
  }();
  thread_local std::string lastFile, lastCanonical;
  thread_local bool known = false;
  if (!known || file != lastFile) {
    std::error_code error;
    lastCanonical = fs::weakly_canonical(file, error).string();
    lastFile = file;
    known = true;
  }
  return !bundled.empty() && lastCanonical == bundled;
}

}  // namespace

Engine automaticEngine(const Scenario& scenario) {
  return isBundledModel(scenario.modelFile) && beyondThreeMassModel(scenario).empty() ? Engine::Analytic : Engine::Simbody;
}

Engine engineNamed(const std::string& word, const Scenario& scenario) {
  if (word == "auto") return automaticEngine(scenario);
  if (word == "analytic") return Engine::Analytic;
  if (word == "simbody") return Engine::Simbody;
  throw std::invalid_argument("no engine '" + word + "' (expected auto, analytic or simbody)");
}

namespace {

/// m: where a trigger that never fired "opens" the valve, the payload's base on the ground.
constexpr double kNeverFiredHeight = 1e-6;

/// The steady descent's speed on `engine`: the three masses', or the model's (every body's
/// weight on its canopies).
double terminalVelocityOn(Engine engine, const Scenario& scenario, const SimbodySettings& settings) {
  if (engine == Engine::Analytic) return ThreeMassSystem(scenario).terminalVelocity();
  // Through the air, whatever the wind: and a sheared wind needs the ground the firing places,
  // which this speed is asked for before.
  Scenario stillAir = scenario;
  stillAir.wind = environment::WindSpec{};
  return SimbodyEngine(stillAir, loadModelDescription(stillAir.modelFile), settings).terminalVelocity();
}

/// The scenario with its activation height where its sensor's trigger opens the valve (draw
/// 0 of its seed), or as it is with the ideal trigger.
Scenario triggered(Engine engine, const Scenario& scenario, const SimbodySettings& settings,
                   std::optional<TriggerFiring>& firing) {
  if (scenario.trigger.sensor == TriggerSensor::Ideal) return scenario;
  firing = fireTrigger(scenario, terminalVelocityOn(engine, scenario, settings));
  Scenario fired = scenario;
  // A trigger that never fired lands under the canopy as it falls: the ground at once.
  fired.simulation.activationHeight = firing->fired ? firing->openingHeight : kNeverFiredHeight;
  fired.simulation.valveOpens = firing->fired;
  return fired;
}

}  // namespace

RunResult runEngine(Engine engine, const Scenario& scenario, const SimbodySettings& settings) {
  std::optional<TriggerFiring> firing;
  const Scenario fired = triggered(engine, scenario, settings, firing);
  RunResult run = engine == Engine::Simbody ? runSimbody(fired, settings) : runAnalytic(fired);
  run.trigger = firing;
  return run;
}

void boundHistoryRows(Engine engine, const Scenario& scenario, SimbodySettings& settings, bool intervalAsked) {
  const double rows = scenario.simulation.maxTime / settings.outputInterval;
  if (engine != Engine::Simbody || !(settings.outputInterval > 0) || rows <= kMaxHistoryRows) return;
  const double least = scenario.simulation.maxTime / kMaxHistoryRows;
  if (intervalAsked)
    throw InputError("", 0, "--output-interval",
                     "gives " + formatForPeople(rows, 3) + " history rows over max_time " +
                         formatForPeople(scenario.simulation.maxTime, 4) + " s; a run writes at most 1e6 rows: "
                         "expected at least " + formatForPeople(least, 3) + " s (or 0, a row per integrator step)");
  settings.outputInterval = least;
}

namespace {

/// m: an activation height whose ground no descent reaches, for the multibody run past the stroke.
constexpr double kBeyondAnyGround = 1e9;

/// Whether a step of `run` ends with the payload `height` or more below the activation point:
/// where a ground that far below would have stopped it.
bool reaches(const RunResult& run, double height) {
  return std::any_of(run.history.begin(), run.history.end(),
                     [&](const Station& s) { return s.motion.payloadDisplacement <= -height; });
}

/// The multibody engine's: one run past any ground gives the run past the ground and, forked
/// where it ends, the case's own: at the case's ground, or at full stroke without an activation
/// height (the same steps up to there: SimbodyForks). A run that never gets there is the
/// case's own too.
GroundRuns simbodyToGroundAndPast(const Scenario& scenario) {
  Scenario unlimited = scenario;
  unlimited.simulation.activationHeight = kBeyondAnyGround;
  SimbodySettings settings;
  settings.outputInterval = 0;
  RunResult own;
  SimbodyForks forks;
  (scenario.simulation.activationHeight ? forks.atGround : forks.atFullStroke) = &own;
  forks.groundHeight = scenario.simulation.activationHeight;
  GroundRuns runs{std::nullopt, runSimbody(unlimited, settings, forks)};
  const std::optional<double>& height = scenario.simulation.activationHeight;
  if (own.history.empty() && height && reaches(runs.pastGround, *height)) own = runSimbody(scenario, settings);  // on BDF
  if (!own.history.empty()) runs.toGround = std::move(own);
  return runs;
}

/// runToGroundAndPast of a scenario whose activation height is settled.
GroundRuns groundRunsOf(Engine engine, const Scenario& scenario) {
  if (engine == Engine::Simbody) return simbodyToGroundAndPast(scenario);
  if (!scenario.simulation.activationHeight) return GroundRuns{std::nullopt, runAnalytic(scenario)};
  requireThreeMassScenario(scenario);
  switch (scenario.simulation.scheme) {
    case Scheme::Adaptive: return runAdaptiveToGroundAndPast(scenario);
    case Scheme::Listing:
    case Scheme::Refined: return runStationsToGroundAndPast(scenario);
  }
  throw std::logic_error("unknown scheme");
}

}  // namespace

GroundRuns runToGroundAndPast(Engine engine, const Scenario& unfired) {
  requireAirIndependentOfGround(unfired, "a run past the ground");
  std::optional<TriggerFiring> firing;
  const Scenario scenario = triggered(engine, unfired, {}, firing);
  GroundRuns runs = groundRunsOf(engine, scenario);
  if (runs.toGround) runs.toGround->trigger = firing;
  runs.pastGround.trigger = firing;
  return runs;
}


}  // namespace prsls
