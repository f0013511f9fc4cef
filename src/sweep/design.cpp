#include "prsls/sweep/design.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "prsls/output/number_format.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/sweep/case_study.hpp"

namespace prsls {
namespace {

constexpr int kScanPoints = 17;
constexpr int kBisections = 40;
/// Keys whose values are even integers, tried one by one.
bool isEvenIntegerKey(const std::string& key) { return key == "retractor.mechanical_advantage"; }

/// The scalar at a dotted key of a document, or an undefined node.
YAML::Node valueAt(const YAML::Node& root, const std::string& dotted) {
  std::stringstream path(dotted);
  YAML::Node node = YAML::Clone(root);
  for (std::string part; std::getline(path, part, '.');) {
    if (!node.IsMap() || !node[part]) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node next = node[part];
    node.reset(next);
  }
  return node;
}

}  // namespace

DesignAnswer designFor(const YAML::Node& base, const std::string& file, const std::string& baseDirectory,
                       const DesignRequest& request) {
  DesignAnswer answer;
  answer.key = request.key;
  const YAML::Node start = valueAt(base, request.key);
  if (!start.IsDefined() || !start.IsScalar())
    throw InputError(file, 0, request.key, "the scenario has no value here to design from");
  const auto parts = splitNumberAndUnit(start.Scalar());
  if (!parts || !(parts->first > 0))
    throw InputError(file, 0, request.key, "expected a positive number to design from, got '" + start.Scalar() + "'");
  answer.unit = parts->second;
  answer.discrete = isEvenIntegerKey(request.key);
  std::tie(answer.low, answer.high) = request.range.value_or(std::make_pair(parts->first / 4, parts->first * 4));

  YAML::Node prepared = YAML::Clone(base);
  if (request.formulation) setDottedKey(prepared, "simulation.formulation", toString(*request.formulation));
  const auto documentWith = [&](double value) {
    YAML::Node document = YAML::Clone(prepared);
    const std::string number = formatRoundTrip(value, request.key.c_str());
    setDottedKey(document, request.key, answer.unit.empty() ? number : number + " " + answer.unit);
    return document;
  };
  const auto evaluate = [&](double value) -> std::pair<double, std::optional<ActivationStudy>> {
    std::optional<ActivationStudy> study;
    try {
      study = activationStudyOf(request.engine, scenarioFromYaml(documentWith(value), file, baseDirectory),
                                request.altimeterError > 0 ? std::optional<double>(request.altimeterError) : std::nullopt,
                                request.targetSpeed);
    } catch (const InputError&) {
    }
    double speed = std::numeric_limits<double>::infinity();
    if (study && study->retraction == EndReason::FullStroke)
      speed = request.altimeterError > 0 ? study->robust.speed : study->optimal.speed;
    answer.tried.emplace_back(value, speed);
    return {speed, study};
  };
  const auto found = [&](double value, const std::optional<ActivationStudy>& study) {
    answer.value = value;
    answer.study = study;
    answer.scenario = documentWith(value);
    const ImpactPoint& fire = request.altimeterError > 0 ? study->robust : study->optimal;
    setDottedKey(answer.scenario, "simulation.activation_height",
                 formatRoundTrip(report_units::inches(fire.activationHeight), "height") + " in");
    return answer;
  };

  if (answer.discrete) {
    // Every even value in the range, smallest first.
    for (long n = 2 * static_cast<long>(std::ceil(answer.low / 2)); static_cast<double>(n) <= answer.high && n <= 1000; n += 2) {
      auto [speed, study] = evaluate(static_cast<double>(n));
      if (speed <= request.targetSpeed) return found(static_cast<double>(n), study);
    }
    return answer;
  }
  double previous = answer.low;
  for (int i = 0; i < kScanPoints; ++i) {
    const double value = answer.low + (answer.high - answer.low) * i / (kScanPoints - 1);
    auto [speed, study] = evaluate(value);
    if (speed > request.targetSpeed) {
      previous = value;
      continue;
    }
    if (i == 0) return found(value, study);
    double lo = previous, hi = value;  // fails at lo, works at hi
    for (int k = 0; k < kBisections && hi - lo > 1e-6 * std::abs(hi); ++k) {
      const double mid = (lo + hi) / 2;
      auto [midSpeed, midStudy] = evaluate(mid);
      if (midSpeed <= request.targetSpeed) {
        hi = mid;
        study = midStudy;
      } else {
        lo = mid;
      }
    }
    return found(hi, study);
  }
  return answer;
}

}  // namespace prsls
