#include <gtest/gtest.h>

#include <cmath>

#include "prsls/physics/gas_law.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

/// ∫ f over [a, b] by composite 5-point Gauss–Legendre, independent of the closed form.
template <typename F>
double integrate(F f, double a, double b, int panels = 200) {
  static const double x[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640, 0.9061798459386640};
  static const double w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
                              0.2369268850561891};
  const double h = (b - a) / panels;
  double sum = 0;
  for (int p = 0; p < panels; ++p) {
    const double mid = a + (p + 0.5) * h;
    for (int i = 0; i < 5; ++i) sum += w[i] * f(mid + x[i] * h / 2) * h / 2;
  }
  return sum;
}

class GasLawBothProcesses : public ::testing::TestWithParam<GasProcess> {
protected:
  GasLaw gas() const {
    Scenario s = test::tustin();
    s.gas.process = GetParam();
    s.gas.polytropicExponent = 1.2;
    return GasLaw(s.retractor, s.gas, s.environment.ambientPressure);
  }
};

TEST_P(GasLawBothProcesses, WorkIsTheIntegralOfTheForce) {
  const GasLaw g = gas();
  const double stroke = test::tustin().retractor.stroke;
  for (double y : {0.1 * stroke, 0.5 * stroke, stroke}) {
    const double quadrature = integrate([&](double x) { return g.force(x); }, 0.0, y);
    EXPECT_NEAR(g.work(y), quadrature, 1e-10 * std::abs(quadrature)) << y;
  }
}

TEST_P(GasLawBothProcesses, ForceIsNetOfAmbientOverThePistonArea) {
  const GasLaw g = gas();
  EXPECT_DOUBLE_EQ(g.force(0), g.pistonArea() * (g.initialAbsolutePressure() - g.ambientPressure()));
}

TEST_P(GasLawBothProcesses, IdealGasLawHoldsForTheFixedCharge) {
  // P·V/T is constant for a closed charge of ideal gas.
  const GasLaw g = gas();
  const double v0 = g.tankVolume();
  for (double y : {0.0, 0.2, 0.6}) {
    const double v = v0 + g.pistonArea() * y;
    EXPECT_NEAR(g.absolutePressure(y) * v / g.temperatureRatio(y), g.initialAbsolutePressure() * v0,
                1e-12 * g.initialAbsolutePressure() * v0);
  }
}

INSTANTIATE_TEST_SUITE_P(Processes, GasLawBothProcesses,
                         ::testing::Values(GasProcess::Adiabatic, GasProcess::Isothermal, GasProcess::Polytropic),
                         [](const auto& testInfo) { return std::string(toString(testInfo.param)); });

TEST(GasLaw, PolytropicLiesBetweenIsothermalAndAdiabaticAndMeetsThemAtItsBounds) {
  Scenario s = test::tustin();
  const auto at = [&](GasProcess process, double exponent) {
    s.gas.process = process;
    s.gas.polytropicExponent = exponent;
    return GasLaw(s.retractor, s.gas, s.environment.ambientPressure);
  };
  const double y = s.retractor.stroke;
  const GasLaw adiabatic = at(GasProcess::Adiabatic, 0), isothermal = at(GasProcess::Isothermal, 0);
  const GasLaw polytropic = at(GasProcess::Polytropic, 1.2);
  EXPECT_GT(polytropic.force(y), adiabatic.force(y));
  EXPECT_LT(polytropic.force(y), isothermal.force(y));
  EXPECT_DOUBLE_EQ(at(GasProcess::Polytropic, s.gas.specificHeatRatio).work(y), adiabatic.work(y));
  EXPECT_NEAR(at(GasProcess::Polytropic, 1 + 1e-6).work(y), isothermal.work(y), 1e-6 * isothermal.work(y));
  // p·V^n is constant along the expansion.
  const double v0 = polytropic.tankVolume(), v = v0 + polytropic.pistonArea() * y;
  EXPECT_NEAR(polytropic.absolutePressure(y) * std::pow(v, 1.2), polytropic.initialAbsolutePressure() * std::pow(v0, 1.2),
              1e-12 * polytropic.initialAbsolutePressure() * std::pow(v0, 1.2));
}

TEST(GasLaw, AdiabaticExpansionCoolsAndFollowsPVk) {
  const Scenario s = test::tustin();
  const GasLaw g(s.retractor, s.gas, s.environment.ambientPressure);
  const double y = s.retractor.stroke;
  const double v = g.tankVolume() + g.pistonArea() * y;
  EXPECT_LT(g.temperatureRatio(y), 1.0);
  EXPECT_NEAR(g.absolutePressure(y) * std::pow(v, 1.4), g.initialAbsolutePressure() * std::pow(g.tankVolume(), 1.4),
              1e-12 * g.initialAbsolutePressure() * std::pow(g.tankVolume(), 1.4));
}

TEST(GasLaw, IsothermalDoesMoreWorkThanAdiabatic) {
  const Scenario s = test::tustin();
  const GasLaw adiabatic(s.retractor, s.gas, s.environment.ambientPressure);
  Scenario::Gas iso = s.gas;
  iso.process = GasProcess::Isothermal;
  const GasLaw isothermal(s.retractor, iso, s.environment.ambientPressure);
  EXPECT_GT(isothermal.work(s.retractor.stroke), adiabatic.work(s.retractor.stroke));
}

}  // namespace
}  // namespace prsls

namespace prsls {
namespace {

TEST(GasLaw, StateAtAgreesWithTheSeparateFormulas) {
  for (GasProcess process : {GasProcess::Adiabatic, GasProcess::Isothermal}) {
    Scenario s = test::tustin();
    s.gas.process = process;
    const GasLaw g(s.retractor, s.gas, s.environment.ambientPressure);
    for (double y : {0.0, 0.1, 0.6}) {
      const GasState state = g.stateAt(y);
      EXPECT_NEAR(state.force, g.force(y), 1e-12 * std::abs(g.force(0)));
      EXPECT_NEAR(state.work, g.work(y), 1e-9 * (1 + std::abs(g.work(0.6))));
      EXPECT_NEAR(state.absolutePressure, g.absolutePressure(y), 1e-12 * g.initialAbsolutePressure());
      EXPECT_NEAR(state.temperatureRatio, g.temperatureRatio(y), 1e-12);
    }
  }
}

}  // namespace
}  // namespace prsls
