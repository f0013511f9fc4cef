#include "prsls/physics/locked_descent.hpp"

#include <cmath>
#include <limits>

#include "prsls/util/bracket.hpp"

namespace prsls {
namespace {

/// ln cosh z and ln sinh z without overflow for large z (z > 0 for sinh).
double logCosh(double z) {
  z = std::abs(z);
  return z + std::log1p(std::exp(-2 * z)) - std::log(2.0);
}
double logSinh(double z) { return z + std::log1p(-std::exp(-2 * z)) - std::log(2.0); }
/// acosh(e^y) for y ≥ 0, without forming e^y.
double acoshOfExp(double y) { return y + std::log1p(std::sqrt(-std::expm1(-2 * y))); }

}  // namespace

/// LockedDescent's closed forms through the air, and the highest point over the ground.
struct ThroughTheAir {
  static double airspeed(const LockedDescent& d, double t);
  static double drop(const LockedDescent& d, double t);
  static double timeToDrop(const LockedDescent& d, double distance);
  static double speedAtDrop(const LockedDescent& d, double distance);
  /// The time of the highest point over the ground (0 when the start descends).
  static double groundApexTime(const LockedDescent& d);
};

LockedDescent::LockedDescent(double mass, double weight, double dragConstant, double initialDescentSpeed,
                             double verticalWind)
    : mass_(mass),
      weight_(weight),
      drag_(dragConstant),
      wind_(verticalWind),
      terminal_(std::sqrt(weight / dragConstant)),
      rate_(weight / (mass * std::sqrt(weight / dragConstant))),
      length_(mass / dragConstant),
      initial_(initialDescentSpeed + verticalWind) {
  if (initial_ < 0) {
    // Rising: gravity and drag both slow it, w = VT·tan(θ0 − κt) until it stops.
    apexAngle_ = std::atan(-initial_ / terminal_);
    apexTime_ = apexAngle_ / rate_;
    apexDrop_ = length_ * std::log(std::cos(apexAngle_));
  } else if (initial_ < terminal_) {
    phase_ = std::atanh(initial_ / terminal_);
    logPhase_ = logCosh(phase_);
  } else if (initial_ > terminal_) {
    phase_ = std::atanh(terminal_ / initial_);
    logPhase_ = logSinh(phase_);
  }
}

double ThroughTheAir::airspeed(const LockedDescent& d, double t) {
  if (d.initial_ < 0) {
    if (t < d.apexTime_) return -d.terminal_ * std::tan(d.apexAngle_ - d.rate_ * t);
    return d.terminal_ * std::tanh(d.rate_ * (t - d.apexTime_));
  }
  if (d.initial_ < d.terminal_) return d.terminal_ * std::tanh(d.rate_ * t + d.phase_);
  if (d.initial_ > d.terminal_) return d.terminal_ / std::tanh(d.rate_ * t + d.phase_);
  return d.terminal_;
}

double LockedDescent::acceleration(double t) const {
  const double s = ThroughTheAir::airspeed(*this, t);
  return (weight_ - drag_ * s * std::abs(s)) / mass_;
}

double ThroughTheAir::drop(const LockedDescent& d, double t) {
  if (d.initial_ < 0) {
    if (t < d.apexTime_) return -d.length_ * std::log(std::cos(d.apexAngle_ - d.rate_ * t) / std::cos(d.apexAngle_));
    return d.apexDrop_ + d.length_ * logCosh(d.rate_ * (t - d.apexTime_));
  }
  if (d.initial_ < d.terminal_) return d.length_ * (logCosh(d.rate_ * t + d.phase_) - d.logPhase_);
  if (d.initial_ > d.terminal_) return d.length_ * (logSinh(d.rate_ * t + d.phase_) - d.logPhase_);
  return d.terminal_ * t;
}

double ThroughTheAir::timeToDrop(const LockedDescent& d, double distance) {
  if (d.initial_ < 0) {
    if (distance <= d.apexDrop_) return d.apexTime_;
    // Falling from rest at the apex: cosh(κτ) = exp((x − x_apex)/L).
    return d.apexTime_ + acoshOfExp((distance - d.apexDrop_) / d.length_) / d.rate_;
  }
  if (distance <= 0) return 0;
  if (d.initial_ < d.terminal_)
    return (acoshOfExp(distance / d.length_ + d.logPhase_) - d.phase_) / d.rate_;
  if (d.initial_ > d.terminal_) {
    // sinh(κt + φ) = sinh φ · exp(x/L), in logs: asinh of a possibly huge number.
    const double logTarget = d.logPhase_ + distance / d.length_;
    const double z = logTarget > 30 ? logTarget + std::log(2.0) : std::asinh(std::exp(logTarget));
    return (z - d.phase_) / d.rate_;
  }
  return distance / d.terminal_;
}

double ThroughTheAir::speedAtDrop(const LockedDescent& d, double distance) {
  // d(s²)/dx = 2(W − C1·s²)/M while falling, so s² relaxes to VT² over the length M/(2·C1):
  // s² = VT² − (VT² − s0²)·e^(−2x/L), from rest at the apex when the body first rises.
  const double vt2 = d.terminal_ * d.terminal_;
  if (d.initial_ < 0) {
    if (distance <= d.apexDrop_) return 0;
    return std::sqrt(-vt2 * std::expm1(-2 * (distance - d.apexDrop_) / d.length_));
  }
  if (distance <= 0) return d.initial_;
  const double s02 = d.initial_ * d.initial_;
  return std::sqrt(s02 - (vt2 - s02) * std::expm1(-2 * distance / d.length_));
}

double LockedDescent::speed(double t) const {
  const double u = ThroughTheAir::airspeed(*this, t);
  return wind_ == 0 ? u : u - wind_;
}

double LockedDescent::drop(double t) const {
  const double x = ThroughTheAir::drop(*this, t);
  return wind_ == 0 ? x : x - wind_ * t;
}

namespace {

/// The first t ≥ lo where `reached` holds, `reached` false before and true after: the
/// bracket's upper end doubled from `guess` (at most 1100 times, past any double), then
/// bisected to double precision. Infinity when it never holds.
template <typename Reached>
double firstTimeWhen(double lo, double guess, Reached reached) {
  double hi = lo + std::max(guess, 1e-9);
  for (int i = 0; !reached(hi); ++i) {
    if (i >= 1100 || !std::isfinite(hi)) return std::numeric_limits<double>::infinity();
    hi = lo + 2 * (hi - lo);
  }
  return util::bisectTime(lo, hi, [&](double t) { return !reached(t); });
}

}  // namespace

double ThroughTheAir::groundApexTime(const LockedDescent& d) {
  if (d.initial_ >= d.wind_) return 0;
  // Rising over the ground until the airspeed, climbing to VT, reaches w.
  if (d.terminal_ <= d.wind_) return std::numeric_limits<double>::infinity();
  return firstTimeWhen(0.0, d.length_ / d.terminal_, [&](double t) { return airspeed(d, t) >= d.wind_; });
}

double LockedDescent::timeToDrop(double distance) const {
  if (wind_ == 0) return ThroughTheAir::timeToDrop(*this, distance);
  // Past the highest point the speed over the ground, u − w, stays positive (u tends to VT > w
  // monotonically), so the drop climbs through every larger distance once.
  const double apex = ThroughTheAir::groundApexTime(*this);
  if (!std::isfinite(apex) || terminal_ <= wind_) return std::numeric_limits<double>::infinity();
  if (distance <= drop(apex)) return apex;
  return firstTimeWhen(apex, (distance - drop(apex)) / (terminal_ - wind_),
                       [&](double t) { return drop(t) >= distance; });
}

double LockedDescent::speedAtDrop(double distance) const {
  if (wind_ == 0) return ThroughTheAir::speedAtDrop(*this, distance);
  const double apex = ThroughTheAir::groundApexTime(*this);
  if (apex > 0 && distance <= drop(apex)) return 0;  // at or above a rising start's highest point
  const double t = timeToDrop(distance);
  if (!std::isfinite(t)) return 0;
  return std::max(0.0, speed(t));
}

}  // namespace prsls
