// libFuzzer target: any bytes as a sweep file, beside a copy of the bundled scenarios (so that
// the shipped sweeps' `base: ../scenarios/...` resolve and their plans are read whole). Bad input
// must end in an InputError, never a crash, a hang, another exception or undefined behaviour;
// a plan that loads must describe itself and give its first cases' values and scenarios.
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "prsls/scenario/input_error.hpp"
#include "prsls/sweep/sweep_plan.hpp"

namespace {

namespace fs = std::filesystem;

/// A folder of this process's own: sweeps/ for the input, scenarios/ and models/ as shipped.
const fs::path& workFolder() {
  static const fs::path folder = [] {
    const fs::path dir = fs::temp_directory_path() / ("prsls-fuzz-sweep-" + std::to_string(::getpid()));
    fs::create_directories(dir / "sweeps");
    fs::copy(fs::path(PRSLS_SOURCE_DIR) / "assets/scenarios", dir / "scenarios", fs::copy_options::recursive);
    fs::copy(fs::path(PRSLS_SOURCE_DIR) / "models", dir / "models", fs::copy_options::recursive);
    return dir;
  }();
  return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = (workFolder() / "sweeps/fuzz.yaml").string();
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const prsls::SweepPlan plan = prsls::loadSweepPlan(path);
    (void)prsls::describePlan(plan);
    for (long i = 0; i < std::min(plan.caseCount(), 3L); ++i) {
      (void)plan.valuesOf(i);
      try {
        (void)plan.scenarioOf(i);
      } catch (const prsls::InputError&) {  // a case the loader refuses is an invalid row
      }
    }
  } catch (const prsls::InputError&) {
  }
  return 0;
}
