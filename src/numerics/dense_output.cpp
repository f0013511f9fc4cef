#include "prsls/numerics/dense_output.hpp"

namespace prsls::numerics {

Kinematic interpolateQuintic(double t0, const Kinematic& a, double t1, const Kinematic& b, double t) {
  const double h = t1 - t0;
  const double s = (t - t0) / h, s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  // Basis for value0, h·rate0, h²·secondRate0, value1, h·rate1, h²·secondRate1.
  const double p[6] = {1 - 10 * s3 + 15 * s4 - 6 * s5, s - 6 * s3 + 8 * s4 - 3 * s5,
                       0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5, 10 * s3 - 15 * s4 + 6 * s5,
                       -4 * s3 + 7 * s4 - 3 * s5, 0.5 * s3 - s4 + 0.5 * s5};
  const double dp[6] = {-30 * s2 + 60 * s3 - 30 * s4, 1 - 18 * s2 + 32 * s3 - 15 * s4,
                        s - 4.5 * s2 + 6 * s3 - 2.5 * s4, 30 * s2 - 60 * s3 + 30 * s4,
                        -12 * s2 + 28 * s3 - 15 * s4, 1.5 * s2 - 4 * s3 + 2.5 * s4};
  const double ddp[6] = {-60 * s + 180 * s2 - 120 * s3, -36 * s + 96 * s2 - 60 * s3, 1 - 9 * s + 18 * s2 - 10 * s3,
                         60 * s - 180 * s2 + 120 * s3, -24 * s + 84 * s2 - 60 * s3, 3 * s - 12 * s2 + 10 * s3};
  const double c[6] = {a.value, h * a.rate, h * h * a.secondRate, b.value, h * b.rate, h * h * b.secondRate};
  Kinematic k;
  for (int i = 0; i < 6; ++i) {
    k.value += p[i] * c[i];
    k.rate += dp[i] * c[i];
    k.secondRate += ddp[i] * c[i];
  }
  k.rate /= h;
  k.secondRate /= h * h;
  return k;
}

double interpolateCubic(double t0, double value0, double rate0, double t1, double value1, double rate1, double t) {
  const double h = t1 - t0;
  const double s = (t - t0) / h;
  return (1 + 2 * s) * (1 - s) * (1 - s) * value0 + s * (1 - s) * (1 - s) * h * rate0 + s * s * (3 - 2 * s) * value1 +
         s * s * (s - 1) * h * rate1;
}

}  // namespace prsls::numerics
