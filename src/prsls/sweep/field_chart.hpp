#pragma once
/// @file
/// The field chart: the report's "given a PRSLS of some known capacity, one can quickly compute
/// the pressure and activation height required to soft land a payload of some lesser weight".
/// The retractor (tank, stroke, N, piston) and the canopy stay as the scenario has them; for
/// each payload weight the design search (design.hpp) finds the tank pressure with the most
/// margin and its robust height; both are rounded to what a person sets in the field and
/// verified there: the run at the rounded pressure fired at the rounded height lands at or
/// under the target, and so does every height within ±E of it. Where the rounded pair does not
/// hold, its eight neighbours on the rounding grid are tried (the one with the least worst
/// impact that holds is kept); a weight that none lands is a row saying so, not a gap.

#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "prsls/export.hpp"
#include "prsls/touchdown/trigger.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

struct ChartRequest {
  double fromWeight = 0, toWeight = 0, weightStep = 0;  ///< N
  double targetSpeed = 0;      ///< m/s
  double altimeterError = 0;   ///< m, ±E the setting must hold over
  double cliffMargin = 0.3048; ///< m
  double pressureStep = 0;     ///< Pa, the charge as a person sets it
  double settingStep = 0;      ///< m, the activation height as a person sets it
  std::optional<double> maxPressure;  ///< Pa, gauge: the tank's rating
  std::string engine = "auto";
  /// With a probe or an altimeter in the scenario: the draws of its randomness each landing
  /// row's trigger setting is chosen over (0: none, the chart's heights are valve openings).
  long triggerDraws = 0;
  /// m, the trigger settings tried either side of a row's activation height.
  double triggerWindow = 5 * 0.3048;
};

struct ChartRow {
  double weight = 0;          ///< N
  bool lands = false;
  double pressure = 0;        ///< Pa, gauge, rounded to the pressure step
  double setting = 0;         ///< m, the activation height, rounded to the setting step
  double nominalImpact = 0;   ///< m/s, the run at (pressure, setting)
  double worstImpact = 0;     ///< m/s, the worst over setting ± E
  double speedMargin = 0;     ///< m/s, target − worst
  std::string note;           ///< why it does not land, or how the setting was found
  /// With trigger draws: the sensor's setting (threshold or probe length, rounded to the
  /// setting step) with the most soft landings over the draws at the row's pressure, and that
  /// probability with its Wilson interval (studyTrigger's best).
  std::optional<TriggerSetting> trigger;
  /// On a chart per ambient temperature (`--temperatures`): the drop zone's air temperature,
  /// K; and with a fill temperature, the gauge pressure to charge to there (fillPressure).
  std::optional<double> ambientTemperature, fillPressure;
};

/// A charge's gauge pressure at `fillTemperature` (K) that reads `gaugePressure` at
/// `temperature` (K) once the sealed tank has taken that temperature: its absolute pressure
/// follows its absolute temperature, p_fill + p_a = (p + p_a)·T_fill/T, gauge against the
/// ambient `ambientPressure` (Pa).
inline double fillPressure(double gaugePressure, double ambientPressure, double temperature, double fillTemperature) {
  return (gaugePressure + ambientPressure) * fillTemperature / temperature - ambientPressure;
}

/// The chart's rows, one per weight from `fromWeight` to `toWeight` every `weightStep`.
/// Throws InputError for a base or request the design refuses.
std::vector<ChartRow> fieldChart(const YAML::Node& base, const std::string& file, const std::string& baseDirectory,
                                 const ChartRequest& request);

/// chart.csv: (ambient_temperature_degF on a chart per temperature) weight_lbf, lands,
/// pressure_psi, (fill_pressure_psi with a fill temperature) activation_height_ft,
/// nominal_impact_ft_s, worst_impact_ft_s, speed_margin_ft_s (empty where it does not land),
/// with trigger draws trigger_setting_ft, probability, ci_low, ci_high, then note.
std::string chartCsv(const std::vector<ChartRow>& rows);
/// Writes DIR/chart.csv atomically.
void writeChartCsv(const std::string& directory, const std::vector<ChartRow>& rows);

}  // namespace prsls

PRSLS_PUBLIC_END
