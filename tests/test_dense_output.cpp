#include <gtest/gtest.h>

#include <cmath>

#include "prsls/numerics/dense_output.hpp"

namespace prsls::numerics {
namespace {

TEST(DenseOutput, QuinticReproducesAnyQuinticPolynomialExactly) {
  const auto p = [](double t) { return 1 - 2 * t + 3 * t * t - 0.5 * std::pow(t, 3) + 0.25 * std::pow(t, 4) - 0.1 * std::pow(t, 5); };
  const auto dp = [](double t) { return -2 + 6 * t - 1.5 * t * t + std::pow(t, 3) - 0.5 * std::pow(t, 4); };
  const auto ddp = [](double t) { return 6 - 3 * t + 3 * t * t - 2 * std::pow(t, 3); };
  const double t0 = 0.3, t1 = 1.7;
  const Kinematic a{p(t0), dp(t0), ddp(t0)}, b{p(t1), dp(t1), ddp(t1)};
  for (double t : {0.3, 0.5, 1.0, 1.42, 1.7}) {
    const Kinematic k = interpolateQuintic(t0, a, t1, b, t);
    EXPECT_NEAR(k.value, p(t), 1e-12);
    EXPECT_NEAR(k.rate, dp(t), 1e-11);
    EXPECT_NEAR(k.secondRate, ddp(t), 1e-10);
  }
}

TEST(DenseOutput, QuinticErrorFallsAsTheSixthPowerOfTheStep) {
  const auto error = [](double h) {
    const Kinematic a{1, 1, 1}, b{std::exp(h), std::exp(h), std::exp(h)};
    return std::abs(interpolateQuintic(0, a, h, b, 0.3 * h).value - std::exp(0.3 * h));
  };
  EXPECT_NEAR(std::log2(error(0.4) / error(0.2)), 6.0, 0.3);
}

TEST(DenseOutput, CubicReproducesACubic) {
  const auto p = [](double t) { return 2 + t - 4 * t * t + t * t * t; };
  const auto dp = [](double t) { return 1 - 8 * t + 3 * t * t; };
  EXPECT_NEAR(interpolateCubic(1, p(1), dp(1), 3, p(3), dp(3), 2.2), p(2.2), 1e-12);
}

}  // namespace
}  // namespace prsls::numerics
