#include "prsls/sweep/field_chart.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "prsls/engines/run_engine.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/scenario/units.hpp"
#include "prsls/sweep/case_study.hpp"
#include "prsls/sweep/design.hpp"
#include "prsls/touchdown/impact_curve.hpp"
#include "prsls/touchdown/detail/ground_dependence.hpp"
#include "prsls/touchdown/detail/sensor_setting.hpp"
#include "prsls/touchdown/trigger.hpp"
#include "prsls/util/detail/atomic_file.hpp"
#include "prsls/util/number_format.hpp"

namespace prsls {
namespace {

using units::Dimension;

/// The base document with `key` set to `value` in `unit`.
YAML::Node withValue(const YAML::Node& base, const std::string& key, double value, const char* unit) {
  YAML::Node document = YAML::Clone(base);
  setDottedKey(document, key, formatRoundTrip(value, key.c_str()) + " " + unit);
  return document;
}

/// A pair (pressure, setting) checked: the nominal run's impact (a run of its own, as `prsls
/// run` gives it) and the worst over setting ± E every inch (off one run past the ground).
struct Check {
  bool holds = false;
  double nominal = 0, worst = 0;
};

Check check(const Scenario& scenario, Engine engine, double setting, const ChartRequest& request) {
  Check c;
  Scenario fired = scenario;
  fired.trigger.sensor = TriggerSensor::Ideal;  // the valve opens at the setting, whatever the scenario's sensor
  fired.simulation.activationHeight = setting;
  const RunResult own = runEngine(engine, fired);
  if (!own.impact) return c;
  c.nominal = own.impact->speed;
  const RunResult past = runEngine(engine, pastAnyGround(scenario));
  const ImpactCurve curve(past);
  const double inch = report_units::fromInches(1);
  const long steps = static_cast<long>(std::ceil(2 * request.altimeterError / inch));
  c.worst = c.nominal;
  for (long k = 0; k <= steps; ++k) {
    const double height = std::max(inch, setting - request.altimeterError + static_cast<double>(k) * inch);
    const std::optional<ImpactPoint> at = curve.at(std::min(height, setting + request.altimeterError));
    c.worst = std::max(c.worst, at ? at->speed : std::numeric_limits<double>::infinity());
  }
  c.holds = c.nominal <= request.targetSpeed && c.worst <= request.targetSpeed;
  return c;
}

/// The sensor's setting, on the setting step's grid within the window either side of the
/// row's activation height, with the most soft landings over the request's draws at the row's
/// pressure (each draw's opening height read off one run past the ground).
TriggerSetting triggerAt(const YAML::Node& document, const std::string& file, const std::string& baseDirectory,
                         Engine engine, const ChartRow& row, const ChartRequest& request) {
  const YAML::Node charged =
      withValue(document, "retractor.initial_pressure", units::fromSI(row.pressure, "psi", Dimension::Pressure), "psi");
  const Scenario scenario = scenarioFromYaml(charged, file, baseDirectory);
  const RunResult past = runEngine(engine, pastAnyGround(scenario));
  const ImpactCurve curve(past);
  return bestSensorSettingNear(curve, scenario, past.terminalVelocity, row.setting, request.triggerWindow,
                               request.settingStep, request.triggerDraws, request.targetSpeed);
}

}  // namespace

std::vector<ChartRow> fieldChart(const YAML::Node& base, const std::string& file, const std::string& baseDirectory,
                                 const ChartRequest& request) {
  if (!(request.weightStep > 0 && request.toWeight >= request.fromWeight && request.pressureStep > 0 && request.settingStep > 0))
    throw InputError("", 0, "--step", "expected a weight step above 0 and --to at or above --from");
  const long weights = static_cast<long>(std::floor((request.toWeight - request.fromWeight) / request.weightStep + 1e-9)) + 1;
  if (weights > 200) throw InputError("", 0, "--step", "expected at most 200 weights on a chart");
  const Scenario nominal = scenarioFromYaml(base, file, baseDirectory);
  requireAirIndependentOfGround(nominal, "a field chart");
  if (request.triggerDraws > 0) {
    if (!firesBySensor(nominal))
      throw InputError(file, 0, "--trigger-draws", "needs a sensor: expected trigger.sensor probe or altimeter in the scenario");
    const double settings = std::floor(2 * request.triggerWindow / request.settingStep) + 1;
    if (settings * static_cast<double>(request.triggerDraws) * static_cast<double>(weights) > kMostTriggerFirings)
      throw InputError("", 0, "--trigger-draws", "expected at most 1e8 firings (weights x settings x draws)");
  }
  const double basePressure = units::fromSI(nominal.retractor.initialGaugePressure, "psi", Dimension::Pressure);
  std::vector<ChartRow> rows;
  for (long i = 0; i < weights; ++i) {
    ChartRow row;
    row.weight = request.fromWeight + static_cast<double>(i) * request.weightStep;
    const YAML::Node document =
        withValue(base, "payload.weight", units::fromSI(row.weight, "lbf", Dimension::Force), "lbf");
    DesignRequest design;
    design.targetSpeed = request.targetSpeed;
    design.altimeterError = request.altimeterError;
    design.cliffMargin = request.cliffMargin;
    design.engine = request.engine;
    design.criterion = DesignCriterion::Margin;
    // Wide: a chart's weights may differ from the base's by a factor of ten.
    const double highest = request.maxPressure ? units::fromSI(*request.maxPressure, "psi", Dimension::Pressure) : 1e4;
    design.range = std::make_pair(std::max(0.02, basePressure / 10), std::min(highest, basePressure * 10));
    design.maximum = request.maxPressure ? std::optional<double>(highest) : std::nullopt;
    DesignAnswer answer;
    try {
      answer = designFor(document, file, baseDirectory, design);
    } catch (const InputError& error) {
      row.note = error.reason();
      rows.push_back(row);
      continue;
    }
    if (!answer.value || !answer.study) {
      row.note = answer.nearest ? "no pressure lands it; nearest " + formatForPeople(answer.nearest->value, 5) + " psi at " +
                                      formatForPeople(report_units::feet(answer.nearest->worstImpact), 4) + " ft/s"
                                : "no pressure lands it";
      rows.push_back(row);
      continue;
    }
    // Round to the field's steps, then verify; the eight neighbours if the rounded pair fails.
    const double pressure = std::round(units::toSI(*answer.value, "psi", Dimension::Pressure) / request.pressureStep) * request.pressureStep;
    const double setting = std::round(answer.study->robust.activationHeight / request.settingStep) * request.settingStep;
    std::optional<Check> best;
    const Engine engine = engineNamed(request.engine, nominal);
    // The rounded pair first; only if it fails, its eight neighbours (the least worst impact).
    for (const auto& [dp, ds] : std::vector<std::pair<int, int>>{{0, 0}, {0, -1}, {0, 1}, {-1, 0}, {1, 0}, {-1, -1}, {-1, 1}, {1, -1}, {1, 1}}) {
      const double p = pressure + dp * request.pressureStep, h = setting + ds * request.settingStep;
      if (p <= 0 || h <= 0 || (request.maxPressure && p > *request.maxPressure)) continue;
      const YAML::Node charged = withValue(document, "retractor.initial_pressure", units::fromSI(p, "psi", Dimension::Pressure), "psi");
      const Check c = check(scenarioFromYaml(charged, file, baseDirectory), engine, h, request);
      if (c.holds && (!best || c.worst < best->worst)) {
        best = c;
        row.pressure = p;
        row.setting = h;
        row.note = dp == 0 && ds == 0 ? "" : "a neighbour of the rounded design";
      }
      if (best && dp == 0 && ds == 0) break;
    }
    if (best) {
      row.lands = true;
      row.nominalImpact = best->nominal;
      row.worstImpact = best->worst;
      row.speedMargin = request.targetSpeed - best->worst;
      if (request.triggerDraws > 0) row.trigger = triggerAt(document, file, baseDirectory, engine, row, request);
    } else {
      row.note = "the design does not hold at the field's steps (" + formatForPeople(*answer.value, 5) + " psi)";
    }
    rows.push_back(row);
  }
  return rows;
}

std::string chartCsv(const std::vector<ChartRow>& rows) {
  const auto any = [&](auto has) { return std::any_of(rows.begin(), rows.end(), has); };
  const bool drawn = any([](const ChartRow& row) { return row.trigger.has_value(); });
  const bool perTemperature = any([](const ChartRow& row) { return row.ambientTemperature.has_value(); });
  const bool filled = any([](const ChartRow& row) { return row.fillPressure.has_value(); });
  std::string csv = std::string(perTemperature ? "ambient_temperature_degF," : "") + "weight_lbf,lands,pressure_psi," +
                    (filled ? "fill_pressure_psi," : "") +
                    "activation_height_ft,nominal_impact_ft_s,worst_impact_ft_s,speed_margin_ft_s,";
  csv += drawn ? "trigger_setting_ft,probability,ci_low,ci_high,note\n" : "note\n";
  for (const ChartRow& row : rows) {
    if (perTemperature)
      csv += (row.ambientTemperature ? formatRoundTrip(std::round((*row.ambientTemperature * 1.8 - 459.67) * 1e9) / 1e9, "temperature") : std::string()) + ",";
    csv += formatRoundTrip(units::fromSI(row.weight, "lbf", Dimension::Force), "weight") + "," + (row.lands ? "true" : "false") + ",";
    if (row.lands)
      csv += formatRoundTrip(units::fromSI(row.pressure, "psi", Dimension::Pressure), "pressure") + "," +
             (filled ? (row.fillPressure ? formatRoundTrip(units::fromSI(*row.fillPressure, "psi", Dimension::Pressure), "fill") : std::string()) + ","
                     : std::string()) +
             formatRoundTrip(report_units::feet(row.setting), "setting") + "," +
             formatRoundTrip(report_units::feet(row.nominalImpact), "impact") + "," +
             formatRoundTrip(report_units::feet(row.worstImpact), "worst") + "," +
             formatRoundTrip(report_units::feet(row.speedMargin), "margin");
    else
      csv += filled ? ",,,,," : ",,,,";
    if (drawn && row.trigger)
      csv += "," + formatRoundTrip(row.trigger->feet(), "trigger setting") + "," +
             formatRoundTrip(row.trigger->probability, "probability") + "," + formatRoundTrip(row.trigger->ciLow, "ci") + "," +
             formatRoundTrip(row.trigger->ciHigh, "ci");
    else if (drawn)
      csv += ",,,,";
    csv += ",\"" + row.note + "\"\n";  // the program's own words, without a quote in them
  }
  return csv;
}

void writeChartCsv(const std::string& directory, const std::vector<ChartRow>& rows) {
  writeFileAtomically(directory + "/chart.csv", chartCsv(rows));
}

}  // namespace prsls
