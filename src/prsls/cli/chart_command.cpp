// prsls chart SCENARIO --vary payload.weight --from W1 --to W2 --step DW: the field chart, a row
// per weight with the charge pressure and the activation height that land it (sweep/field_chart.hpp).

#include <filesystem>
#include <memory>
#include <ostream>
#include <sstream>

#include "prsls/environment/standard_atmosphere.hpp"
#include "prsls/sweep/case_study.hpp"
#include "prsls/touchdown/trigger.hpp"
#include "prsls/cli/command.hpp"
#include "prsls/cli/options.hpp"
#include "prsls/output/output_folder.hpp"
#include "prsls/output/report.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/input_file.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/scenario/units.hpp"
#include "prsls/sweep/field_chart.hpp"
#include "prsls/util/number_format.hpp"

namespace prsls::cli {

namespace {

namespace fs = std::filesystem;
using units::Dimension;

struct ChartOptions {
  std::string scenario, vary = "payload.weight", from, to, step, targetSpeed = "10 ft/s", altimeterError = "1 ft",
                        pressureStep = "10 psi", settingStep = "0.5 ft", maxPressure, engine = "auto", out, temperatures,
                        fillTemperature;
  long triggerDraws = 0;
  bool force = false;
};

std::string feet(double meters) { return formatForPeople(report_units::feet(meters), 4); }
/// A probability in per cent, three significant digits.
std::string percent(double share) { return formatForPeople(100 * share, 3) + " %"; }

/// A temperature with its unit, K: degF (or F), degC (or C), K, degR (or R). Offset units are
/// read here as temperatures, not differences (the scenario's quantities refuse them).
double temperatureOption(const std::string& text, const std::string& option) {
  const auto parts = splitNumberAndUnit(text);
  const std::string expected = "expected a temperature with its unit (degF, degC, K or degR), got '" + text + "'";
  if (!parts || parts->second.empty()) throw InputError("", 0, option, expected);
  const double x = parts->first;
  const std::string& unit = parts->second;
  double kelvin = 0;
  if (unit == "degF" || unit == "F" || unit == "°F") kelvin = (x + 459.67) / 1.8;
  else if (unit == "degC" || unit == "C" || unit == "°C") kelvin = x + 273.15;
  else if (unit == "K") kelvin = x;
  else if (unit == "degR" || unit == "R") kelvin = x / 1.8;
  else throw InputError("", 0, option, expected);
  if (!(kelvin > 150 && kelvin < 400)) throw InputError("", 0, option, "expected a drop zone's air, 150 to 400 K; got " + text);
  return kelvin;
}

/// "100 °F (310.9 K)".
std::string inWords(double kelvin) {
  return formatForPeople(kelvin * 1.8 - 459.67, 4) + " °F (" + formatForPeople(kelvin, 4) + " K)";
}

/// The charts' ambient temperatures (K) from `--temperatures`: one chart at the scenario's own
/// air when none are asked for (nullopt).
std::vector<std::optional<double>> chartTemperatures(const ChartOptions& options, const Scenario& scenario) {
  if (options.temperatures.empty()) return {std::nullopt};
  if (scenario.environment.atmosphere != Atmosphere::Standard)
    throw InputError(options.scenario, scenario.lineOf("environment"), "--temperatures",
                     "needs environment.atmosphere: standard in the scenario (its air's density follows the temperature)");
  std::vector<std::optional<double>> temperatures;
  std::istringstream list(options.temperatures);
  for (std::string item; std::getline(list, item, ',');) {
    const double kelvin = temperatureOption(item, "--temperatures");
    const double offset = kelvin - environment::standardAtmosphere(scenario.environment.dropZoneElevation).temperature;
    if (!(offset > -60 && offset <= 60))
      throw InputError("", 0, "--temperatures",
                       "expected temperatures within 60 K of the standard day's at the drop zone; " + item + " is " +
                           formatForPeople(offset, 3) + " K from it");
    temperatures.emplace_back(kelvin);
  }
  if (temperatures.empty() || temperatures.size() > 12)
    throw InputError("", 0, "--temperatures", "expected 1 to 12 temperatures, separated by commas");
  return temperatures;
}

int drawChart(const ChartOptions& options, const Invocation& io) {
  if (options.vary != "payload.weight")
    throw InputError("", 0, "--vary", "expected payload.weight (a chart keeps the retractor and canopy), got " + options.vary);
  const Scenario scenario = loadScenarioFile(options.scenario);
  warnDeprecations(scenario, io.err);
  const std::string directory =
      options.out.empty() ? (fs::path("results") / (fs::path(options.scenario).stem().string() + "-chart")).string() : options.out;
  OutputFolder folder(directory, options.force, inputsOf(scenario));
  ChartRequest request;
  const auto weight = [&](const std::string& text, const char* option) {
    return quantityOption(text, option, Dimension::Force, "lbf", 0.1, 1e5, io);
  };
  request.fromWeight = weight(options.from, "--from");
  request.toWeight = weight(options.to, "--to");
  request.weightStep = weight(options.step, "--step");
  request.targetSpeed = quantityOption(options.targetSpeed, "--target-speed", Dimension::Velocity, "ft/s", 0, 1e4, io);
  request.altimeterError = quantityOption(options.altimeterError, "--altimeter-error", Dimension::Length, "ft", -1e-300, 1000, io);
  request.pressureStep = quantityOption(options.pressureStep, "--pressure-step", Dimension::Pressure, "psi", 0, 1000, io);
  request.settingStep = quantityOption(options.settingStep, "--setting-step", Dimension::Length, "ft", 0, 100, io);
  if (!options.maxPressure.empty())
    request.maxPressure = quantityOption(options.maxPressure, "--max-pressure", Dimension::Pressure, "psi", 0, 1e4, io);
  request.engine = options.engine;
  request.triggerDraws = options.triggerDraws;
  std::optional<double> fillTemperature;
  if (!options.fillTemperature.empty()) fillTemperature = temperatureOption(options.fillTemperature, "--fill-temperature");
  const YAML::Node base =
      parseYamlDocument(readInputFile(options.scenario, "scenario", kMaxYamlInputBytes), options.scenario, "scenario");
  const fs::path parent = fs::path(options.scenario).parent_path();
  const bool drawn = request.triggerDraws > 0;
  const std::string sensorSetting = scenario.trigger.sensor == TriggerSensor::Probe ? "probe length (ft)" : "altimeter set to (ft)";
  std::vector<ChartRow> rows;
  std::vector<ReportTable> tables;
  long landed = 0;
  for (const std::optional<double>& temperature : chartTemperatures(options, scenario)) {
    // A chart per temperature: the drop zone's air that warm (its offset from the standard day),
    // the charge at it unless the scenario gives its own.
    YAML::Node document = YAML::Clone(base);
    if (temperature) {
      const double standardDay = environment::standardAtmosphere(scenario.environment.dropZoneElevation).temperature;
      setDottedKey(document, "environment.temperature_offset", formatRoundTrip(*temperature - standardDay, "offset") + " K");
    }
    std::vector<ChartRow> chart = fieldChart(document, options.scenario, parent.empty() ? "." : parent.string(), request);
    const double airTemperature = temperature.value_or(scenario.environment.airTemperature);
    ReportTable table;
    table.caption = std::string(temperature ? "At " + inWords(*temperature) + " on the drop zone: w" : "W") +
                    "hat to set, a row per payload weight (verified at the values shown)";
    table.header = {"payload (lbf)", "charge (psi, gauge)", "fire at (ft)", "lands at (ft/s)",
                    "worst within ±" + feet(request.altimeterError) + " ft (ft/s)", "note"};
    if (fillTemperature) table.header.insert(table.header.begin() + 2, "fill at " + inWords(*fillTemperature) + " to (psi)");
    if (drawn) {
      table.header[fillTemperature ? 3 : 2] = "valve opens at (ft)";  // the sensor's setting is what a person sets
      table.header.insert(table.header.end() - 1,
                          {sensorSetting, "soft landings of " + std::to_string(request.triggerDraws) + " draws (95 % CI)"});
    }
    for (ChartRow& row : chart) {
      row.ambientTemperature = temperature;
      if (fillTemperature && row.lands)
        row.fillPressure = fillPressure(row.pressure, scenario.environment.ambientPressure, airTemperature, *fillTemperature);
      const double lbf = units::fromSI(row.weight, "lbf", Dimension::Force);
      const double psi = units::fromSI(row.pressure, "psi", Dimension::Pressure);
      std::vector<std::string> cells;
      if (row.lands) {
        ++landed;
        cells = {formatForPeople(lbf, 5), formatForPeople(psi, 5), feet(row.setting), feet(row.nominalImpact), feet(row.worstImpact)};
        if (row.fillPressure)
          cells.insert(cells.begin() + 2, formatForPeople(units::fromSI(*row.fillPressure, "psi", Dimension::Pressure), 5));
        if (row.trigger)
          cells.insert(cells.end(), {formatForPeople(row.trigger->feet(), 5),
                                     percent(row.trigger->probability) + " (" + percent(row.trigger->ciLow) + " to " +
                                         percent(row.trigger->ciHigh) + ")"});
        cells.push_back(row.note);
      } else {
        cells = {formatForPeople(lbf, 5), "—", "—", "—", "—"};
        if (fillTemperature) cells.push_back("—");
        if (drawn) cells.insert(cells.end(), {"—", "—"});
        cells.push_back("does not land: " + row.note);
      }
      table.rows.push_back(cells);
      rows.push_back(row);
    }
    tables.push_back(std::move(table));
  }
  writeChartCsv(folder.staging(), rows);
  ReportContent report;
  report.title = "PRSLS field chart: " + scenario.name;
  report.command = io.commandText;
  const auto& r = scenario.retractor;
  report.headline.subject =
      "Retractor: " + formatForPeople(units::fromSI(r.tankVolume, "in^3", Dimension::Volume), 4) + " in³ tank, " +
      formatForPeople(units::fromSI(r.stroke, "in", Dimension::Length), 4) + " in stroke, N = " +
      std::to_string(r.mechanicalAdvantage) + ", " + formatForPeople(units::fromSI(r.pistonRadius, "in", Dimension::Length), 4) +
      " in piston; canopy " + formatForPeople(report_units::feet(scenario.parachute.diameter), 4) + " ft, Cd " +
      formatForPeople(scenario.parachute.dragCoefficient, 3);
  report.headline.verdict = std::to_string(landed) + " of " + std::to_string(rows.size()) +
                            (tables.size() > 1 ? " rows (" + std::to_string(tables.size()) + " temperatures)" : " weights") +
                            " land at or under " + feet(request.targetSpeed) + " ft/s within ±" +
                            feet(request.altimeterError) + " ft of the setting";
  if (fillTemperature)
    report.headline.verdict += "; a sealed charge's absolute pressure follows its absolute temperature, so fill to the "
                               "pressure shown at " + inWords(*fillTemperature);
  report.tables = tables;
  report.appendix = {inputsTable(scenario)};
  report.fieldSheet = true;
  writeReport(folder.staging(), report);
  fs::rename(folder.staging() + "/report.html", folder.staging() + "/chart.html");
  folder.commit();
  io.out << "  " << report.headline.verdict << "\n";
  for (const ReportTable& table : tables) {
    if (tables.size() > 1) io.out << "  " << table.caption.substr(0, table.caption.find(':')) << ":\n";
    const std::size_t at = fillTemperature ? 1 : 0;  // the fill column shifts what follows the charge
    for (const auto& row : table.rows)
      io.out << "  " << row[0] << " lbf: "
             << (row[1] == "—" ? row.back()
                               : row[1] + " psi" + (fillTemperature ? " (fill to " + row[2] + " psi at " + inWords(*fillTemperature) + ")" : std::string()) + ", fire at " +
                                     row[2 + at] + " ft, lands at " + row[3 + at] + " ft/s" +
                                     (drawn ? "; " + sensorSetting.substr(0, sensorSetting.size() - 5) + " " + row[5 + at] +
                                                  " ft: " + row[6 + at] + " soft"
                                            : std::string()))
             << "\n";
  }
  io.out << "  wrote " << folder.path() << "/chart.csv, chart.html\n";
  return kSuccess;
}

}  // namespace

Command chartCommand() {
  return {"chart", "The field chart: per payload weight, the charge and activation height that soft-land it",
          [](CLI::App& command) {
            auto o = std::make_shared<ChartOptions>();
            command.add_option("scenario", o->scenario, "Scenario YAML file (the retractor and canopy)")->required();
            command.add_option("--vary", o->vary, "The key a row varies (payload.weight)");
            command.add_option("--from", o->from, "Lightest payload (bare: lbf)")->required();
            command.add_option("--to", o->to, "Heaviest payload (bare: lbf)")->required();
            command.add_option("--step", o->step, "Between rows (bare: lbf)")->required();
            command.add_option("--target-speed", o->targetSpeed, "Soft-landing goal (default 10 ft/s; bare: ft/s)");
            command.add_option("--altimeter-error", o->altimeterError, "± the setting must hold over (default 1 ft; bare: ft)");
            command.add_option("--pressure-step", o->pressureStep, "The charge as set in the field (default 10 psi; bare: psi)");
            command.add_option("--setting-step", o->settingStep, "The height as set in the field (default 0.5 ft; bare: ft)");
            command.add_option("--max-pressure", o->maxPressure, "The tank's rating (bare: psi)");
            command.add_option("--trigger-draws", o->triggerDraws,
                               "With a probe or altimeter in the scenario: per row, the sensor's setting with the most "
                               "soft landings over N draws of its randomness, and that probability")
                ->check(CLI::Range(1L, 1000000L));
            command.add_option("--temperatures", o->temperatures,
                               "A chart per drop-zone air temperature, comma separated with units (\"0 degF, 59 degF, "
                               "100 degF\"); the scenario's standard atmosphere takes each as its offset");
            command.add_option("--fill-temperature", o->fillTemperature,
                               "Where the charge is filled (with its unit): each row adds the gauge pressure to fill to "
                               "there, its absolute pressure following its absolute temperature");
            command.add_option("--engine", o->engine, "auto (default), analytic or simbody")
                ->check(CLI::IsMember({"auto", "analytic", "simbody"}));
            command.add_option("--out", o->out, "Output folder (default results/<scenario>-chart)");
            command.add_flag("--force", o->force, "Replace an earlier result in --out");
            return Action([o](const Invocation& io) { return drawChart(*o, io); });
          }};
}

}  // namespace prsls::cli
