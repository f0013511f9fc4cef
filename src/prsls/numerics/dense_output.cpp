#include "prsls/numerics/dense_output.hpp"

#include <cmath>

namespace prsls::numerics {

QuinticBasis::QuinticBasis(double t0, double t1, double t) : h_(t1 - t0) {
  const double s = (t - t0) / h_, s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  // Basis for value0, h·rate0, h²·secondRate0, value1, h·rate1, h²·secondRate1.
  const double p[6] = {1 - 10 * s3 + 15 * s4 - 6 * s5, s - 6 * s3 + 8 * s4 - 3 * s5,
                       0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5, 10 * s3 - 15 * s4 + 6 * s5,
                       -4 * s3 + 7 * s4 - 3 * s5, 0.5 * s3 - s4 + 0.5 * s5};
  const double dp[6] = {-30 * s2 + 60 * s3 - 30 * s4, 1 - 18 * s2 + 32 * s3 - 15 * s4,
                        s - 4.5 * s2 + 6 * s3 - 2.5 * s4, 30 * s2 - 60 * s3 + 30 * s4,
                        -12 * s2 + 28 * s3 - 15 * s4, 1.5 * s2 - 4 * s3 + 2.5 * s4};
  const double ddp[6] = {-60 * s + 180 * s2 - 120 * s3, -36 * s + 96 * s2 - 60 * s3, 1 - 9 * s + 18 * s2 - 10 * s3,
                         60 * s - 180 * s2 + 120 * s3, -24 * s + 84 * s2 - 60 * s3, 3 * s - 12 * s2 + 10 * s3};
  for (int i = 0; i < 6; ++i) p_[i] = p[i], dp_[i] = dp[i], ddp_[i] = ddp[i];
}

Kinematic QuinticBasis::operator()(const Kinematic& a, const Kinematic& b) const {
  const double h = h_;
  const double c[6] = {a.value, h * a.rate, h * h * a.secondRate, b.value, h * b.rate, h * h * b.secondRate};
  Kinematic k;
  for (int i = 0; i < 6; ++i) {
    k.value += p_[i] * c[i];
    k.rate += dp_[i] * c[i];
    k.secondRate += ddp_[i] * c[i];
  }
  k.rate /= h;
  k.secondRate /= h * h;
  return k;
}

Kinematic interpolateQuintic(double t0, const Kinematic& a, double t1, const Kinematic& b, double t) {
  return QuinticBasis(t0, t1, t)(a, b);
}

QuinticSegment::QuinticSegment(double t0, const Kinematic& a, double t1, const Kinematic& b)
    : t0_(t0), h_(t1 - t0), start_(a.value) {
  const double d = b.value - a.value;
  const double r0 = h_ * a.rate, r1 = h_ * b.rate, q0 = h_ * h_ * a.secondRate, q1 = h_ * h_ * b.secondRate;
  // The Hermite basis of interpolateQuintic collected by powers of s.
  c_[0] = 0;
  c_[1] = r0;
  c_[2] = 0.5 * q0;
  c_[3] = 10 * d - 6 * r0 - 4 * r1 - 1.5 * q0 + 0.5 * q1;
  c_[4] = -15 * d + 8 * r0 + 7 * r1 + 1.5 * q0 - q1;
  c_[5] = 6 * d - 3 * r0 - 3 * r1 - 0.5 * q0 + 0.5 * q1;
  d_[0] = e_[0] = e_[1] = 0;
  for (int k = 1; k < 6; ++k) d_[k] = k * c_[k];
  for (int k = 2; k < 6; ++k) e_[k] = k * (k - 1) * c_[k];
  const double rise = riseAt(1), slope0 = slopeAt(0), slope1 = slopeAt(1);
  if (rise > 0 && slope0 > 0 && slope1 > 0) {
    inverseRise_ = 1 / rise;
    inverseSlope0_ = rise / slope0;
    inverseSlope1_ = rise / slope1;
  }
}

double QuinticSegment::parameterReaching(double level, double guess) const {
  const double target = level - start_;
  if (guess > 0 && guess < 1) {
    // A close guess (a walk's): two Newton corrections whatever they are, so the common case
    // has no branch to mispredict. A second correction under 1e-9 means the quadratic
    // convergence has passed the last place; anything else takes the guarded iteration below.
    double s = guess, correction = 0;
    for (int i = 0; i < 2; ++i) {
      correction = (riseAt(s) - target) / slopeAt(s);
      s -= correction;
    }
    if (std::abs(correction) <= 1e-9 && s >= 0 && s <= 1) return s;
  }
  double lo = 0, hi = 1;
  double s = guess;
  if (!(s > 0 && s < 1)) {
    const double rise = riseAt(1);
    s = rise > 0 ? target / rise : 0.5;
    if (!(s > 0 && s < 1)) s = 0.5;
  }
  for (int i = 0; i < 100; ++i) {
    const double miss = riseAt(s) - target;
    if (miss == 0) break;
    (miss < 0 ? lo : hi) = s;
    const double slope = slopeAt(s);
    double next = slope > 0 ? s - miss / slope : (lo + hi) / 2;
    const bool newton = next > lo && next < hi;
    if (!newton) next = (lo + hi) / 2;  // Newton left the bracket: bisect
    // Newton converges quadratically: after a correction of 1e-9 the next would be below the
    // last place, so this iterate is final.
    const bool converged = (newton && std::abs(next - s) <= 1e-9) || hi - lo <= 4e-16;
    s = next;
    if (converged) break;
  }
  return s;
}

double interpolateCubic(double t0, double value0, double rate0, double t1, double value1, double rate1, double t) {
  const double h = t1 - t0;
  const double s = (t - t0) / h;
  return (1 + 2 * s) * (1 - s) * (1 - s) * value0 + s * (1 - s) * (1 - s) * h * rate0 + s * s * (3 - 2 * s) * value1 +
         s * s * (s - 1) * h * rate1;
}

double interpolateCubicSlope(double t0, double value0, double rate0, double t1, double value1, double rate1, double t) {
  const double h = t1 - t0;
  const double s = (t - t0) / h;
  // d/dt of the Hermite basis: (6s² − 6s)/h, (3s² − 4s + 1), (6s − 6s²)/h, (3s² − 2s).
  return (6 * s * s - 6 * s) / h * value0 + (3 * s * s - 4 * s + 1) * rate0 + (6 * s - 6 * s * s) / h * value1 +
         (3 * s * s - 2 * s) * rate1;
}

}  // namespace prsls::numerics
