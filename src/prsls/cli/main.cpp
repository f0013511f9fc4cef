// The prsls program: the table of subcommands (command.hpp) on a CLI11 parser, and the exit
// codes. Everything else is in the library and in the subcommands' own files.

#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "prsls/version.hpp"
#include "prsls/cli/command.hpp"
#include "prsls/multibody/plugins.hpp"
#include "prsls/scenario/input_error.hpp"


namespace {

using namespace prsls::cli;

/// Edit distance, for "did you mean".
std::size_t distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// The closest of `known` to `typed`, if it is close enough to be what was meant.
std::string nearest(const std::string& typed, const std::vector<std::string>& known) {
  std::string best;
  std::size_t bestDistance = 3;
  for (const auto& candidate : known) {
    const std::size_t d = distance(typed, candidate);
    if (d < bestDistance || (d == bestDistance && best.empty() && candidate.rfind(typed, 0) == 0)) {
      best = candidate;
      bestDistance = d;
    }
    if (candidate.rfind(typed, 0) == 0 && best.empty()) best = candidate;
  }
  return best;
}

/// "did you mean ..." for an unknown subcommand or option in `args`.
std::string suggestion(const CLI::App& app, const std::vector<std::string>& args) {
  std::vector<std::string> subcommands;
  for (const CLI::App* sub : app.get_subcommands({})) subcommands.push_back(sub->get_name());
  if (!args.empty() && args.front().rfind("-", 0) != 0 &&
      std::find(subcommands.begin(), subcommands.end(), args.front()) == subcommands.end()) {
    const std::string near = nearest(args.front(), subcommands);
    return near.empty() ? "" : "; did you mean '" + near + "'?";
  }
  const CLI::App* command = nullptr;
  for (const CLI::App* sub : app.get_subcommands({}))
    if (!args.empty() && sub->get_name() == args.front()) command = sub;
  if (!command) return "";
  std::vector<std::string> options;
  for (const CLI::Option* option : command->get_options())
    for (const auto& name : option->get_lnames()) options.push_back("--" + name);
  for (const auto& arg : args) {
    if (arg.rfind("--", 0) != 0) continue;
    const std::string name = arg.substr(0, arg.find('='));
    if (std::find(options.begin(), options.end(), name) != options.end()) continue;
    const std::string near = nearest(name, options);
    if (!near.empty()) return "; did you mean '" + near + "'?";
  }
  return "";
}

/// A bash completion script for `app`: subcommands, then each one's options, else file names.
/// `source <(prsls completion)`, or save it under /etc/bash_completion.d/.
std::string bashCompletion(const CLI::App& app) {
  std::string commands = "help completion", cases;
  for (const CLI::App* sub : app.get_subcommands({})) {
    commands += " " + sub->get_name();
    std::string options = "--help";
    for (const CLI::Option* option : sub->get_options())
      for (const auto& name : option->get_lnames()) options += " --" + name;
    cases += "    " + sub->get_name() + ") options=\"" + options + "\" ;;\n";
  }
  return "# bash completion for prsls: source <(prsls completion)\n"
         "_prsls() {\n"
         "  local current=${COMP_WORDS[COMP_CWORD]} options=\"\"\n"
         "  if [ \"$COMP_CWORD\" -eq 1 ]; then\n"
         "    COMPREPLY=($(compgen -W \"" + commands + " --help --version\" -- \"$current\"))\n"
         "    return\n"
         "  fi\n"
         "  case \"${COMP_WORDS[1]}\" in\n" + cases +
         "    help) options=\"" + commands + "\" ;;\n"
         "  esac\n"
         "  if [[ \"$current\" == -* || \"${COMP_WORDS[1]}\" == help ]]; then\n"
         "    COMPREPLY=($(compgen -W \"$options\" -- \"$current\"))\n"
         "  else\n"
         "    COMPREPLY=($(compgen -f -- \"$current\"))\n"
         "  fi\n"
         "}\n"
         "complete -o filenames -F _prsls prsls\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  CLI::App app{"prsls: parachute retraction soft landing simulator", "prsls"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("prsls ") + PRSLS_VERSION_STRING);
  app.footer("Also: prsls help [COMMAND] (a command's options), prsls completion (bash: source <(prsls completion))");
  // Extensions: libraries of force types, loaded before any model is read (multibody/plugins.hpp).
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins,
                 "Load force types from a shared library (repeatable; also PRSLS_PLUGIN_PATH, colon-separated "
                 "libraries or folders)")
      ->type_name("LIB");
  app.fallthrough();  // --plugin may follow the command, as the other options do
  std::vector<std::pair<CLI::App*, Action>> actions;
  for (const Command& command : commandTable()) {
    CLI::App* sub = app.add_subcommand(command.name, command.help);
    actions.emplace_back(sub, command.define(*sub));
  }
  // `prsls help [COMMAND]` and `prsls completion`: what a user types before reading --help.
  if (!args.empty() && args.front() == "help") {
    if (args.size() == 1) {
      std::cout << app.help();
      return kSuccess;
    }
    for (const CLI::App* sub : app.get_subcommands({}))
      if (sub->get_name() == args[1]) {
        std::cout << sub->help();
        return kSuccess;
      }
    std::cerr << "prsls: help: no command '" << args[1] << "'" << suggestion(app, {args[1]}) << " (see prsls --help)\n";
    return kBadInput;
  }
  if (args.size() == 1 && args.front() == "completion") {
    std::cout << bashCompletion(app);
    return kSuccess;
  }
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return kSuccess;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return kSuccess;
  } catch (const CLI::CallForVersion&) {
    std::cout << "prsls " << PRSLS_VERSION_STRING << '\n';
    return kSuccess;
  } catch (const CLI::ParseError& error) {
    std::cerr << "prsls: " << error.what() << suggestion(app, args) << " (see prsls --help)\n";
    return kBadInput;
  }
  std::string commandText = "prsls";
  for (const auto& arg : args) commandText += " " + (arg.find(' ') == std::string::npos ? arg : "'" + arg + "'");
  const Invocation io{std::cout, std::cerr, commandText, ::isatty(STDERR_FILENO) != 0};
  try {
    std::vector<std::string> libraries = prsls::pluginsFromEnvironment();
    libraries.insert(libraries.end(), plugins.begin(), plugins.end());
    for (const std::string& library : libraries) prsls::loadPlugin(library);
    for (const auto& [sub, action] : actions)
      if (sub->parsed()) return action(io);
  } catch (const prsls::InputError& error) {
    std::cerr << "prsls: " << error.what() << '\n';
    return kBadInput;
  } catch (const std::exception& error) {
    std::cerr << "prsls: " << error.what() << '\n';
    return kRunFailure;
  }
  return kSuccess;
}
