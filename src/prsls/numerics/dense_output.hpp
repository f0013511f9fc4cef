#pragma once
/// @file
/// Dense output between two integrator steps: quintic Hermite interpolation of a coordinate
/// from its value, rate and second rate at both ends (so position, velocity and acceleration
/// at a sample are mutually consistent and exact at the ends), and cubic Hermite for
/// quantities known with their first derivative only (the work integrals). Samples cost
/// arithmetic only, where a Simbody realization per sample would cost far more than the
/// integration itself.

#include <optional>

#include "prsls/util/bracket.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls::numerics {

/// A coordinate and its first two time derivatives.
struct Kinematic {
  double value = 0, rate = 0, secondRate = 0;
};

/// The quintic through `start` at t0 and `end` at t1, evaluated (with its derivatives) at t.
Kinematic interpolateQuintic(double t0, const Kinematic& start, double t1, const Kinematic& end, double t);

/// interpolateQuintic's Hermite basis at t in [t0, t1], formed once for the many quantities a
/// row interpolates at one instant (the same arithmetic, so the same bits).
class QuinticBasis {
public:
  PRSLS_INTERNAL QuinticBasis(double t0, double t1, double t);
  PRSLS_INTERNAL Kinematic operator()(const Kinematic& start, const Kinematic& end) const;

private:
  double h_;
  double p_[6], dp_[6], ddp_[6];
};

/// The same quintic as interpolateQuintic, its coefficients formed once for many evaluations
/// (a curve evaluated at thousands of points): in powers of s = (t − t0)/(t1 − t0), with the
/// ends' difference formed first so a coordinate far from zero keeps its digits.
class QuinticSegment {
public:
  QuinticSegment(double t0, const Kinematic& start, double t1, const Kinematic& end);
  double startTime() const { return t0_; }
  double endTime() const { return t0_ + h_; }
  /// Value and rate at time t.
  double valueAt(double t) const { return start_ + riseAt(parameterAt(t)); }
  double rateAt(double t) const { return slopeAt(parameterAt(t)) / h_; }
  double secondRateAt(double t) const { return curvatureAt(parameterAt(t)) / (h_ * h_); }
  /// The first time in the segment where the value reaches `level`, given that the value
  /// starts below it and ends at or above it: parameterReaching from the guess's parameter.
  double firstTimeReaching(double level, double guess) const {
    return timeAt(parameterReaching(level, parameterAt(guess)));
  }

  // The polynomial in its own parameter s = (t − t0)/h: 0 at the start, 1 at the end. A walk
  // along many levels works here, with one division a level fewer than in time.
  double duration() const { return h_; }
  double timeAt(double s) const { return t0_ + s * h_; }
  double parameterAt(double t) const { return (t - t0_) / h_; }
  // In Estrin's form (pairs of terms, then pairs of pairs): a shorter chain of dependent
  // operations than Horner's, which is what a root finder waits on.
  /// value − value at the start.
  double riseAt(double s) const {
    const double s2 = s * s;
    return s * ((c_[1] + c_[2] * s) + s2 * ((c_[3] + c_[4] * s) + s2 * c_[5]));
  }
  /// dvalue/ds and d²value/ds² (the rates times h and h²).
  double slopeAt(double s) const {
    const double s2 = s * s;
    return (d_[1] + d_[2] * s) + s2 * ((d_[3] + d_[4] * s) + s2 * d_[5]);
  }
  double curvatureAt(double s) const { return (e_[2] + e_[3] * s) + s * s * (e_[4] + e_[5] * s); }
  /// The first s in [0, 1] where the value reaches `level`, given that it starts below and ends
  /// at or above it: Newton's method from `guess` (outside (0, 1): from the chord's crossing),
  /// kept inside a shrinking bracket, to double precision; 100 iterations at most.
  double parameterReaching(double level, double guess) const;
  /// A first guess for parameterReaching that depends on nothing but the level: the inverse
  /// function's cubic Hermite (s against the value, from the slopes at both ends), close enough
  /// for two Newton corrections while the value rises through the segment; −1 when it does not
  /// rise at both ends. Levels guessed this way do not wait on one another.
  double parameterGuess(double level) const {
    if (!(inverseRise_ > 0)) return -1;
    const double u = (level - start_) * inverseRise_, v = 1 - u;
    return u * (v * v * inverseSlope0_ + u * ((3 - 2 * u) - v * inverseSlope1_));
  }

private:
  double t0_, h_;
  double start_;
  double c_[6];  ///< c_[0] = 0: the value is start_ + Σ c_k s^k
  double d_[6];  ///< k·c_k: the slope's coefficients (d_[0] unused)
  double e_[6];  ///< k·(k − 1)·c_k: the curvature's (e_[0], e_[1] unused)
  /// 1/rise over the segment, and rise/slope at each end (the inverse's slopes in u = rise
  /// fraction); inverseRise_ = 0 when the value does not rise at both ends.
  double inverseRise_ = 0, inverseSlope0_ = 0, inverseSlope1_ = 0;
};

/// The instant inside a step where a coordinate's speed |rate| is least, given its motion along
/// the step (`at(t)` gives the Kinematic at t): where the rate passes zero (the speed is zero
/// there), or where the second rate passes zero as the speed stops falling. nullopt when the
/// speed is least at an end of the step. Bisection to double precision in time.
template <typename At>
std::optional<double> timeOfLeastSpeed(double t0, const Kinematic& start, double t1, const Kinematic& end, At at) {
  const auto bisect = [&](auto positiveBefore) {
    return util::bisectTime(t0, t1, [&](double t) { return positiveBefore(at(t)); });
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
/// Its slope at t.
double interpolateCubicSlope(double t0, double value0, double rate0, double t1, double value1, double rate1, double t);

}  // namespace prsls::numerics

PRSLS_PUBLIC_END
