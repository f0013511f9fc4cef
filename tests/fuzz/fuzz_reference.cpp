// libFuzzer target: any bytes as a validation reference (the measured points `prsls validate`
// compares a run with). Bad input must end in an InputError, never a crash, a hang, another
// exception or undefined behaviour.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "prsls/scenario/input_error.hpp"
#include "prsls/validation/validation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("prsls-fuzz-reference-" + std::to_string(::getpid()) + ".yaml")).string();
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    (void)prsls::loadReference(path);
  } catch (const prsls::InputError&) {
  }
  return 0;
}
