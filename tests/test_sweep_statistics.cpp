// What a sweep tells its user: the statistics in sweep.json against figures from the
// literature and from the rows themselves, the laws a Monte Carlo draws from, and the plan's
// refusal of a law that can leave a key's range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "prsls/scenario/input_error.hpp"
#include "prsls/sweep/sweep_plan.hpp"
#include "prsls/sweep/sweep_statistics.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

std::string writeSweep(const fs::path& dir, const std::string& body) {
  const fs::path path = dir / "sweep.yaml";
  std::ofstream(path) << "base: " << test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml") << "\n" << body;
  return path.string();
}

TEST(SweepStatistics, PercentilesInterpolateBetweenOrderStatisticsAsNumpyDoes) {
  // numpy.percentile([1, 2, 3, 4], [5, 50, 99]) = [1.15, 2.5, 3.97]
  const std::vector<double> four{1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(percentile(four, 0.05), 1.15);
  EXPECT_DOUBLE_EQ(percentile(four, 0.50), 2.5);
  EXPECT_DOUBLE_EQ(percentile(four, 0.99), 3.97);
  EXPECT_DOUBLE_EQ(percentile(four, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(four, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(percentile({7.5}, 0.95), 7.5);
}

TEST(SweepStatistics, WilsonIntervalMatchesTheTextbookFigures) {
  // Brown, Cai and DasGupta (2001): 0 of 10 gives [0, 0.2775]; 5 of 10 gives [0.2366, 0.7634].
  const auto none = wilsonInterval(0, 10);
  EXPECT_DOUBLE_EQ(none.first, 0.0);
  EXPECT_NEAR(none.second, 0.2775, 5e-5);
  const auto half = wilsonInterval(5, 10);
  EXPECT_NEAR(half.first, 0.2366, 5e-5);
  EXPECT_NEAR(half.second, 0.7634, 5e-5);
  const auto all = wilsonInterval(10, 10);  // symmetric with none
  EXPECT_NEAR(all.first, 1 - none.second, 1e-15);
  EXPECT_DOUBLE_EQ(all.second, 1.0);
}

TEST(SweepStatistics, SpearmanRanksTiesByTheirMeanRank) {
  // scipy.stats.spearmanr([1, 2, 3, 4, 5], [5, 6, 7, 8, 7]) = 0.8207826816681233
  EXPECT_NEAR(*spearman({1, 2, 3, 4, 5}, {5, 6, 7, 8, 7}), 0.8207826816681233, 1e-14);
  EXPECT_DOUBLE_EQ(*spearman({1, 2, 3}, {30, 20, 10}), -1.0);
  EXPECT_FALSE(spearman({1, 2, 3}, {4, 4, 4}).has_value());  // a constant side has no ranks
  EXPECT_FALSE(spearman({1, 2}, {3, 4}).has_value());
}

TEST(SweepStatistics, SweepJsonAgreesWithTheRowsOfSweepCsv) {
  const fs::path dir = test::scratchFolder("prsls-sweep-statistics-");
  const std::string sweep = writeSweep(dir, "monte_carlo:\n  samples: 60\n  seed: 3\n  vary:\n"
                                            "    simulation.activation_height: {uniform: [12 ft, 16 ft]}\n"
                                            "    retractor.initial_pressure: {triangular: [180 psi, 220 psi, 260 psi]}\n");
  const auto o = test::runPrsls({"sweep", sweep, "--target-speed", "7 ft/s", "--out", (dir / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const auto j = nlohmann::json::parse(test::slurp(dir / "out/sweep.json"));
  for (const char* key : {"cases", "valid", "invalid", "target_speed_in_s", "metrics", "exceedance", "impact_phase",
                          "sensitivity"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["cases"], 60);
  EXPECT_EQ(j["target_speed_in_s"], 84.0);  // 7 ft/s, as entered

  // Recount from sweep.csv: impact speeds, their exceedances and landing phases.
  std::ifstream csv(dir / "out/sweep.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  for (std::stringstream cells(line); std::getline(cells, line, ',');) header.push_back(line);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t impact = column("impact_speed_in_s"), phase = column("impact_phase");
  ASSERT_LT(impact, header.size());
  ASSERT_LT(phase, header.size());
  std::vector<double> speeds;
  int above = 0, afterStroke = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    for (std::stringstream in(line); std::getline(in, line, ',');) cells.push_back(line);
    speeds.push_back(std::stod(cells[impact]));
    above += speeds.back() > 84.0 ? 1 : 0;
    afterStroke += cells[phase] == "after_stroke" ? 1 : 0;
  }
  ASSERT_EQ(speeds.size(), 60u);
  std::sort(speeds.begin(), speeds.end());
  const auto& m = j["metrics"]["impact_speed_in_s"];
  EXPECT_EQ(m["count"], 60);
  EXPECT_DOUBLE_EQ(m["min"].get<double>(), speeds.front());
  EXPECT_DOUBLE_EQ(m["max"].get<double>(), speeds.back());
  EXPECT_NEAR(m["p50"].get<double>(), (speeds[29] + speeds[30]) / 2, 1e-9);
  const auto& e = j["exceedance"]["impact_speed_in_s"];
  EXPECT_EQ(e["count"], above);
  EXPECT_DOUBLE_EQ(e["probability"].get<double>(), above / 60.0);
  EXPECT_LE(e["ci95"][0].get<double>(), above / 60.0);
  EXPECT_GE(e["ci95"][1].get<double>(), above / 60.0);
  EXPECT_EQ(j["impact_phase"]["after_stroke"], afterStroke);
  // The activation height is what sets the impact speed here; its rank correlation says so.
  EXPECT_TRUE(j["sensitivity"]["impact_speed_in_s"].contains("simulation.activation_height"));
  for (const char* plot : {"impact-speed-histogram.png", "impact-speed-cdf.svg",
                           "impact-speed-vs-simulation-activation-height.png"})
    EXPECT_TRUE(fs::exists(dir / "out/plots" / plot)) << plot;
  EXPECT_NE(test::slurp(dir / "out/report.html").find("of drops land above 7 ft/s"), std::string::npos);
}

TEST(SweepPlan, LawsDrawWithTheirOwnMedianAndMode) {
  const fs::path dir = test::scratchFolder("prsls-sweep-laws-");
  const SweepPlan plan = loadSweepPlan(writeSweep(
      dir, "monte_carlo:\n  samples: 4000\n  seed: 11\n  vary:\n"
           "    payload.weight: {lognormal: [60 lbf, 0.1]}\n"
           "    retractor.initial_pressure: {triangular: [200 psi, 210 psi, 240 psi]}\n"));
  std::vector<double> weights, pressures;
  for (long i = 0; i < plan.caseCount(); ++i) {
    const auto values = plan.valuesOf(i);
    weights.push_back(values[0]);
    pressures.push_back(values[1]);
    ASSERT_GT(values[0], 0.0);
    ASSERT_GE(values[1], 200.0);
    ASSERT_LE(values[1], 240.0);
  }
  std::sort(weights.begin(), weights.end());
  // The median of a lognormal is its median parameter; its sampling error is about 1.25 σ/√n.
  EXPECT_NEAR(percentile(weights, 0.5), 60.0, 4 * 1.25 * 6.0 / std::sqrt(4000.0));
  // A triangular law's mean is (a + c + b)/3 = 216.67 psi, its sd (a²+b²+c²-ab-ac-bc)/18 under the root.
  double mean = 0;
  for (double p : pressures) mean += p / static_cast<double>(pressures.size());
  const double sd = std::sqrt((200.0 * 200 + 240.0 * 240 + 210.0 * 210 - 200.0 * 240 - 200.0 * 210 - 240.0 * 210) / 18);
  EXPECT_NEAR(mean, 650.0 / 3, 4 * sd / std::sqrt(4000.0));
}

TEST(SweepPlan, ALawThatCanLeaveTheKeysRangeIsRefusedUnlessTruncated) {
  const fs::path dir = test::scratchFolder("prsls-sweep-range-");
  try {
    loadSweepPlan(writeSweep(dir, "monte_carlo:\n  samples: 10\n  vary:\n    payload.weight: {normal: [60 lbf, 15 lbf]}\n"));
    FAIL() << "a normal weight can be negative and was accepted";
  } catch (const InputError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("payload.weight"), std::string::npos) << what;
    EXPECT_NE(what.find("sweep.yaml:5"), std::string::npos) << what;
    EXPECT_NE(what.find("min:"), std::string::npos) << what;
  }
  const SweepPlan truncated = loadSweepPlan(writeSweep(
      dir, "monte_carlo:\n  samples: 2000\n  vary:\n    payload.weight: {normal: [60 lbf, 15 lbf], min: 40 lbf, max: 80 lbf}\n"));
  for (long i = 0; i < truncated.caseCount(); ++i) {
    ASSERT_GE(truncated.valuesOf(i)[0], 40.0);
    ASSERT_LE(truncated.valuesOf(i)[0], 80.0);
  }
  EXPECT_THROW(loadSweepPlan(writeSweep(dir, "monte_carlo:\n  samples: 10\n  vary:\n"
                                             "    payload.weight: {uniform: [60 lbf, 50 lbf]}\n")),
               InputError);
  EXPECT_THROW(loadSweepPlan(writeSweep(dir, "monte_carlo:\n  samples: 10\n  vary:\n"
                                             "    payload.weight: {normal: [60 lbf, 5 lbf], min: 70 lbf, max: 65 lbf}\n")),
               InputError);
}

}  // namespace
}  // namespace prsls
