#include "prsls/output/run_table.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <cstdlib>
#include <set>
#include <stdexcept>

#include "prsls/output/detail/history_rows.hpp"
#include "prsls/output/run_files.hpp"
#include "prsls/results/history_columns.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/input_file.hpp"
#include "prsls/scenario/detail/text.hpp"

namespace prsls {
namespace {

/// What `prsls plot` reads of a result folder, at most: a summary is a few kB, a history a
/// million rows (kMaxHistoryRows) of some forty numbers.
constexpr std::size_t kMaxSummaryBytes = 1u << 20;          // 1 MiB
constexpr std::size_t kMaxHistoryBytes = std::size_t{1} << 30;  // 1 GiB
constexpr long kMaxHistoryRowsRead = 2000000;
constexpr int kMaxJsonDepth = 16;

std::string labelOf(const nlohmann::ordered_json& summary) {
  return summary.value("scenario", std::string("run")) + " (" + summary.value("engine", std::string("?")) + ", " +
         summary.value("formulation", std::string("?")) + ")";
}

/// The summary of a result folder, checked as an input: a JSON object whose texts are one line
/// each (they become plot labels) and whose numbers are finite.
nlohmann::ordered_json readSummary(const std::string& path) {
  const std::string text = readInputFile(path, "summary", kMaxSummaryBytes);
  if (const auto bad = firstInvalidUtf8(text)) throw InputError(path, lineAt(text, *bad), "", "not UTF-8 text");
  // Nesting bounded before the parser sees it (a summary nests two deep).
  int depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\') ++i;
      else if (c == '"') inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxJsonDepth) throw InputError(path, lineAt(text, i), "", "nested deeper than a summary is");
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  nlohmann::ordered_json summary;
  try {
    summary = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    throw InputError(path, lineAt(text, error.byte > 0 ? error.byte - 1 : 0), "", "not valid JSON (is it a prsls result folder?)");
  }
  if (!summary.is_object()) throw InputError(path, 1, "", "expected a JSON object of summary values, got " + std::string(summary.type_name()));
  for (const char* key : {"scenario", "engine", "formulation"}) {
    const auto found = summary.find(key);
    if (found == summary.end() || !found->is_string())
      throw InputError(path, 0, key, "expected a text (the run's label), got " +
                                         std::string(found == summary.end() ? "nothing" : found->type_name()));
    const std::string& value = found->get_ref<const std::string&>();
    if (const auto bad = firstControlCharacter(value))
      throw InputError(path, 0, key, describeControlCharacter(value, *bad) + " is not allowed in a label");
  }
  return summary;
}

}  // namespace

const std::vector<double>& RunTable::column(const std::string& name) const {
  const auto found = columns.find(name);
  if (found == columns.end()) throw std::out_of_range("no column " + name + " in " + label);
  return found->second;
}

RunTable tableFromRun(const RunResult& run, const Summary& summary) {
  RunTable table;
  table.summary = summaryJson(summary);
  table.label = labelOf(table.summary);
  const auto names = historyColumns(run);
  std::vector<std::vector<double>*> columns;
  for (const std::string& name : names) columns.push_back(&table.columns[name]);
  forEachHistoryRow(run, [&](const Station& s) {
    for (std::size_t c = 0; c < names.size(); ++c) columns[c]->push_back(historyValue(run, s, c));
  });
  return table;
}

RunTable readRunTable(const std::string& directory) {
  RunTable table;
  table.summary = readSummary(directory + "/summary.json");
  table.label = labelOf(table.summary);
  const std::string historyPath = directory + "/history.csv";
  const std::string text = readInputFile(historyPath, "history", kMaxHistoryBytes);
  std::size_t at = 0;
  const auto nextLine = [&](std::string& line) {
    if (at >= text.size()) return false;
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    line.assign(text, at, end - at);
    at = end + 1;
    return true;
  };
  std::string line;
  nextLine(line);
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (std::size_t from = 0; from <= line.size();) {
    std::size_t comma = line.find(',', from);
    if (comma == std::string::npos) comma = line.size();
    const std::string name = line.substr(from, comma - from);
    if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
      throw InputError(historyPath, 1, "", "expected a header of column names (lower case, digits, _), got '" +
                                               shortened(name, 40) + "'");
    if (!seen.insert(name).second) throw InputError(historyPath, 1, name, "a column named twice");
    names.push_back(name);
    from = comma + 1;
  }
  for (const std::string& required : historyColumns())
    if (!seen.count(required)) throw InputError(historyPath, 1, required, "missing column (is it a prsls history?)");
  std::vector<std::vector<double>*> columns;
  for (const std::string& name : names) columns.push_back(&table.columns[name]);
  long row = 1;
  while (nextLine(line)) {
    if (line.empty() && at >= text.size()) break;  // the last line's end
    if (++row > kMaxHistoryRowsRead + 1)
      throw InputError(historyPath, static_cast<int>(row), "", "more than " + std::to_string(kMaxHistoryRowsRead) + " rows");
    std::size_t from = 0;
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (from > line.size())
        throw InputError(historyPath, static_cast<int>(row), names[c],
                         "missing value (" + std::to_string(names.size()) + " columns expected)");
      std::size_t comma = line.find(',', from);
      if (comma == std::string::npos) comma = line.size();
      const std::string field = line.substr(from, comma - from);
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(value))
        throw InputError(historyPath, static_cast<int>(row), names[c], "expected a finite number, got '" + shortened(field, 40) + "'");
      columns[c]->push_back(value);
      from = comma + 1;
    }
    if (from <= line.size())
      throw InputError(historyPath, static_cast<int>(row), "", "more values than the header's " + std::to_string(names.size()) + " columns");
  }
  if (row < 2) throw InputError(historyPath, 2, "", "expected at least one row");
  return table;
}

bool isActivationFolder(const std::string& directory) {
  std::error_code error;
  return std::filesystem::exists(std::filesystem::path(directory) / "activation.json", error);
}

ActivationTable readActivationTable(const std::string& directory) {
  ActivationTable table;
  const std::string jsonPath = directory + "/activation.json";
  const nlohmann::ordered_json json = readSummary(jsonPath);  // the same checks: an object with its labels
  table.label = json.value("scenario", std::string("study")) + " (" + json.value("engine", std::string("?")) + ", " +
                json.value("formulation", std::string("?")) + ")";
  const std::string csvPath = directory + "/activation.csv";
  const std::string text = readInputFile(csvPath, "activation curve", kMaxHistoryBytes);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (line.rfind("activation_height_in,impact_speed_in_s,", 0) != 0)
    throw InputError(csvPath, 1, "", "expected activation.csv's header (activation_height_in,impact_speed_in_s,...)");
  for (int row = 2; std::getline(in, line) && row <= kMaxHistoryRowsRead; ++row) {
    if (line.empty()) continue;
    std::istringstream cells(line);
    std::string height, speed;
    std::getline(cells, height, ',');
    std::getline(cells, speed, ',');
    char *endHeight = nullptr, *endSpeed = nullptr;
    const double h = std::strtod(height.c_str(), &endHeight), v = std::strtod(speed.c_str(), &endSpeed);
    if (height.empty() || speed.empty() || *endHeight != '\0' || *endSpeed != '\0' || !std::isfinite(h) || !std::isfinite(v))
      throw InputError(csvPath, row, "", "expected a height and a speed, finite numbers");
    table.heightsIn.push_back(h);
    table.speedsInS.push_back(v);
  }
  if (table.heightsIn.empty()) throw InputError(csvPath, 2, "", "expected at least one row");
  return table;
}

}  // namespace prsls
