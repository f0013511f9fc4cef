#include "prsls/sweep/design.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "prsls/output/number_format.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/sweep/case_study.hpp"

namespace prsls {
namespace {

constexpr int kScanPoints = 17;
constexpr int kBisections = 40;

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
  std::tie(answer.low, answer.high) = request.range.value_or(std::make_pair(parts->first / 4, parts->first * 4));

  const auto evaluate = [&](double value) -> std::pair<double, std::optional<ActivationStudy>> {
    YAML::Node document = YAML::Clone(base);
    const std::string number = formatRoundTrip(value, request.key.c_str());
    setDottedKey(document, request.key, answer.unit.empty() ? number : number + " " + answer.unit);
    std::optional<ActivationStudy> study;
    try {
      study = activationStudyOf(request.engine, scenarioFromYaml(document, file, baseDirectory));
    } catch (const InputError&) {
    }
    const double speed = study ? study->optimal.speed : std::numeric_limits<double>::infinity();
    answer.tried.emplace_back(value, speed);
    return {speed, study};
  };

  double previous = answer.low;
  for (int i = 0; i < kScanPoints; ++i) {
    const double value = answer.low + (answer.high - answer.low) * i / (kScanPoints - 1);
    auto [speed, study] = evaluate(value);
    if (speed > request.targetSpeed) {
      previous = value;
      continue;
    }
    if (i == 0) {
      answer.value = value;
      answer.study = study;
      return answer;
    }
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
    answer.value = hi;
    answer.study = study;
    return answer;
  }
  return answer;
}

}  // namespace prsls
