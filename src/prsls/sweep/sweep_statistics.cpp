#include "prsls/sweep/sweep_statistics.hpp"

#include "prsls/sweep/detail/sorted_runs.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>

namespace prsls {
namespace {

namespace fs = std::filesystem;

const double kMissing = std::numeric_limits<double>::quiet_NaN();

/// Where percentile p of n sorted values lies: between ranks `lower` and lower + 1, `fraction`
/// of the way (numpy's "type 7"); at the largest when lower is the last rank.
struct PercentilePlace {
  std::size_t lower;
  double fraction;
  bool largest;
};
PercentilePlace percentilePlace(std::size_t n, double p) {
  const double h = (static_cast<double>(n) - 1) * p;
  const auto lower = static_cast<std::size_t>(std::floor(h));
  if (lower + 1 >= n) return {n - 1, 0.0, true};
  return {lower, h - static_cast<double>(lower), false};
}
template <typename ValueAt>
double percentileOf(std::size_t n, double p, ValueAt at) {
  const PercentilePlace place = percentilePlace(n, p);
  if (place.largest) return at(n - 1);
  return at(place.lower) + place.fraction * (at(place.lower + 1) - at(place.lower));
}

constexpr double kPercentiles[] = {0.01, 0.05, 0.50, 0.95, 0.99};

/// The statistics of sorted values, in one pass over them.
ColumnStatistics describeSorted(const SortedRuns<double>& sorted) {
  ColumnStatistics c;
  const std::size_t n = sorted.size();
  c.count = static_cast<long>(n);
  if (n == 0) return c;
  // The ranks whose values the percentiles and the distribution need, in order.
  c.distributionStep = std::max<std::size_t>(1, n / kDistributionPoints);
  std::vector<std::size_t> wanted;
  for (std::size_t i = 0; i < n; i += c.distributionStep) wanted.push_back(i);
  for (double p : kPercentiles) {
    const PercentilePlace place = percentilePlace(n, p);
    wanted.push_back(place.lower);
    if (!place.largest) wanted.push_back(place.lower + 1);
  }
  wanted.push_back(n - 1);
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  std::vector<double> atWanted(wanted.size());
  // Mean and spread by Welford's recurrence over the sorted values: stable for a million values.
  double mean = 0, squares = 0;
  std::size_t rank = 0, w = 0;
  auto reader = sorted.read();
  for (double v; reader.next(v); ++rank) {
    if (rank == 0) c.minimum = v;
    c.maximum = v;
    const double delta = v - mean;
    mean += delta / static_cast<double>(rank + 1);
    squares += delta * (v - mean);
    if (w < wanted.size() && wanted[w] == rank) atWanted[w++] = v;
  }
  c.mean = mean;
  c.standardDeviation = n > 1 ? std::sqrt(squares / static_cast<double>(n - 1)) : 0.0;
  const auto at = [&](std::size_t r) {
    return atWanted[static_cast<std::size_t>(std::lower_bound(wanted.begin(), wanted.end(), r) - wanted.begin())];
  };
  c.p01 = percentileOf(n, 0.01, at);
  c.p05 = percentileOf(n, 0.05, at);
  c.p50 = percentileOf(n, 0.50, at);
  c.p95 = percentileOf(n, 0.95, at);
  c.p99 = percentileOf(n, 0.99, at);
  for (std::size_t i = 0; i < n; i += c.distributionStep) c.distribution.push_back(at(i));
  c.distribution.push_back(c.maximum);
  return c;
}

/// Each value of a spilled column, read a block at a time.
template <typename Visit>
void forEachValue(const fs::path& file, Visit visit) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  constexpr std::size_t kBlock = 8192;
  std::vector<double> block(kBlock);
  for (;;) {
    in.read(reinterpret_cast<char*>(block.data()), static_cast<std::streamsize>(kBlock * sizeof(double)));
    const auto count = static_cast<std::size_t>(in.gcount()) / sizeof(double);
    for (std::size_t i = 0; i < count; ++i) visit(block[i]);
    if (count < kBlock) return;
  }
}

/// Each case's values of two spilled columns, side by side.
template <typename Visit>
void forEachPair(const fs::path& first, const fs::path& second, Visit visit) {
  std::ifstream a(first, std::ios::binary), b(second, std::ios::binary);
  if (!a || !b) throw std::runtime_error("cannot read " + (a ? second : first).string());
  constexpr std::size_t kBlock = 8192;
  std::vector<double> x(kBlock), y(kBlock);
  for (;;) {
    a.read(reinterpret_cast<char*>(x.data()), static_cast<std::streamsize>(kBlock * sizeof(double)));
    b.read(reinterpret_cast<char*>(y.data()), static_cast<std::streamsize>(kBlock * sizeof(double)));
    const auto count = static_cast<std::size_t>(std::min(a.gcount(), b.gcount())) / sizeof(double);
    for (std::size_t i = 0; i < count; ++i) visit(x[i], y[i]);
    if (count < kBlock) return;
  }
}

/// Calls visit(record, centredRank) for the records of `sorted` in order, where centredRank is
/// twice the record's rank less (n + 1), ranks counted from 1 and ties sharing their mean: an
/// integer in [1 − n, n − 1] that sums of ranks' products keep exact. Two readers walk the
/// runs: one ahead to find where a tie ends, one behind to hand out its records.
template <typename Record, typename Less, typename Visit>
void forEachCentredRank(const SortedRuns<Record, Less>& sorted, Less less, Visit visit) {
  const auto n = static_cast<std::int64_t>(sorted.size());
  auto ahead = sorted.read(), behind = sorted.read();
  Record first{}, next{}, record{};
  bool more = ahead.next(first);
  std::int64_t rank = 0;  // of the tie's first record, from 0
  while (more) {
    std::int64_t tie = 1;
    while ((more = ahead.next(next)) && !less(first, next)) ++tie;  // sorted: not less is equal
    const std::int64_t centred = 2 * rank + tie - n;
    for (std::int64_t k = 0; k < tie; ++k)
      if (behind.next(record)) visit(record, centred);
    rank += tie;
    first = next;
  }
}

/// Spearman's ρ of pairs added one at a time, by two external sorts.
class RankCorrelation {
 public:
  RankCorrelation(const fs::path& scratch, const std::string& stem, std::size_t pairsPerRun)
      : scratch_(scratch), stem_(stem), pairsPerRun_(pairsPerRun), byFirst_(scratch, stem + ".x", pairsPerRun) {}

  void add(double x, double y) {
    if (!std::isnan(x) && !std::isnan(y)) byFirst_.add({x, y});
  }

  std::optional<double> value() {
    byFirst_.seal();
    const auto n = byFirst_.size();
    if (n < 3) return std::nullopt;
    // The sums are of products of integers under 2n in size: exact in 128 bits for any sweep.
    __extension__ using Exact = __int128;
    Exact sxx = 0, syy = 0, sxy = 0;
    SortedRuns<Ranked, BySecond> bySecond(scratch_, stem_ + ".y", pairsPerRun_);
    forEachCentredRank(byFirst_, ByFirst{}, [&](const Pair& p, std::int64_t rx) {
      sxx += static_cast<Exact>(rx) * rx;
      bySecond.add({p.y, rx});
    });
    bySecond.seal();
    forEachCentredRank(bySecond, BySecond{}, [&](const Ranked& r, std::int64_t ry) {
      syy += static_cast<Exact>(ry) * ry;
      sxy += static_cast<Exact>(r.rankOfFirst) * ry;
    });
    if (sxx <= 0 || syy <= 0) return std::nullopt;
    return static_cast<double>(sxy) / std::sqrt(static_cast<double>(sxx) * static_cast<double>(syy));
  }

 private:
  struct Pair {
    double x, y;
  };
  struct ByFirst {
    bool operator()(const Pair& a, const Pair& b) const { return a.x < b.x; }
  };
  struct Ranked {
    double y;
    std::int64_t rankOfFirst;  ///< the pair's centred rank by x
  };
  struct BySecond {
    bool operator()(const Ranked& a, const Ranked& b) const { return a.y < b.y; }
  };
  fs::path scratch_;
  std::string stem_;
  std::size_t pairsPerRun_;
  SortedRuns<Pair, ByFirst> byFirst_;
};

/// Runs `tasks` on `threads` threads (the caller's among them), the first failure rethrown.
void sideBySide(const std::vector<std::function<void()>>& tasks, int threads) {
  std::atomic<std::size_t> next{0};
  std::mutex failure;
  std::exception_ptr failed;
  const auto work = [&] {
    try {
      for (std::size_t i; (i = next++) < tasks.size();) tasks[i]();
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure);
      if (!failed) failed = std::current_exception();
      next = tasks.size();
    }
  };
  std::vector<std::thread> helpers;
  for (int t = 1; t < threads && static_cast<std::size_t>(t) < tasks.size(); ++t) helpers.emplace_back(work);
  work();
  for (auto& helper : helpers) helper.join();
  if (failed) std::rethrow_exception(failed);
}

}  // namespace

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
    cells.push_back(line.substr(start, comma - start));
  cells.push_back(line.substr(start));
  return cells;
}

void splitCsv(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t start = 0;
  for (std::size_t comma; (comma = line.find(',', start)) != std::string_view::npos; start = comma + 1)
    cells.push_back(line.substr(start, comma - start));
  cells.push_back(line.substr(start));
}

double cellValue(std::string_view cell) {
  if (cell.empty()) return kMissing;
  double value = 0;
  const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  return error == std::errc() && end == cell.data() + cell.size() ? value : kMissing;
}

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kMissing;
  return percentileOf(sorted.size(), p, [&](std::size_t rank) { return sorted[rank]; });
}

std::optional<double> spearman(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) return std::nullopt;
  // Runs as long as the pairs: all in memory, so no folder is ever written.
  RankCorrelation rho(fs::path(), "spearman", x.size());
  for (std::size_t i = 0; i < x.size(); ++i) rho.add(x[i], y[i]);
  return rho.value();
}

SweepStatistics sweepStatistics(const std::string& csvPath, std::size_t variedColumns, double targetSpeedInS,
                                const std::string& scratch, int threads, std::size_t valuesPerRun,
                                const std::vector<std::string>& wordColumns) {
  std::ifstream in(csvPath, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + csvPath);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = splitCsv(line);
  const auto indexOf = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t verdict = indexOf("verdict"), phase = indexOf("impact_phase"), impact = indexOf("impact_speed_in_s");
  const std::size_t outcome = indexOf("outcome");
  const std::size_t overG = indexOf("over_g"), bottomedOut = indexOf("pad_bottomed_out"), tipsOver = indexOf("tips_over");
  // The numeric columns: all but the case number, the verdict and the text ones.
  const auto isWord = [&](std::size_t c) {
    return std::find(wordColumns.begin(), wordColumns.end(), header[c]) != wordColumns.end();
  };
  std::vector<std::size_t> numeric;
  for (std::size_t c = 1; c < header.size(); ++c)
    if (c != verdict && c != phase && c != outcome && !isWord(c) && header[c] != "formulation" &&
        header[c] != "gas_process" && header[c] != "end_reason" && header[c] != "full_stroke" &&
        header[c] != "payload_thrown_upward" && c != overG && c != bottomedOut && c != tipsOver)
      numeric.push_back(c);

  fs::create_directories(scratch);
  std::vector<std::unique_ptr<std::FILE, int (*)(std::FILE*)>> spills;
  for (std::size_t c : numeric)
    spills.emplace_back(std::fopen((fs::path(scratch) / (std::to_string(c) + ".bin")).c_str(), "wb"), &std::fclose);
  for (const auto& spill : spills)
    if (!spill) throw std::runtime_error("cannot write the sweep's statistics in " + scratch);

  SweepStatistics s;
  s.targetSpeedInS = targetSpeedInS;
  if (overG < header.size()) s.landings = 0;
  if (tipsOver < header.size()) s.tipOverJudged = 0;
  for (std::size_t c = 1; c <= variedColumns && c < header.size(); ++c) s.variedColumns.push_back(header[c]);
  // Each column's values go to its file a block at a time.
  constexpr std::size_t kSpillBlock = 4096;
  std::vector<std::vector<double>> buffers(numeric.size());
  const auto spill = [&](std::size_t k) {
    std::vector<double>& pending = buffers[k];
    if (std::fwrite(pending.data(), sizeof(double), pending.size(), spills[k].get()) != pending.size())
      throw std::runtime_error("cannot write the sweep's statistics in " + scratch);
    pending.clear();
  };
  std::vector<std::string_view> cells;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    ++s.cases;
    splitCsv(line, cells);
    if (outcome < cells.size()) ++s.outcomes[std::string(cells[outcome])];
    const bool valid = cells.size() == header.size() && verdict < cells.size() &&
                       cells[verdict].rfind("invalid", 0) != 0 && cells[verdict].rfind("failed", 0) != 0;
    if (!valid) {
      ++s.invalid;
      continue;
    }
    ++s.valid;
    if (s.landings && overG < cells.size() && !cells[overG].empty()) {
      ++*s.landings;
      s.overG += cells[overG] == "true";
      s.bottomedOut += bottomedOut < cells.size() && cells[bottomedOut] == "true";
    }
    if (s.tipOverJudged && tipsOver < cells.size() && !cells[tipsOver].empty()) {
      ++*s.tipOverJudged;
      const bool tipped = cells[tipsOver] == "true";
      s.tippedOver += tipped;
      s.hardOrTippedOver += tipped || (outcome < cells.size() && cells[outcome] == "hard");
    }
    for (std::size_t k = 0; k < numeric.size(); ++k) {
      std::vector<double>& pending = buffers[k];
      pending.push_back(cellValue(cells[numeric[k]]));
      if (pending.size() == kSpillBlock) spill(k);
    }
    const std::string_view landed = phase < cells.size() ? cells[phase] : std::string_view();
    if (landed == "retracting")
      ++s.retracting;
    else if (landed == "after_stroke")
      ++s.afterStroke;
    else
      ++s.noImpact;
    if (impact < cells.size() && cellValue(cells[impact]) > targetSpeedInS && landed == "after_stroke")
      ++s.exceedingAfterStroke;
  }
  for (std::size_t k = 0; k < numeric.size(); ++k) spill(k);
  for (auto& file : spills)
    if (std::fclose(file.release()) != 0) throw std::runtime_error("cannot write the sweep's statistics in " + scratch);

  const auto spillOf = [&](std::size_t c) { return fs::path(scratch) / (std::to_string(c) + ".bin"); };
  // The results' columns (the varied keys are the plan's) described and the varied keys' rank
  // correlations with the impact speeds, side by side: each an external sort or two.
  std::vector<std::size_t> results;
  for (std::size_t c : numeric)
    if (c > variedColumns) results.push_back(c);
  std::vector<ColumnStatistics> described(results.size());
  std::vector<std::function<void()>> tasks;
  for (std::size_t i = 0; i < results.size(); ++i)
    tasks.emplace_back([&, i] {
      SortedRuns<double> sorted(scratch, "c" + std::to_string(results[i]), valuesPerRun);
      forEachValue(spillOf(results[i]), [&](double v) {
        if (!std::isnan(v)) sorted.add(v);
      });
      sorted.seal();
      described[i] = describeSorted(sorted);
    });
  struct Correlation {
    std::size_t metric, key;
    std::optional<double> rho;
  };
  std::vector<Correlation> correlations;
  for (const char* metric : {"impact_speed_in_s", "min_impact_speed_in_s"})
    if (const std::size_t m = indexOf(metric); m < header.size())
      for (std::size_t c = 1; c <= variedColumns && c < header.size(); ++c)
        if (!isWord(c)) correlations.push_back({m, c, std::nullopt});
  for (Correlation& r : correlations)
    tasks.emplace_back([&] {
      RankCorrelation rho(scratch, "r" + std::to_string(r.key) + "-" + std::to_string(r.metric), valuesPerRun);
      forEachPair(spillOf(r.key), spillOf(r.metric), [&](double key, double metric) { rho.add(key, metric); });
      r.rho = rho.value();
    });
  sideBySide(tasks, threads);
  for (std::size_t i = 0; i < results.size(); ++i) s.metrics.emplace_back(header[results[i]], described[i]);
  for (const char* metric : {"impact_speed_in_s", "min_impact_speed_in_s"}) {
    const std::size_t m = indexOf(metric);
    if (m >= header.size()) continue;
    Exceedance e;
    e.limit = targetSpeedInS;
    forEachValue(spillOf(m), [&](double v) {
      if (!std::isnan(v)) {
        ++e.of;
        e.count += v > targetSpeedInS ? 1 : 0;
      }
    });
    if (e.of > 0) {
      e.probability = static_cast<double>(e.count) / static_cast<double>(e.of);
      e.ci95 = wilsonInterval(e.count, e.of);
    }
    s.exceedance[metric] = e;
    auto& sensitivity = s.sensitivity[metric];
    for (const Correlation& r : correlations)
      if (r.metric == m) sensitivity.emplace_back(header[r.key], r.rho);
  }
  std::error_code ignored;
  fs::remove_all(scratch, ignored);
  return s;
}

}  // namespace prsls
