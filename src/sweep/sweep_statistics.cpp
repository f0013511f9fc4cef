#include "prsls/sweep/sweep_statistics.hpp"

#include "prsls/sweep/sweep_runner.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>

namespace prsls {
namespace {

namespace fs = std::filesystem;

const double kMissing = std::numeric_limits<double>::quiet_NaN();

/// The mean ranks of `values` (1-based, ties sharing their mean), as `Rank`: a rank is a whole
/// or half number, exact in a float up to 2^23 cases (half the memory of a double).
template <typename Rank>
std::vector<Rank> ranks(const std::vector<double>& values) {
  // 32-bit indices (a sweep has at most 1e8 cases), ties in case order without stable_sort's
  // buffer.
  std::vector<std::uint32_t> order(values.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return values[a] < values[b] || (values[a] == values[b] && a < b);
  });
  std::vector<Rank> rank(values.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
    const double mean = (static_cast<double>(i) + static_cast<double>(j)) / 2 + 1;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = static_cast<Rank>(mean);
    i = j + 1;
  }
  return rank;
}

/// Pearson's correlation of two rankings of n values (their mean is (n + 1)/2).
template <typename Rank>
std::optional<double> rankCorrelation(const std::vector<Rank>& rx, const std::vector<Rank>& ry) {
  const double n = static_cast<double>(rx.size());
  const double mean = (n + 1) / 2;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    const double dx = static_cast<double>(rx[i]) - mean, dy = static_cast<double>(ry[i]) - mean;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  if (!(sxx > 0) || !(syy > 0)) return std::nullopt;
  return sxy / std::sqrt(sxx * syy);
}

/// Each variable's ranks replace its values as soon as they are formed: a million pairs peak at
/// about 24 MB.
template <typename Rank>
std::optional<double> spearmanAs(std::vector<double> x, std::vector<double> y) {
  const std::vector<Rank> rx = ranks<Rank>(x);
  std::vector<double>().swap(x);
  const std::vector<Rank> ry = ranks<Rank>(y);
  std::vector<double>().swap(y);
  return rankCorrelation(rx, ry);
}

/// Reads back a spilled column.
std::vector<double> readColumn(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  in.seekg(0, std::ios::end);
  const auto bytes = static_cast<std::size_t>(in.tellg());
  in.seekg(0);
  std::vector<double> values(bytes / sizeof(double));
  in.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(values.size() * sizeof(double)));
  return values;
}

/// The pairs of two spilled columns where neither is missing, read a block at a time (what
/// Spearman's ρ ranks, without both whole columns beside it).
std::pair<std::vector<double>, std::vector<double>> readPairs(const fs::path& first, const fs::path& second) {
  std::ifstream a(first, std::ios::binary), b(second, std::ios::binary);
  std::pair<std::vector<double>, std::vector<double>> pairs;
  // Room for every case at once, so the columns are not copied as they grow.
  const auto cases = static_cast<std::size_t>(std::min(fs::file_size(first), fs::file_size(second)) / sizeof(double));
  pairs.first.reserve(cases);
  pairs.second.reserve(cases);
  constexpr std::size_t kBlock = 8192;
  std::vector<double> x(kBlock), y(kBlock);
  for (;;) {
    a.read(reinterpret_cast<char*>(x.data()), static_cast<std::streamsize>(kBlock * sizeof(double)));
    b.read(reinterpret_cast<char*>(y.data()), static_cast<std::streamsize>(kBlock * sizeof(double)));
    const auto count = static_cast<std::size_t>(std::min(a.gcount(), b.gcount())) / sizeof(double);
    for (std::size_t i = 0; i < count; ++i)
      if (!std::isnan(x[i]) && !std::isnan(y[i])) {
        pairs.first.push_back(x[i]);
        pairs.second.push_back(y[i]);
      }
    if (count < kBlock) return pairs;
  }
}

ColumnStatistics describe(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }), values.end());
  ColumnStatistics c;
  c.count = static_cast<long>(values.size());
  if (values.empty()) return c;
  std::sort(values.begin(), values.end());
  // Mean and spread by Welford's recurrence: stable for a million values.
  double mean = 0, squares = 0;
  long n = 0;
  for (double v : values) {
    ++n;
    const double delta = v - mean;
    mean += delta / static_cast<double>(n);
    squares += delta * (v - mean);
  }
  c.mean = mean;
  c.standardDeviation = n > 1 ? std::sqrt(squares / static_cast<double>(n - 1)) : 0.0;
  c.minimum = values.front();
  c.maximum = values.back();
  c.p01 = percentile(values, 0.01);
  c.p05 = percentile(values, 0.05);
  c.p50 = percentile(values, 0.50);
  c.p95 = percentile(values, 0.95);
  c.p99 = percentile(values, 0.99);
  return c;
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
  const double h = (static_cast<double>(sorted.size()) - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

std::pair<double, double> wilsonInterval(long successes, long trials, double z) {
  const double n = static_cast<double>(trials), p = static_cast<double>(successes) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::optional<double> spearman(std::vector<double> x, std::vector<double> y) {
  if (x.size() != y.size() || x.size() < 3) return std::nullopt;
  if (x.size() <= (std::size_t{1} << 23)) return spearmanAs<float>(std::move(x), std::move(y));
  return spearmanAs<double>(std::move(x), std::move(y));
}

SweepStatistics sweepStatistics(const std::string& csvPath, std::size_t variedColumns, double targetSpeedInS,
                                const std::string& scratch, int threads) {
  std::ifstream in(csvPath, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + csvPath);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = splitCsv(line);
  const auto indexOf = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t verdict = indexOf("verdict"), phase = indexOf("impact_phase"), impact = indexOf("impact_speed_in_s");
  // The numeric columns: all but the case number, the verdict and the text ones.
  std::vector<std::size_t> numeric;
  for (std::size_t c = 1; c < header.size(); ++c)
    if (c != verdict && c != phase && header[c] != "formulation" && header[c] != "gas_process" &&
        header[c] != "end_reason" && header[c] != "full_stroke" && header[c] != "payload_thrown_upward")
      numeric.push_back(c);

  fs::create_directories(scratch);
  std::vector<std::unique_ptr<std::FILE, int (*)(std::FILE*)>> spills;
  for (std::size_t c : numeric)
    spills.emplace_back(std::fopen((fs::path(scratch) / (std::to_string(c) + ".bin")).c_str(), "wb"), &std::fclose);
  for (const auto& spill : spills)
    if (!spill) throw std::runtime_error("cannot write the sweep's statistics in " + scratch);

  SweepStatistics s;
  s.targetSpeedInS = targetSpeedInS;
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
    const bool valid = cells.size() == header.size() && verdict < cells.size() &&
                       cells[verdict].rfind("invalid", 0) != 0 && cells[verdict].rfind("failed", 0) != 0;
    if (!valid) {
      ++s.invalid;
      continue;
    }
    ++s.valid;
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
  const auto column = [&](std::size_t c) { return readColumn(spillOf(c)); };
  // The results' columns (the varied keys are the plan's), described side by side: a column
  // and its sort at a time per thread.
  std::vector<std::size_t> results;
  for (std::size_t c : numeric)
    if (c > variedColumns) results.push_back(c);
  std::vector<ColumnStatistics> described(results.size());
  {
    std::atomic<std::size_t> next{0};
    std::mutex failure;
    std::exception_ptr failed;
    const auto work = [&] {
      try {
        for (std::size_t i; (i = next++) < results.size();) described[i] = describe(column(results[i]));
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure);
        failed = std::current_exception();
        next = results.size();
      }
    };
    std::vector<std::thread> helpers;
    for (int t = 1; t < threads; ++t) helpers.emplace_back(work);
    work();
    for (auto& helper : helpers) helper.join();
    if (failed) std::rethrow_exception(failed);
  }
  // The threads' sorted columns went back to their malloc arenas, which keep them: handed back
  // now, before the rankings take as much again (a million cases: 32 → 24 MB resident here).
  releaseFreedMemory();
  for (std::size_t i = 0; i < results.size(); ++i) s.metrics.emplace_back(header[results[i]], described[i]);
  for (const char* metric : {"impact_speed_in_s", "min_impact_speed_in_s"}) {
    const std::size_t m = indexOf(metric);
    if (m >= header.size()) continue;
    Exceedance e;
    e.limit = targetSpeedInS;
    for (double v : column(m))
      if (!std::isnan(v)) {
        ++e.of;
        e.count += v > targetSpeedInS ? 1 : 0;
      }
    if (e.of > 0) {
      e.probability = static_cast<double>(e.count) / static_cast<double>(e.of);
      e.ci95 = wilsonInterval(e.count, e.of);
    }
    s.exceedance[metric] = e;
    auto& correlations = s.sensitivity[metric];
    for (std::size_t c = 1; c <= variedColumns && c < header.size(); ++c) {
      auto [x, y] = readPairs(spillOf(c), spillOf(m));
      correlations.emplace_back(header[c], spearman(std::move(x), std::move(y)));
    }
  }
  std::error_code ignored;
  fs::remove_all(scratch, ignored);
  return s;
}

}  // namespace prsls
