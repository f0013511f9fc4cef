// What an adversarial round of probes found (reliability, round three): a scenario that ran
// shell commands through gnuplot, commands that lost each other's results or deleted their own
// inputs, pictures cut short by a full disk, a YAML alias bomb. Each test failed on the code
// before its fix.

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <cmath>
#include <functional>
#include <string>
#include <tuple>

#include "prsls/output/output_folder.hpp"
#include "prsls/output/plots.hpp"
#include "prsls/engines/run_engine.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/quantities.hpp"
#include "prsls/sweep/distributed.hpp"
#include "prsls/sweep/sweep_plan.hpp"
#include "prsls/validation/validation.hpp"
#include "prsls/scenario/input_error.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;
using test::Outcome;
using test::slurp;

Outcome prsls(const std::vector<std::string>& args) { return test::runPrsls(args); }
fs::path scratch() { return test::scratchFolder("prsls-hostile-"); }
std::string tustinPath() { return test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"); }

/// The Tustin scenario with its `name:` line replaced by `nameLine`, written into `dir`.
fs::path tustinNamed(const fs::path& dir, const std::string& nameLine, const std::string& file = "named.yaml") {
  std::string text = slurp(tustinPath());
  text = std::regex_replace(text, std::regex("\nname: [^\n]*\n"), "\n" + nameLine + "\n");
  std::ofstream(dir / file) << text;
  return dir / file;
}

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// Item 1: a name with a line break put "!touch FILE" on a line of its own in the plots' script,
// where gnuplot ran it as a shell command.
TEST(ScriptInjection, ALineBreakInAScenarioStringIsRefusedAtLoadWithItsLine) {
  const fs::path dir = scratch();
  const fs::path scenario = tustinNamed(dir, "name: \"x\\n!touch " + (dir / "PWNED").string() + "\\n\"");
  const Outcome o = prsls({"run", scenario.string(), "--plots", "--out", (dir / "out").string()});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find(scenario.string() + ":3: name: a line break"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir / "PWNED"));
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// Found beside item 1: gnuplot substitutes `backquoted` commands even inside double-quoted
// strings, so a name such as "x `touch FILE`" ran too. Strings are single-quoted now.
TEST(ScriptInjection, ABackquotedCommandInANameIsDrawnAsTextNotRun) {
  const fs::path dir = scratch();
  const std::string name = "x `touch " + (dir / "PWNED").string() + "` system('touch " + (dir / "PWNED2").string() + "') y";
  const fs::path scenario = tustinNamed(dir, "name: \"" + name + "\"");
  const Outcome o = prsls({"run", scenario.string(), "--plots", "--out", (dir / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_FALSE(fs::exists(dir / "PWNED"));
  EXPECT_FALSE(fs::exists(dir / "PWNED2"));
  const std::string svg = slurp(dir / "out/plots/line-tension-vs-time.svg");
  EXPECT_NE(svg.find("`touch"), std::string::npos) << "the name is drawn as written";
}

TEST(ScriptInjection, AnOutputFolderWithALineBreakIsRefused) {
  const fs::path dir = scratch();
  const Outcome o = prsls({"run", tustinPath(), "--plots", "--out", (dir / "a\nb").string()});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("--out: a line break (U+000A)"), std::string::npos) << o.err;
  EXPECT_TRUE(fs::is_empty(dir));
}

// Item 2: opening a folder deleted every staging folder beside it, a live one included, so two
// commands on one --out both printed "wrote" and left only a report.
TEST(OutputFolderLock, ASecondCommandOnAFolderInUseIsRefusedAndTheFirstKeepsItsResults) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  OutputFolder first(out.string(), false);
  write(fs::path(first.staging()) / "summary.json", "{}");
  const Outcome o = prsls({"run", tustinPath(), "--out", out.string()});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("another prsls is writing"), std::string::npos) << o.err;
  ASSERT_TRUE(fs::exists(fs::path(first.staging()) / "summary.json")) << "the live staging folder was removed";
  first.commit();
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

TEST(OutputFolderLock, AStagingFolderADeadCommandLeftIsCleared) {
  const fs::path dir = scratch();
  fs::create_directories(dir / ".out.staging.999999999");
  ASSERT_EQ(prsls({"run", tustinPath(), "--out", (dir / "out").string()}).code, 0);
  EXPECT_FALSE(fs::exists(dir / ".out.staging.999999999"));
  EXPECT_FALSE(fs::exists(dir / ".out.lock")) << "the lock is removed when the command ends";
}

// Item 3: the output folder held the command's inputs and replacing it deleted them.
TEST(OutputFolderInputs, PlottingAFolderIntoItselfIsRefusedAndKeepsItsHistory) {
  const fs::path dir = scratch();
  ASSERT_EQ(prsls({"run", tustinPath(), "--out", (dir / "r1").string()}).code, 0);
  const Outcome o = prsls({"plot", (dir / "r1").string(), "--out", (dir / "r1").string()});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("an input of this command"), std::string::npos) << o.err;
  EXPECT_TRUE(fs::exists(dir / "r1/history.csv"));
  EXPECT_TRUE(fs::exists(dir / "r1/summary.json"));
}

TEST(OutputFolderInputs, RunningADesignedScenarioIntoItsOwnFolderIsRefusedAndKeepsIt) {
  const fs::path dir = scratch();
  const Outcome design = prsls({"design", tustinPath(), "--target-speed", "10 ft/s", "--out", (dir / "dz").string()});
  ASSERT_EQ(design.code, 0) << design.err;
  ASSERT_TRUE(fs::exists(dir / "dz/design.yaml"));
  const Outcome o = prsls({"run", (dir / "dz/design.yaml").string(), "--out", (dir / "dz").string()});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_TRUE(fs::exists(dir / "dz/design.yaml"));
}

TEST(OutputFolderInputs, ForceNeverDeletesTheScenarioOrAUsersFile) {
  const fs::path dir = scratch();
  fs::create_directories(dir / "throw");
  fs::copy_file(tustinPath(), dir / "throw/mine.yaml");
  write(dir / "throw/notes.txt", "my notes\n");
  const Outcome o = prsls({"run", (dir / "throw/mine.yaml").string(), "--out", (dir / "throw").string(), "--force"});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_TRUE(fs::exists(dir / "throw/mine.yaml"));
  EXPECT_EQ(slurp(dir / "throw/notes.txt"), "my notes\n");
}

TEST(OutputFolderInputs, ForceUpdatesPrslssOwnFilesAndKeepsTheUsersBesideThem) {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  ASSERT_EQ(prsls({"run", tustinPath(), "--plots", "--out", out.string()}).code, 0);
  write(out / "notes.txt", "my notes\n");
  write(out / "mine/data.csv", "1,2\n");
  EXPECT_EQ(prsls({"run", tustinPath(), "--out", out.string()}).code, 2) << "refused without --force";
  const Outcome o = prsls({"run", tustinPath(), "--out", out.string(), "--force"});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(slurp(out / "notes.txt"), "my notes\n");
  EXPECT_EQ(slurp(out / "mine/data.csv"), "1,2\n");
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "plots")) << "the previous run's own plots went with it";
  const std::string manifest = slurp(out / OutputFolder::kManifest);
  EXPECT_EQ(manifest.find("notes.txt"), std::string::npos) << "a user's file is never listed as prsls's";
}

TEST(OutputFolderInputs, ForceRefusesToOverwriteAUsersFileOfAResultsName) {
  const fs::path dir = scratch();
  write(dir / "out/summary.json", "mine\n");
  const Outcome o = prsls({"run", tustinPath(), "--out", (dir / "out").string(), "--force"});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("which prsls did not write and a new result would overwrite"), std::string::npos) << o.err;
  EXPECT_EQ(slurp(dir / "out/summary.json"), "mine\n");
}

// Item 20 (its second half): a folder holding only a user's file named like the manifest was
// taken for prsls's own and replaced.
TEST(OutputFolderInputs, AUsersFileNamedLikeTheManifestIsNotAManifest) {
  const fs::path dir = scratch();
  write(dir / "out" / OutputFolder::kManifest, "my own list\n");
  const Outcome o = prsls({"run", tustinPath(), "--out", (dir / "out").string()});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_EQ(slurp(dir / "out" / OutputFolder::kManifest), "my own list\n");
}

/// Runs `draw` in a child process under a file-size limit of `bytes` (it stands in for a full
/// disk: a write past it fails as one with no room does; gnuplot inherits it); the child's exit
/// code, `draw`'s return.
int exitUnderFileLimit(rlim_t bytes, const std::function<int()>& draw) {
  const pid_t child = ::fork();
  if (child < 0) return -1;
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{bytes, bytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::_exit(draw());
  }
  int status = 0;
  if (::waitpid(child, &status, 0) != child || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

/// 0 if renderPlots throws a message holding `named`, 2 if another, 1 if it does not throw.
int renderFailure(const std::vector<PlotSpec>& plots, const fs::path& dir, int jobs, const std::string& named) {
  try {
    std::string problem;
    renderPlots(plots, dir.string(), &problem, jobs);
  } catch (const std::runtime_error& error) {
    return std::string(error.what()).find(named) != std::string::npos ? 0 : 2;
  }
  return 1;
}

// Item 4: a full disk while drawing gave exit 0, "drew 23 plots" and 45 empty pictures.
TEST(FullDisk, APictureCutShortIsAFailureAndNoPlotIsKept) {
  const fs::path dir = scratch();
  const PlotSpec plot{"Cut short", "x (-)", "y (-)", {{"a", {0, 1, 2}, {0, 1, 4}}}};
  // 8 KB: the script fits, a picture does not.
  EXPECT_EQ(exitUnderFileLimit(8192, [&] { return renderFailure({plot}, dir, 1, "gnuplot"); }), 0)
      << "renderPlots must throw, naming gnuplot";
  for (const auto& entry : fs::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << entry.path();
}

// The scripts are written by the threads that run them: one that cannot be written is the
// failure, named, and no script or picture of any thread is left behind.
TEST(FullDisk, AScriptThatCannotBeWrittenOnAnyThreadIsAFailureAndNothingIsLeft) {
  const fs::path dir = scratch();
  std::vector<double> x(200), y(200);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i), y[i] = 0.5 * static_cast<double>(i);
  const PlotSpec first{"First", "x (-)", "y (-)", {{"a", x, y}}}, second{"Second", "x (-)", "y (-)", {{"b", x, y}}};
  // 256 bytes: no script fits.
  EXPECT_EQ(exitUnderFileLimit(256, [&] { return renderFailure({first, second}, dir, 2, "cannot write the plots' script"); }), 0)
      << "renderPlots must throw, naming the script";
  for (const auto& entry : fs::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << entry.path();
}

// Item 5: ten lines, each level ten aliases of the last, took longer than anyone waits.
TEST(YamlAliases, AnAliasBombIsRefusedAtOnceWithItsLine) {
  const fs::path dir = scratch();
  std::string text = slurp(tustinPath());
  text += "bomb0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 10; ++level) {
    text += "bomb" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int i = 0; i < 10; ++i) text += std::string(i ? ", " : "") + "*a" + std::to_string(level - 1);
    text += "]\n";
  }
  write(dir / "bomb.yaml", text);
  const Outcome o = prsls({"run", (dir / "bomb.yaml").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("a YAML alias (*name) is not allowed"), std::string::npos) << o.err;
}

// Item 6: --accuracy nan passed CLI11's range (every comparison with NaN is false) and reached
// a Simbody assertion: rc 134 and a staging folder left behind.
TEST(NumericOptions, NanAndInfinitiesAreRefusedWhenParsed) {
  const fs::path dir = scratch();
  for (const char* value : {"nan", "inf", "-inf", "NaN"}) {
    const Outcome o = prsls({"run", tustinPath(), "--engine", "simbody", "--accuracy", value, "--out", (dir / "out").string()});
    EXPECT_EQ(o.code, 2) << value << ": " << o.err;
    EXPECT_NE(o.err.find("--accuracy: expected a finite number"), std::string::npos) << o.err;
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

std::string sweepFile(const fs::path& dir, const std::string& body) {
  write(dir / "sweep.yaml", "base: " + tustinPath() + "\n" + body);
  return (dir / "sweep.yaml").string();
}

/// The refusal loadSweepPlan gives, or "" if it accepts the file.
std::string planRefusal(const std::string& path) {
  try {
    loadSweepPlan(path);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

// Item 7: four grid axes whose product is 2^64 + 4 ran as "4 cases" (the count wrapped).
TEST(SweepPlanLimits, ACaseCountPastTheLimitIsRefusedWithoutOverflow) {
  const fs::path dir = scratch();
  // 65536^4 = 2^64: each axis alone is fine, their product wraps to 0 in 64 bits.
  std::string grid = "grid:\n";
  for (const char* key : {"retractor.initial_pressure", "payload.weight", "parachute.drag_coefficient", "parachute.diameter"})
    grid += std::string("  ") + key + ": {from: 1, to: 2, steps: 65536}\n";
  const std::string refusal = planRefusal(sweepFile(dir, grid));
  EXPECT_NE(refusal.find("more than 1e8 cases"), std::string::npos) << refusal;
  const Outcome o = prsls({"sweep", (dir / "sweep.yaml").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(o.code, 2) << o.err;
}

// Item 9: the plan was expanded before it was checked (keys by the thousand, a million steps
// each: gigabytes, then bad_alloc). A key that is not the scenario's is refused at its line
// before anything is expanded.
TEST(SweepPlanLimits, AnUnknownGridKeyIsRefusedBeforeAnyAxisIsExpanded) {
  const fs::path dir = scratch();
  std::string grid = "grid:\n  payload.weight: {from: 40 lbf, to: 80 lbf, steps: 1000000}\n";
  for (int i = 0; i < 2000; ++i) grid += "  junk.key" + std::to_string(i) + ": {from: 1, to: 2, steps: 1000000}\n";
  const std::string refusal = planRefusal(sweepFile(dir, grid));
  EXPECT_NE(refusal.find(":4: grid.junk.key0: not a scenario key a sweep can vary"), std::string::npos) << refusal;
}

// Item 17: Monte Carlo keys were read with defaults: seed abc, -1 and 1.5 became 0, a
// misspelt key was ignored, and samples: 1e3 was refused though it is a whole number.
TEST(SweepPlanLimits, MonteCarloKeysAreCheckedAndAWholeNumberMayHaveAnExponent) {
  const fs::path dir = scratch();
  const std::string vary = "  vary:\n    parachute.drag_coefficient: {uniform: [0.7, 0.8]}\n";
  for (const char* seed : {"abc", "-1", "1.5", "99999999999999999999999", "0x10"}) {
    const std::string refusal = planRefusal(sweepFile(dir, "monte_carlo:\n  samples: 10\n  seed: " + std::string(seed) + "\n" + vary));
    EXPECT_NE(refusal.find("monte_carlo.seed: expected a whole number from 0 to 18446744073709551615"), std::string::npos)
        << seed << ": " << refusal;
  }
  EXPECT_NE(planRefusal(sweepFile(dir, "monte_carlo:\n  samples: 10\n  sead: 3\n" + vary)).find("monte_carlo.sead: unknown key"),
            std::string::npos);
  const SweepPlan plan = loadSweepPlan(sweepFile(dir, "monte_carlo:\n  samples: 1e3\n  seed: 18446744073709551615\n" + vary));
  EXPECT_EQ(plan.samples, 1000);
  EXPECT_EQ(plan.seed, 18446744073709551615ull);
  EXPECT_NE(planRefusal(sweepFile(dir, "monte_carlo:\n  samples: 2.5\n" + vary)).find("monte_carlo.samples: expected a whole number"),
            std::string::npos);
}

// Item 18: a grid [0.5 lbf, 62.5 lbf] of payload weights (the first lighter than the piston)
// was refused whole and blamed on line 1 of the base file, while [62.5 lbf, 0.5 lbf] ran with an
// invalid row. One rule now: the case is an invalid row, blamed on the sweep file's line.
TEST(SweepPlanLimits, ACaseRefusedAcrossKeysIsAnInvalidRowAtTheSweepFilesLineInEitherOrder) {
  const fs::path dir = scratch();
  for (const std::string values : {"[0.5 lbf, 62.5 lbf]", "[62.5 lbf, 0.5 lbf]"}) {
    const SweepPlan plan = loadSweepPlan(sweepFile(dir, "grid:\n  payload.weight: " + values + "\n"));
    const long light = values.front() == '[' && values[1] == '0' ? 0 : 1;
    try {
      plan.scenarioOf(light);
      ADD_FAILURE() << values << ": the light case was accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), (dir / "sweep.yaml").string()) << error.what();
      EXPECT_EQ(error.line(), 3) << error.what();
      EXPECT_EQ(error.key(), "grid.payload.weight") << error.what();
      EXPECT_NE(error.reason().find("retractor.piston_weight expected less than payload.weight"), std::string::npos)
          << error.what();
    }
    EXPECT_NO_THROW(plan.scenarioOf(1 - light));
  }
  // A value outside the key's own range is the plan's fault, whatever its place.
  const std::string refusal = planRefusal(sweepFile(dir, "grid:\n  payload.weight:\n    - 62.5 lbf\n    - -3 lbf\n"));
  EXPECT_NE(refusal.find("sweep.yaml:5: grid.payload.weight: expected a value above 0"), std::string::npos) << refusal;
}

// Item 16: normal (0.75, 0.05) truncated to [0.1, 0.2] gave every draw 0.1, silently: 1000
// rejections then the bound. Below an acceptance of 1e-3 the law is drawn by its inverse CDF.
TEST(TruncatedLaws, ALawAlmostWhollyOutsideItsBoundsIsDrawnByItsInverseCdfAndSaysSo) {
  const fs::path dir = scratch();
  const SweepPlan plan = loadSweepPlan(sweepFile(
      dir, "monte_carlo:\n  samples: 20000\n  seed: 3\n  vary:\n"
           "    parachute.drag_coefficient: {normal: [0.75, 0.05], min: 0.1, max: 0.2}\n"));
  ASSERT_EQ(plan.random.size(), 1u);
  EXPECT_TRUE(plan.random[0].inverseCdf);
  EXPECT_NE(describePlan(plan).find("drawn by the inverse of its CDF"), std::string::npos) << describePlan(plan);
  // Eleven standard deviations below the mean, the truncated law is nearly exponential from
  // its upper bound: mean ≈ 0.2 − σ²/(0.75 − 0.2) (Mills' ratio), all draws inside, none equal.
  double sum = 0, least = 1, most = 0;
  for (long i = 0; i < plan.caseCount(); ++i) {
    const double v = plan.valuesOf(i)[0];
    sum += v;
    least = std::min(least, v);
    most = std::max(most, v);
  }
  const double mean = sum / static_cast<double>(plan.caseCount());
  // Mills' ratio to second order: E[Z | Z > z] − z ≈ 1/z − 2/z³ for the upper tail, here the
  // lower tail mirrored, z = 11 standard deviations.
  const double z = (0.75 - 0.2) / 0.05;
  const double meanOffset = 0.05 * (1 / z - 2 / (z * z * z));
  EXPECT_NEAR(mean, 0.2 - meanOffset, 2e-4);
  EXPECT_GE(least, 0.1);
  EXPECT_LE(most, 0.2);
  EXPECT_LT(least, 0.199);
}

TEST(TruncatedLaws, AWideTruncationStillDrawsByRejectionAsBefore) {
  const fs::path dir = scratch();
  const SweepPlan plan = loadSweepPlan(sweepFile(
      dir, "monte_carlo:\n  samples: 10\n  seed: 3\n  vary:\n"
           "    parachute.drag_coefficient: {normal: [0.75, 0.0375], min: 0.45, max: 1.05}\n"));
  EXPECT_FALSE(plan.random[0].inverseCdf);
  EXPECT_EQ(describePlan(plan).find("inverse"), std::string::npos);
}

// Item 14: a piston the gas cannot lift got line tensions of −0.1 lbf and 19.6 lbf from the
// analytic engine, where the multibody engine held it on its bottom stop (62.5 lbf, the weight).
// A seeded sample of such retractors: every scheme agrees with the multibody engine.
TEST(StalledAtStart, EveryEngineHoldsThePistonOnItsBottomStopAndAgrees) {
  std::uint64_t state = 20261218;
  const auto uniform = [&](double lo, double hi) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  int cases = 0;
  for (int draw = 0; draw < 12; ++draw) {
    Scenario s = test::tustin();
    s.simulation.formulation = Formulation::Consistent;
    s.payload.suspendedWeight = 4.4482216152605 * uniform(30, 3000);
    s.retractor.mechanicalAdvantage = 2 * static_cast<int>(uniform(1, 7));
    s.retractor.pistonWeight = s.payload.suspendedWeight * uniform(0.005, 0.05);
    s.retractor.pistonRadius = 0.0254 * uniform(0.5, 3);
    // The gas's force at most 80 % of what holds the piston down: N line tensions of the weight
    // and the piston's own weight (1e-300 psi among them).
    const double area = M_PI * s.retractor.pistonRadius * s.retractor.pistonRadius;
    const double holdingForce = s.retractor.mechanicalAdvantage * s.payload.suspendedWeight + s.retractor.pistonWeight;
    s.retractor.initialGaugePressure = draw == 0 ? 6894.757e-300 : uniform(0, 0.8) * holdingForce / area;
    if (draw % 3 == 1) s.simulation.activationHeight = 0.3048 * uniform(2, 30);
    const RunResult reference = runEngine(Engine::Simbody, s);
    const Summary expected = summarize(reference);
    ASSERT_EQ(expected.endReason, s.simulation.activationHeight ? EndReason::Touchdown : EndReason::Stalled);
    for (Scheme scheme : {Scheme::Listing, Scheme::Refined, Scheme::Adaptive}) {
      s.simulation.scheme = scheme;
      const Summary got = summarize(runEngine(Engine::Analytic, s));
      const std::string what = "draw " + std::to_string(draw) + ", " + toString(scheme);
      EXPECT_EQ(got.endReason, expected.endReason) << what;
      ASSERT_TRUE(got.stall) << what;
      EXPECT_NEAR(got.initialLineTension, s.payload.suspendedWeight, 1e-9 * s.payload.suspendedWeight) << what;
      for (const auto& [name, a, b] : std::vector<std::tuple<const char*, double, double>>{
               {"initial tension", got.initialLineTension, expected.initialLineTension},
               {"peak tension", got.peakLineTension, expected.peakLineTension},
               {"final tension", got.finalLineTension, expected.finalLineTension},
               {"least speed", got.minPayloadSpeed, expected.minPayloadSpeed},
               {"end speed", got.payloadSpeedAtEnd, expected.payloadSpeedAtEnd},
               {"end time", got.endTime, expected.endTime},
               {"stall force", got.stall->pistonForce, expected.stall->pistonForce},
               {"stall tension", got.stall->lineTension, expected.stall->lineTension}})
        EXPECT_NEAR(a, b, 1e-6 * std::max(1.0, std::abs(b))) << what << ": " << name;
      if (expected.impact) {
        ASSERT_TRUE(got.impact) << what;
        EXPECT_NEAR(got.impact->speed, expected.impact->speed, 1e-6 * expected.impact->speed) << what;
        EXPECT_NEAR(got.impact->time, expected.impact->time, 1e-6) << what;
      }
      ++cases;
    }
  }
  EXPECT_EQ(cases, 36);
}

// Item 10: --output-interval 1e-6 s wrote a 742 MB history; 1e-9 s ran out of memory.
TEST(HistoryRows, AnOutputIntervalPastAMillionRowsIsRefusedNamingTheOption) {
  const fs::path dir = scratch();
  const Outcome o = prsls({"run", tustinPath(), "--engine", "simbody", "--output-interval", "1e-9 s", "--out",
                           (dir / "out").string()});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("--output-interval: gives 4e+09 history rows"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// Item 8: `mpirun -np 2 prsls sweep … --resume` of a finished sweep hung 4 tries in 6: rank 0
// returned before MPI_Init and the others waited for it. Every rank now ends, rc 0; and a
// folder rank 0 refuses ends every rank too (rc 2). `timeout` stands between a hang and CI.
TEST(MpiEarlyEnd, AFinishedSweepResumedOrARefusedFolderEndsEveryRank) {
  if (!builtWithMpi()) GTEST_SKIP() << "built without MPI";
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) {
    if (std::getenv("CI")) FAIL() << "mpirun is not installed (.ci/setup installs openmpi-bin)";
    GTEST_SKIP() << "no mpirun";
  }
  const fs::path dir = scratch();
  const std::string sweep = sweepFile(dir, "grid:\n  retractor.initial_pressure: [200 psi, 220 psi]\n");
  ASSERT_EQ(prsls({"sweep", sweep, "--out", (dir / "out").string()}).code, 0);
  write(dir / "foreign/mine.txt", "mine\n");
  const auto mpirun = [&](const std::string& arguments) {
    const std::string command = "timeout 60 mpirun --allow-run-as-root --oversubscribe -np 2 " + std::string(PRSLS_BINARY) +
                                " sweep " + sweep + " " + arguments + " > " + (dir / "mpirun.log").string() + " 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  for (int attempt = 0; attempt < 3; ++attempt) {
    EXPECT_EQ(mpirun("--resume --out " + (dir / "out").string()), 0) << slurp(dir / "mpirun.log");
    EXPECT_NE(slurp(dir / "mpirun.log").find("nothing to do"), std::string::npos) << slurp(dir / "mpirun.log");
  }
  EXPECT_EQ(mpirun("--out " + (dir / "foreign").string()), 2) << slurp(dir / "mpirun.log");  // 124: timeout's, a hang
}

// Item 11: `prsls plot` read its folders without the loaders' limits: a FIFO history hung, a
// summary linked to /dev/zero read a gigabyte, and bad content (a JSON array, a number for the
// scenario's name, a nan cell, a missing column) ended in exit 3 with a library's own text.
TEST(PlotInputs, EveryBadResultFolderIsRefusedInOneLineNamingFileAndLine) {
  const fs::path dir = scratch();
  ASSERT_EQ(prsls({"run", tustinPath(), "--out", (dir / "good").string()}).code, 0);
  const std::string history = slurp(dir / "good/history.csv"), summary = slurp(dir / "good/summary.json");
  const auto folder = [&](const std::string& name, const std::string& summaryText, const std::string& historyText) {
    write(dir / name / "summary.json", summaryText);
    write(dir / name / "history.csv", historyText);
    return (dir / name).string();
  };
  const std::string header = history.substr(0, history.find('\n') + 1);
  std::string nanCell = history;
  nanCell.replace(nanCell.find(",", header.size()) + 1, 1, "nan,");  // the second cell of row 2
  const std::string withoutTension = std::regex_replace(history, std::regex(",line_tension_lbf,"), ",line_tension,");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {folder("array", "[1, 2]", history), "summary.json:1: expected a JSON object"},
      {folder("number-name", std::regex_replace(summary, std::regex("\"scenario\": \"[^\"]*\""), "\"scenario\": 7"), history),
       "summary.json: scenario: expected a text"},
      {folder("line-break", std::regex_replace(summary, std::regex("\"scenario\": \"[^\"]*\""), "\"scenario\": \"a\\nb\""), history),
       "summary.json: scenario: a line break"},
      {folder("not-json", "{\"scenario\": ", history), "summary.json:1: not valid JSON"},
      {folder("nan-cell", summary, nanCell), "history.csv:2: "},
      {folder("missing-column", summary, withoutTension), "history.csv:1: line_tension_lbf: missing column"},
      {folder("no-rows", summary, header), "history.csv:2: expected at least one row"},
  };
  ::mkfifo((dir / "fifo-history").c_str(), 0644);
  fs::create_directories(dir / "fifo");
  write(dir / "fifo/summary.json", summary);
  fs::rename(dir / "fifo-history", dir / "fifo/history.csv");
  fs::create_directories(dir / "zero");
  fs::create_symlink("/dev/zero", dir / "zero/summary.json");
  write(dir / "zero/history.csv", history);
  std::vector<std::pair<std::string, std::string>> all = cases;
  all.push_back({(dir / "fifo").string(), "history.csv: is a FIFO"});
  all.push_back({(dir / "zero").string(), "summary.json: is a device"});
  for (const auto& [input, expected] : all) {
    const Outcome o = prsls({"plot", input, "--out", (dir / "plotted").string()});
    EXPECT_EQ(o.code, 2) << input << ": " << o.err;
    EXPECT_NE(o.err.find(expected), std::string::npos) << input << ": " << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_FALSE(fs::exists(dir / "plotted"));
  }
}

// Item 19: a reference with no points passed as "0 of 0 within", a point given three times
// counted three times, unknown keys were ignored and an unknown quantity was refused only after
// the run, without its line.
TEST(ValidationReference, IsCheckedWhenReadWithTheLineOfWhatIsWrong) {
  const fs::path dir = scratch();
  const std::string point = "  - quantity: peak_line_tension_lbf\n    value: 100\n    uncertainty: 5\n    source: Figure 3\n";
  const auto refusal = [&](const std::string& text) {
    write(dir / "reference.yaml", text);
    try {
      loadReference((dir / "reference.yaml").string());
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_NE(refusal("name: drop\npoints: []\n").find(":2: points: expected at least one measured point"), std::string::npos);
  EXPECT_NE(refusal("name: drop\npoints:\n" + point + point).find(":7: points[1].quantity: peak_line_tension_lbf is measured twice"),
            std::string::npos);
  EXPECT_NE(refusal("name: drop\nnotes: x\npoints:\n" + point).find(":2: notes: unknown key"), std::string::npos);
  EXPECT_NE(refusal("name: drop\npoints:\n" + point + "    sigma: 2\n").find("points[0].sigma: unknown key"), std::string::npos);
  EXPECT_NE(refusal("name: drop\npoints:\n  - quantity: peak_tension\n    value: 1\n    uncertainty: 1\n    source: x\n")
                .find(":3: points[0].quantity: 'peak_tension' is not a numeric quantity of summary.json"),
            std::string::npos);
  EXPECT_EQ(refusal("name: drop\npoints:\n" + point), "");
}

// Item 12: inputs beyond the physics ran for minutes and said nothing (air of 1e-20 lb/ft³: a
// residual of 2.3e14 in·lbf against 1.8e4 of gas work, exit 0, no warning). Their ranges now
// refuse them (the corpus); a ledger that does not close is flagged, in summary.json and on the
// terminal: here the seed formulation's own defect with a heavy piston, which the consistent
// formulation does not have.
TEST(LedgerWarning, ARunWhoseLedgerDoesNotCloseSaysSoAndOneThatClosesDoesNot) {
  const fs::path dir = scratch();
  std::string text = std::regex_replace(slurp(tustinPath()), std::regex("piston_weight: 1 lbf"), "piston_weight: 30 lbf");
  write(dir / "heavy-piston.yaml", text);
  const Outcome seed = prsls({"run", (dir / "heavy-piston.yaml").string(), "--out", (dir / "seed").string()});
  ASSERT_EQ(seed.code, 0) << seed.err;
  EXPECT_NE(seed.out.find("warning: the energy ledger does not close"), std::string::npos) << seed.out;
  EXPECT_NE(slurp(dir / "seed/summary.json").find("the energy ledger does not close"), std::string::npos);
  const Outcome consistent = prsls({"run", (dir / "heavy-piston.yaml").string(), "--formulation", "consistent", "--out",
                                    (dir / "consistent").string()});
  ASSERT_EQ(consistent.code, 0) << consistent.err;
  EXPECT_EQ(consistent.out.find("energy ledger does not close"), std::string::npos) << consistent.out;
  EXPECT_NE(slurp(dir / "consistent/summary.json").find("\"warnings\": []"), std::string::npos);
}

// Item 15: `design --range -5 100` searched from a pressure no scenario may have.
TEST(DesignRange, BoundsOutsideTheKeysRangeAreRefusedBeforeTheSearch) {
  const fs::path dir = scratch();
  const Outcome o = prsls({"design", tustinPath(), "--target-speed", "10", "--range", "-5", "100", "--out",
                           (dir / "d").string()});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("--range: expected values above 0.01 and at most 10000 psi"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir / "d"));
}

// Item 12's other half: the ranges are stated where a user looks, the README's table of keys,
// and stated as the loader checks them.
TEST(StatedRanges, TheReadmesTableOfKeysGivesEveryDeclaredRange) {
  const std::string readme = slurp(test::sourcePath("README.md"));
  for (const QuantityDeclaration& d : quantityDeclarations()) {
    if (d.key.rfind("risers.", 0) == 0) continue;  // "as for suspension_lines"
    const std::size_t row = readme.find("\n| `" + d.key + "` |");
    ASSERT_NE(row, std::string::npos) << d.key;
    const std::string line = readme.substr(row + 1, readme.find('\n', row + 1) - row - 1);
    EXPECT_NE(line.find("| " + rangeText(d) + " |"), std::string::npos) << line << "\n  expected: " << rangeText(d);
  }
}

// Item 20: a Monte Carlo of one case wrote "std": 0.0, which the sample standard deviation (n − 1)
// does not define.
TEST(SweepStatisticsOfOneCase, HaveNoStandardDeviationAndSaySo) {
  const fs::path dir = scratch();
  sweepFile(dir, "monte_carlo:\n  samples: 1\n  seed: 1\n  vary:\n    parachute.drag_coefficient: {uniform: [0.7, 0.8]}\n");
  const Outcome o = prsls({"sweep", (dir / "sweep.yaml").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string json = slurp(dir / "out/sweep.json");
  EXPECT_NE(json.find("\"std\": null"), std::string::npos);
  EXPECT_EQ(json.find("\"std\": 0.0"), std::string::npos);
  EXPECT_NE(json.find("needs at least two cases"), std::string::npos);
}

}  // namespace
}  // namespace prsls
