#include "prsls/touchdown/impact_curve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace prsls {
namespace {

double drop(const Station& s) { return -s.motion.payloadDisplacement; }

/// The payload's drop (down positive) and its rates.
numerics::Kinematic dropOf(const Station& s) {
  return {-s.motion.payloadDisplacement, -s.motion.payloadVelocity, -s.motion.payloadAcceleration};
}

}  // namespace

ImpactCurve::ImpactCurve(const RunResult& run, std::optional<LockedTail> tail) : run_(run), tail_(std::move(tail)) {
  const auto& h = run.history;
  for (std::size_t i = 0; i < h.size(); ++i) {
    reach_ = std::max(reach_, drop(h[i]));
    if (i > 0 && h[i].time > h[i - 1].time)
      segments_.push_back({numerics::QuinticSegment(h[i - 1].time, dropOf(h[i - 1]), h[i].time, dropOf(h[i])), reach_,
                           h[i].pistonLocked});
  }
  for (std::size_t i = 1; i < h.size(); ++i)
    if (h[i].pistonLocked && !h[i - 1].pistonLocked) dropAtLock_ = drop(h[i - 1]);
  if (!dropAtLock_ && run.endReason == EndReason::FullStroke && !h.empty()) dropAtLock_ = drop(h.back());
  rowsReach_ = reach_;
  if (tail_) {
    dropAtLock_ = tail_->dropAtLock;
    reach_ = std::max(reach_, tail_->dropAtLock + tail_->descent.drop(tail_->endTime - tail_->lockTime));
  }
}

std::size_t ImpactCurve::segmentReaching(double height, std::size_t hint) const {
  if (hint < segments_.size() && segments_[hint].highest >= height &&
      (hint == 0 || segments_[hint - 1].highest < height))
    return hint;
  // The running maximum is sorted: bisect it.
  return static_cast<std::size_t>(
      std::lower_bound(segments_.begin(), segments_.end(), height,
                       [](const Segment& s, double value) { return s.highest < value; }) -
      segments_.begin());
}

ImpactPoint ImpactCurve::onSegment(std::size_t segment, double height, double* time) const {
  // The first segment whose running maximum reaches the height starts below it (the maximum
  // before it does not reach) and ends at or above it (its end sets the new maximum).
  const Segment& s = segments_[segment];
  const double guess = time && *time > s.drop.startTime() ? *time : s.drop.startTime();
  const double t = s.drop.firstTimeReaching(height, guess);
  if (time) *time = t;
  return ImpactPoint{height, std::abs(s.drop.rateAt(t)), t, s.locked ? ImpactPhase::AfterStroke : ImpactPhase::Retracting};
}

std::optional<ImpactPoint> ImpactCurve::at(double height) const {
  const auto& h = run_.history;
  if (h.empty() || !(height >= 0)) return std::nullopt;
  if (height == 0) return ImpactPoint{0, std::abs(h.front().motion.payloadVelocity), 0, ImpactPhase::Retracting};
  if (tail_ && height > rowsReach_) {
    if (height > reach_) return std::nullopt;
    const double since = tail_->descent.timeToDrop(height - tail_->dropAtLock);
    return ImpactPoint{height, tail_->descent.speed(since), tail_->lockTime + since, ImpactPhase::AfterStroke};
  }
  const std::size_t segment = segmentReaching(height, 0);
  if (segment >= segments_.size()) return std::nullopt;
  return onSegment(segment, height, nullptr);
}

std::vector<double> ImpactCurve::speedsOnGrid(double from, double step, long count) const {
  std::vector<double> speeds;
  speeds.reserve(static_cast<std::size_t>(std::max(0L, count)));
  std::size_t segment = 0;
  double time = 0;
  for (long k = 0; k < count; ++k) {
    const double height = from + static_cast<double>(k) * step;
    if (tail_ && height > rowsReach_) {
      speeds.push_back(height > reach_ ? std::numeric_limits<double>::infinity()
                                       : tail_->descent.speedAtDrop(height - tail_->dropAtLock));
      continue;
    }
    if (height == 0 || !(height >= 0)) {
      const auto point = at(height);
      speeds.push_back(point ? point->speed : std::numeric_limits<double>::infinity());
      continue;
    }
    segment = segmentReaching(height, segment);
    if (segment >= segments_.size()) {
      speeds.push_back(std::numeric_limits<double>::infinity());
      continue;
    }
    // First guess: the last height's time and speed carried a grid step further; Newton then
    // needs one or two iterations.
    if (!speeds.empty() && std::isfinite(speeds.back()) && speeds.back() > 0) time += step / speeds.back();
    speeds.push_back(onSegment(segment, height, &time).speed);
  }
  return speeds;
}

}  // namespace prsls
