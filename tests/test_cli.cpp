#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;
using test::Outcome;
using test::slurp;

Outcome prsls(const std::vector<std::string>& args) { return test::runPrsls(args); }

class Cli : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("prsls-cli-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string writeScenario(const std::string& text) {
    fs::create_directories(dir_);
    const fs::path path = dir_ / "scenario.yaml";
    std::ofstream(path) << text;
    return path.string();
  }
  fs::path dir_;
  const std::string tustin_ = test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml");
};

TEST_F(Cli, RunWritesHistoryAndSummaryAndPrintsTheReportNumbers) {
  const Outcome o = prsls({"run", tustin_, "--out", (dir_ / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("21.34 ft/s (256.1 in/s)"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("107.9 lbf"), std::string::npos);
  EXPECT_NE(o.out.find("6.779 ft/s (81.34 in/s)"), std::string::npos);
  EXPECT_NE(o.out.find("54.74 lbf"), std::string::npos);
  EXPECT_NE(o.out.find("1.468 s"), std::string::npos);
  const auto summary = nlohmann::json::parse(slurp(dir_ / "out/summary.json"));
  EXPECT_EQ(summary["end_reason"], "full_stroke");
  EXPECT_EQ(summary["full_stroke"], true);
  EXPECT_EQ(summary["steps"], 240);
  const std::string history = slurp(dir_ / "out/history.csv");
  EXPECT_EQ(history.rfind("step,time_s,dt_s,piston_force_lbf,piston_disp_in,confluence_disp_in,", 0), 0u);
  EXPECT_EQ(std::count(history.begin(), history.end(), '\n'), 242);
  for (const auto& entry : fs::directory_iterator(dir_ / "out")) {  // no temporaries left behind, the manifest only
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == ".prsls-results" || name.front() != '.') << entry.path();
  }
}

TEST_F(Cli, SameInputGivesTheSameBytes) {
  ASSERT_EQ(prsls({"run", tustin_, "--out", (dir_ / "a").string()}).code, 0);
  ASSERT_EQ(prsls({"run", tustin_, "--out", (dir_ / "b").string()}).code, 0);
  EXPECT_EQ(slurp(dir_ / "a/history.csv"), slurp(dir_ / "b/history.csv"));
  EXPECT_EQ(slurp(dir_ / "a/summary.json"), slurp(dir_ / "b/summary.json"));
}

TEST_F(Cli, FormulationAndPistonStepOverrideTheScenario) {
  const Outcome o = prsls({"run", tustin_, "--formulation", "consistent", "--piston-step", "0.2 in", "--out",
                           (dir_ / "c").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const auto summary = nlohmann::json::parse(slurp(dir_ / "c/summary.json"));
  EXPECT_EQ(summary["formulation"], "consistent");
  EXPECT_EQ(summary["steps"], 120);
}

TEST_F(Cli, TheOldWordSeedStillNamesTheReportFormulationWithAWarning) {
  std::string text = slurp(tustin_);
  const auto at = text.find("formulation: report");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 19, "formulation: seed");
  const Outcome o = prsls({"run", writeScenario(text), "--out", (dir_ / "old").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.err.find("scenario.yaml:"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("simulation.formulation: 'seed' is deprecated"), std::string::npos) << o.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "old/summary.json"))["formulation"], "report");
  // The same run as the bundled scenario's, which says report.
  ASSERT_EQ(prsls({"run", tustin_, "--out", (dir_ / "new").string()}).code, 0);
  EXPECT_EQ(slurp(dir_ / "old/history.csv"), slurp(dir_ / "new/history.csv"));
  const Outcome option = prsls({"run", tustin_, "--formulation", "seed", "--out", (dir_ / "option").string()});
  ASSERT_EQ(option.code, 0) << option.err;
  EXPECT_NE(option.err.find("--formulation: 'seed' is deprecated"), std::string::npos) << option.err;
}

TEST_F(Cli, BadScenarioExitsTwoWithOneLineAndWritesNothing) {
  std::string text = slurp(tustin_);
  text.replace(text.find("stroke: 24 in"), 13, "stroke: 24 psi");
  const std::string path = writeScenario(text);
  const Outcome o = prsls({"run", path, "--out", (dir_ / "out").string()});
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_NE(o.err.find(path + ":8: retractor.stroke: "), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  EXPECT_TRUE(o.out.empty());
}

TEST_F(Cli, MissingScenarioFileExitsTwo) {
  const Outcome o = prsls({"run", (dir_ / "nope.yaml").string(), "--out", (dir_ / "out").string()});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("nope.yaml"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(Cli, BadPistonStepNamesTheOption) {
  const Outcome o = prsls({"run", tustin_, "--piston-step", "0.1 psi", "--out", (dir_ / "out").string()});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("--piston-step"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(Cli, UnknownOptionOrCommandExitsTwo) {
  EXPECT_EQ(prsls({"run", tustin_, "--frobnicate"}).code, 2);
  EXPECT_EQ(prsls({"fly", tustin_}).code, 2);
  EXPECT_EQ(prsls({"run", tustin_, "--formulation", "best"}).code, 2);
  EXPECT_EQ(prsls({}).code, 2);
}

TEST_F(Cli, StalledRunIsACompletedRun) {
  std::string text = slurp(tustin_);
  text.replace(text.find("220 psi"), 7, "20 psi");
  const Outcome o = prsls({"run", writeScenario(text), "--out", (dir_ / "out").string()});
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("stalled"), std::string::npos);
  const auto summary = nlohmann::json::parse(slurp(dir_ / "out/summary.json"));
  EXPECT_EQ(summary["end_reason"], "stalled");
  EXPECT_EQ(summary["full_stroke"], false);
}

TEST_F(Cli, SimbodyRunWritesTheSameColumnsAndKeys) {
  ASSERT_EQ(prsls({"run", tustin_, "--out", (dir_ / "a").string()}).code, 0);
  const Outcome o = prsls({"run", tustin_, "--engine", "simbody", "--out", (dir_ / "s").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string analytic = slurp(dir_ / "a/history.csv"), simbody = slurp(dir_ / "s/history.csv");
  EXPECT_EQ(analytic.substr(0, analytic.find('\n')), simbody.substr(0, simbody.find('\n')));
  const auto a = nlohmann::json::parse(slurp(dir_ / "a/summary.json"));
  const auto b = nlohmann::json::parse(slurp(dir_ / "s/summary.json"));
  for (const auto& [key, value] : a.items()) EXPECT_TRUE(b.contains(key)) << key;
  EXPECT_EQ(b["engine"], "simbody");
  EXPECT_EQ(b["formulation"], "consistent");
  EXPECT_EQ(b["end_reason"], "full_stroke");
}

TEST_F(Cli, CompareSeparatesNumericalDifferencesFromTheReportFormulationsDefect) {
  const Outcome o = prsls({"compare", tustin_, "--piston-step", "0.02 in", "--out", (dir_ / "c").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("numerical"), std::string::npos);
  EXPECT_NE(o.out.find("report defect"), std::string::npos);
  for (const char* engine : {"analytic-report", "analytic-consistent", "simbody"}) {
    EXPECT_TRUE(fs::exists(dir_ / "c" / engine / "history.csv")) << engine;
    EXPECT_TRUE(fs::exists(dir_ / "c" / engine / "summary.json")) << engine;
  }
  const auto j = nlohmann::json::parse(slurp(dir_ / "c/comparison.json"));
  const auto& stroke = j["metrics"]["stroke_time_s"];
  EXPECT_LT(std::abs(stroke["numerical_relative_difference"].get<double>()), 1e-4);
  EXPECT_NEAR(j["metrics"]["min_payload_speed_in_s"]["seed_relative_difference"].get<double>(), -0.0223, 0.002);
  EXPECT_EQ(j["verdict"]["largest_seed_metric"], "min_payload_speed_in_s");
  EXPECT_GT(j["history"]["common_piston_stations"].get<int>(), 1000);
  EXPECT_LT(j["history"]["columns"]["payload_vel_in_s"]["numerical_relative"].get<double>(), 1e-4);
  EXPECT_GT(j["history"]["columns"]["payload_vel_in_s"]["seed_relative"].get<double>(), 1e-3);
}

TEST_F(Cli, RunWithActivationHeightFollowsTheDropToTheGround) {
  std::string text = slurp(tustin_);
  const std::string seed = "  formulation: report";
  text.replace(text.find(seed), seed.size(), "  formulation: consistent\n  activation_height: 200 in");
  const Outcome o = prsls({"run", writeScenario(text), "--out", (dir_ / "t").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("after_stroke"), std::string::npos) << o.out;
  const auto j = nlohmann::json::parse(slurp(dir_ / "t/summary.json"));
  EXPECT_EQ(j["end_reason"], "touchdown");
  EXPECT_EQ(j["impact_phase"], "after_stroke");
  EXPECT_NEAR(j["impact_speed_in_s"].get<double>(), 174.7, 0.1);
  EXPECT_NEAR(j["speed_after_lock_in_s"].get<double>(), 168.0, 0.1);
}

TEST_F(Cli, ActivationWritesTheCurveAndTheHeights) {
  const Outcome o = prsls({"activation", tustin_, "--formulation", "consistent", "--from", "100 in", "--to", "220 in",
                           "--step", "2 in", "--out", (dir_ / "a").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("optimum"), std::string::npos);
  EXPECT_NE(o.out.find("robust"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(dir_ / "a/activation.json"));
  EXPECT_NEAR(j["optimal_activation_height_in"].get<double>(), 163.9, 0.2);
  EXPECT_EQ(j["window_in"].size(), 1u);
  const std::string csv = slurp(dir_ / "a/activation.csv");
  EXPECT_EQ(csv.rfind("activation_height_in,impact_speed_in_s,impact_phase", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 62);
  EXPECT_EQ(prsls({"activation", tustin_, "--step", "-1 in", "--out", (dir_ / "b").string()}).code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "b"));
}

TEST_F(Cli, TheAnalyticEnginesRefusalOfAnExtendedScenarioNamesTheLine) {
  const fs::path scenario = test::sourcePath("assets/scenarios/tustin-1994-04-20-elastic.yaml");
  const auto o = prsls({"run", scenario.string(), "--engine", "analytic", "--out", (dir_ / "out").string()});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find(scenario.string() + ":17: retractor.valve_opening_time: "), std::string::npos) << o.err;
}

TEST_F(Cli, SimbodyCountsItsIntegratorStepsNotItsRows) {
  const auto o = prsls({"run", tustin_, "--engine", "simbody", "--out", (dir_ / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const auto summary = nlohmann::json::parse(test::slurp(dir_ / "out/summary.json"));
  const auto rows = std::count(std::istreambuf_iterator<char>(*std::make_unique<std::ifstream>(dir_ / "out/history.csv")),
                               std::istreambuf_iterator<char>(), '\n');
  EXPECT_GT(rows, 1000);  // a row every millisecond
  EXPECT_LT(summary["steps"].get<long>(), 200);  // the integrator's steps
}

TEST_F(Cli, HelpAndVersionExitZero) {
  EXPECT_EQ(prsls({"--help"}).code, 0);
  const Outcome v = prsls({"--version"});
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("prsls"), std::string::npos);
}

}  // namespace
}  // namespace prsls
