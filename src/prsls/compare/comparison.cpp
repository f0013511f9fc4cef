#include "prsls/compare/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "prsls/results/history_columns.hpp"
#include "prsls/results/summary.hpp"

namespace prsls {
namespace {

constexpr std::size_t kSeed = 0, kConsistent = 1, kSimbody = 2;

std::size_t columnIndex(const std::string& name) {
  const auto& names = historyColumns();
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

/// Columns that do not describe the physics at a station: row counters and spacing.
bool comparable(const std::string& column) { return column != "step" && column != "dt_s"; }

}  // namespace

double relativeDifference(double a, double b) { return a == 0 ? b - a : (b - a) / std::abs(a); }

std::vector<double> resampleAtPistonDisplacement(const RunResult& run, double y) {
  const std::size_t pistonColumn = columnIndex("piston_disp_in");
  const auto& h = run.history;
  for (std::size_t i = 1; i < flightRowCount(run); ++i) {  // the flight's stations: a landing's piston may go back
    const double y0 = historyValue(h[i - 1], pistonColumn), y1 = historyValue(h[i], pistonColumn);
    if (!(y >= std::min(y0, y1) && y <= std::max(y0, y1)) || y0 == y1) continue;
    const double w = (y - y0) / (y1 - y0);
    std::vector<double> values(historyColumns().size());
    for (std::size_t c = 0; c < values.size(); ++c)
      values[c] = (1 - w) * historyValue(h[i - 1], c) + w * historyValue(h[i], c);
    return values;
  }
  return {};
}

Comparison compareRuns(std::vector<EngineRun> runs) {
  Comparison result;
  result.runs = std::move(runs);
  std::vector<std::vector<SummaryField>> summaries;
  for (const auto& r : result.runs) summaries.push_back(summaryFields(summarize(r.run)));
  for (const auto& fields : summaries)
    for (const SummaryField& field : fields)
      if (field.key == "end_reason") result.endReasons.push_back(std::get<std::string>(field.value));
  std::string verdicts;
  for (std::size_t i = 0; i < result.runs.size(); ++i)
    verdicts += (i ? ", " : "") + result.runs[i].label + " " + result.endReasons[i];
  if (std::adjacent_find(result.endReasons.begin(), result.endReasons.end(), std::not_equal_to<>()) !=
      result.endReasons.end())
    result.physicsDifference = "the engines reach different verdicts (" + verdicts +
                               "): they differ in what happens, not only in its numbers";
  else if (std::find(result.endReasons.begin(), result.endReasons.end(), "stalled") != result.endReasons.end())
    result.physicsDifference = "the piston stalls in every engine (" + verdicts +
                               "); the analytic engines stop at the stall, while the Simbody engine lets the piston "
                               "fall back and runs on to max_time, so what follows the stall differs by physics, not "
                               "numerics";
  // Every metric with a number in the first run, side by side (NaN where another has none).
  for (std::size_t k = 0; k < summaries.front().size(); ++k) {
    const SummaryField& field = summaries.front()[k];
    if (!field.number()) continue;
    MetricComparison metric{field.key, {}};
    for (const auto& fields : summaries) {
      const double* value = fields[k].number();
      metric.values.push_back(value ? *value : std::nan(""));
    }
    result.metrics.push_back(metric);
  }

  // Common stations: the consistent run's own, inside every run's travel.
  const auto& names = historyColumns();
  for (const auto& name : names)
    if (comparable(name)) result.columns.push_back({name, 0, 0, 0});
  const std::size_t pistonColumn = columnIndex("piston_disp_in");
  const RunResult& consistent = result.runs[kConsistent].run;
  for (std::size_t row = 0; row < flightRowCount(consistent); ++row) {
    const Station& station = consistent.history[row];
    const double y = historyValue(station, pistonColumn);
    const auto seed = resampleAtPistonDisplacement(result.runs[kSeed].run, y);
    const auto simbody = resampleAtPistonDisplacement(result.runs[kSimbody].run, y);
    if (seed.empty() || simbody.empty()) continue;
    ++result.commonStations;
    for (auto& deviation : result.columns) {
      const std::size_t c = columnIndex(deviation.column);
      const double reference = historyValue(station, c);
      deviation.scale = std::max(deviation.scale, std::abs(reference));
      deviation.numerical = std::max(deviation.numerical, std::abs(simbody[c] - reference));
      deviation.formulation = std::max(deviation.formulation, std::abs(seed[c] - reference));
    }
  }
  return result;
}

}  // namespace prsls
