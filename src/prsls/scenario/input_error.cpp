#include "prsls/scenario/input_error.hpp"

#include "prsls/scenario/input_file.hpp"

namespace prsls {
namespace {

std::string formatMessage(const std::string& file, int line, const std::string& key,
                          const std::string& what) {
  std::string message = file.empty() ? std::string("command line") : file;
  if (line > 0) message += ":" + std::to_string(line);
  message += ": ";
  // A key or a value a user typed can be megabytes long: echo the start of it.
  if (!key.empty()) message += shortened(key, 120) + ": ";
  message += shortened(what, 400);
  // One line on stderr, whatever the parser below us put in its text.
  for (char& c : message)
    if (c == '\n' || c == '\r') c = ' ';
  return message;
}

}  // namespace

InputError::InputError(const std::string& file, int line, const std::string& key,
                       const std::string& what)
    : std::runtime_error(formatMessage(file, line, key, what)), file_(file), line_(line), key_(key), reason_(what) {}

}  // namespace prsls
