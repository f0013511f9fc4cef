#include "prsls/touchdown/activation_study.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>

#include "prsls/results/outcome.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/output_units.hpp"

namespace prsls {
namespace {

/// An inch, m: the robust search and the window edges are resolved to a tenth of one.
double inch() { return report_units::fromInches(1); }

double speedAt(const ImpactCurve& curve, double height) {
  const auto point = curve.at(height);
  return point ? point->speed : std::numeric_limits<double>::infinity();
}

/// The time the payload spends within kHoverHeight above the ground under kHoverSpeed before
/// it lands from `height`: the last foot of its drop, sampled at 24 heights.
double slowTimeInLastFoot(const ImpactCurve& curve, double height) {
  constexpr int kSamples = 24;
  double time = 0;
  std::optional<ImpactPoint> previous;
  for (int k = 0; k <= kSamples; ++k) {
    const auto point = curve.at(std::max(0.0, height - kHoverHeight * (1 - static_cast<double>(k) / kSamples)));
    if (!point) return time;
    if (previous && previous->speed < kHoverSpeed && point->speed < kHoverSpeed) time += point->time - previous->time;
    previous = point;
  }
  return time;
}

/// Whether a landing from `height` at `speed` hovers (only a landing under 1 ft/s may).
bool hoversAt(const ImpactCurve& curve, double height, double speed) {
  if (!(speed < kHoverSpeed)) return false;
  if (curve.runsEachHeight()) {  // the run fired there says (the runs below are others')
    const auto point = curve.at(height);
    return point && point->hover;
  }
  return isHover(speed, slowTimeInLastFoot(curve, height));
}

bool softLanding(const ImpactPoint& p, double target) { return p.speed <= target && !p.hover; }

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
  // A hover is no landing: it counts as the worst impact there is.
  const auto fill = [&](const std::vector<std::size_t>& indices) {
    std::vector<double> at;
    at.reserve(indices.size());
    for (std::size_t i : indices) at.push_back(heights[i]);
    const std::vector<double> values = curve.speedsAt(at);
    for (std::size_t k = 0; k < indices.size(); ++k)
      grid.speeds[indices[k]] = hoversAt(curve, at[k], values[k]) ? std::numeric_limits<double>::infinity() : values[k];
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

/// P(soft landing) for a normal altimeter error of σ at each grid height, and its best height:
/// the valve opens at a true height H + x, x ~ N(0, σ²), so P(H) = ∫ soft(H + x) φ(x/σ)/σ dx,
/// by quadrature over the fine grid's cells (0.1 in) out to 6σ either side. A true height at or
/// below the ground, or beyond what the run reaches, is no soft landing.
void landingProbabilities(const ImpactCurve& curve, const ActivationRequest& request, ActivationStudy& study) {
  const double sigma = request.altimeterSd, cell = 0.1 * inch(), reach = 6 * sigma;
  const double lowest = std::max(cell / 2, study.request.from - reach), highest = std::min(curve.reach(), study.request.to + reach);
  if (!(highest > lowest)) return;
  const long count = std::min<long>(static_cast<long>((highest - lowest) / cell) + 1, 4000000);
  std::vector<double> heights(static_cast<std::size_t>(count));
  for (long i = 0; i < count; ++i) heights[static_cast<std::size_t>(i)] = lowest + static_cast<double>(i) * cell;
  const std::vector<double> speeds = curve.speedsAt(heights);
  std::vector<char> soft(heights.size());
  for (std::size_t i = 0; i < heights.size(); ++i)
    soft[i] = speeds[i] <= request.targetSpeed && !hoversAt(curve, heights[i], speeds[i]);
  const auto normalBelow = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const auto probabilityAt = [&](double h) {
    const auto first = std::lower_bound(heights.begin(), heights.end(), h - reach - cell) - heights.begin();
    double p = 0;
    for (auto i = static_cast<std::size_t>(first); i < heights.size() && heights[i] <= h + reach + cell; ++i)
      if (soft[i]) p += normalBelow((heights[i] + cell / 2 - h) / sigma) - normalBelow((heights[i] - cell / 2 - h) / sigma);
    return std::clamp(p, 0.0, 1.0);
  };
  study.probability.clear();
  for (const ImpactPoint& p : study.grid) study.probability.push_back(probabilityAt(p.activationHeight));
  double bestHeight = study.request.from;
  study.bestProbability = -1;
  for (double h : heights) {
    if (h < study.request.from || h > study.request.to) continue;
    const double p = probabilityAt(h);
    if (p > study.bestProbability) study.bestProbability = p, bestHeight = h;
  }
  if (study.bestProbability < 0) return;
  if (auto point = curve.at(bestHeight)) {
    point->hover = hoversAt(curve, bestHeight, point->speed);
    study.mostProbable = *point;
  }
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
    if (point) {
      study.grid.push_back(*point);
      study.grid.back().hover = hoversAt(curve, point->activationHeight, point->speed);
    }
  if (study.grid.empty()) throw std::invalid_argument("no activation height in the range reaches the ground");

  // Optimum: the best grid point that does not hover (a knife-edge hover of 0.09 in/s is no
  // landing), then golden section within a grid step either side; the refined point is kept
  // only if it lands lower and does not hover either.
  const auto landingSpeed = [](const ImpactPoint& p) { return p.hover ? std::numeric_limits<double>::infinity() : p.speed; };
  const auto best = std::min_element(study.grid.begin(), study.grid.end(), [&](const ImpactPoint& a, const ImpactPoint& b) {
    return landingSpeed(a) < landingSpeed(b);
  });
  study.optimal = *best;
  if (!best->hover) {
    const double refined = goldenMinimum(curve, std::max(from, best->activationHeight - request.step),
                                         std::min(to, best->activationHeight + request.step), 1e-4 * inch());
    if (auto point = curve.at(refined); point && point->speed < best->speed) {
      point->hover = hoversAt(curve, refined, point->speed);
      if (!point->hover) study.optimal = *point;
    }
  }

  // Window: runs of grid points landing softly, edges refined by bisection where the speed
  // crosses the target (a hover's edge stays on the grid).
  for (std::size_t i = 0; i < study.grid.size(); ++i) {
    if (!softLanding(study.grid[i], request.targetSpeed)) continue;
    std::size_t j = i;
    while (j + 1 < study.grid.size() && softLanding(study.grid[j + 1], request.targetSpeed)) ++j;
    double lo = study.grid[i].activationHeight, hi = study.grid[j].activationHeight;
    if (i > 0 && !study.grid[i - 1].hover)
      lo = crossing(curve, lo, study.grid[i - 1].activationHeight, request.targetSpeed);
    if (j + 1 < study.grid.size() && !study.grid[j + 1].hover)
      hi = crossing(curve, hi, study.grid[j + 1].activationHeight, request.targetSpeed);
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
  // Candidates whose band stays the cliff margin below the cliff.
  const double highestCandidate =
      study.dropAtFullStroke ? std::min(to, *study.dropAtFullStroke - request.cliffMargin - e) : to;
  const RobustGrid grid = highestCandidate >= from
                              ? robustGridSpeeds(curve, heights, from, highestCandidate, e, study.optimal.activationHeight)
                              : RobustGrid{std::vector<double>(heights.size(), 0), 1, 0};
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
  if (bestHeight && std::isfinite(bestWorst)) {
    study.robust = *curve.at(*bestHeight);
    study.robust.speed = bestWorst;
    study.robustFound = true;
  } else {
    study.robust.speed = std::numeric_limits<double>::infinity();
  }
  study.speedMargin = request.targetSpeed - study.robust.speed;
  if (study.dropAtFullStroke && study.robustFound) study.cliffMargin = *study.dropAtFullStroke - (study.robust.activationHeight + e);
  if (request.altimeterSd > 0) landingProbabilities(curve, request, study);
  return study;
}

ActivationRequest activationDefaults(const ImpactCurve& curve) {
  using report_units::fromFeet;
  ActivationRequest request;
  request.from = fromFeet(1);
  request.to = curve.dropAtFullStroke().value_or(curve.reach()) + fromFeet(5);
  request.step = report_units::fromInches(1);
  request.altimeterError = fromFeet(1);
  request.targetSpeed = fromFeet(10);
  request.cliffMargin = fromFeet(1);
  return request;
}

ActivationRequest activationRequest(const ImpactCurve& curve, const ActivationOverrides& overrides) {
  ActivationRequest request = activationDefaults(curve);
  request.from = overrides.from.value_or(request.from);
  request.to = overrides.to.value_or(request.to);
  request.step = overrides.step.value_or(request.step);
  request.altimeterError = overrides.altimeterError.value_or(request.altimeterError);
  request.cliffMargin = overrides.cliffMargin.value_or(request.cliffMargin);
  request.targetSpeed = overrides.targetSpeed.value_or(request.targetSpeed);
  request.altimeterSd = overrides.altimeterSd.value_or(request.altimeterSd);
  if (!(request.to > request.from))
    throw InputError("", 0, overrides.toName, "expected a height above " + overrides.fromName);
  if ((request.to - request.from) / request.step > 1e6)
    throw InputError("", 0, overrides.stepName,
                     "expected at most a million heights between " + overrides.fromName + " and " + overrides.toName);
  return request;
}

}  // namespace prsls
