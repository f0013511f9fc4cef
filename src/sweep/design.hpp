#pragma once
/// @file
/// The report's field use: given this retractor and this cargo, what is the smallest value of
/// a key (by default the tank pressure) that soft-lands it, and from what height. The best
/// impact speed (at the optimal activation height) is scanned over the range at 17 values to
/// bracket the first one at or under the target, then bisected (a safeguarded root search:
/// the bracket only ever shrinks). Values the scenario loader rejects count as failing.

#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "prsls/touchdown/activation_study.hpp"

namespace prsls {

struct DesignRequest {
  std::string key = "retractor.initial_pressure";
  std::optional<std::pair<double, double>> range;  ///< in the base value's unit; default [v/4, 4v]
  double targetSpeed = 0;                          ///< m/s
  std::string engine = "analytic";
};

struct DesignAnswer {
  std::string key, unit;
  double low = 0, high = 0;
  std::optional<double> value;           ///< the smallest value that works, in `unit`
  std::optional<ActivationStudy> study;  ///< at that value
  std::vector<std::pair<double, double>> tried;  ///< (value, best impact speed m/s; inf if none)
};

/// Throws InputError (naming `file` and the key) when the key has no numeric value to start from.
DesignAnswer designFor(const YAML::Node& base, const std::string& file, const std::string& baseDirectory,
                       const DesignRequest& request);

}  // namespace prsls
