#pragma once
/// @file
/// The statistics of a finished sweep, from its sweep.csv: per numeric column over the valid
/// cases, the count, mean, sample standard deviation (n − 1), extremes and percentiles (linear
/// interpolation between order statistics, numpy's default "type 7"); the share of landings
/// above a target speed with its Wilson score interval at 95 %; how the cases landed (during
/// the retraction, after the stroke, not at all); and Spearman's rank correlation of each varied
/// key with the impact speeds.
///
/// Memory stays flat in the number of cases: one pass over the file spills each numeric column
/// into a file of its own (binary doubles); each is then sorted by an external merge sort
/// (SortedRuns: runs of kStatisticsRunValues values on disk, merged as they are read) and its
/// statistics taken from the sorted stream in one pass. Spearman's ρ sorts the pairs by one
/// side, then by the other carrying the first side's rank, and sums the products of the ranks
/// as it goes: no column is ever held whole.

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "prsls/util/proportion.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

/// Values an external sort holds in memory at once, per column being described (runs of this
/// many go to disk): 1 MB of doubles, so a sweep of any size describes its columns in a few MB.
constexpr std::size_t kStatisticsRunValues = std::size_t{1} << 17;
/// Points a column keeps of its distribution (for its CDF), at most, besides its largest value.
constexpr std::size_t kDistributionPoints = 2000;

struct ColumnStatistics {
  long count = 0;
  double mean = 0, standardDeviation = 0, minimum = 0, maximum = 0;
  double p01 = 0, p05 = 0, p50 = 0, p95 = 0, p99 = 0;
  /// The sorted values at ranks 0, k, 2k, … below count, k = distributionStep =
  /// max(1, count / kDistributionPoints), then the largest: the column's distribution curve
  /// without the column.
  std::vector<double> distribution;
  std::size_t distributionStep = 1;
};

struct Exceedance {
  double limit = 0;  ///< in the column's unit
  long count = 0, of = 0;
  std::optional<double> probability;             ///< count/of, none when of is zero
  std::optional<std::pair<double, double>> ci95;  ///< Wilson score interval
};

struct SweepStatistics {
  long cases = 0, valid = 0, invalid = 0;
  double targetSpeedInS = 0;
  std::vector<std::string> variedColumns;  ///< the varied keys' columns, "<key> [<unit>]"
  std::vector<std::pair<std::string, ColumnStatistics>> metrics;  ///< sweep.csv's order
  std::map<std::string, Exceedance> exceedance;  ///< by metric (impact_speed_in_s, min_impact_speed_in_s)
  long retracting = 0, afterStroke = 0, noImpact = 0;
  /// Cases by outcome (soft, hard, hover, stalled, thrown_up, not_landed, invalid), every case.
  std::map<std::string, long> outcomes;
  /// Landings on a pad (sweep.csv's over_g and pad_bottomed_out columns, where it has them): how
  /// many cases landed on it, how many over the g limit, how many bottomed out.
  std::optional<long> landings;
  long overG = 0, bottomedOut = 0;
  /// Touchdowns whose tip-over margin is known (sweep.csv's tips_over column, where it has one):
  /// how many, how many tipped over, and how many tipped over or landed above the target.
  std::optional<long> tipOverJudged;
  long tippedOver = 0, hardOrTippedOver = 0;
  /// Of the cases that land above the target, how many after the stroke ended.
  long exceedingAfterStroke = 0;
  /// By metric, then varied column: Spearman's ρ (none when undefined).
  std::map<std::string, std::vector<std::pair<std::string, std::optional<double>>>> sensitivity;
};

/// The cells of a sweep.csv line (its cells hold no commas: sweepRow cleans its verdicts).
std::vector<std::string> splitCsv(const std::string& line);
/// The same as views into `line` (valid while it is), into `cells`: for reading a million rows
/// without a string per cell.
void splitCsv(std::string_view line, std::vector<std::string_view>& cells);
/// A cell's number, or NaN for an empty cell or text.
double cellValue(std::string_view cell);

/// Percentile p in [0, 1] of sorted values, numpy's linear interpolation ("type 7").
double percentile(const std::vector<double>& sorted, double p);
/// Spearman's rank correlation of paired values (ties take their mean rank), pairs with a NaN
/// left out; none when either side is constant or there are fewer than three pairs. The rank
/// sums are exact integers, so the figure does not depend on the order of the pairs.
std::optional<double> spearman(const std::vector<double>& x, const std::vector<double>& y);

/// The statistics of `csvPath` (a sweep.csv whose first `variedColumns` columns after `case` are
/// the varied keys), landings counted above `targetSpeedInS`. `scratch` is a folder for the
/// spilled columns and the sorts' runs (removed afterwards); `threads` describe columns side by
/// side, each sort holding `valuesPerRun` values in memory. Throws std::runtime_error when the
/// file cannot be read or the scratch folder written.
/// `wordColumns`: varied columns whose values are words (not described, not correlated).
SweepStatistics sweepStatistics(const std::string& csvPath, std::size_t variedColumns, double targetSpeedInS,
                                const std::string& scratch, int threads = 1,
                                std::size_t valuesPerRun = kStatisticsRunValues,
                                const std::vector<std::string>& wordColumns = {});

}  // namespace prsls

PRSLS_PUBLIC_END
