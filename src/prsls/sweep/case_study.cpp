#include "prsls/sweep/case_study.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "prsls/analytic/detail/descent.hpp"
#include "prsls/engines/run_engine.hpp"
#include "prsls/results/outcome.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/touchdown/detail/ground_dependence.hpp"

namespace prsls {

Engine caseEngine(const std::string& engine, const Scenario& scenario) { return engineNamed(engine, scenario); }

RunResult caseRun(Engine engine, const Scenario& scenario) {
  SimbodySettings settings;
  settings.outputInterval = 0;  // a row per step: what the summary and the curve need
  return runEngine(engine, scenario, settings);
}

std::optional<ActivationRequest> defaultActivationRequest(const ImpactCurve& curve) {
  if (!curve.dropAtFullStroke()) return std::nullopt;
  return activationDefaults(curve);
}

namespace {

/// An analytic run to full stroke (or its other end) of `scenario`, with the lock and the
/// locked descent after it in closed form.
CaseDescent withLockedTail(RunResult run, const Scenario& scenario) {
  CaseDescent descent{std::move(run), std::nullopt};
  if (descent.run.endReason == EndReason::FullStroke && !descent.run.history.empty())
    descent.tail = lockedTailOf(ThreeMassSystem(scenario), descent.run.history.back(), scenario.simulation.maxTime);
  return descent;
}

/// The descent past any ground of `runs` (the analytic engines' with its closed-form tail).
CaseDescent descentOf(Engine engine, RunResult pastGround, const Scenario& scenario) {
  if (engine == Engine::Simbody) return CaseDescent{std::move(pastGround), std::nullopt};
  return withLockedTail(std::move(pastGround), scenario);
}

}  // namespace

CaseDescent caseDescent(Engine engine, const Scenario& scenario) {
  requireAirIndependentOfGround(scenario, "a study of activation heights");
  Scenario toStroke = scenario;
  toStroke.simulation.activationHeight.reset();
  return descentOf(engine, runToGroundAndPast(engine, toStroke).pastGround, toStroke);
}

CaseRuns caseRuns(Engine engine, const Scenario& scenario) {
  // A run past any ground flies through another air where the air depends on the ground: the
  // case is its own run, and no descent stands for other heights.
  if (airDependsOnGround(scenario)) return CaseRuns{CaseDescent{caseRun(engine, scenario), std::nullopt}, std::nullopt};
  GroundRuns runs = runToGroundAndPast(engine, scenario);
  // Without a ground, the analytic case's own run is the descent's; the multibody run's fork at
  // full stroke is.
  std::optional<RunResult> own = std::move(runs.toGround);
  return CaseRuns{descentOf(engine, std::move(runs.pastGround), scenario), std::move(own)};
}

namespace {

/// The heights each run on its own, remembered (thread-safe).
struct RunsByHeight {
  Engine engine;
  Scenario scenario;
  SimbodySettings settings;  ///< a row per step: what the summary's hover rule reads
  std::mutex mutex;
  std::map<double, std::optional<ImpactPoint>> impacts;
  long runs = 0;

  RunResult runAt(double height) const {
    Scenario fired = scenario;
    fired.trigger = Scenario::Trigger{};  // the valve opens at the height asked
    fired.simulation.activationHeight = height;
    return runEngine(engine, fired, settings);
  }
  std::optional<ImpactPoint> impactAt(double height) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (const auto known = impacts.find(height); known != impacts.end()) return known->second;
      if (++runs > kMostRunsEachHeight)
        throw InputError("", 0, "--step",
                         "each activation height is a run of its own here (the air depends on the ground); expected at "
                         "most " + std::to_string(kMostRunsEachHeight) + " runs: a coarser --step or a narrower range");
    }
    const RunResult run = runAt(height);
    std::optional<ImpactPoint> point;
    if (run.impact) {
      point = ImpactPoint{height, run.impact->speed, run.impact->time, run.impact->phase};
      point->hover = isHover(run.impact->speed, summarize(run).slowTimeInLastFoot);
    }
    const std::lock_guard<std::mutex> lock(mutex);
    impacts.emplace(height, point);
    return point;
  }
};

}  // namespace

ImpactsByRun impactsByRunOf(Engine engine, const Scenario& scenario, SimbodySettings settings) {
  auto runs = std::make_shared<RunsByHeight>();
  runs->engine = engine;
  runs->scenario = scenario;
  settings.outputInterval = 0;
  runs->settings = settings;
  ImpactsByRun result;
  // Fired high, the piston locks before the ground: its drop there is the cliff's first guess;
  // fired just above that cliff, again (the cliff moves with the air the height gives).
  double height = report_units::fromFeet(100);
  for (int tries = 0; tries < 4; ++tries) {
    result.describing = runs->runAt(height);
    if (result.describing.lock || !result.describing.impact) break;
    height *= 3;  // retracting still at the ground: higher
  }
  result.reach = height;
  if (result.describing.lock) {
    for (int refine = 0; refine < 2; ++refine) {
      const auto locked = std::find_if(result.describing.history.begin(), result.describing.history.end(),
                                       [](const Station& s) { return s.pistonLocked; });
      if (locked == result.describing.history.begin() || locked == result.describing.history.end()) break;
      result.dropAtFullStroke = -std::prev(locked)->motion.payloadDisplacement;
      const RunResult nearer = runs->runAt(*result.dropAtFullStroke + 0.01);
      if (!nearer.lock) break;
      result.describing = nearer;
    }
    if (result.dropAtFullStroke) result.reach = *result.dropAtFullStroke + report_units::fromFeet(20);
  }
  result.impactAt = [runs](double h) { return runs->impactAt(h); };
  return result;
}

ImpactCurve curveOfRunsAtEachHeight(Engine engine, const Scenario& scenario, SimbodySettings settings) {
  return ImpactCurve(impactsByRunOf(engine, scenario, std::move(settings)));
}

std::optional<ActivationStudy> activationStudyOf(const CaseDescent& descent, const StudySettings& settings) {
  const ImpactCurve curve(descent.run, descent.tail);
  auto request = defaultActivationRequest(curve);
  if (!request) return std::nullopt;
  if (settings.altimeterError) request->altimeterError = *settings.altimeterError;
  if (settings.targetSpeed) request->targetSpeed = *settings.targetSpeed;
  if (settings.cliffMargin) request->cliffMargin = *settings.cliffMargin;
  if (settings.altimeterSd) request->altimeterSd = *settings.altimeterSd;
  try {
    return studyActivation(curve, *request);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

std::optional<ActivationStudy> activationStudyOf(Engine engine, const Scenario& scenario,
                                                 const StudySettings& settings) {
  return activationStudyOf(caseDescent(engine, scenario), settings);
}

void setDottedKey(YAML::Node root, const std::string& dotted, const std::string& text) {
  std::stringstream path(dotted);
  std::vector<std::string> parts;
  for (std::string part; std::getline(path, part, '.');) parts.push_back(part);
  YAML::Node node = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = node[parts[i]];
    node.reset(next);
  }
  node[parts.back()] = text;
}

}  // namespace prsls
