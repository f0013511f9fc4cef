#include "prsls/sweep/case_study.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "prsls/analytic/adaptive_scheme.hpp"
#include "prsls/analytic/descent.hpp"
#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/engines/run_engine.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/scenario/output_units.hpp"

namespace prsls {

std::string caseEngine(const std::string& engine, const Scenario& scenario) {
  return engine == "auto" ? toString(automaticEngine(scenario)) : engine;
}

RunResult caseRun(const std::string& engine, const Scenario& scenario) {
  SimbodySettings settings;
  settings.outputInterval = 0;  // a row per step: what the summary and the curve need
  return runEngine(caseEngine(engine, scenario) == "simbody" ? Engine::Simbody : Engine::Analytic, scenario, settings);
}

std::optional<ActivationRequest> defaultActivationRequest(const ImpactCurve& curve) {
  if (!curve.dropAtFullStroke()) return std::nullopt;
  using report_units::fromFeet;
  using report_units::fromInches;
  ActivationRequest request;
  request.from = fromFeet(1);
  request.to = *curve.dropAtFullStroke() + fromFeet(5);
  request.step = fromInches(1);
  request.altimeterError = fromFeet(1);
  request.targetSpeed = fromFeet(10);
  request.cliffMargin = fromFeet(1);
  return request;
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

/// An analytic run to full stroke (or its other end) of `scenario`, with the lock and the
/// locked descent after it in closed form.
CaseDescent withLockedTail(RunResult run, const Scenario& scenario) {
  CaseDescent descent{std::move(run), std::nullopt};
  if (descent.run.endReason == EndReason::FullStroke && !descent.run.history.empty())
    descent.tail = lockedTailOf(ThreeMassSystem(scenario), descent.run.history.back(), scenario.simulation.maxTime);
  return descent;
}

}  // namespace

CaseDescent caseDescent(const std::string& requested, const Scenario& scenario) {
  const std::string engine = caseEngine(requested, scenario);
  if (engine != "simbody") {
    Scenario toStroke = scenario;
    toStroke.simulation.activationHeight.reset();
    return withLockedTail(caseRun(engine, toStroke), toStroke);
  }
  Scenario unlimited = scenario;
  unlimited.simulation.activationHeight = kBeyondAnyGround;  // one run, every height
  return CaseDescent{caseRun(engine, unlimited), std::nullopt};
}

CaseRuns caseRuns(const std::string& requested, const Scenario& scenario) {
  const std::string engine = caseEngine(requested, scenario);
  if (engine == "simbody") {
    // One run past the ground gives the study's run and, forked where it ends, the case's own:
    // at the case's ground, or at full stroke without an activation height (the same steps up
    // to there: SimbodyForks). A run that never gets there is the case's own too.
    Scenario unlimited = scenario;
    unlimited.simulation.activationHeight = kBeyondAnyGround;
    SimbodySettings settings;
    settings.outputInterval = 0;
    RunResult own;
    SimbodyForks forks;
    (scenario.simulation.activationHeight ? forks.atGround : forks.atFullStroke) = &own;
    forks.groundHeight = scenario.simulation.activationHeight;
    RunResult past = runSimbody(unlimited, settings, forks);
    const std::optional<double>& height = scenario.simulation.activationHeight;
    if (own.history.empty() && height && reaches(past, *height)) own = caseRun(engine, scenario);  // on BDF
    std::optional<RunResult> ownRun;
    if (!own.history.empty()) ownRun = std::move(own);
    return CaseRuns{CaseDescent{std::move(past), std::nullopt}, std::move(ownRun)};
  }
  if (!scenario.simulation.activationHeight) return CaseRuns{caseDescent(engine, scenario), {}};
  // One pass serves both: the run past the ground (the study's) and the run to it.
  requireThreeMassScenario(scenario);
  const auto both = [&scenario](auto runs) {
    return CaseRuns{withLockedTail(std::move(runs.pastGround), scenario), std::move(runs.toGround)};
  };
  return scenario.simulation.scheme == Scheme::Adaptive ? both(runAdaptiveToGroundAndPast(scenario))
                                                        : both(runStationsToGroundAndPast(scenario));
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

std::optional<ActivationStudy> activationStudyOf(const std::string& engine, const Scenario& scenario,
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
