// Extensions loaded by the program: `prsls --plugin LIB` and PRSLS_PLUGIN_PATH load a library of
// force types; a data file never loads code; a library built for another ABI is refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <cstdio>
#include <sstream>

#include "prsls/multibody/force_registry.hpp"
#include "prsls/multibody/plugins.hpp"
#include "prsls/scenario/input_error.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

/// The Tustin scenario on the report's model with a constant upward force of `lift` on the
/// payload, written into `folder`; returns the scenario's path.
std::string tustinWithLift(const fs::path& folder, const std::string& lift) {
  std::string model = test::slurp(test::sourcePath("models/prsls.urdf"));
  model.replace(model.rfind("</robot>"), 8,
                "  <prsls:force type=\"constant_lift\" link=\"payload\" force=\"" + lift + "\"/>\n</robot>\n");
  std::ofstream(folder / "lifted.urdf") << model;
  std::string scenario = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  std::ofstream(folder / "lifted.yaml") << "model: lifted.urdf\n" << scenario;
  return (folder / "lifted.yaml").string();
}

/// history.csv's columns by name.
std::map<std::string, std::vector<double>> historyColumns(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (std::size_t i = 0; i < names.size() && std::getline(row, cell, ','); ++i) columns[names[i]].push_back(std::atof(cell.c_str()));
  }
  return columns;
}

TEST(Plugins, AForceTypeFromALibraryActsInTheProgramAndDoesForceTimesRise) {
  const fs::path dir = test::scratchFolder("prsls-plugin-");
  const auto ran = test::runPrsls({"--plugin", PRSLS_TEST_PLUGIN_constant_lift, "run", tustinWithLift(dir, "5 lbf"),
                                   "--engine", "simbody", "--out", (dir / "out").string()});
  ASSERT_EQ(ran.code, 0) << ran.err;
  auto columns = historyColumns(dir / "out/history.csv");
  ASSERT_TRUE(columns.count("lift_work_inlbf") && columns.count("lift_height_in")) << "columns missing";
  const auto& height = columns["lift_height_in"];
  const auto& rise = columns["payload_disp_in"];
  // The declared column is the payload's height: it moves as the payload's displacement does.
  for (std::size_t i = 0; i < height.size(); i += 50) EXPECT_NEAR(height[i] - height.front(), rise[i], 1e-3) << i;
  // A constant force's work is F·Δz (closed form), here in in-lbf.
  const double expected = 5.0 * (height.back() - height.front());
  EXPECT_NEAR(columns["lift_work_inlbf"].back(), expected, 1e-4 * std::abs(expected) + 1e-3);
  EXPECT_NE(expected, 0);
  double worst = 0;
  for (double r : columns["energy_residual_inlbf"]) worst = std::max(worst, std::abs(r));
  EXPECT_LT(worst, 1e-6 * columns["gas_work_inlbf"].back());
}

TEST(Plugins, AModelNamingATypeNoLibraryProvidesIsRefusedNamingTheType) {
  const fs::path dir = test::scratchFolder("prsls-plugin-");
  const auto ran = test::runPrsls({"run", tustinWithLift(dir, "5 lbf"), "--engine", "simbody", "--out", (dir / "out").string()});
  EXPECT_EQ(ran.code, 2);
  EXPECT_NE(ran.err.find("prsls:force 'constant_lift'"), std::string::npos) << ran.err;
  EXPECT_NE(ran.err.find("--plugin"), std::string::npos) << ran.err;
  EXPECT_FALSE(fs::exists(dir / "out/summary.json"));
}

TEST(Plugins, ALibraryBuiltForAnotherAbiIsRefusedByName) {
  const fs::path dir = test::scratchFolder("prsls-plugin-");
  const auto ran = test::runPrsls({"--plugin", PRSLS_TEST_PLUGIN_wrong_abi, "run",
                                   test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"), "--out", (dir / "out").string()});
  EXPECT_EQ(ran.code, 2);
  EXPECT_NE(ran.err.find(PRSLS_TEST_PLUGIN_wrong_abi), std::string::npos) << ran.err;
  EXPECT_NE(ran.err.find("was built for prsls-plugin-0 prsls-0.1"), std::string::npos) << ran.err;
  EXPECT_NE(ran.err.find(pluginAbi()), std::string::npos) << ran.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Plugins, ALibraryThatIsNoPluginIsRefused) {
  const auto ran = test::runPrsls({"--plugin", PRSLS_TEST_PLUGIN_no_entry_point, "run",
                                   test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml")});
  EXPECT_EQ(ran.code, 2);
  EXPECT_NE(ran.err.find("is no prsls plugin"), std::string::npos) << ran.err;
}

TEST(Plugins, ThePluginPathLoadsTheLibrariesOfAFolder) {
  const fs::path dir = test::scratchFolder("prsls-plugin-");
  fs::create_directories(dir / "plugins");
  fs::copy_file(PRSLS_TEST_PLUGIN_constant_lift, dir / "plugins/libconstant_lift.so");
  const auto ran = test::runPrsls({"run", tustinWithLift(dir, "2 lbf"), "--engine", "simbody", "--out", (dir / "out").string()},
                                  {"PRSLS_PLUGIN_PATH=" + (dir / "plugins").string()});
  ASSERT_EQ(ran.code, 0) << ran.err;
  EXPECT_NE(test::slurp(dir / "out/history.csv").find("lift_work_inlbf"), std::string::npos);
}

TEST(Plugins, ALibraryNamedTwiceRegistersItsTypesOnce) {
  // A second registration of constant_lift would be refused ("registered already").
  const fs::path dir = test::scratchFolder("prsls-plugin-");
  fs::create_directories(dir / "plugins");
  const std::string library = (dir / "plugins/liblift.so").string();
  fs::copy_file(PRSLS_TEST_PLUGIN_constant_lift, library);
  const auto ran = test::runPrsls({"--plugin", library, "run", tustinWithLift(dir, "1 lbf"), "--plugin",
                                   (dir / "plugins/../plugins/liblift.so").string(), "--out", (dir / "out").string()},
                                  {"PRSLS_PLUGIN_PATH=" + (dir / "plugins").string()});
  ASSERT_EQ(ran.code, 0) << ran.err;
  EXPECT_NE(test::slurp(dir / "out/history.csv").find("lift_work_inlbf"), std::string::npos);
}

TEST(SharedLibrary, ExportsTheProjectsOwnNamesOnlyAFewHundredOfThem) {
  // nm lists the dynamic symbol table; every entry must be one of ours (functions, const
  // members, vtables, type information, thunks, guard variables: src/package/exports.map).
  FILE* pipe = ::popen("nm -D --defined-only '" PRSLS_SHARED_LIBRARY "'", "r");
  ASSERT_NE(pipe, nullptr);
  const std::regex ours("_Z(N|NK|TVN|TIN|TSN|Thn[0-9]+_N|Thn[0-9]+_NK|GVN|GVZN)5prsls.*");
  int exported = 0;
  std::vector<std::string> foreign;
  char line[4096];
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    std::istringstream fields(line);
    std::string address, kind, name;
    fields >> address >> kind >> name;
    if (name.empty()) continue;
    ++exported;
    if (!std::regex_match(name, ours)) foreign.push_back(name);
  }
  ASSERT_EQ(::pclose(pipe), 0);
  EXPECT_GT(exported, 100);  // the public API is there
  // About 495 with GCC's optimised build; clang's sanitizer build (-O1) emits some inline
  // functions and template instances besides (7 more at 709f4d9): the bound keeps both in sight.
  EXPECT_LT(exported, 550);
  EXPECT_TRUE(foreign.empty()) << foreign.size() << " foreign names, the first " << foreign.front();
}

}  // namespace
}  // namespace prsls
