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

double LockedDescent::airspeed(double t) const {
  if (initial_ < 0) {
    if (t < apexTime_) return -terminal_ * std::tan(apexAngle_ - rate_ * t);
    return terminal_ * std::tanh(rate_ * (t - apexTime_));
  }
  if (initial_ < terminal_) return terminal_ * std::tanh(rate_ * t + phase_);
  if (initial_ > terminal_) return terminal_ / std::tanh(rate_ * t + phase_);
  return terminal_;
}

double LockedDescent::acceleration(double t) const {
  const double s = airspeed(t);
  return (weight_ - drag_ * s * std::abs(s)) / mass_;
}

double LockedDescent::airDrop(double t) const {
  if (initial_ < 0) {
    if (t < apexTime_) return -length_ * std::log(std::cos(apexAngle_ - rate_ * t) / std::cos(apexAngle_));
    return apexDrop_ + length_ * logCosh(rate_ * (t - apexTime_));
  }
  if (initial_ < terminal_) return length_ * (logCosh(rate_ * t + phase_) - logPhase_);
  if (initial_ > terminal_) return length_ * (logSinh(rate_ * t + phase_) - logPhase_);
  return terminal_ * t;
}

double LockedDescent::airTimeToDrop(double distance) const {
  if (initial_ < 0) {
    if (distance <= apexDrop_) return apexTime_;
    // Falling from rest at the apex: cosh(κτ) = exp((x − x_apex)/L).
    return apexTime_ + acoshOfExp((distance - apexDrop_) / length_) / rate_;
  }
  if (distance <= 0) return 0;
  if (initial_ < terminal_)
    return (acoshOfExp(distance / length_ + logPhase_) - phase_) / rate_;
  if (initial_ > terminal_) {
    // sinh(κt + φ) = sinh φ · exp(x/L), in logs: asinh of a possibly huge number.
    const double logTarget = logPhase_ + distance / length_;
    const double z = logTarget > 30 ? logTarget + std::log(2.0) : std::asinh(std::exp(logTarget));
    return (z - phase_) / rate_;
  }
  return distance / terminal_;
}

double LockedDescent::airSpeedAtDrop(double distance) const {
  // d(s²)/dx = 2(W − C1·s²)/M while falling, so s² relaxes to VT² over the length M/(2·C1):
  // s² = VT² − (VT² − s0²)·e^(−2x/L), from rest at the apex when the body first rises.
  const double vt2 = terminal_ * terminal_;
  if (initial_ < 0) {
    if (distance <= apexDrop_) return 0;
    return std::sqrt(-vt2 * std::expm1(-2 * (distance - apexDrop_) / length_));
  }
  if (distance <= 0) return initial_;
  const double s02 = initial_ * initial_;
  return std::sqrt(s02 - (vt2 - s02) * std::expm1(-2 * distance / length_));
}

double LockedDescent::speed(double t) const { return wind_ == 0 ? airspeed(t) : airspeed(t) - wind_; }

double LockedDescent::drop(double t) const { return wind_ == 0 ? airDrop(t) : airDrop(t) - wind_ * t; }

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

double LockedDescent::groundApexTime() const {
  if (initial_ >= wind_) return 0;
  // Rising over the ground until the airspeed, climbing to VT, reaches w.
  if (terminal_ <= wind_) return std::numeric_limits<double>::infinity();
  return firstTimeWhen(0.0, length_ / terminal_, [&](double t) { return airspeed(t) >= wind_; });
}

double LockedDescent::timeToDrop(double distance) const {
  if (wind_ == 0) return airTimeToDrop(distance);
  // Past the highest point the speed over the ground, u − w, stays positive (u tends to VT > w
  // monotonically), so the drop climbs through every larger distance once.
  const double apex = groundApexTime();
  if (!std::isfinite(apex) || terminal_ <= wind_) return std::numeric_limits<double>::infinity();
  if (distance <= drop(apex)) return apex;
  return firstTimeWhen(apex, (distance - drop(apex)) / (terminal_ - wind_),
                       [&](double t) { return drop(t) >= distance; });
}

double LockedDescent::speedAtDrop(double distance) const {
  if (wind_ == 0) return airSpeedAtDrop(distance);
  const double apex = groundApexTime();
  if (apex > 0 && distance <= drop(apex)) return 0;  // at or above a rising start's highest point
  const double t = timeToDrop(distance);
  if (!std::isfinite(t)) return 0;
  return std::max(0.0, speed(t));
}

}  // namespace prsls
