#pragma once
/// @file
/// The command line's table of subcommands. Each subcommand lives in a file of its own
/// (<name>_command.cpp): it adds its options to the parser and returns what runs once they are
/// parsed. main.cpp only builds the parser from the table, parses, and maps errors to exit codes.

#include <CLI/CLI.hpp>

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace prsls::cli {

/// Exit codes: 0 done (a stalled run included), 2 bad input, 3 failure while running or writing.
enum ExitCode : int { kSuccess = 0, kBadInput = 2, kRunFailure = 3 };

/// What a subcommand runs with.
struct Invocation {
  std::ostream& out;
  std::ostream& err;
  std::string commandText;  ///< as typed, for reports
  bool terminal = false;    ///< stderr is a terminal: progress may be drawn there
};

using Action = std::function<int(const Invocation&)>;

struct Command {
  std::string name, help;
  /// Adds the subcommand's options to `parser`; returns what runs once they are parsed.
  std::function<Action(CLI::App& parser)> define;
};

Command runCommand();
Command compareCommand();
Command activationCommand();
Command plotCommand();
Command sweepCommand();
Command designCommand();
Command validateCommand();
Command chartCommand();
Command cushionCommand();

/// Every subcommand, in the order `prsls --help` lists them.
inline std::vector<Command> commandTable() {
  return {runCommand(),    compareCommand(), activationCommand(), plotCommand(),
          sweepCommand(),  designCommand(),  chartCommand(),  cushionCommand(),      validateCommand()};
}

}  // namespace prsls::cli
