#include "prsls/results/detail/landing_recorder.hpp"

#include <algorithm>
#include <cmath>

#include "prsls/util/bracket.hpp"

namespace prsls {
namespace {
constexpr double kStandardGravity = 9.80665;  ///< g0, m/s²: load factors are in it
constexpr double kFilterLeadIn = 0.05;        ///< s the filter's ends are held
}  // namespace

std::vector<double> cfcFilter(const std::vector<double>& samples, double interval, double cfc, double before,
                              double after) {
  if (samples.empty()) return {};
  const auto lead = static_cast<std::size_t>(std::ceil(kFilterLeadIn / interval));
  std::vector<double> x(lead, before);
  x.insert(x.end(), samples.begin(), samples.end());
  x.insert(x.end(), lead, after);
  // SAE J211-1, appendix C: wd = 2π·CFC·2.0775, wa = tan(wd·T/2).
  const double wd = 2 * M_PI * cfc * 2.0775, wa = std::tan(wd * interval / 2), root2 = std::sqrt(2.0);
  const double denominator = 1 + root2 * wa + wa * wa;
  const double a0 = wa * wa / denominator, a1 = 2 * a0, a2 = a0;
  const double b1 = -2 * (wa * wa - 1) / denominator, b2 = (-1 + root2 * wa - wa * wa) / denominator;
  const auto pass = [&](std::vector<double>& v) {
    std::vector<double> y(v.size());
    for (std::size_t n = 0; n < v.size(); ++n) {
      if (n < 2) {
        y[n] = v[n];  // held ends: the filter starts settled on them
        continue;
      }
      y[n] = a0 * v[n] + a1 * v[n - 1] + a2 * v[n - 2] + b1 * y[n - 1] + b2 * y[n - 2];
    }
    v = std::move(y);
  };
  pass(x);
  std::reverse(x.begin(), x.end());
  pass(x);
  std::reverse(x.begin(), x.end());
  return std::vector<double>(x.begin() + static_cast<long>(lead), x.end() - static_cast<long>(lead));
}

LandingRecorder::LandingRecorder(double contactTime, double contactSpeed, double gravity, double usableStroke,
                                 double accelerationBefore)
    : gravity_(gravity), usableStroke_(usableStroke), accelerationBefore_(accelerationBefore) {
  landing_.contactTime = contactTime;
  landing_.contactSpeed = contactSpeed;
  landing_.peakTime = contactTime;
}

/// One instant of the landing after the previous one (both on `at`): the crossings between
/// them (the first stop, the rest speed, the apex of a rebound) located by bisection.
void LandingRecorder::consider(double t, const Kinematics& k, const Dense& at) {
  if (!started_) {
    started_ = true;
    previousTime_ = t;
    previous_ = k;
    if (std::abs(k.velocity) < kRestSpeed) belowSince_ = t;
    return;
  }
  const double t0 = previousTime_;
  const auto locate = [&](auto notYet) {
    return util::bisectBracket(t0, t, notYet, 80, [](double time) { return 1e-15 * (1 + time); });
  };
  // The payload turns from going down to going up: its first stop, or a deepest crush.
  if (previous_.velocity < 0 && k.velocity >= 0) {
    const double stop = locate([&](double time) { return at(time).velocity < 0; });
    if (!landing_.firstStopTime) landing_.firstStopTime = stop;
    landing_.strokeUsed = std::max(landing_.strokeUsed, at(stop).crush);
  }
  // The top of a rebound: up, then down again, off the ground.
  if (previous_.velocity > 0 && k.velocity <= 0 && leftGround_) {
    const double apex = locate([&](double time) { return at(time).velocity > 0; });
    landing_.reboundHeight = std::max(landing_.reboundHeight, -at(apex).crush);
  }
  if (k.crush < 0) leftGround_ = true;
  if (leftGround_) landing_.reboundHeight = std::max(landing_.reboundHeight, -k.crush);
  landing_.strokeUsed = std::max(landing_.strokeUsed, k.crush);
  const bool below = std::abs(k.velocity) < kRestSpeed;
  if (below && !belowSince_)
    belowSince_ = locate([&](double time) { return !(std::abs(at(time).velocity) < kRestSpeed); });
  if (!below) belowSince_.reset();
  previousTime_ = t;
  previous_ = k;
}

std::optional<double> LandingRecorder::addStretch(double t0, double t1, const Dense& at) {
  started_ = started_ && t0 == previousTime_;
  if (!started_) consider(t0, at(t0), at);
  else {
    // After an event the state at t0 may have jumped (a lock's impulse): restart from it.
    previous_ = at(t0);
  }
  const double contact = landing_.contactTime;
  // The greatest deceleration: at the stretch's ends, or near its greatest sample, refined by
  // golden section on the engine's accelerations.
  double bestTime = t0, best = previous_.acceleration;
  if (const double end = at(t1).acceleration; end > best) best = end, bestTime = t1;
  std::optional<double> rest;
  for (;; ++nextSample_) {
    const double t = contact + static_cast<double>(nextSample_) * kSampleInterval;
    if (t > t1) break;
    const Kinematics k = at(std::max(t, t0));
    samples_.push_back(k.acceleration);
    if (k.acceleration > best) best = k.acceleration, bestTime = std::max(t, t0);
    if (t > t0) consider(t, k, at);
    if (!rest && belowSince_ && previousTime_ >= *belowSince_ + kRestDuration) rest = *belowSince_ + kRestDuration;
  }
  if (t1 > previousTime_) consider(t1, at(t1), at);
  if (!rest && belowSince_ && previousTime_ >= *belowSince_ + kRestDuration) rest = *belowSince_ + kRestDuration;
  double lo = std::max(t0, bestTime - kSampleInterval), hi = std::min(t1, bestTime + kSampleInterval);
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 60 && hi - lo > 1e-13 * (1 + hi); ++i) {
    const double a = hi - ratio * (hi - lo), b = lo + ratio * (hi - lo);
    if (at(a).acceleration >= at(b).acceleration) hi = b;
    else lo = a;
  }
  const double refinedTime = (lo + hi) / 2, refined = at(refinedTime).acceleration;
  if (refined > best) best = refined, bestTime = refinedTime;
  if (best > landing_.peakDeceleration) {
    landing_.peakDeceleration = best;
    landing_.peakTime = bestTime;
  }
  if (rest) landing_.timeToRest = *rest - kRestDuration - contact;
  return rest;
}

void LandingRecorder::holdFrom(double time) {
  if (!landing_.firstStopTime) landing_.firstStopTime = time;
  landing_.timeToRest = (belowSince_ ? std::min(*belowSince_, time) : time) - landing_.contactTime;
}

RunResult::Landing LandingRecorder::finish(double energyAbsorbed, const char* endedBy) const {
  RunResult::Landing landing = landing_;
  landing.energyAbsorbed = energyAbsorbed;
  landing.endedBy = endedBy;
  landing.bottomedOut = landing.strokeUsed > usableStroke_;
  landing.peakLoadFactor = (landing.peakDeceleration + gravity_) / kStandardGravity;
  if (landing.firstStopTime && *landing.firstStopTime > landing.contactTime)
    landing.meanDeceleration = landing.contactSpeed / (*landing.firstStopTime - landing.contactTime);
  double filtered = -1e300;
  // After the landing: at rest (a pad holds it still), or as it was at the follow's end.
  const double after = landing.endedBy == std::string("rest") || samples_.empty() ? 0.0 : samples_.back();
  for (double a : cfcFilter(samples_, kSampleInterval, kChannelFrequencyClass, accelerationBefore_, after))
    filtered = std::max(filtered, a);
  landing.peakLoadFactorFiltered = samples_.empty() ? 0 : (filtered + gravity_) / kStandardGravity;
  return landing;
}

}  // namespace prsls
