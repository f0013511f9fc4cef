#pragma once
/// @file
/// The report's field use: given this retractor and this cargo, what is the smallest value of
/// a key (by default the tank pressure) that soft-lands it, and from what height.
///
/// "Soft-lands": the best impact speed (at the optimal activation height) is at most the
/// target, or, with an altimeter error E, the worst impact within ±E of the robust height is.
/// A continuous key is scanned over its range at 17 values to bracket the first one that
/// works, then bisected (a safeguarded root search: the bracket only ever shrinks); a key with
/// discrete values (the mechanical advantage, an even integer) is tried value by value. A value
/// the scenario loader rejects, or one whose retractor never finishes its stroke, does not
/// land (a stall counts as failing).

#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "prsls/scenario/scenario.hpp"
#include "prsls/touchdown/activation_study.hpp"

namespace prsls {

struct DesignRequest {
  std::string key = "retractor.initial_pressure";
  std::optional<std::pair<double, double>> range;  ///< in the base value's unit; default [v/4, 4v]
  double targetSpeed = 0;                          ///< m/s
  std::string engine = "analytic";
  /// m; above zero, the design holds for an altimeter this far off either way (robust height).
  double altimeterError = 0;
  /// Overrides the scenario's simulation.formulation.
  std::optional<Formulation> formulation;
};

struct DesignAnswer {
  std::string key, unit;
  double low = 0, high = 0;
  bool discrete = false;                 ///< tried value by value
  std::optional<double> value;           ///< the smallest value that works, in `unit`
  std::optional<ActivationStudy> study;  ///< at that value
  std::vector<std::pair<double, double>> tried;  ///< (value, impact speed m/s the design judges by; inf if none)
  YAML::Node scenario;                   ///< the designed scenario's document (the value set, fired at its height)
};

/// Throws InputError (naming `file` and the key) when the key has no numeric value to start from.
DesignAnswer designFor(const YAML::Node& base, const std::string& file, const std::string& baseDirectory,
                       const DesignRequest& request);

}  // namespace prsls
