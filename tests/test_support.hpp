#pragma once
// Paths to the repository's own files and small helpers shared by the tests.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "prsls/scenario/scenario.hpp"
#include "prsls/scenario/scenario_loader.hpp"

extern char** environ;

namespace prsls {
// Readable test names in ctest instead of GoogleTest's byte dumps.
inline void PrintTo(GasProcess process, std::ostream* os) { *os << toString(process); }
inline void PrintTo(Formulation formulation, std::ostream* os) { *os << toString(formulation); }
inline void PrintTo(Scheme scheme, std::ostream* os) { *os << toString(scheme); }
}  // namespace prsls

namespace prsls::test {

inline std::string sourcePath(const std::string& relative) { return std::string(PRSLS_SOURCE_DIR) + "/" + relative; }

inline Scenario tustin() { return loadScenarioFile(sourcePath("assets/scenarios/tustin-1994-04-20.yaml")); }
inline Scenario tustinIsothermal() {
  return loadScenarioFile(sourcePath("assets/scenarios/tustin-1994-04-20-isothermal.yaml"));
}

inline double inches(double meters) { return meters / 0.0254; }

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// An empty folder of this test's own under the temporary directory (tests run in parallel).
inline std::filesystem::path scratchFolder(const std::string& prefix) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      (prefix + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// What `prsls ARGS...` printed and returned.
struct Outcome {
  int code;
  std::string out, err;
};

/// Runs the prsls program as a user would (its own process, from the working folder), its
/// output captured; `environment` entries NAME=VALUE are added to this process's environment.
inline Outcome runPrsls(const std::vector<std::string>& args, const std::vector<std::string>& environment = {}) {
  char outName[] = "/tmp/prsls-test-out-XXXXXX", errName[] = "/tmp/prsls-test-err-XXXXXX";
  const int outFd = ::mkstemp(outName), errFd = ::mkstemp(errName);
  std::vector<std::string> all = {PRSLS_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> variables(environment);
  for (char** e = environ; *e; ++e) variables.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& v : variables) envp.push_back(v.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, outFd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, errFd, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, PRSLS_BINARY, &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  if (spawned == 0) ::waitpid(pid, &status, 0);
  ::close(outFd);
  ::close(errFd);
  Outcome outcome{spawned != 0 ? -1 : WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status),
                  slurp(outName), slurp(errName)};
  ::unlink(outName);
  ::unlink(errName);
  return outcome;
}
inline double poundsForce(double newtons) { return newtons / 4.4482216152605; }

}  // namespace prsls::test
