#pragma once
/// @file
/// The prsls command line, as a library function so tests can drive it. main() only forwards.

#include <iosfwd>
#include <string>
#include <vector>

namespace prsls::cli {

/// Exit codes: 0 done (a stalled run included), 2 bad input, 3 failure while running or writing.
enum ExitCode : int { kSuccess = 0, kBadInput = 2, kRunFailure = 3 };

/// Runs `prsls ARGS...` (args exclude the program name), printing to `out` and `err`.
int runCommandLine(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace prsls::cli
