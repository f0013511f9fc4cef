#include "prsls/sweep/case_study.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "prsls/analytic/detail/descent.hpp"
#include "prsls/engines/run_engine.hpp"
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
