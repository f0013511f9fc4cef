#include "prsls/scenario/data_directory.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

#include "prsls/scenario/input_error.hpp"

#ifndef PRSLS_DATA_FROM_LIBRARY
#define PRSLS_DATA_FROM_LIBRARY "../share/prsls"
#endif

namespace prsls {
namespace {

namespace fs = std::filesystem;

/// The file this code was loaded from: the shared library, or the executable it is linked into.
fs::path loadedFrom() {
  Dl_info info{};
  std::error_code error;
  if (::dladdr(reinterpret_cast<void*>(&loadedFrom), &info) != 0 && info.dli_fname) {
    const fs::path object = fs::canonical(info.dli_fname, error);
    if (!error) return object;
  }
  const fs::path self = fs::canonical("/proc/self/exe", error);
  return error ? fs::path() : self;
}

std::string find() {
  if (const char* given = std::getenv("PRSLS_DATA_DIR"); given && *given) return given;
  const fs::path object = loadedFrom();
  if (object.empty()) return "";
  std::error_code error;
  // As installed, and the build tree's mirror of it; a static link sits in the executable's
  // folder, whose data are one level down.
  for (const fs::path& candidate : {object.parent_path() / PRSLS_DATA_FROM_LIBRARY,
                                    object.parent_path() / "share" / "prsls"})
    if (fs::is_directory(candidate / "models", error)) return fs::weakly_canonical(candidate, error).string();
  return "";
}

}  // namespace

const std::string& dataDirectory() {
  static const std::string directory = find();
  return directory;
}

std::string builtInModelDirectory() {
  if (dataDirectory().empty())
    throw InputError("", 0, "model",
                     "prsls cannot find its bundled models (share/prsls beside its library); set PRSLS_DATA_DIR to "
                     "the folder that holds models/");
  return dataDirectory() + "/models";
}

}  // namespace prsls
