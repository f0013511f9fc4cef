// The field chart: every row, rerun with `prsls run` at its pressure and setting, lands as the
// chart says; a weight the retractor cannot land is a row that says so.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "prsls/engines/run_engine.hpp"
#include "prsls/environment/standard_atmosphere.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/sweep/field_chart.hpp"
#include "prsls/touchdown/trigger.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

std::vector<std::vector<std::string>> csvRows(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(FieldChart, WithTriggerDrawsEachRowsProbabilityIsItsDrawsRunOneByOne) {
  // The chart reads each draw's impact off one run past the ground; here every draw of the
  // altimeter at the row's setting and pressure is run on its own and counted.
  const std::string file = test::sourcePath("assets/scenarios/tustin-1994-04-20-altimeter.yaml");
  const YAML::Node base = YAML::LoadFile(file);
  ChartRequest request;
  request.fromWeight = request.toWeight = 80 * 4.4482216152605;
  request.weightStep = 10 * 4.4482216152605;
  request.targetSpeed = 8.5 * 0.3048;  // tight: near the worst impact within ±1 ft
  request.altimeterError = 0.3048;
  request.pressureStep = 10 * 6894.757293168361;
  request.settingStep = 0.5 * 0.3048;
  request.triggerDraws = 60;
  const std::vector<ChartRow> rows = fieldChart(base, file, fs::path(file).parent_path().string(), request);
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_TRUE(rows[0].lands) << rows[0].note;
  ASSERT_TRUE(rows[0].trigger.has_value());
  const TriggerSetting& chosen = *rows[0].trigger;
  YAML::Node charged = YAML::Clone(base);
  charged["payload"]["weight"] = "80 lbf";
  std::ostringstream psi;
  psi.precision(17);
  psi << rows[0].pressure / 6894.757293168361 << " psi";
  charged["retractor"]["initial_pressure"] = psi.str();
  Scenario s = scenarioFromYaml(charged, file, fs::path(file).parent_path().string());
  // Found writing this test: the row's check ran the scenario's altimeter at its own threshold,
  // not the valve opening at the row's height. The nominal impact is the valve opening there.
  Scenario opened = s;
  opened.trigger.sensor = TriggerSensor::Ideal;
  opened.simulation.activationHeight = rows[0].setting;
  const RunResult nominal = runEngine(Engine::Analytic, opened);
  ASSERT_TRUE(nominal.impact.has_value());
  EXPECT_NEAR(nominal.impact->speed, rows[0].nominalImpact, 1e-9 * rows[0].nominalImpact);
  s.trigger.threshold = chosen.setting;
  const double vt = runEngine(Engine::Analytic, pastAnyGround(s)).terminalVelocity;
  long soft = 0;
  for (long d = 0; d < request.triggerDraws; ++d) {
    const TriggerFiring firing = fireTrigger(s, vt, static_cast<std::uint64_t>(d));
    ASSERT_TRUE(firing.fired) << d;
    Scenario own = s;
    own.trigger.sensor = TriggerSensor::Ideal;
    own.simulation.activationHeight = firing.openingHeight;
    const RunResult run = runEngine(Engine::Analytic, own);
    ASSERT_TRUE(run.impact.has_value()) << d;
    soft += run.impact->speed <= request.targetSpeed;
  }
  EXPECT_EQ(soft, chosen.soft);
  EXPECT_GT(chosen.soft, 0);
  EXPECT_DOUBLE_EQ(chosen.probability, static_cast<double>(soft) / static_cast<double>(request.triggerDraws));
  EXPECT_LE(chosen.ciLow, chosen.probability);
  EXPECT_GE(chosen.ciHigh, chosen.probability);
}

TEST(FieldChart, TriggerDrawsWithoutASensorAreRefusedNamingTheOption) {
  const fs::path dir = test::scratchFolder("prsls-chart-");
  const auto refused = test::runPrsls({"chart", test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"), "--from", "50 lbf",
                                       "--to", "60 lbf", "--step", "10 lbf", "--trigger-draws", "10", "--out",
                                       (dir / "chart").string()});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("--trigger-draws"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir / "chart"));
}

TEST(FieldChart, EveryRowRerunAtItsPressureAndSettingLandsAsTheChartSays) {
  const fs::path dir = test::scratchFolder("prsls-chart-");
  const std::string scenario = test::sourcePath("assets/scenarios/heavy-pallet-2000lbf.yaml");
  const auto charted = test::runPrsls({"chart", scenario, "--from", "1000 lbf", "--to", "2500 lbf", "--step", "750 lbf",
                                       "--out", (dir / "chart").string()});
  ASSERT_EQ(charted.code, 0) << charted.err;
  const auto rows = csvRows(dir / "chart/chart.csv");
  ASSERT_EQ(rows.size(), 4u);  // header and 1000, 1750, 2500 lbf
  EXPECT_TRUE(fs::exists(dir / "chart/chart.html"));
  const std::string base = test::slurp(scenario);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    ASSERT_EQ(row[1], "true") << row[0] << " lbf: " << row.back();
    std::string edited = base;
    edited.replace(edited.find("weight: 2000 lbf"), 16, "weight: " + row[0] + " lbf");
    edited.replace(edited.find("initial_pressure: 2150 psi"), 26, "initial_pressure: " + row[2] + " psi");
    edited += "  activation_height: " + row[3] + " ft\n";  // the file ends in its simulation section
    const fs::path file = dir / ("row" + std::to_string(i) + ".yaml");
    std::ofstream(file) << edited;
    const auto ran = test::runPrsls({"run", file.string(), "--out", (dir / ("run" + std::to_string(i))).string()});
    ASSERT_EQ(ran.code, 0) << ran.err;
    const std::string summary = test::slurp(dir / ("run" + std::to_string(i)) / "summary.json");
    const std::size_t at = summary.find("\"impact_speed_in_s\": ");
    ASSERT_NE(at, std::string::npos);
    const double impact = std::stod(summary.substr(at + 21)) / 12;  // ft/s
    EXPECT_NEAR(impact, std::stod(row[4]), 1e-9 * impact) << row[0] << " lbf";
    EXPECT_LE(impact, 10.0) << row[0] << " lbf";
    EXPECT_LE(std::stod(row[4]), std::stod(row[5]));  // the nominal impact is within the worst
    EXPECT_NE(summary.find("\"outcome\": \"soft\""), std::string::npos) << row[0] << " lbf";
  }
}

TEST(FieldChart, AWeightTheRetractorCannotLandIsARowThatSaysSo) {
  const fs::path dir = test::scratchFolder("prsls-chart-");
  const auto charted = test::runPrsls({"chart", test::sourcePath("assets/scenarios/heavy-pallet-2000lbf.yaml"), "--from", "2000",
                                       "--to", "8000", "--step", "6000", "--max-pressure", "3000 psi", "--out",
                                       (dir / "chart").string()});
  ASSERT_EQ(charted.code, 0) << charted.err;
  const auto rows = csvRows(dir / "chart/chart.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][1], "true");
  EXPECT_EQ(rows[2][1], "false");  // 8000 lbf under a 64 ft canopy with at most 3000 psi
  EXPECT_NE(charted.out.find("8000 lbf: does not land"), std::string::npos) << charted.out;
}

TEST(FieldChart, OnlyThePayloadWeightIsVaried) {
  const auto refused = test::runPrsls({"chart", test::sourcePath("assets/scenarios/heavy-pallet-2000lbf.yaml"), "--vary",
                                       "retractor.stroke", "--from", "1", "--to", "2", "--step", "1"});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("--vary"), std::string::npos) << refused.err;
}

TEST(FieldChart, AChartPerTemperatureLandsEachRowInThatAirAndFillsAtTheChargesTemperature) {
  const fs::path dir = test::scratchFolder("prsls-chart-t-");
  const std::string scenario = test::sourcePath("assets/scenarios/heavy-pallet-2000lbf-5000ft.yaml");
  const auto charted = test::runPrsls({"chart", scenario, "--from", "1800 lbf", "--to", "1800 lbf", "--step", "100 lbf",
                                       "--temperatures", "0 degF, 100 degF", "--fill-temperature", "59 degF", "--out",
                                       (dir / "chart").string()});
  ASSERT_EQ(charted.code, 0) << charted.err;
  const auto rows = csvRows(dir / "chart/chart.csv");
  ASSERT_EQ(rows.size(), 3u);  // header and 1800 lbf at each temperature
  EXPECT_EQ(rows[0][0], "ambient_temperature_degF");
  EXPECT_EQ(rows[0][4], "fill_pressure_psi");
  const std::string html = test::slurp(dir / "chart/chart.html");
  EXPECT_NE(html.find("At 0 °F (255.4 K) on the drop zone"), std::string::npos);
  EXPECT_NE(html.find("At 100 °F (310.9 K) on the drop zone"), std::string::npos);
  const std::string base = test::slurp(scenario);
  const double standardDay = environment::standardAtmosphere(5000 * 0.3048).temperature;  // ISA + 15 K in the file
  std::vector<double> pressures;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    ASSERT_EQ(row[2], "true") << row[0] << " degF: " << row.back();
    const double kelvin = (std::stod(row[0]) + 459.67) / 1.8;
    std::string edited = base;
    edited.replace(edited.find("weight: 2000 lbf"), 16, "weight: " + row[1] + " lbf");
    edited.replace(edited.find("initial_pressure: 2450 psi"), 26, "initial_pressure: " + row[3] + " psi");
    std::ostringstream offset;
    offset.precision(17);
    offset << "temperature_offset: " << kelvin - standardDay << " K";
    edited.replace(edited.find("temperature_offset: 15 K"), 24, offset.str());
    edited += "  activation_height: " + row[5] + " ft\n";
    const Scenario s = loadScenarioText(edited, "row.yaml");
    EXPECT_NEAR(s.environment.airTemperature, kelvin, 1e-9) << row[0];
    const RunResult run = runEngine(Engine::Analytic, s);
    ASSERT_TRUE(run.impact) << row[0];
    EXPECT_NEAR(run.impact->speed / 0.3048, std::stod(row[6]), 1e-6) << row[0] << " degF";
    EXPECT_LE(run.impact->speed / 0.3048, 10.0) << row[0] << " degF";
    // Filled at 59 °F, sealed, taken to the drop zone: the absolute pressure scales by T/T_fill.
    const double ambientPsi = s.environment.ambientPressure / 6894.757293168361;
    const double fill = std::stod(row[4]), set = std::stod(row[3]);
    EXPECT_NEAR((fill + ambientPsi) * kelvin / ((59 + 459.67) / 1.8) - ambientPsi, set, 1e-9 * set) << row[0];
    pressures.push_back(set);
  }
  // Colder air is denser: the canopy falls slower and the same pallet needs less charge.
  EXPECT_LT(pressures[0], pressures[1]);
}

TEST(FieldChart, TemperaturesNeedTheStandardAtmosphereAndUnits) {
  const auto reportAir = test::runPrsls({"chart", test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"), "--from",
                                         "50 lbf", "--to", "60 lbf", "--step", "10 lbf", "--temperatures", "50 degF"});
  EXPECT_EQ(reportAir.code, 2);
  EXPECT_NE(reportAir.err.find("--temperatures"), std::string::npos) << reportAir.err;
  EXPECT_NE(reportAir.err.find("environment.atmosphere: standard"), std::string::npos) << reportAir.err;
  const auto bare = test::runPrsls({"chart", test::sourcePath("assets/scenarios/heavy-pallet-2000lbf-5000ft.yaml"), "--from",
                                    "1800 lbf", "--to", "1800 lbf", "--step", "100 lbf", "--temperatures", "50"});
  EXPECT_EQ(bare.code, 2);
  EXPECT_NE(bare.err.find("with its unit"), std::string::npos) << bare.err;
  const auto far = test::runPrsls({"chart", test::sourcePath("assets/scenarios/heavy-pallet-2000lbf-5000ft.yaml"), "--from",
                                   "1800 lbf", "--to", "1800 lbf", "--step", "100 lbf", "--temperatures", "250 degF"});
  EXPECT_EQ(far.code, 2);
  EXPECT_NE(far.err.find("within 60 K"), std::string::npos) << far.err;
}

}  // namespace
}  // namespace prsls
