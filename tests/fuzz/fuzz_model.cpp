// libFuzzer target: any bytes as a URDF model, read and bound to the Tustin scenario as the
// Simbody engine does. Bad input must end in an InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "prsls/multibody/model_description.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/scenario_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const prsls::Scenario scenario =
      prsls::loadScenarioFile(std::string(PRSLS_SOURCE_DIR) + "/assets/scenarios/tustin-1994-04-20.yaml");
  try {
    const prsls::ModelDescription model =
        prsls::loadModelDescriptionText(std::string(reinterpret_cast<const char*>(data), size), "fuzz.urdf");
    prsls::SimbodyEngine engine(scenario, model);
  } catch (const prsls::InputError&) {
  }
  return 0;
}
