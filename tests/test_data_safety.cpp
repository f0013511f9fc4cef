// No way to lose a user's data: sweeps follow the result-folder rules of every other command,
// every write is checked, and a resume trusts nothing it has not checked.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "prsls/output/output_folder.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/sweep/distributed.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;
using test::Outcome;
using test::slurp;

const char* kGrid = "base: SCENARIO\ngrid:\n  retractor.initial_pressure: {from: 180 psi, to: 260 psi, steps: 6}\n";

fs::path writeSweep(const fs::path& dir) {
  std::string text = kGrid;
  text.replace(text.find("SCENARIO"), 8, test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  const fs::path file = dir / "grid.yaml";
  std::ofstream(file) << text;
  return file;
}

Outcome prsls(const std::vector<std::string>& args) { return test::runPrsls(args); }

/// The resumable staging folder a sweep into `out` keeps while it is unfinished.
fs::path stagingOf(const fs::path& out) { return out.parent_path() / ("." + out.filename().string() + ".resumable"); }

TEST(SweepFolder, AFolderOfTheUsersFilesIsRefusedAndKept) {
  const fs::path dir = test::scratchFolder("prsls-safety-");
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine/sweep.csv") << "my own table\n";
  std::ofstream(dir / "mine/notes.txt") << "notes\n";
  const Outcome o = prsls({"sweep", writeSweep(dir).string(), "--out", (dir / "mine").string()});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("--force"), std::string::npos) << o.err;
  EXPECT_EQ(slurp(dir / "mine/sweep.csv"), "my own table\n");
  EXPECT_EQ(slurp(dir / "mine/notes.txt"), "notes\n");
}

TEST(SweepFolder, ASweepReplacesItsOwnEarlierResultWhole) {
  const fs::path dir = test::scratchFolder("prsls-safety-");
  const std::string sweep = writeSweep(dir).string();
  ASSERT_EQ(prsls({"sweep", sweep, "--out", (dir / "out").string()}).code, 0);
  const std::string first = slurp(dir / "out/sweep.csv");
  ASSERT_EQ(prsls({"sweep", sweep, "--out", (dir / "out").string()}).code, 0);
  EXPECT_EQ(slurp(dir / "out/sweep.csv"), first);
  EXPECT_FALSE(fs::exists(stagingOf(dir / "out")));
}

TEST(SweepFolder, TwoSweepsCannotWriteOneFolderAtOnce) {
  const fs::path dir = test::scratchFolder("prsls-safety-");
  const OutputFolder first((dir / "out").string(), OutputFolder::Options{false, true, false, {}});
  EXPECT_THROW(OutputFolder((dir / "out").string(), OutputFolder::Options{false, true, false, {}}), InputError);
}

TEST(SweepFolder, AFullDiskIsExitThreeAndNoSweepCsv) {
  const fs::path dir = test::scratchFolder("prsls-safety-");
  const std::string sweep = writeSweep(dir).string();
  // A file-size limit stands in for a full disk: a write past it fails (EFBIG) like one with
  // no room (ENOSPC). The rows are a few hundred bytes each, the header more: 2 KB holds some.
  const std::string command = "trap '' XFSZ; ulimit -f 2; exec " + std::string(PRSLS_BINARY) + " sweep " + sweep +
                              " --out " + (dir / "out").string() + " > " + (dir / "stdout").string() + " 2> " +
                              (dir / "stderr").string();
  const int status = std::system(("bash -c \"" + command + "\"").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << slurp(dir / "stderr");
  EXPECT_NE(slurp(dir / "stderr").find("cannot write"), std::string::npos) << slurp(dir / "stderr");
  EXPECT_EQ(slurp(dir / "stdout").find("wrote"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out/sweep.csv"));
  // What did get written is whole rows only, ready for a --resume once there is room.
  const std::string partial = slurp(stagingOf(dir / "out") / "sweep.csv.partial");
  ASSERT_FALSE(partial.empty());
  EXPECT_EQ(partial.back(), '\n');
  const Outcome resumed = prsls({"sweep", sweep, "--resume", "--out", (dir / "out").string()});
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  ASSERT_EQ(prsls({"sweep", sweep, "--out", (dir / "whole").string()}).code, 0);
  EXPECT_EQ(slurp(dir / "out/sweep.csv"), slurp(dir / "whole/sweep.csv"));
}

// Under mpirun the ranks compute their first cases while MPI starts, before they know where a
// resume starts (the writer tells them once MPI is up): the file resumed on two ranks is the
// whole one.
TEST(SweepFolder, AnInterruptedSweepResumedOnTwoMpiRanksIsTheWholeFile) {
  if (!builtWithMpi()) GTEST_SKIP() << "built without MPI";
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) {
    if (std::getenv("CI")) FAIL() << "mpirun is not installed (.ci/setup installs openmpi-bin)";
    GTEST_SKIP() << "no mpirun";
  }
  const fs::path dir = test::scratchFolder("prsls-safety-");
  const std::string sweep = writeSweep(dir).string();
  const std::string interrupted = "trap '' XFSZ; ulimit -f 2; exec " + std::string(PRSLS_BINARY) + " sweep " + sweep +
                                  " --out " + (dir / "out").string() + " > /dev/null 2>&1";
  std::system(("bash -c \"" + interrupted + "\"").c_str());
  const std::string partial = slurp(stagingOf(dir / "out") / "sweep.csv.partial");
  ASSERT_FALSE(partial.empty());
  // Rows are written in batches, so how many got in before the limit depends on timing.
  const bool keptRows = std::count(partial.begin(), partial.end(), '\n') > 1;
  const std::string resume = std::string("mpirun --allow-run-as-root --oversubscribe -np 2 ") + PRSLS_BINARY + " sweep " +
                             sweep + " --resume --out " + (dir / "out").string() + " > " + (dir / "mpirun.log").string() +
                             " 2>&1";
  ASSERT_EQ(std::system(resume.c_str()), 0) << slurp(dir / "mpirun.log");
  EXPECT_EQ(slurp(dir / "mpirun.log").find("kept from the interrupted run") != std::string::npos, keptRows)
      << slurp(dir / "mpirun.log");
  ASSERT_EQ(prsls({"sweep", sweep, "--out", (dir / "whole").string()}).code, 0);
  EXPECT_EQ(slurp(dir / "out/sweep.csv"), slurp(dir / "whole/sweep.csv"));
}

/// An interrupted sweep's partial file, tampered with by `edit`, refused by --resume.
class TamperedPartial : public ::testing::TestWithParam<std::pair<const char*, std::string (*)(const std::string&)>> {};

TEST_P(TamperedPartial, IsRefusedWithTheReasonAndLeftAsItWas) {
  const fs::path dir = test::scratchFolder("prsls-safety-");
  const std::string sweep = writeSweep(dir).string();
  ASSERT_EQ(prsls({"sweep", sweep, "--out", (dir / "whole").string()}).code, 0);
  const std::string whole = slurp(dir / "whole/sweep.csv");
  // The partial of an interrupted run into `out`, with the plan's fingerprint beside it.
  const fs::path staging = stagingOf(dir / "out");
  fs::create_directories(staging);
  fs::copy_file(dir / "whole/sweep.plan", staging / "sweep.plan");
  const std::string tampered = GetParam().second(whole);
  std::ofstream(staging / "sweep.csv.partial", std::ios::binary) << tampered;
  const Outcome o = prsls({"sweep", sweep, "--resume", "--out", (dir / "out").string()});
  EXPECT_EQ(o.code, 2) << GetParam().first << ": " << o.err;
  EXPECT_NE(o.err.find("sweep.csv.partial"), std::string::npos) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_EQ(slurp(staging / "sweep.csv.partial"), tampered);
  EXPECT_FALSE(fs::exists(dir / "out/sweep.csv"));
}

/// The first `n` lines of `text` (header included), each with its newline.
std::string firstLines(const std::string& text, int n) {
  std::size_t end = 0;
  for (int i = 0; i < n; ++i) end = text.find('\n', end) + 1;
  return text.substr(0, end);
}
std::string lineOf(const std::string& text, int n) { return firstLines(text, n + 1).substr(firstLines(text, n).size()); }

INSTANTIATE_TEST_SUITE_P(
    Resume, TamperedPartial,
    ::testing::Values(
        std::make_pair("duplicated row", +[](const std::string& w) { return firstLines(w, 3) + lineOf(w, 2); }),
        std::make_pair("missing row", +[](const std::string& w) { return firstLines(w, 2) + lineOf(w, 3); }),
        std::make_pair("more rows than the plan", +[](const std::string& w) { return w + lineOf(w, 3); }),
        std::make_pair("garbage line", +[](const std::string& w) {
          return firstLines(w, 3) + std::string("5,garbage\0here,", 15) + "\n";
        }),
        std::make_pair("another header", +[](const std::string& w) { return "case,x\n" + w.substr(w.find('\n') + 1); })),
    [](const auto& test) {
      std::string name = test.param.first;
      for (char& c : name)
        if (c == ' ') c = '_';
      return name;
    });

TEST(SweepResume, AFinishedSweepOfAnotherPlanIsRefused) {
  const fs::path dir = test::scratchFolder("prsls-safety-");
  const std::string sweep = writeSweep(dir).string();
  ASSERT_EQ(prsls({"sweep", sweep, "--out", (dir / "out").string()}).code, 0);
  const std::string before = slurp(dir / "out/sweep.csv");
  std::ofstream(sweep, std::ios::app) << "monte_carlo:\n  samples: 2\n  seed: 3\n  vary:\n"
                                         "    parachute.drag_coefficient: {uniform: [0.7, 0.8]}\n";
  const Outcome o = prsls({"sweep", sweep, "--resume", "--out", (dir / "out").string()});
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("another plan"), std::string::npos) << o.err;
  EXPECT_EQ(slurp(dir / "out/sweep.csv"), before);
}

TEST(SweepResume, AFinishedSweepOfThisPlanIsLeftAsItIs) {
  const fs::path dir = test::scratchFolder("prsls-safety-");
  const std::string sweep = writeSweep(dir).string();
  ASSERT_EQ(prsls({"sweep", sweep, "--out", (dir / "out").string()}).code, 0);
  const std::string before = slurp(dir / "out/sweep.csv");
  const Outcome o = prsls({"sweep", sweep, "--resume", "--out", (dir / "out").string()});
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(slurp(dir / "out/sweep.csv"), before);
}

}  // namespace
}  // namespace prsls
