#include "prsls/touchdown/impact_curve.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <thread>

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
  segments_.reserve(h.size());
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

ImpactCurve::ImpactCurve(ImpactsByRun runs)
    : byRun_(std::make_shared<const ImpactsByRun>(std::move(runs))), run_(byRun_->describing) {
  dropAtLock_ = byRun_->dropAtFullStroke;
  reach_ = rowsReach_ = byRun_->reach;
}

std::vector<std::optional<ImpactPoint>> ImpactCurve::runEach(const std::vector<double>& heights) const {
  std::vector<std::optional<ImpactPoint>> points(heights.size());
  const std::size_t workers =
      std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), std::max<std::size_t>(heights.size(), 1));
  std::vector<std::exception_ptr> failures(workers);
  const auto work = [&](std::size_t w) {
    try {
      for (std::size_t i = w; i < heights.size(); i += workers) points[i] = at(heights[i]);
    } catch (...) {
      failures[w] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(work, w);
  work(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& failure : failures)
    if (failure) std::rethrow_exception(failure);
  return points;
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

ImpactPoint ImpactCurve::onSegment(std::size_t segment, double height, bool time) const {
  // The first segment whose running maximum reaches the height starts below it (the maximum
  // before it does not reach) and ends at or above it (its end sets the new maximum).
  const Segment& s = segments_[segment];
  const double parameter = s.drop.parameterReaching(height, s.drop.parameterGuess(height));
  return ImpactPoint{height, std::abs(s.drop.slopeAt(parameter)) / s.drop.duration(), time ? s.drop.timeAt(parameter) : 0,
                     s.locked ? ImpactPhase::AfterStroke : ImpactPhase::Retracting};
}

std::optional<ImpactPoint> ImpactCurve::at(double height) const {
  if (byRun_) return height > 0 && height <= reach_ ? byRun_->impactAt(height) : std::nullopt;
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
  return onSegment(segment, height, true);
}

template <typename HeightAt, typename Emit>
void ImpactCurve::walk(long count, HeightAt heightAt, bool times, Emit emit) const {
  std::size_t segment = 0;
  for (long k = 0; k < count; ++k) {
    const double height = heightAt(k);
    if (tail_ && height > rowsReach_) {
      // On the closed-form locked descent: the speed from the drop alone, the time if asked.
      if (height > reach_) {
        emit(std::optional<ImpactPoint>());
      } else if (times) {
        emit(at(height));
      } else {
        emit(std::optional<ImpactPoint>(
            ImpactPoint{height, tail_->descent.speedAtDrop(height - tail_->dropAtLock), 0, ImpactPhase::AfterStroke}));
      }
      continue;
    }
    if (!(height > 0)) {
      emit(at(height));
      continue;
    }
    // Heights increase, so the segment only moves forward.
    while (segment < segments_.size() && segments_[segment].highest < height) ++segment;
    if (segment >= segments_.size()) {
      emit(std::optional<ImpactPoint>());
      continue;
    }
    emit(std::optional<ImpactPoint>(onSegment(segment, height, times)));
  }
}

namespace {
std::vector<double> speedsOf(const std::vector<std::optional<ImpactPoint>>& points) {
  std::vector<double> speeds(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    speeds[i] = points[i] ? points[i]->speed : std::numeric_limits<double>::infinity();
  return speeds;
}
std::vector<double> gridHeights(double from, double step, long count) {
  std::vector<double> heights(static_cast<std::size_t>(std::max(0L, count)));
  for (std::size_t k = 0; k < heights.size(); ++k) heights[k] = from + static_cast<double>(k) * step;
  return heights;
}
}  // namespace

std::vector<std::optional<ImpactPoint>> ImpactCurve::pointsOnGrid(double from, double step, long count) const {
  if (byRun_) return runEach(gridHeights(from, step, count));
  std::vector<std::optional<ImpactPoint>> points;
  points.reserve(static_cast<std::size_t>(std::max(0L, count)));
  walk(count, [&](long k) { return from + static_cast<double>(k) * step; }, true,
       [&](const std::optional<ImpactPoint>& point) { points.push_back(point); });
  return points;
}

std::vector<double> ImpactCurve::speedsOnGrid(double from, double step, long count) const {
  if (byRun_) return speedsOf(runEach(gridHeights(from, step, count)));
  std::vector<double> speeds;
  speeds.reserve(static_cast<std::size_t>(std::max(0L, count)));
  walk(count, [&](long k) { return from + static_cast<double>(k) * step; }, false, [&](const std::optional<ImpactPoint>& point) {
    speeds.push_back(point ? point->speed : std::numeric_limits<double>::infinity());
  });
  return speeds;
}

std::vector<double> ImpactCurve::speedsAt(const std::vector<double>& heights) const {
  if (byRun_) return speedsOf(runEach(heights));
  std::vector<double> speeds;
  speeds.reserve(heights.size());
  walk(static_cast<long>(heights.size()), [&](long k) { return heights[static_cast<std::size_t>(k)]; }, false,
       [&](const std::optional<ImpactPoint>& point) {
         speeds.push_back(point ? point->speed : std::numeric_limits<double>::infinity());
       });
  return speeds;
}

}  // namespace prsls
