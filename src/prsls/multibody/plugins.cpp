#include "prsls/multibody/plugins.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "prsls/scenario/input_error.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

struct Loaded {
  std::mutex mutex;
  std::vector<std::string> paths;  ///< canonical
};

Loaded& loaded() {
  static Loaded instance;
  return instance;
}

[[noreturn]] void refuse(const std::string& path, const std::string& what) {
  throw InputError("", 0, "--plugin", "'" + path + "' " + what);
}

}  // namespace

const char* pluginAbi() { return PRSLS_PLUGIN_ABI; }

void loadPlugin(const std::string& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) refuse(path, "is not a file (a plugin is a shared library, .so)");
  const std::string canonical = fs::canonical(path, error).string();
  Loaded& state = loaded();
  std::lock_guard<std::mutex> lock(state.mutex);
  if (std::find(state.paths.begin(), state.paths.end(), canonical) != state.paths.end()) return;
  // Its own symbols stay its own (RTLD_LOCAL); everything it needs of prsls is this library.
  void* library = ::dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!library) {
    const char* why = ::dlerror();
    refuse(path, std::string("cannot be loaded: ") + (why ? why : "unknown reason"));
  }
  using AbiFunction = const char* (*)();
  using RegisterFunction = void (*)();
  const auto abi = reinterpret_cast<AbiFunction>(::dlsym(library, "prsls_plugin_abi"));
  const auto registration = reinterpret_cast<RegisterFunction>(::dlsym(library, "prsls_plugin_register"));
  if (!abi || !registration) {
    ::dlclose(library);
    refuse(path, "is no prsls plugin (it defines no PRSLS_PLUGIN entry points)");
  }
  const std::string theirs = abi() ? abi() : "";
  if (theirs != pluginAbi()) {
    ::dlclose(library);
    refuse(path, "was built for " + theirs + "; this prsls is " + pluginAbi() + " (rebuild it against this prsls)");
  }
  try {
    registration();
  } catch (const std::exception& failure) {
    refuse(path, std::string("could not register its force types: ") + failure.what());
  }
  state.paths.push_back(canonical);  // never closed: its types live as long as the program
}

std::vector<std::string> pluginsFromEnvironment() {
  std::vector<std::string> libraries;
  const char* value = std::getenv("PRSLS_PLUGIN_PATH");
  if (!value) return libraries;
  const std::string text = value;
  for (std::size_t start = 0; start <= text.size();) {
    std::size_t end = text.find(':', start);
    if (end == std::string::npos) end = text.size();
    const std::string entry = text.substr(start, end - start);
    start = end + 1;
    if (entry.empty()) continue;
    std::error_code error;
    if (fs::is_directory(entry, error)) {
      std::vector<std::string> found;
      for (const auto& file : fs::directory_iterator(entry, error))
        if (file.path().extension() == ".so") found.push_back(file.path().string());
      std::sort(found.begin(), found.end());
      libraries.insert(libraries.end(), found.begin(), found.end());
    } else {
      libraries.push_back(entry);
    }
  }
  return libraries;
}

std::vector<std::string> loadedPlugins() {
  Loaded& state = loaded();
  std::lock_guard<std::mutex> lock(state.mutex);
  return state.paths;
}

}  // namespace prsls
