#include "prsls/sweep/case_study.hpp"

#include <sstream>
#include <stdexcept>
#include <vector>

#include "prsls/engines/run_engine.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/scenario/output_units.hpp"

namespace prsls {

RunResult caseRun(const std::string& engine, const Scenario& scenario) {
  SimbodySettings settings;
  settings.outputInterval = 0;  // a row per step: what the summary and the curve need
  return runEngine(engine == "simbody" ? Engine::Simbody : Engine::Analytic, scenario, settings);
}

std::optional<ActivationRequest> defaultActivationRequest(const ImpactCurve& curve) {
  if (!curve.dropAtFullStroke()) return std::nullopt;
  using report_units::fromFeet;
  using report_units::fromInches;
  return ActivationRequest{fromFeet(1), *curve.dropAtFullStroke() + fromFeet(5), fromInches(1), fromFeet(1),
                           fromFeet(10)};
}

std::optional<ActivationStudy> activationStudyOf(const std::string& engine, const Scenario& scenario,
                                                 std::optional<double> altimeterError, std::optional<double> targetSpeed) {
  Scenario unlimited = scenario;
  unlimited.simulation.activationHeight = 1e9;  // never meets the ground: one run, every height
  const RunResult descent = caseRun(engine, unlimited);
  const ImpactCurve curve(descent);
  auto request = defaultActivationRequest(curve);
  if (!request) return std::nullopt;
  if (altimeterError) request->altimeterError = *altimeterError;
  if (targetSpeed) request->targetSpeed = *targetSpeed;
  try {
    return studyActivation(curve, *request);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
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
