#include "output/output_folder.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "scenario/input_error.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

/// What prsls writes at the top of a result folder.
bool looksLikeResults(const fs::path& folder) {
  for (const char* name : {"summary.json", "comparison.json", "activation.json", "report.html", "sweep.csv", "design.json", "validation.json"})
    if (fs::exists(folder / name)) return true;
  return false;
}

}  // namespace

OutputFolder::OutputFolder(std::string path, bool force) : path_(std::move(path)) {
  fs::path target = fs::path(path_).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  path_ = target.string();
  std::error_code error;
  if (fs::exists(target, error)) {
    if (!fs::is_directory(target, error))
      throw InputError("", 0, "--out", "'" + path_ + "' exists and is not a folder");
    if (!force && !fs::is_empty(target, error) && !looksLikeResults(target))
      throw InputError("", 0, "--out",
                       "'" + path_ + "' holds files that are not prsls results; it would be replaced whole "
                       "(use --force to allow that)");
  }
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  fs::create_directories(parent);
  const std::string prefix = "." + target.filename().string() + ".staging.";
  for (const auto& entry : fs::directory_iterator(parent, error))
    if (entry.path().filename().string().rfind(prefix, 0) == 0) fs::remove_all(entry.path(), error);
  staging_ = (parent / (prefix + std::to_string(::getpid()))).string();
  fs::create_directories(staging_);
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

void OutputFolder::commit() {
  std::error_code error;
  if (fs::exists(path_, error)) {
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, path_.c_str(), RENAME_EXCHANGE) != 0)
      throw std::runtime_error("cannot replace " + path_ + ": " + std::strerror(errno));
    fs::remove_all(staging_, error);  // now the old results
  } else if (::rename(staging_.c_str(), path_.c_str()) != 0) {
    throw std::runtime_error("cannot create " + path_ + ": " + std::strerror(errno));
  }
  committed_ = true;
}

}  // namespace prsls
