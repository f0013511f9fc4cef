#pragma once
/// @file
/// A run's history as a table of named columns in output units: what plots and reports draw,
/// whether the run is in memory or read back from a result folder.

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "prsls/results/run_result.hpp"
#include "prsls/results/summary.hpp"

namespace prsls {

struct RunTable {
  std::string label;  ///< "scenario (engine, formulation)"
  std::map<std::string, std::vector<double>> columns;
  nlohmann::ordered_json summary;

  const std::vector<double>& column(const std::string& name) const;
};

RunTable tableFromRun(const RunResult& run, const Summary& summary);
/// Reads DIR/history.csv and DIR/summary.json. Throws InputError naming the file.
RunTable readRunTable(const std::string& directory);

}  // namespace prsls
