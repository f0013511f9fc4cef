#include "prsls/output/output_folder.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "prsls/output/atomic_file.hpp"
#include "prsls/scenario/input_error.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

constexpr const char* kLockFile = ".lock";

[[noreturn]] void refuse(const std::string& what) { throw InputError("", 0, "--out", what); }

/// Every entry under `folder`, relative, directories with a trailing '/', sorted.
std::vector<std::string> entriesUnder(const fs::path& folder) {
  std::vector<std::string> entries;
  std::error_code error;
  for (fs::recursive_directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    std::string relative = fs::relative(it->path(), folder, error).generic_string();
    if (it->is_directory(error) && !it->is_symlink(error)) relative += '/';
    entries.push_back(relative);
  }
  std::sort(entries.begin(), entries.end());
  return entries;
}

/// The first entry of `folder` that its manifest does not list (so not written by prsls), or "".
std::string firstForeignEntry(const fs::path& folder) {
  std::set<std::string> listed{OutputFolder::kManifest};
  std::ifstream manifest(folder / OutputFolder::kManifest);
  bool hasManifest = static_cast<bool>(manifest);
  std::string line;
  if (hasManifest && std::getline(manifest, line) && line.rfind("prsls result folder", 0) == 0) {
    while (std::getline(manifest, line)) listed.insert(line);
  } else {
    hasManifest = false;
  }
  for (const std::string& entry : entriesUnder(folder))
    if (!listed.count(entry)) return hasManifest ? entry : entry + " (the folder has no " + OutputFolder::kManifest +
                                                              " manifest: prsls did not write it, or an older prsls did)";
  return "";
}

bool isWithin(const fs::path& inner, const fs::path& outer) {
  const auto [end, _] = std::mismatch(outer.begin(), outer.end(), inner.begin(), inner.end());
  return end == outer.end();
}

}  // namespace

OutputFolder::OutputFolder(std::string path, Options options)
    : shown_(std::move(path)), force_(options.force), resumable_(options.resumable) {
  if (shown_.empty()) refuse("expected a folder, got an empty path");
  std::error_code error;
  fs::path target = fs::absolute(shown_, error).lexically_normal();
  if (error) refuse("'" + shown_ + "' is not a usable path: " + error.message());
  if (target.filename().empty()) target = target.parent_path();
  // Through a symbolic link to where it points; a link to nothing is refused, never replaced.
  if (fs::is_symlink(fs::symlink_status(target, error))) {
    const fs::path resolved = fs::canonical(target, error);
    if (error) refuse("'" + shown_ + "' is a symbolic link to nothing that exists (" + error.message() + ")");
    target = resolved;
  } else {
    target = fs::weakly_canonical(target, error);
    if (error) refuse("'" + shown_ + "' is not a usable path: " + error.message());
  }
  target_ = target.string();
  const fs::path here = fs::current_path(error);
  if (!target.has_relative_path()) refuse("'" + shown_ + "' is the file system's root");
  if (!error && isWithin(here, target))
    refuse("'" + shown_ + "' is the current folder or holds it; it would be replaced whole (name a folder of its own)");
  if (fs::exists(target, error)) {
    if (!fs::is_directory(target, error)) refuse("'" + shown_ + "' exists and is not a folder");
    if (!force_)
      if (const std::string foreign = firstForeignEntry(target); !foreign.empty())
        refuse("'" + shown_ + "' holds '" + foreign + "', which prsls did not write; the folder would be replaced "
               "whole (use --force to allow that)");
  }
  const fs::path parent = target.parent_path();
  fs::create_directories(parent, error);
  if (error) refuse("cannot create '" + parent.string() + "': " + error.message());
  const std::string name = target.filename().string();
  const std::string prefix = "." + name + ".staging.";
  for (const auto& entry : fs::directory_iterator(parent, error))
    if (entry.path().filename().string().rfind(prefix, 0) == 0) fs::remove_all(entry.path(), error);
  if (!resumable_) {
    staging_ = (parent / (prefix + std::to_string(::getpid()))).string();
    fs::create_directories(staging_, error);
    if (error) refuse("cannot create '" + staging_ + "': " + error.message());
    return;
  }
  staging_ = (parent / ("." + name + ".resumable")).string();
  fs::create_directories(staging_, error);
  if (error) refuse("cannot create '" + staging_ + "': " + error.message());
  lock_ = ::open((fs::path(staging_) / kLockFile).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_ < 0) refuse("cannot lock '" + staging_ + "': " + std::strerror(errno));
  if (::flock(lock_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_);
    lock_ = -1;
    refuse("another prsls is writing '" + shown_ + "' (its staging folder " + staging_ + " is locked)");
  }
  for (const auto& entry : fs::directory_iterator(staging_, error)) {
    if (entry.path().filename() == kLockFile) continue;
    if (options.resume)
      resumed_ = true;
    else
      fs::remove_all(entry.path(), error);
  }
}

OutputFolder::~OutputFolder() {
  if (lock_ >= 0) ::close(lock_);
  if (committed_ || resumable_) return;  // a resumable run's files wait for its --resume
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

void OutputFolder::commit() {
  std::error_code error;
  if (fs::exists(target_, error) && !force_)
    if (const std::string foreign = firstForeignEntry(target_); !foreign.empty())
      throw InputError("", 0, "--out",
                       "'" + shown_ + "' gained '" + foreign + "' while prsls worked; nothing was replaced (the new "
                       "results are in " + staging_ + ")");
  if (resumable_) fs::remove(fs::path(staging_) / kLockFile, error);
  std::ostringstream manifest;
  manifest << "prsls result folder: every entry below was written by prsls; a folder holding anything else is not "
              "replaced without --force\n";
  for (const std::string& entry : entriesUnder(staging_))
    if (entry != kManifest) manifest << entry << '\n';
  writeFileAtomically((fs::path(staging_) / kManifest).string(), manifest.str());
  if (fs::exists(target_, error)) {
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0)
      throw std::runtime_error("cannot replace " + shown_ + ": " + std::strerror(errno));
    fs::remove_all(staging_, error);  // now the old results
  } else if (::rename(staging_.c_str(), target_.c_str()) != 0) {
    throw std::runtime_error("cannot create " + shown_ + ": " + std::strerror(errno));
  }
  committed_ = true;
}

}  // namespace prsls
