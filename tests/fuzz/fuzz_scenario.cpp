// libFuzzer target: any bytes as a scenario file. Bad input must end in an InputError, never a
// crash, a hang, another exception or undefined behaviour.
#include <cstddef>
#include <cstdint>
#include <string>

#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/scenario_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    prsls::loadScenarioText(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const prsls::InputError&) {
  }
  return 0;
}
