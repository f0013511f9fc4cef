#include "prsls/touchdown/impact_curve.hpp"

#include <algorithm>
#include <cmath>

#include "prsls/numerics/dense_output.hpp"

namespace prsls {
namespace {

double drop(const Station& s) { return -s.motion.payloadDisplacement; }

numerics::Kinematic payloadOf(const Station& s) {
  return {s.motion.payloadDisplacement, s.motion.payloadVelocity, s.motion.payloadAcceleration};
}

}  // namespace

ImpactCurve::ImpactCurve(const RunResult& run) : run_(run) {
  for (const Station& s : run.history) {
    reach_ = std::max(reach_, drop(s));
    highestDrop_.push_back(reach_);
  }
  for (std::size_t i = 1; i < run.history.size(); ++i)
    if (run.history[i].pistonLocked && !run.history[i - 1].pistonLocked) dropAtLock_ = drop(run.history[i - 1]);
  if (!dropAtLock_ && run.endReason == EndReason::FullStroke) dropAtLock_ = drop(run.history.back());
}

std::optional<ImpactPoint> ImpactCurve::at(double height) const {
  const auto& h = run_.history;
  if (h.empty() || !(height >= 0)) return std::nullopt;
  if (height == 0) return ImpactPoint{0, std::abs(h.front().motion.payloadVelocity), 0, ImpactPhase::Retracting};
  // The first row to reach the height: the running maximum is sorted, so bisect it.
  const auto first = std::lower_bound(highestDrop_.begin(), highestDrop_.end(), height);
  if (first == highestDrop_.end()) return std::nullopt;
  for (std::size_t i = std::max<std::size_t>(1, static_cast<std::size_t>(first - highestDrop_.begin())); i < h.size(); ++i) {
    const Station& a = h[i - 1];
    const Station& b = h[i];
    // The first row at or beyond the height; the lock row (same instant) is skipped, so a
    // height equal to the drop at full stroke lands just before the lock.
    if (!(b.time > a.time) || !(drop(a) < height && drop(b) >= height)) continue;
    double lo = a.time, hi = b.time;
    for (int k = 0; k < 80 && hi - lo > 1e-15 * (1 + hi); ++k) {
      const double mid = (lo + hi) / 2;
      const double y = numerics::interpolateQuintic(a.time, payloadOf(a), b.time, payloadOf(b), mid).value;
      (-y < height ? lo : hi) = mid;
    }
    const numerics::Kinematic at = numerics::interpolateQuintic(a.time, payloadOf(a), b.time, payloadOf(b), hi);
    return ImpactPoint{height, std::abs(at.rate), hi, b.pistonLocked ? ImpactPhase::AfterStroke : ImpactPhase::Retracting};
  }
  return std::nullopt;
}

}  // namespace prsls
