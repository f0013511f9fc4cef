#pragma once
// Paths to the repository's own files and small helpers shared by the tests.

#include <ostream>
#include <string>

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
inline double poundsForce(double newtons) { return newtons / 4.4482216152605; }

}  // namespace prsls::test
