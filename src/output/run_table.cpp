#include "prsls/output/run_table.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "prsls/output/run_files.hpp"
#include "prsls/scenario/input_error.hpp"

namespace prsls {
namespace {

std::string labelOf(const nlohmann::ordered_json& summary) {
  return summary.value("scenario", std::string("run")) + " (" + summary.value("engine", std::string("?")) + ", " +
         summary.value("formulation", std::string("?")) + ")";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot be read (is it a prsls result folder?)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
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
  for (std::size_t c = 0; c < names.size(); ++c) {
    auto& values = table.columns[names[c]];
    for (const Station& s : run.history) values.push_back(historyValue(s, c));
  }
  return table;
}

RunTable readRunTable(const std::string& directory) {
  RunTable table;
  const std::string summaryPath = directory + "/summary.json";
  try {
    table.summary = nlohmann::ordered_json::parse(slurp(summaryPath));
  } catch (const nlohmann::json::exception& error) {
    throw InputError(summaryPath, 0, "", std::string("not valid JSON: ") + error.what());
  }
  table.label = labelOf(table.summary);
  const std::string historyPath = directory + "/history.csv";
  std::istringstream csv(slurp(historyPath));
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> names;
  for (std::istringstream header(line); std::getline(header, line, ',');) names.push_back(line);
  if (names.empty()) throw InputError(historyPath, 1, "", "expected a header of column names");
  int row = 1;
  while (std::getline(csv, line)) {
    ++row;
    std::istringstream fields(line);
    std::string field;
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (!std::getline(fields, field, ','))
        throw InputError(historyPath, row, names[c], "missing value (" + std::to_string(names.size()) + " columns expected)");
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      if (end == field.c_str() || *end != '\0') throw InputError(historyPath, row, names[c], "not a number: '" + field + "'");
      table.columns[names[c]].push_back(value);
    }
  }
  return table;
}

}  // namespace prsls
