#pragma once
/// @file
/// Dense output between two integrator steps: quintic Hermite interpolation of a coordinate
/// from its value, rate and second rate at both ends (so position, velocity and acceleration
/// at a sample are mutually consistent and exact at the ends), and cubic Hermite for
/// quantities known with their first derivative only (the work integrals). Samples cost
/// arithmetic only, where a Simbody realization per sample would cost far more than the
/// integration itself.

#include <optional>

namespace prsls::numerics {

/// A coordinate and its first two time derivatives.
struct Kinematic {
  double value = 0, rate = 0, secondRate = 0;
};

/// The quintic through `start` at t0 and `end` at t1, evaluated (with its derivatives) at t.
Kinematic interpolateQuintic(double t0, const Kinematic& start, double t1, const Kinematic& end, double t);

/// The same quintic as interpolateQuintic, its coefficients formed once for many evaluations
/// (a curve evaluated at thousands of points): in powers of s = (t − t0)/(t1 − t0), with the
/// ends' difference formed first so a coordinate far from zero keeps its digits.
class QuinticSegment {
public:
  QuinticSegment(double t0, const Kinematic& start, double t1, const Kinematic& end);
  double startTime() const { return t0_; }
  double endTime() const { return t0_ + h_; }
  /// Value and rate at time t.
  double valueAt(double t) const {
    const double s = (t - t0_) / h_;
    return start_ + s * (c_[1] + s * (c_[2] + s * (c_[3] + s * (c_[4] + s * c_[5]))));
  }
  double rateAt(double t) const {
    const double s = (t - t0_) / h_;
    return (c_[1] + s * (2 * c_[2] + s * (3 * c_[3] + s * (4 * c_[4] + s * 5 * c_[5])))) / h_;
  }
  double secondRateAt(double t) const {
    const double s = (t - t0_) / h_;
    return (2 * c_[2] + s * (6 * c_[3] + s * (12 * c_[4] + s * 20 * c_[5]))) / (h_ * h_);
  }
  /// The first time in the segment where the value reaches `level`, given that the value
  /// starts below it and ends at or above it (Newton's method kept inside a shrinking bracket,
  /// to double precision; 100 iterations at most).
  double firstTimeReaching(double level, double guess) const;

private:
  double t0_, h_;
  double start_;
  double c_[6];  ///< c_[0] = 0: the value is start_ + Σ c_k s^k
};

/// The instant inside a step where a coordinate's speed |rate| is least, given its motion along
/// the step (`at(t)` gives the Kinematic at t): where the rate passes zero (the speed is zero
/// there), or where the second rate passes zero as the speed stops falling. nullopt when the
/// speed is least at an end of the step. Bisection to double precision in time.
template <typename At>
std::optional<double> timeOfLeastSpeed(double t0, const Kinematic& start, double t1, const Kinematic& end, At at) {
  const auto bisect = [&](auto positiveBefore) {
    double lo = t0, hi = t1;
    for (int i = 0; i < 80 && hi - lo > 1e-15 * (1 + (hi < 0 ? -hi : hi)); ++i) {
      const double mid = (lo + hi) / 2;
      (positiveBefore(at(mid)) ? lo : hi) = mid;
    }
    return hi;
  };
  if ((start.rate > 0) != (end.rate > 0)) {
    const bool upward = start.rate > 0;
    return bisect([upward](const Kinematic& k) { return (k.rate > 0) == upward; });
  }
  // Same direction throughout: the speed falls while the second rate opposes the rate, so its
  // least value is where the second rate turns to agree with it.
  const double direction = start.rate > 0 ? 1.0 : -1.0;
  if (direction * start.secondRate < 0 && direction * end.secondRate >= 0)
    return bisect([direction](const Kinematic& k) { return direction * k.secondRate < 0; });
  return std::nullopt;
}

/// The cubic through (value, rate) at t0 and t1, evaluated at t.
double interpolateCubic(double t0, double value0, double rate0, double t1, double value1, double rate1, double t);

}  // namespace prsls::numerics
