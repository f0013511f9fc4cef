#include "prsls/engines/run_engine.hpp"

#include <filesystem>

#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/scenario/data_directory.hpp"

namespace prsls {

const char* toString(Engine engine) { return engine == Engine::Analytic ? "analytic" : "simbody"; }

Engine automaticEngine(const Scenario& scenario) {
  namespace fs = std::filesystem;
  std::error_code error;  // an unreadable path is not the bundled model
  const bool bundledModel =
      !dataDirectory().empty() && fs::weakly_canonical(scenario.modelFile, error) ==
                                      fs::weakly_canonical(fs::path(dataDirectory()) / "models" / "prsls.urdf", error);
  return bundledModel && beyondThreeMassModel(scenario).empty() ? Engine::Analytic : Engine::Simbody;
}

RunResult runEngine(Engine engine, const Scenario& scenario, const SimbodySettings& settings) {
  return engine == Engine::Simbody ? runSimbody(scenario, settings) : runAnalytic(scenario);
}

}  // namespace prsls
