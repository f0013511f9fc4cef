#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "test_support.hpp"

extern char** environ;

namespace prsls {
namespace {

namespace fs = std::filesystem;
using test::Outcome;
using test::slurp;

Outcome prsls(const std::vector<std::string>& args) { return test::runPrsls(args); }
fs::path scratch() { return test::scratchFolder("prsls-rel-"); }

/// EXPECTED: "file: text" per line.
std::map<std::string, std::string> expectations(const fs::path& folder) {
  std::map<std::string, std::string> result;
  std::ifstream in(folder / "EXPECTED");
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto colon = line.find(": ");
    result[line.substr(0, colon)] = colon == std::string::npos ? "" : line.substr(colon + 2);
  }
  return result;
}

void expectOneLineRefusal(const Outcome& o, const fs::path& out, const std::string& context) {
  EXPECT_EQ(o.code, 2) << context << "\n" << o.out;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << context << ": " << o.err;
  EXPECT_EQ(o.err.rfind("prsls: ", 0), 0u) << context << ": " << o.err;
  EXPECT_FALSE(fs::exists(out)) << context << ": something was written";
  EXPECT_TRUE(o.out.empty()) << context;
}

TEST(BadInputCorpus, EveryMalformedScenarioIsRefusedInOneLineNamingFileAndKey) {
  const fs::path corpus = test::sourcePath("tests/corpus/scenarios");
  const auto expected = expectations(corpus);
  ASSERT_GE(expected.size(), 30u);
  const fs::path dir = scratch();
  for (const auto& [file, key] : expected) {
    const fs::path path = corpus / file;
    ASSERT_TRUE(fs::exists(path)) << path;
    const Outcome o = prsls({"run", path.string(), "--out", (dir / "out").string()});
    expectOneLineRefusal(o, dir / "out", file);
    EXPECT_EQ(o.err.rfind("prsls: " + path.string(), 0), 0u) << o.err;
    if (key.rfind("~ ", 0) == 0) {
      EXPECT_NE(o.err.find(key.substr(2)), std::string::npos) << file << ": " << o.err;
    } else if (!key.empty()) {
      EXPECT_NE(o.err.find(": " + key + ": "), std::string::npos) << file << ": " << o.err;
    }
  }
}

TEST(BadInputCorpus, EveryMalformedModelIsRefusedInOneLineNamingTheModel) {
  const fs::path corpus = test::sourcePath("tests/corpus/models");
  const auto expected = expectations(corpus);
  ASSERT_GE(expected.size(), 10u);
  const fs::path dir = scratch();
  for (const auto& [file, text] : expected) {
    const fs::path path = corpus / file;
    const Outcome o = prsls({"run", path.string(), "--engine", "simbody", "--out", (dir / "out").string()});
    expectOneLineRefusal(o, dir / "out", file);
    EXPECT_NE(o.err.find(".urdf"), std::string::npos) << file << ": " << o.err;
    EXPECT_NE(o.err.find(text), std::string::npos) << file << ": " << o.err;
  }
}

// The probe: each of these read "no such scenario file".
TEST(BadInput, WhatIsNotARegularFileIsNamedForWhatItIs) {
  const fs::path dir = scratch();
  fs::create_directories(dir / "folder.yaml");
  ASSERT_EQ(::mkfifo((dir / "pipe.yaml").c_str(), 0600), 0);
  fs::create_symlink(dir / "loop-b.yaml", dir / "loop-a.yaml");
  fs::create_symlink(dir / "loop-a.yaml", dir / "loop-b.yaml");
  for (const auto& [path, what] : std::vector<std::pair<std::string, std::string>>{
           {(dir / "folder.yaml").string(), "is a folder"},
           {(dir / "pipe.yaml").string(), "is a FIFO"},
           {(dir / "loop-a.yaml").string(), "is a symbolic link that loops"},
           {"/dev/zero", "is a device"},
           {(dir / "absent.yaml").string(), "no such scenario file"}}) {
    const Outcome o = prsls({"run", path, "--out", (dir / "out").string()});
    expectOneLineRefusal(o, dir / "out", path);
    EXPECT_NE(o.err.find(what), std::string::npos) << o.err;
  }
}

TEST(OutputFolder, AnEarlierResultFolderIsReplacedWhole) {
  const fs::path dir = scratch() / "out";
  const std::string tustin = test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml");
  ASSERT_EQ(prsls({"run", tustin, "--plots", "--out", dir.string()}).code, 0);
  ASSERT_TRUE(fs::exists(dir / "plots"));
  // The next run draws no plots: the folder is the new run's alone, no plot of the old one left.
  ASSERT_EQ(prsls({"run", tustin, "--formulation", "consistent", "--out", dir.string()}).code, 0);
  EXPECT_FALSE(fs::exists(dir / "plots"));
  EXPECT_NE(slurp(dir / "summary.json").find("\"consistent\""), std::string::npos);
  for (const auto& entry : fs::directory_iterator(dir.parent_path()))
    EXPECT_EQ(entry.path().filename().string().find(".staging."), std::string::npos) << entry.path();
}

TEST(OutputFolder, AUsersFileInAResultFolderIsNeverReplaced) {
  const fs::path dir = scratch() / "out";
  const std::string tustin = test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml");
  ASSERT_EQ(prsls({"run", tustin, "--out", dir.string()}).code, 0);
  std::ofstream(dir / "chapter1.tex") << "precious\n";
  const Outcome refused = prsls({"run", tustin, "--out", dir.string()});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("chapter1.tex"), std::string::npos) << refused.err;
  EXPECT_EQ(slurp(dir / "chapter1.tex"), "precious\n");
}

TEST(OutputFolder, AUsersSubfolderInAResultFolderIsNeverReplaced) {
  const fs::path dir = scratch() / "out";
  const std::string tustin = test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml");
  ASSERT_EQ(prsls({"run", tustin, "--out", dir.string()}).code, 0);
  fs::create_directories(dir / "Documents");
  const Outcome refused = prsls({"run", tustin, "--out", dir.string()});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("Documents/"), std::string::npos) << refused.err;
  EXPECT_TRUE(fs::is_directory(dir / "Documents"));
}

TEST(OutputFolder, AFolderWithOurFileNamesButNoManifestIsNotOurs) {
  // The old guard took a folder for a result if it held any one file of ours by name.
  const fs::path dir = scratch() / "thesis";
  fs::create_directories(dir);
  std::ofstream(dir / "report.html") << "my own report\n";
  const Outcome refused = prsls({"run", test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"), "--out", dir.string()});
  EXPECT_EQ(refused.code, 2);
  EXPECT_EQ(slurp(dir / "report.html"), "my own report\n");
}

TEST(OutputFolder, OutThroughASymbolicLinkWritesWhereItPointsAndKeepsTheLink) {
  const fs::path dir = scratch();
  const std::string tustin = test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml");
  fs::create_directories(dir / "elsewhere");
  fs::create_directory_symlink(dir / "elsewhere", dir / "link");
  ASSERT_EQ(prsls({"run", tustin, "--out", (dir / "link").string()}).code, 0);
  ASSERT_EQ(prsls({"run", tustin, "--out", (dir / "link").string()}).code, 0);  // and again, replacing it
  EXPECT_TRUE(fs::is_symlink(dir / "link"));
  EXPECT_TRUE(fs::exists(dir / "elsewhere/summary.json"));
  // A link to nothing is refused, never replaced by a folder.
  fs::create_directory_symlink(dir / "nowhere", dir / "dangling");
  EXPECT_EQ(prsls({"run", tustin, "--out", (dir / "dangling").string()}).code, 2);
  EXPECT_TRUE(fs::is_symlink(dir / "dangling"));
}

TEST(OutputFolder, TheCurrentFolderAndAnEmptyPathAreRefusedBeforeAnyRun) {
  const std::string tustin = test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml");
  for (const std::string& out : std::vector<std::string>{".", "", fs::current_path().parent_path().string()}) {
    const Outcome refused = prsls({"run", tustin, "--out", out});
    EXPECT_EQ(refused.code, 2) << "'" << out << "'";
    EXPECT_EQ(refused.out, "") << "'" << out << "': printed before refusing";
    EXPECT_NE(refused.err.find("--out"), std::string::npos) << refused.err;
  }
}

TEST(OutputFolder, AFolderOfOtherFilesIsRefusedWithoutForceAndKeptWithIt) {
  const fs::path dir = scratch() / "thesis";
  fs::create_directories(dir);
  std::ofstream(dir / "chapter1.tex") << "precious\n";
  const std::string tustin = test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml");
  const Outcome refused = prsls({"run", tustin, "--out", dir.string()});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("--force"), std::string::npos) << refused.err;
  EXPECT_EQ(slurp(dir / "chapter1.tex"), "precious\n");
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  ASSERT_EQ(prsls({"run", tustin, "--force", "--out", dir.string()}).code, 0);
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_EQ(slurp(dir / "chapter1.tex"), "precious\n") << "--force writes beside a user's files, never over them";
}

/// Starts the prsls executable; returns its pid.
pid_t spawnPrsls(const std::vector<std::string>& args) {
  std::vector<std::string> all = {PRSLS_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, PRSLS_BINARY, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

class Interrupted : public ::testing::TestWithParam<int> {};

TEST_P(Interrupted, RunLeavesThePreviousFilesCompleteAndUntouched) {
  const fs::path dir = scratch() / "out";
  const std::string tustin = test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml");
  ASSERT_EQ(prsls({"activation", tustin, "--out", dir.string()}).code, 0);
  const std::string csv = slurp(dir / "activation.csv"), json = slurp(dir / "activation.json");
  // A study two hundred times finer takes seconds: stop it part-way.
  const pid_t pid = spawnPrsls({"activation", tustin, "--engine", "simbody", "--step", "0.002 in", "--out", dir.string()});
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  ASSERT_EQ(::kill(pid, GetParam()), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status)) << "finished before the signal: make the run slower";
  EXPECT_EQ(slurp(dir / "activation.csv"), csv);
  EXPECT_EQ(slurp(dir / "activation.json"), json);
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == ".prsls-results" || name.front() != '.') << entry.path();
  }
  // The next command clears what the interrupted one left beside the folder.
  ASSERT_EQ(prsls({"activation", tustin, "--out", dir.string()}).code, 0);
  for (const auto& entry : fs::directory_iterator(dir.parent_path()))
    EXPECT_EQ(entry.path().filename().string().find(".staging."), std::string::npos) << entry.path();
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupted, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& testInfo) { return testInfo.param == SIGINT ? "SIGINT" : "SIGTERM"; });

}  // namespace
}  // namespace prsls
