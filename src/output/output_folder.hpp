#pragma once
/// @file
/// Result folders are replaced whole, never mixed: a command writes into a hidden staging
/// folder beside the target and commit() swaps it in with one atomic rename (Linux
/// RENAME_EXCHANGE). An interrupted command (SIGINT, SIGTERM, a crash) leaves the previous
/// folder as it was; its staging folder is removed by the next command on the same target.
/// A non-empty folder that is not a prsls result is refused unless forced, so `--out ~` cannot
/// replace a home directory.

#include <string>

namespace prsls {

class OutputFolder {
public:
  /// Throws InputError (key "--out") when `path` holds something other than prsls results and
  /// `force` is false.
  OutputFolder(std::string path, bool force);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Where to write now.
  const std::string& staging() const { return staging_; }
  /// The folder the results end up in.
  const std::string& path() const { return path_; }
  /// Swaps the staging folder in; the old folder, if any, is removed.
  void commit();

private:
  std::string path_;
  std::string staging_;
  bool committed_ = false;
};

}  // namespace prsls
