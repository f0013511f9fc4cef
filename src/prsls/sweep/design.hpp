#pragma once
/// @file
/// The report's field use: given this retractor and this cargo, which value of a key (by default
/// the tank pressure) soft-lands it, and from what height — found by a search that cannot miss
/// a band of values that land.
///
/// "Lands" at a value: its activation study has a robust height (the height whose worst impact
/// over ±E of altimeter error is least, its band at least the cliff margin below the cliff) and
/// that worst impact is at most the target; a hover, a stall or a payload thrown upward never
/// lands. The whole range is scanned at a spacing of the resolution (default the range / 1000),
/// so every interval of values wider than the resolution that lands holds a scanned value; the
/// edges of each band are refined by bisection, and between two values that do not land the
/// search looks into every dip of the worst impact (golden section) for a band narrower than
/// the spacing. Of the values that land it chooses by the criterion:
///   margin   the largest speed margin (target − worst impact), refined within a spacing of the
///            best scanned value; ties to the middle of the widest band;
///   smallest the lower edge of the first band;  largest  the upper edge of the last band
/// (the default for a payload weight: the heaviest cargo this retractor soft-lands). A key with
/// discrete values (the mechanical advantage, an even integer) is tried value by value. The
/// chosen value is rounded to what a person would set (a tenth of the resolution's decade) and
/// its study made again there.

#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "prsls/scenario/scenario.hpp"
#include "prsls/touchdown/activation_study.hpp"
#include "prsls/touchdown/trigger.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

enum class DesignCriterion { Margin, Smallest, Largest };
const char* toString(DesignCriterion criterion);

struct DesignRequest {
  std::string key = "retractor.initial_pressure";
  std::optional<std::pair<double, double>> range;  ///< in the base value's unit; default [v/4, 4v]
  double targetSpeed = 0;                          ///< m/s
  std::string engine = "auto";                     ///< auto, analytic or simbody
  /// m; the design holds for an altimeter this far off either way (the robust height's band).
  double altimeterError = 0;
  /// m; the robust band's top stays this far below the cliff.
  double cliffMargin = 0.3048;
  /// Override the scenario's simulation.formulation and simulation.scheme.
  std::optional<Formulation> formulation;
  std::optional<Scheme> scheme;
  /// The scan's spacing in the key's unit (default the range / 1000).
  std::optional<double> resolution;
  /// Default: Largest for payload.weight, Margin otherwise.
  std::optional<DesignCriterion> criterion;
  /// The key may not exceed this (a tank's rated pressure), in its unit.
  std::optional<double> maximum;
  /// With a probe or an altimeter in the scenario: a value lands only where the sensor's best
  /// setting (on a `settingStep` grid within `triggerWindow` of the robust height) soft-lands
  /// at least this share of `triggerDraws` draws of its randomness (studyTrigger).
  std::optional<double> minProbability;
  long triggerDraws = 200;
  double settingStep = 0.5 * 0.3048;    ///< m
  double triggerWindow = 5 * 0.3048;    ///< m
};

/// One value of the key, judged.
struct DesignEvaluation {
  double value = 0;          ///< in the key's unit
  bool lands = false;        ///< soft at its robust height
  double worstImpact = 0;    ///< m/s at the robust height (infinite without one)
  double speedMargin = 0;    ///< m/s, target − worstImpact
  std::string verdict;       ///< in words, for the table: "lands", "lands too hard", "stalls", "thrown upward", ...
  /// With a minimum probability: the sensor's best setting at this value and its share.
  std::optional<TriggerSetting> trigger;
};

struct DesignAnswer {
  std::string key, unit;
  double low = 0, high = 0, resolution = 0;
  bool discrete = false;                 ///< tried value by value
  DesignCriterion criterion = DesignCriterion::Margin;
  std::vector<std::pair<double, double>> bands;  ///< the intervals of values that land, [from, to], edges refined
  std::optional<double> value;           ///< the chosen value, in `unit`, rounded as a person sets it
  std::string why;                       ///< why this value, in words
  std::optional<ActivationStudy> study;  ///< at that value
  /// Without a value that lands: the value whose worst impact came nearest the target (with
  /// a minimum probability: the most probable soft landing reached).
  std::optional<DesignEvaluation> nearest;
  /// With a minimum probability: the sensor's best setting at the chosen value.
  std::optional<TriggerSetting> trigger;
  std::vector<DesignEvaluation> tried;   ///< every evaluation, in the order made
  YAML::Node scenario;                   ///< the designed scenario's document (the value set, fired at its height)
  std::string formulation;               ///< the formulation the cases ran in
};

/// Throws InputError (naming `file` and the key) when the key has no numeric value to start
/// from, or a minimum probability without a sensor in the scenario.
DesignAnswer designFor(const YAML::Node& base, const std::string& file, const std::string& baseDirectory,
                       const DesignRequest& request);

}  // namespace prsls

PRSLS_PUBLIC_END
