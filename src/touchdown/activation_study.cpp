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
  for (int i = 0; i < 100 && std::abs(outside - inside) > 1e-6 * inch(); ++i) {
    const double mid = (inside + outside) / 2;
    (speedAt(curve, mid) <= target ? inside : outside) = mid;
  }
  return inside;
}

/// Whether fine height `k` lies in the window of a candidate at height `h` (the sliding
/// maximum's own test).
bool inWindow(double candidate, double height, double e) {
  return height <= candidate + e + 1e-12 && !(height < candidate - e - 1e-12);
}

/// The impact speeds the robust search reads, on the fine grid `heights`: exact where any
/// candidate that can win looks, −infinity (never a window's maximum) elsewhere. Every tenth
/// height is evaluated first, and one candidate's window (the one at the optimum) in full: its
/// worst impact G0 bounds the answer, so a candidate whose window holds a sampled height above
/// G0 cannot win and its window need not be filled. What is left is a band about the optimum,
/// a few hundred heights of the thousands on the grid; the search over it picks the height the
/// full grid would (each speed the same to the root finder's last bits: its first guesses
/// differ, 3e-16 apart on 6 of 10,000 Monte Carlo cases).
std::vector<double> robustGridSpeeds(const ImpactCurve& curve, const std::vector<double>& heights, double from,
                                     double to, double e, double optimum) {
  const std::size_t n = heights.size();
  const double unknown = -std::numeric_limits<double>::infinity();
  std::vector<double> speeds(n, unknown);
  std::vector<char> known(n, 0);
  const auto fill = [&](const std::vector<std::size_t>& indices) {
    std::vector<double> at;
    at.reserve(indices.size());
    for (std::size_t i : indices) at.push_back(heights[i]);
    const std::vector<double> values = curve.speedsAt(at);
    for (std::size_t k = 0; k < indices.size(); ++k) {
      speeds[indices[k]] = values[k];
      known[indices[k]] = 1;
    }
  };
  const auto isCandidate = [&](std::size_t k) { return !(heights[k] < from - 1e-12 || heights[k] > to + 1e-12); };
  // The candidate nearest the optimum, and its window in full.
  std::size_t anchor = n;
  for (std::size_t k = 0; k < n; ++k)
    if (isCandidate(k) && (anchor == n || std::abs(heights[k] - optimum) < std::abs(heights[anchor] - optimum))) anchor = k;
  if (anchor == n) return speeds;
  std::vector<std::size_t> first;
  for (std::size_t k = 0; k < n; ++k)
    if (k % 10 == 0 || k + 1 == n || inWindow(heights[anchor], heights[k], e)) first.push_back(k);
  fill(first);
  double bound = unknown;  // G0
  for (std::size_t k = 0; k < n; ++k)
    if (inWindow(heights[anchor], heights[k], e)) bound = std::max(bound, speeds[k]);
  // Candidates whose window holds no known speed above G0 may still win; fill their windows.
  // The window's largest known speed, by a sliding maximum over the known heights.
  std::vector<char> needed(n, 0);
  std::deque<std::size_t> window;
  std::size_t next = 0;
  for (std::size_t k = 0; k < n; ++k) {
    while (next < n && heights[next] <= heights[k] + e + 1e-12) {
      if (known[next]) {
        while (!window.empty() && speeds[window.back()] <= speeds[next]) window.pop_back();
        window.push_back(next);
      }
      ++next;
    }
    while (!window.empty() && heights[window.front()] < heights[k] - e - 1e-12) window.pop_front();
    if (!isCandidate(k) || (!window.empty() && speeds[window.front()] > bound)) continue;
    needed[k] = 1;  // marks the candidate; its window is filled below
  }
  std::vector<std::size_t> rest;
  std::size_t lo = 0;  // windows move forward with the candidates
  for (std::size_t k = 0, filledTo = 0; k < n; ++k) {
    if (!needed[k]) continue;
    while (lo < n && heights[lo] < heights[k] - e - 1e-12) ++lo;
    for (std::size_t i = std::max(lo, filledTo); i < n && heights[i] <= heights[k] + e + 1e-12; ++i) {
      if (!known[i]) rest.push_back(i);
      filledTo = i + 1;
    }
  }
  fill(rest);
  return speeds;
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
  for (const auto& point : curve.pointsOnGrid(from, request.step, std::min(count, 1000000L) + 1))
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
  const long fineCount = std::min<long>(static_cast<long>((fineTo - fineFrom) / (0.1 * inch())), 2000000);
  std::vector<double> heights;
  heights.reserve(static_cast<std::size_t>(fineCount + 1));
  for (long i = 0; i <= fineCount; ++i) heights.push_back(fineFrom + static_cast<double>(i) * (0.1 * inch()));
  const std::vector<double> speeds = robustGridSpeeds(curve, heights, from, to, e, study.optimal.activationHeight);
  study.robust = study.optimal;
  double bestWorst = std::numeric_limits<double>::infinity();
  std::optional<double> bestHeight;
  std::deque<std::size_t> window;  // indices of a decreasing run of speeds: window[0] is the max
  std::size_t next = 0;
  for (std::size_t k = 0; k < heights.size(); ++k) {
    const double h = heights[k];
    while (next < heights.size() && heights[next] <= h + e + 1e-12) {
      while (!window.empty() && speeds[window.back()] <= speeds[next]) window.pop_back();
      window.push_back(next++);
    }
    while (heights[window.front()] < h - e - 1e-12) window.pop_front();
    if (h < from - 1e-12 || h > to + 1e-12) continue;
    if (speeds[window.front()] < bestWorst) {
      bestWorst = speeds[window.front()];
      bestHeight = h;
      study.robustWorstHeight = heights[window.front()];
    }
  }
  if (bestHeight) {
    study.robust = *curve.at(*bestHeight);
    study.robust.speed = bestWorst;
  }
  return study;
}

}  // namespace prsls
