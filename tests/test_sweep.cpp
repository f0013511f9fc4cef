#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "prsls/scenario/input_error.hpp"
#include "prsls/sweep/sweep_plan.hpp"
#include "prsls/sweep/sweep_runner.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;
using test::slurp;

fs::path scratch() { return test::scratchFolder("prsls-sweep-"); }

/// Writes a sweep file next to a copy-free reference to the Tustin scenario.
std::string writeSweep(const fs::path& dir, const std::string& body) {
  const fs::path path = dir / "sweep.yaml";
  std::ofstream(path) << "base: " << test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml") << "\n" << body;
  return path.string();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> result;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) result.push_back(line);
  return result;
}

TEST(SweepPlan, GridIsTheProductOfItsAxesLastFastest) {
  const fs::path dir = scratch();
  const SweepPlan plan = loadSweepPlan(writeSweep(dir, "grid:\n  retractor.initial_pressure: [180 psi, 220 psi]\n"
                                                       "  payload.weight: {from: 40 lbf, to: 80 lbf, steps: 5}\n"));
  EXPECT_EQ(plan.caseCount(), 10);
  EXPECT_EQ(plan.columns(), (std::vector<std::string>{"retractor.initial_pressure [psi]", "payload.weight [lbf]"}));
  EXPECT_EQ(plan.valuesOf(0), (std::vector<double>{180, 40}));
  EXPECT_EQ(plan.valuesOf(1), (std::vector<double>{180, 50}));
  EXPECT_EQ(plan.valuesOf(9), (std::vector<double>{220, 80}));
}

// Found by fuzz_sweep: a law whose parameters all carry one unit of another dimension ("40 ft"
// for a pressure) reached the range check unconverted, and its UnitError escaped the loader
// without naming the file or the key.
TEST(SweepPlan, ALawInAUnitOfAnotherDimensionIsRefusedNamingTheKey) {
  const fs::path dir = scratch();
  const std::string path =
      writeSweep(dir, "monte_carlo:\n  samples: 4\n  seed: 1\n  vary:\n    retractor.initial_pressure: {normal: [40 ft, 4 ft]}\n");
  try {
    (void)loadSweepPlan(path);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("retractor.initial_pressure"), std::string::npos) << what;
    EXPECT_NE(what.find("'ft' is not a unit of pressure"), std::string::npos) << what;
  }
}

TEST(SweepPlan, MonteCarloDrawsAreReproducibleAndFollowTheirLaws) {
  const fs::path dir = scratch();
  const SweepPlan plan = loadSweepPlan(writeSweep(
      dir, "monte_carlo:\n  samples: 4000\n  seed: 7\n  vary:\n    parachute.drag_coefficient: {normal: [0.75, 0.0375], min: 0.6, max: 0.9}\n"
           "    simulation.activation_height: {uniform: [13 ft, 15 ft]}\n"));
  double sum = 0, sumSquares = 0;
  for (long i = 0; i < plan.caseCount(); ++i) {
    const auto values = plan.valuesOf(i);
    EXPECT_EQ(values, plan.valuesOf(i));  // a pure function of the case
    EXPECT_GE(values[1], 13.0);
    EXPECT_LE(values[1], 15.0);
    EXPECT_GE(values[0], 0.6);  // truncated at four standard deviations
    EXPECT_LE(values[0], 0.9);
    sum += values[0];
    sumSquares += values[0] * values[0];
  }
  const double n = static_cast<double>(plan.caseCount());
  const double mean = sum / n, sd = std::sqrt(sumSquares / n - mean * mean);
  EXPECT_NEAR(mean, 0.75, 4 * 0.0375 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.0375, 0.003);
  EXPECT_EQ(plan.columns()[1], "simulation.activation_height [ft]");
}

// Found in the plan line of the shipped Monte Carlo: the truncation bounds came out with six
// decimals ("[0.450000, 1.050000]") where the law's own numbers have six significant digits.
TEST(SweepPlan, ALawInWordsWritesItsTruncationAsItsOtherNumbers) {
  RandomAxis axis;
  axis.key = "parachute.drag_coefficient";
  axis.a = 0.75;
  axis.b = 0.0375;
  axis.min = 0.45;
  axis.max = 1.05;
  EXPECT_EQ(describeLaw(axis), "normal, mean 0.75, sd 0.0375, truncated to [0.45, 1.05]");
  axis.min.reset();
  axis.unit = "psi";
  axis.max = 300;
  EXPECT_EQ(describeLaw(axis), "normal, mean 0.75 psi, sd 0.0375 psi, truncated to [-inf, 300] psi");
}

TEST(SweepPlan, AnUnknownScenarioKeyIsAnInputErrorNamingIt) {
  const fs::path dir = scratch();
  try {
    loadSweepPlan(writeSweep(dir, "grid:\n  retractor.bogus: [1 in]\n"));
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("retractor.bogus"), std::string::npos) << error.what();
  }
  EXPECT_THROW(loadSweepPlan(writeSweep(dir, "grids:\n  a: [1]\n")), InputError);
  // Mixed units are converted into the first value's.
  const SweepPlan mixed = loadSweepPlan(writeSweep(dir, "grid:\n  payload.weight: [40 lbf, 50 N]\n"));
  ASSERT_EQ(mixed.grid[0].values.size(), 2u);
  EXPECT_EQ(mixed.grid[0].unit, "lbf");
  EXPECT_NEAR(mixed.grid[0].values[1], 50 / 4.4482216152605, 1e-12);
  EXPECT_THROW(loadSweepPlan(writeSweep(dir, "grid:\n  payload.weight: [40 lbf, 50 s]\n")), InputError);
}

// The probe: a typo in a sweep file's key was reported against the base scenario.
TEST(SweepPlan, ATypoInAVariedKeyNamesTheSweepFileAndItsLine) {
  const fs::path dir = scratch();
  for (const std::string& body : {std::string("grid:\n  retractor.initial_presure: [200 psi]\n"),
                                  std::string("grid:\n  retractor.initial_pressure: [200 psu]\n")}) {
    try {
      loadSweepPlan(writeSweep(dir, body));
      FAIL() << "accepted: " << body;
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), (dir / "sweep.yaml").string()) << error.what();
      EXPECT_EQ(error.line(), 3) << error.what();
      EXPECT_EQ(error.key().rfind("grid.retractor.", 0), 0u) << error.what();
    }
  }
}

TEST(Sweep, RowsAreTheSameBytesForAnyThreadCount) {
  const fs::path dir = scratch();
  const SweepPlan plan = loadSweepPlan(writeSweep(dir, "grid:\n  retractor.initial_pressure: [150 psi, 220 psi, 280 psi]\n"
                                                       "  payload.weight: [50 lbf, 70 lbf]\n"));
  runSweep(plan, {(dir / "one").string(), 1, false, {}});
  runSweep(plan, {(dir / "two").string(), 2, false, {}});
  const std::string one = slurp(dir / "one/sweep.csv");
  EXPECT_EQ(one, slurp(dir / "two/sweep.csv"));
  const auto rows = lines(one);
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0], sweepHeader(plan));
  EXPECT_EQ(rows[3].rfind("2,220,50,", 0), 0u) << rows[3];
}

TEST(Sweep, AFailedCaseIsARowWithItsVerdict) {
  const fs::path dir = scratch();
  const SweepPlan plan = loadSweepPlan(writeSweep(dir, "grid:\n  payload.weight: [62.5 lbf, 0.5 lbf]\n"));
  const SweepOutcome outcome = runSweep(plan, {(dir / "out").string(), 1, false, {}});
  EXPECT_EQ(outcome.failed, 1);
  const auto rows = lines(slurp(dir / "out/sweep.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_NE(rows[1].find(",full_stroke"), std::string::npos);
  EXPECT_NE(rows[2].find(",invalid: "), std::string::npos) << rows[2];
}

TEST(Sweep, ResumeKeepsTheFinishedRowsAndEndsWithTheSameFile) {
  const fs::path dir = scratch();
  const SweepPlan plan = loadSweepPlan(writeSweep(dir, "grid:\n  retractor.initial_pressure: {from: 180 psi, to: 260 psi, steps: 6}\n"));
  runSweep(plan, {(dir / "whole").string(), 1, false, {}});
  const std::string whole = slurp(dir / "whole/sweep.csv");
  // An interrupted run: four rows and half of the fifth on disk.
  fs::create_directories(dir / "cut");
  fs::copy_file(dir / "whole/sweep.plan", dir / "cut/sweep.plan");
  const auto cut = whole.find('\n', whole.find('\n', whole.find('\n', whole.find('\n', whole.find('\n') + 1) + 1) + 1) + 1);
  std::ofstream(dir / "cut/sweep.csv.partial", std::ios::binary) << whole.substr(0, cut + 1) << whole.substr(cut + 1, 20);
  long reported = 0;
  const SweepOutcome outcome = runSweep(plan, {(dir / "cut").string(), 1, true, [&](long done, long) { reported = done; }});
  EXPECT_EQ(outcome.resumedFrom, 4);
  EXPECT_EQ(reported, 6);
  EXPECT_EQ(slurp(dir / "cut/sweep.csv"), whole);
  EXPECT_FALSE(fs::exists(dir / "cut/sweep.csv.partial"));
}

TEST(Sweep, MonteCarloOfTheShippedSweepLandsEveryCase) {
  const fs::path dir = scratch();
  SweepPlan plan = loadSweepPlan(test::sourcePath("assets/sweeps/tustin-monte-carlo.yaml"));
  plan.samples = 20;  // the shipped 1000 take seconds; the rows do not depend on the count
  runSweep(plan, {dir.string(), 2, false, {}});
  const auto rows = lines(slurp(dir / "sweep.csv"));
  ASSERT_EQ(rows.size(), 21u);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_NE(rows[i].find(",touchdown"), std::string::npos) << rows[i];
}

TEST(Sweep, TheShippedFrictionGridRetractsFullyInEveryCase) {
  const fs::path dir = scratch();
  runSweep(loadSweepPlan(test::sourcePath("assets/sweeps/tustin-friction.yaml")), {dir.string(), 2, false, {}});
  const auto rows = lines(slurp(dir / "sweep.csv"));
  ASSERT_EQ(rows.size(), 13u);  // 4 sheave efficiencies x 3 seal frictions
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_NE(rows[i].find(",full_stroke"), std::string::npos) << rows[i];
}

}  // namespace
}  // namespace prsls

#include "prsls/sweep/case_study.hpp"
#include "prsls/sweep/design.hpp"

namespace prsls {
namespace {

/// Tustin at `psi`: whether its study's robust height (±`error`, its band 1 ft below the cliff)
/// lands at or under 10 ft/s.
bool landsAt(double psi, double error = 0) {
  Scenario s = test::tustin();
  s.retractor.initialGaugePressure = psi * 6894.757293168361;
  const auto study = activationStudyOf(Engine::Analytic, s, {error, 10 * 0.3048, 0.3048, {}});
  return study && study->robustFound && study->robust.speed <= 10 * 0.3048;
}

TEST(Design, TheSmallestCriterionFindsTheLowerEdgeOfTheFirstBand) {
  const std::string file = test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml");
  DesignRequest request;
  request.targetSpeed = 10 * 0.3048;
  request.criterion = DesignCriterion::Smallest;
  const DesignAnswer answer = designFor(YAML::LoadFile(file), file, test::sourcePath("assets/scenarios"), request);
  ASSERT_TRUE(answer.value.has_value());
  EXPECT_EQ(answer.unit, "psi");
  EXPECT_TRUE(landsAt(*answer.value));
  ASSERT_FALSE(answer.bands.empty());
  EXPECT_FALSE(landsAt(answer.bands.front().first - answer.resolution / 100));
  EXPECT_NEAR(*answer.value, answer.bands.front().first, 0.1);  // rounded up to a tenth of a psi
  EXPECT_LT(*answer.value, 220.0);  // Tustin itself lands at 6.9 ft/s
  ASSERT_TRUE(answer.study.has_value());
  EXPECT_LE(answer.study->robust.speed, request.targetSpeed);
}

TEST(Design, TheMarginCriterionLandsWithMarginAndKeepsItsBandBelowTheCliff) {
  const std::string file = test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml");
  DesignRequest request;
  request.targetSpeed = 10 * 0.3048;
  request.altimeterError = 0.3048;
  const DesignAnswer answer = designFor(YAML::LoadFile(file), file, test::sourcePath("assets/scenarios"), request);
  ASSERT_TRUE(answer.value && answer.study);
  EXPECT_EQ(answer.criterion, DesignCriterion::Margin);
  EXPECT_GT(answer.study->speedMargin, 0.3048);  // more than a foot per second below the goal
  ASSERT_TRUE(answer.study->cliffMargin.has_value());
  EXPECT_GE(*answer.study->cliffMargin, request.cliffMargin - 1e-9);
  // No value that lands scanned a margin better than the answer's (to a resolution's change).
  for (const DesignEvaluation& e : answer.tried) {
    if (e.lands) {
      EXPECT_LE(e.speedMargin, answer.study->speedMargin + 0.01 * 0.3048) << e.value;
    }
  }
}

TEST(Design, SaysSoWhenNoValueInTheRangeWorksAndGivesTheNearest) {
  const std::string file = test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml");
  DesignRequest request;
  request.targetSpeed = 1 * 0.3048;
  request.range = std::make_pair(100.0, 160.0);  // too weak: higher ones can stop the payload dead
  const DesignAnswer answer = designFor(YAML::LoadFile(file), file, test::sourcePath("assets/scenarios"), request);
  EXPECT_FALSE(answer.value.has_value());
  EXPECT_TRUE(answer.bands.empty());
  EXPECT_GE(answer.tried.size(), 1001u);  // the whole scan
  ASSERT_TRUE(answer.nearest.has_value());
}

TEST(Design, CommandWritesDesignJson) {
  const fs::path dir = scratch();
  const test::Outcome o = test::runPrsls({"design", test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"),
                                          "--target-speed", "10 ft/s", "--out", (dir / "d").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const auto j = nlohmann::json::parse(slurp(dir / "d/design.json"));
  for (const char* key : {"key", "value", "unit", "min_impact_speed_in_s", "optimal_activation_height_in",
                          "robust_activation_height_in"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["found"], true);
}

}  // namespace
}  // namespace prsls

#include "prsls/sweep/distributed.hpp"

namespace prsls {
namespace {

TEST(DistributedSweep, TwoMpiRanksWriteTheSameFileAsOneProcess) {
  if (!builtWithMpi()) GTEST_SKIP() << "built without MPI";
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) {
    if (std::getenv("CI")) FAIL() << "mpirun is not installed (.ci/setup installs openmpi-bin)";
    GTEST_SKIP() << "no mpirun";
  }
  const fs::path dir = scratch();
  const std::string file = test::sourcePath("assets/sweeps/tustin-pressure-weight-grid.yaml");
  runSweep(loadSweepPlan(file), {(dir / "one").string(), 1, false, {}});
  const std::string command = std::string("mpirun --allow-run-as-root --oversubscribe -np 2 ") + PRSLS_BINARY +
                              " sweep " + file + " --out " + (dir / "two").string() + " > " +
                              (dir / "mpirun.log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << slurp(dir / "mpirun.log");
  EXPECT_EQ(slurp(dir / "two/sweep.csv"), slurp(dir / "one/sweep.csv"));
  EXPECT_NE(slurp(dir / "mpirun.log").find("MPI ranks"), std::string::npos);
}

std::vector<std::vector<std::string>> csvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  for (const std::string& line : lines(text)) {
    rows.emplace_back();
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) rows.back().push_back(cell);
  }
  return rows;
}

/// The sweep `sweepFile` run now against its rows of an earlier version (`beforeCsv`): every
/// column the same bytes, but the impact speeds the study finds (within `speedTolerance`
/// relative, and as much in in/s near zero; the least speed, at the optimum, within
/// `optimumTolerance`) and the optimal height (golden section's 1e-4 in).
void expectRowsAsBefore(const std::string& sweepFile, const std::string& beforeCsv, double speedTolerance,
                        double optimumTolerance) {
  const fs::path dir = scratch();
  runSweep(loadSweepPlan(test::sourcePath(sweepFile)), {(dir / "now").string(), 2, false, {}});
  const auto before = csvRows(slurp(test::sourcePath(beforeCsv)));
  const auto now = csvRows(slurp(dir / "now/sweep.csv"));
  ASSERT_EQ(before.size(), now.size());
  // Columns added since (the ledger's residual share, ...) are checked elsewhere; every column of
  // then is still there, with its values.
  const auto& header = before[0];
  std::vector<std::size_t> nowColumn;
  for (const std::string& name : header) {
    const auto found = std::find(now[0].begin(), now[0].end(), name);
    ASSERT_NE(found, now[0].end()) << "column " << name << " is gone";
    nowColumn.push_back(static_cast<std::size_t>(found - now[0].begin()));
  }
  const auto columnOf = [&](const std::string& name) {
    return nowColumn[static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin())];
  };
  for (std::size_t r = 1; r < before.size(); ++r) {
    ASSERT_EQ(now[0].size(), now[r].size()) << r;
    // A piston the gas could not lift at all: the analytic engine now holds it on its bottom
    // stop as the multibody engine does, so the line carries the whole weight (it gave less
    // before, from a piston accelerating into its cylinder). Checked against that instead.
    const auto beforeColumn = static_cast<std::size_t>(std::find(header.begin(), header.end(), "max_piston_disp_in") - header.begin());
    if (before[r].back() == "stalled" && before[r][beforeColumn] == "0") {
      const double weight = std::stod(now[r][columnOf("payload.weight [lbf]")]);
      for (const char* tension : {"initial_line_tension_lbf", "peak_line_tension_lbf", "final_line_tension_lbf"})
        EXPECT_NEAR(std::stod(now[r][columnOf(tension)]), weight, 1e-12 * weight) << "case " << r - 1 << ", " << tension;
      EXPECT_EQ(now[r].back(), "stalled") << "case " << r - 1;
      continue;
    }
    // The robust height now keeps its ±1 ft band a foot below the cliff (issue 23: a band that
    // touched the cliff was called robust); its columns are checked against that rule instead.
    const std::string& robustCell = now[r][columnOf("robust_activation_height_in")];
    if (!robustCell.empty()) {
      EXPECT_LE(std::stod(robustCell) + 12, std::stod(now[r][columnOf("drop_at_full_stroke_in")]) - 12 + 1e-6)
          << "case " << r - 1;
    }
    for (std::size_t c = 0; c < header.size(); ++c) {
      const std::string& name = header[c];
      if (name == "robust_activation_height_in" || name == "robust_worst_impact_speed_in_s") continue;
      const bool optimum = name == "min_impact_speed_in_s", speed = optimum || name == "robust_worst_impact_speed_in_s";
      const bool height = name == "optimal_activation_height_in";
      const std::string& cell = now[r][nowColumn[c]];
      // The report's formulation was called "seed" then (issue 24).
      if (name == "formulation" && before[r][c] == "seed") {
        EXPECT_EQ(cell, "report") << "case " << r - 1;
        continue;
      }
      if (!(speed || height) || before[r][c].empty()) {
        EXPECT_EQ(before[r][c], cell) << "case " << r - 1 << ", " << name;
        continue;
      }
      const double was = std::stod(before[r][c]), is = std::stod(cell);
      const double tolerance = speed ? (optimum ? optimumTolerance : speedTolerance) * (std::abs(was) + 1) : 1e-4;
      EXPECT_NEAR(is, was, tolerance) << "case " << r - 1 << ", " << name;
    }
  }
}

// The faster activation study (closed-form locked descent, Newton on the dense output, one run
// per case) against the shipped grid's sweep.csv of version 0.2.0: the runs' own columns are
// the same bytes; impact speeds move in the last digits (bisection then, Newton now); heights
// found by golden section move within its tolerance of 1e-4 in.
TEST(Sweep, TheShippedGridMatchesItsRowsOfVersion020) {
  expectRowsAsBefore("assets/sweeps/tustin-pressure-weight-grid.yaml", "tests/data/tustin-pressure-weight-grid-0.2.0.csv",
                     1e-9, 1e-9);
}

// The same grid on the adaptive scheme against its rows at commit 33f3d0d, before the impact
// curve's root finder took its guess from the inverse of each segment and its polynomials in
// Estrin's form: the speeds at the robust heights are the same to 1e-12 (they moved by 1e-15
// relative; the property test ImpactCurve.EveryImpactIsWhereThePayloadsPathFirstReachesTheHeight
// bounds every speed against the path itself to 1e-14), the least speed 1e-9 (golden section
// may take another path to its optimum when speeds move in the last place, and at a kink the
// speed follows the height's 1e-4 in tolerance), everything else the same bytes (the robust
// heights and the window's edges included).
TEST(Sweep, TheAdaptiveGridMatchesItsRowsBeforeTheFasterRootFinder) {
  expectRowsAsBefore("tests/data/tustin-adaptive-pressure-weight-grid.yaml",
                     "tests/data/tustin-adaptive-pressure-weight-grid-33f3d0d.csv", 1e-12, 1e-9);
}

}  // namespace
}  // namespace prsls

#include <set>

#include "prsls/scenario/quantities.hpp"
#include "prsls/scenario/scenario_loader.hpp"

namespace prsls {
namespace {

/// Everything of a scenario the engines read, exactly (hexadecimal floats).
std::string everythingOf(Scenario s) {
  std::ostringstream out;
  out << std::hexfloat;
  for (const QuantityDeclaration& d : quantityDeclarations()) {
    const double* field = d.field(s);
    out << d.key << '=' << (field ? *field : -1.0) << ';';
  }
  out << s.name << '|' << s.sourceFile << '|' << s.modelFile << '|' << s.retractor.mechanicalAdvantage << '|'
      << toString(s.simulation.formulation) << toString(s.simulation.scheme) << toString(s.gas.process)
      << toString(s.retractor.valveModel) << static_cast<int>(s.parachute.apparentMass) << '|'
      << s.simulation.activationHeight.has_value() << s.suspensionLines.has_value() << s.risers.has_value();
  return out.str();
}

/// The scenario of every case, or the loader's refusal: scenarioOf (the values set into the
/// base read once, where it can) against the loader on the case's YAML. Keys are reported at
/// the base's lines, a varied key at none; a refused case is blamed on a varied key, at its line
/// in the sweep file, with the loader's reason.
void expectCasesAsTheLoaderReadsThem(const SweepPlan& plan, const std::string& what, int& cases, int& refused) {
  std::set<std::string> varied;
  for (const auto& axis : plan.grid) varied.insert(axis.key);
  for (const auto& axis : plan.random) varied.insert(axis.key);
  const auto expectedLine = [&](const std::string& key) { return varied.count(key) ? 0 : plan.baseScenario->lineOf(key); };
  for (long i = 0; i < plan.caseCount(); ++i) {
    std::string fast, loader, fastReason;
    try {
      const Scenario scenario = plan.scenarioOf(i);
      fast = everythingOf(scenario);
      for (const QuantityDeclaration& d : quantityDeclarations())
        ASSERT_EQ(scenario.lineOf(d.key), expectedLine(d.key)) << what << ", case " << i << ", " << d.key;
    } catch (const InputError& error) {
      fast = "refused";
      fastReason = error.reason();
      ASSERT_EQ(error.file(), plan.file) << what << ", case " << i << ": " << error.what();
      bool atAVariedKeysLine = false;
      for (const auto& [key, at] : plan.variedAt)
        if (error.line() == at.first && error.key() == at.second) atAVariedKeysLine = true;
      ASSERT_TRUE(atAVariedKeysLine) << what << ", case " << i << ": " << error.what();
    }
    try {
      loader = everythingOf(scenarioFromYaml(plan.documentOf(i), plan.baseFile, plan.baseDirectory));
    } catch (const InputError& error) {
      loader = "refused";
      ++refused;
      ASSERT_NE(fastReason.find(error.reason()), std::string::npos) << what << ", case " << i << ": " << fastReason;
    }
    ++cases;
    ASSERT_EQ(fast, loader) << what << ", case " << i;
  }
}

/// A value of `key` in its declared unit, written as a sweep file would.
std::string valueText(double value, const QuantityDeclaration& d) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return d.unit.empty() ? out.str() : out.str() + " " + d.unit;
}

// Every declared key on every bundled scenario, each over values inside its range, at and
// beyond its bounds and across the checks between keys: a case's scenario set straight into
// the base read once is the loader's, field for field, or the loader's own refusal.
TEST(SweepPlan, ACaseSetIntoTheBaseReadOnceIsTheScenarioTheLoaderReads) {
  const fs::path dir = scratch();
  int plans = 0, cases = 0, refused = 0, fast = 0, refusedAtLoad = 0;
  for (const char* base : {"tustin-1994-04-20", "tustin-1994-04-20-friction", "tustin-1994-04-20-elastic",
                           "tustin-1994-04-20-isothermal", "tustin-1994-04-20-pod", "heavy-pallet-2000lbf"}) {
    const std::string basePath = test::sourcePath("assets/scenarios/" + std::string(base) + ".yaml");
    const Scenario scenario = loadScenarioFile(basePath);
    for (const QuantityDeclaration& d : quantityDeclarations()) {
      Scenario copy = scenario;
      const double* field = d.field(copy);
      // The base's own value in the declared unit (a mid-range one where it has none).
      const double perUnit = d.dimension ? units::siPerUnit(d.unit, *d.dimension) : 1.0;
      const double own = field ? *field / perUnit : std::min(d.upperInclusive, std::max(1.0, d.lowerExclusive * 2));
      // Values the key takes go into one plan, each value it refuses into a plan of its own,
      // refused when read, at the value's line of the sweep file.
      std::string values = valueText(own, d);
      for (double v : {own * 0.5, own * 2, own * 40, d.upperInclusive, d.upperInclusive * 1.5, d.lowerExclusive, -own}) {
        const bool inRange = (d.lowerExclusive < 0 && d.lowerExclusive > -1e-200 ? v >= 0 : v > d.lowerExclusive) &&
                             v <= d.upperInclusive;
        if (inRange) {
          values += ", " + valueText(v, d);
          continue;
        }
        std::ofstream(dir / "sweep.yaml") << "base: " << basePath << "\ngrid:\n  " << d.key << ":\n    - "
                                          << valueText(own, d) << "\n    - " << valueText(v, d) << "\n";
        try {
          loadSweepPlan((dir / "sweep.yaml").string());
          ADD_FAILURE() << base << ", " << d.key << " = " << v << " was not refused";
        } catch (const InputError& error) {
          EXPECT_GE(error.line(), 3) << error.what();  // the key's line, or a value's
          EXPECT_EQ(error.file(), (dir / "sweep.yaml").string()) << error.what();
          ++refusedAtLoad;
        }
      }
      std::ofstream(dir / "sweep.yaml") << "base: " << basePath << "\ngrid:\n  " << d.key << ": [" << values << "]\n";
      SweepPlan plan;
      try {
        plan = loadSweepPlan((dir / "sweep.yaml").string());
      } catch (const InputError&) {
        continue;  // a key this base does not take
      }
      ++plans;
      if (!plan.directKeys.empty()) ++fast;
      expectCasesAsTheLoaderReadsThem(plan, std::string(base) + ", " + d.key, cases, refused);
    }
  }
  // Across keys: the piston against the payload, the piston step against the stroke.
  for (const std::string grid : {"  retractor.piston_weight: [1 lbf, 62 lbf, 62.5 lbf, 70 lbf]\n"
                                 "  payload.weight: [62.5 lbf, 1.5 lbf, 80 lbf]\n",
                                 "  retractor.stroke: [24 in, 0.5 in, 0.12 in]\n  simulation.piston_step: [0.1 in, 0.3 in]\n",
                                 "  retractor.stroke: [24 in, 0.5 in]\n  simulation.piston_step: [0.1 in, 1 in, 1e-7 in]\n"}) {
    const std::string path = writeSweep(dir, "grid:\n" + grid);
    const SweepPlan plan = loadSweepPlan(path);
    ++plans;
    if (!plan.directKeys.empty()) ++fast;
    expectCasesAsTheLoaderReadsThem(plan, grid, cases, refused);
  }
  EXPECT_GT(plans, 60);
  EXPECT_GT(fast, 40);  // most keys take the fast path
  EXPECT_GT(refusedAtLoad, 200);
  EXPECT_GT(refused, 5);  // across keys
  EXPECT_GT(cases - refused, 100);
}

}  // namespace
}  // namespace prsls
