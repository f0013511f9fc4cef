#include "prsls/touchdown/activation_study.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>

#include "prsls/scenario/output_units.hpp"

namespace prsls {
namespace {

/// An inch, m: the robust search and the window edges are resolved to a tenth of one.
double inch() { return report_units::fromInches(1); }

double speedAt(const ImpactCurve& curve, double height) {
  const auto point = curve.at(height);
  return point ? point->speed : std::numeric_limits<double>::infinity();
}

/// Golden-section search for the minimum of the curve's speed on [a, b].
double goldenMinimum(const ImpactCurve& curve, double a, double b, double tolerance) {
  const double r = (std::sqrt(5.0) - 1) / 2;
  double c = b - r * (b - a), d = a + r * (b - a);
  double fc = speedAt(curve, c), fd = speedAt(curve, d);
  for (int i = 0; i < 200 && b - a > tolerance; ++i) {
    if (fc <= fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - r * (b - a);
      fc = speedAt(curve, c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + r * (b - a);
      fd = speedAt(curve, d);
    }
  }
  return (a + b) / 2;
}

/// The height in [lo, hi] where the speed crosses `target` (inside on the `lo` side).
double crossing(const ImpactCurve& curve, double inside, double outside, double target) {
  const double tolerance = 1e-6 * inch();
  for (int i = 0; i < 100 && std::abs(outside - inside) > tolerance; ++i) {
    const double mid = (inside + outside) / 2;
    (speedAt(curve, mid) <= target ? inside : outside) = mid;
  }
  return inside;
}

/// Indices of a sliding window's maximum: a decreasing run of values, the front the largest
/// (among equals the latest). Indices come in increasing order.
class SlidingMaximum {
public:
  explicit SlidingMaximum(std::size_t capacity) { indices_.reserve(capacity); }
  void push(std::size_t index, const std::vector<double>& values) {
    while (indices_.size() > head_ && values[indices_.back()] <= values[index]) indices_.pop_back();
    indices_.push_back(index);
  }
  /// Drops the front while `outside(front)`.
  template <typename Outside>
  void dropWhile(Outside outside) {
    while (head_ < indices_.size() && outside(indices_[head_])) ++head_;
  }
  bool empty() const { return head_ == indices_.size(); }
  std::size_t front() const { return indices_[head_]; }

private:
  std::vector<std::size_t> indices_;
  std::size_t head_ = 0;
};

/// What the robust search reads on the fine grid `heights`: the speeds, exact where a candidate
/// that can win looks and −infinity (never a window's maximum) elsewhere, and the candidates
/// that can win, [first, last]. A sample of the heights is evaluated first (every 40th at ±1 ft:
/// six or more to a window), and the window of the candidate nearest the optimum in full: its worst impact G0 bounds the answer, so a candidate
/// whose window holds a sampled height above G0 cannot win and its window need not be filled.
/// What is left is a band about the optimum, a few hundred heights of the thousands on the
/// grid; the search over it picks the height the full grid would (each speed the same to the
/// root finder's last bits: its first guesses differ, 3e-16 apart on 6 of 10,000 Monte Carlo
/// cases).
struct RobustGrid {
  std::vector<double> speeds;
  std::size_t first = 0, last = 0;  ///< candidates that can win; first > last when none
};

RobustGrid robustGridSpeeds(const ImpactCurve& curve, const std::vector<double>& heights, double from, double to,
                            double e, double optimum) {
  const std::size_t n = heights.size();
  RobustGrid grid{std::vector<double>(n, -std::numeric_limits<double>::infinity()), 1, 0};
  const auto fill = [&](const std::vector<std::size_t>& indices) {
    std::vector<double> at;
    at.reserve(indices.size());
    for (std::size_t i : indices) at.push_back(heights[i]);
    const std::vector<double> values = curve.speedsAt(at);
    for (std::size_t k = 0; k < indices.size(); ++k) grid.speeds[indices[k]] = values[k];
  };
  // Heights are increasing: windows and the candidates' range by bisection, with the sliding
  // maximum's own tolerance.
  const auto firstAtOrAbove = [&](double h) {
    return static_cast<std::size_t>(std::lower_bound(heights.begin(), heights.end(), h - 1e-12) - heights.begin());
  };
  const auto firstAbove = [&](double h) {
    return static_cast<std::size_t>(std::upper_bound(heights.begin(), heights.end(), h + 1e-12) - heights.begin());
  };
  const std::size_t c0 = firstAtOrAbove(from), c1 = firstAbove(to);  // candidates [c0, c1)
  if (c0 >= c1) return grid;
  std::size_t anchor = std::min(c1 - 1, std::max(c0, firstAtOrAbove(optimum)));
  if (anchor > c0 && std::abs(heights[anchor - 1] - optimum) <= std::abs(heights[anchor] - optimum)) --anchor;
  const std::size_t a0 = firstAtOrAbove(heights[anchor] - e), a1 = firstAbove(heights[anchor] + e);
  // The sampled heights, increasing: every stride-th (a window holds six or more), the anchor's
  // window, the last.
  const std::size_t kSampleStride = std::clamp<std::size_t>((a1 - a0) / 6, 1, 40);
  std::vector<std::size_t> sampled;
  sampled.reserve(n / kSampleStride + (a1 - a0) + 2);
  for (std::size_t k = 0; k < a0; k += kSampleStride) sampled.push_back(k);
  for (std::size_t k = a0; k < a1; ++k) sampled.push_back(k);
  for (std::size_t k = (a1 + kSampleStride - 1) / kSampleStride * kSampleStride; k < n; k += kSampleStride)
    sampled.push_back(k);
  if (sampled.back() != n - 1) sampled.push_back(n - 1);
  fill(sampled);
  std::vector<char> known(n, 0);
  for (std::size_t k : sampled) known[k] = 1;
  double bound = -std::numeric_limits<double>::infinity();  // G0
  for (std::size_t k = a0; k < a1; ++k) bound = std::max(bound, grid.speeds[k]);
  // A candidate can win only if no sampled speed in its window exceeds G0; such candidates
  // get their windows filled. Windows slide with the candidate, so the ones clear of every
  // sampled speed above G0 lie between two consecutive such samples (or beyond the first or
  // last), where the gap is wider than a window: found by bisection in those gaps alone.
  std::vector<std::size_t> high;
  for (std::size_t k : sampled)
    if (grid.speeds[k] > bound) high.push_back(k);
  // Candidate k's window leaves out a high sample i below it / j above it.
  const auto clearAbove = [&](std::size_t i, std::size_t k) { return heights[i] < heights[k] - e - 1e-12; };
  const auto clearBelow = [&](std::size_t j, std::size_t k) { return heights[j] > heights[k] + e + 1e-12; };
  // The first candidate in [lo, hi) for which `holds` does (it holds from there on).
  const auto firstWhere = [](std::size_t lo, std::size_t hi, auto holds) {
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (holds(mid))
        hi = mid;
      else
        lo = mid + 1;
    }
    return lo;
  };
  std::vector<std::size_t> rest;
  std::size_t filledTo = 0;
  for (std::size_t gap = 0; gap <= high.size(); ++gap) {
    const bool below = gap > 0, above = gap < high.size();  // a high sample on that side
    if (below && above && heights[high[gap]] - heights[high[gap - 1]] <= 2 * e) continue;  // no window fits
    const std::size_t first =
        below ? firstWhere(c0, c1, [&](std::size_t k) { return clearAbove(high[gap - 1], k); }) : c0;
    const std::size_t end =
        above ? firstWhere(first, c1, [&](std::size_t k) { return !clearBelow(high[gap], k); }) : c1;
    for (std::size_t k = first; k < end; ++k) {
      if (grid.first > grid.last) grid.first = k;
      grid.last = k;
      // The window's unsampled heights, each once.
      const double h = heights[k];
      const std::size_t lo = std::max(firstAtOrAbove(h - e), filledTo), top = firstAbove(h + e);
      for (std::size_t i = lo; i < top; ++i)
        if (!known[i]) rest.push_back(i);
      filledTo = std::max(filledTo, top);
    }
  }
  fill(rest);
  return grid;
}

}  // namespace

ActivationStudy studyActivation(const ImpactCurve& curve, const ActivationRequest& request) {
  if (!(request.step > 0) || !(request.to > request.from) || request.from < 0)
    throw std::invalid_argument("the activation-height range is empty (need 0 <= from < to, step > 0)");
  if (request.from > curve.reach())
    throw std::invalid_argument("the run ends (max_time) before the payload drops to the lowest height asked");
  ActivationStudy study;
  study.request = request;
  study.request.to = std::min(request.to, curve.reach());
  study.dropAtFullStroke = curve.dropAtFullStroke();
  study.reach = curve.reach();
  const RunResult& run = curve.run();
  study.retraction = run.lock || run.endReason == EndReason::FullStroke ? EndReason::FullStroke : run.endReason;
  study.stall = run.stall;
  study.iterationLimit = run.iterationLimit;
  const double from = study.request.from, to = study.request.to;

  const long count = static_cast<long>(std::floor((to - from) / request.step + 1e-9));
  const auto points = curve.pointsOnGrid(from, request.step, std::min(count, 1000000L) + 1);
  study.grid.reserve(points.size());
  for (const auto& point : points)
    if (point) study.grid.push_back(*point);
  if (study.grid.empty()) throw std::invalid_argument("no activation height in the range reaches the ground");

  // Optimum: the best grid point, then golden section within a grid step either side.
  const auto best = std::min_element(study.grid.begin(), study.grid.end(),
                                     [](const ImpactPoint& a, const ImpactPoint& b) { return a.speed < b.speed; });
  const double refined = goldenMinimum(curve, std::max(from, best->activationHeight - request.step),
                                       std::min(to, best->activationHeight + request.step), 1e-4 * inch());
  study.optimal = *curve.at(refined);
  if (best->speed < study.optimal.speed) study.optimal = *best;

  // Window: runs of grid points at or under the target, edges refined by bisection.
  for (std::size_t i = 0; i < study.grid.size(); ++i) {
    if (study.grid[i].speed > request.targetSpeed) continue;
    std::size_t j = i;
    while (j + 1 < study.grid.size() && study.grid[j + 1].speed <= request.targetSpeed) ++j;
    double lo = study.grid[i].activationHeight, hi = study.grid[j].activationHeight;
    if (i > 0) lo = crossing(curve, lo, study.grid[i - 1].activationHeight, request.targetSpeed);
    if (j + 1 < study.grid.size()) hi = crossing(curve, hi, study.grid[j + 1].activationHeight, request.targetSpeed);
    study.window.emplace_back(lo, hi);
    i = j;
  }

  // Robust: minimise the worst impact over [H − E, H + E], on a fine grid with a sliding
  // maximum. Heights below zero are clipped (an altimeter cannot read below the ground).
  const double e = request.altimeterError;
  const double fineFrom = std::max(0.0, from - e), fineTo = std::min(curve.reach(), to + e);
  const double tenth = 0.1 * inch();
  const long fineCount = std::min<long>(static_cast<long>((fineTo - fineFrom) / tenth), 2000000);
  // An int index (the count is bounded above) converts to double in vector instructions.
  std::vector<double> heights(static_cast<std::size_t>(std::max(fineCount, -1L) + 1));
  const int fineHeights = static_cast<int>(heights.size());
  for (int i = 0; i < fineHeights; ++i) heights[static_cast<std::size_t>(i)] = fineFrom + static_cast<double>(i) * tenth;
  const RobustGrid grid = robustGridSpeeds(curve, heights, from, to, e, study.optimal.activationHeight);
  const std::vector<double>& speeds = grid.speeds;
  study.robust = study.optimal;
  double bestWorst = std::numeric_limits<double>::infinity();
  std::optional<double> bestHeight;
  if (grid.first <= grid.last) {
    // Only the candidates that can win; their windows are whole.
    SlidingMaximum window(heights.size());
    std::size_t next = static_cast<std::size_t>(
        std::lower_bound(heights.begin(), heights.end(), heights[grid.first] - e - 1e-12) - heights.begin());
    for (std::size_t k = grid.first; k <= grid.last; ++k) {
      const double h = heights[k];
      for (; next < heights.size() && heights[next] <= h + e + 1e-12; ++next) window.push(next, speeds);
      window.dropWhile([&](std::size_t i) { return heights[i] < h - e - 1e-12; });
      if (speeds[window.front()] < bestWorst) {
        bestWorst = speeds[window.front()];
        bestHeight = h;
        study.robustWorstHeight = heights[window.front()];
      }
    }
  }
  if (bestHeight) {
    study.robust = *curve.at(*bestHeight);
    study.robust.speed = bestWorst;
  }
  return study;
}

}  // namespace prsls
