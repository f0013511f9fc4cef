#pragma once
// Paths to the repository's own files and small helpers shared by the tests.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"

#include "scenario/scenario.hpp"
#include "scenario/scenario_loader.hpp"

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

inline Outcome runPrsls(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = cli::runCommandLine(args, out, err);
  return {code, out.str(), err.str()};
}
inline double poundsForce(double newtons) { return newtons / 4.4482216152605; }

}  // namespace prsls::test
