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
  const std::vector<double> speeds = curve.speedsOnGrid(fineFrom, 0.1 * inch(), fineCount + 1);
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
