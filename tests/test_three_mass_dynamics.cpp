#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <utility>

#include "prsls/physics/three_mass_system.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

/// Solves the four equations of motion (piston, payload, canopy, pulley constraint) for
/// [ÿ, ÿp, ÿc, Tc] as a linear system, independently of the report's closed forms.
using Vector4 = std::array<double, 4>;
using Matrix4 = std::array<Vector4, 4>;

/// x with a·x = b, by Gaussian elimination with partial pivoting.
Vector4 solve(Matrix4 a, Vector4 b) {
  for (int col = 0; col < 4; ++col) {
    int pivot = col;
    for (int row = col + 1; row < 4; ++row)
      if (std::abs(a[row][col]) > std::abs(a[pivot][col])) pivot = row;
    std::swap(a[col], a[pivot]);
    std::swap(b[col], b[pivot]);
    for (int row = col + 1; row < 4; ++row) {
      const double factor = a[row][col] / a[col][col];
      for (int k = col; k < 4; ++k) a[row][k] -= factor * a[col][k];
      b[row] -= factor * b[col];
    }
  }
  Vector4 x{};
  for (int row = 3; row >= 0; --row) {
    double sum = b[row];
    for (int k = row + 1; k < 4; ++k) sum -= a[row][k] * x[k];
    x[row] = sum / a[row][row];
  }
  return x;
}

Vector4 solveDirectly(const ThreeMassSystem& sys, Formulation formulation, double gasForce, double vc) {
  const double n = sys.mechanicalAdvantage();
  const double drag = sys.parachute().drag(vc);
  Matrix4 a{};
  Vector4 b{};
  // Piston: Mpist·(ÿ [+ ÿp]) + N·Tc = F − Wpist
  a[0][0] = sys.pistonMass();
  a[0][1] = formulation == Formulation::Consistent ? sys.pistonMass() : 0.0;
  a[0][3] = n;
  b[0] = gasForce - sys.pistonWeight();
  // Payload: Mp·ÿp − (N+1)·Tc = −F − Wp
  a[1][1] = sys.payloadMass();
  a[1][3] = -(n + 1);
  b[1] = -gasForce - sys.payloadWeight();
  // Canopy: Mc·ÿc − Tc = −drag
  a[2][2] = sys.parachute().apparentMass();
  a[2][3] = -1;
  b[2] = -drag;
  // Pulleys: N·ÿ − ÿp − ÿc = 0
  a[3][0] = n;
  a[3][1] = -1;
  a[3][2] = -1;
  b[3] = 0;
  return solve(a, b);
}

class ClosedForms : public ::testing::TestWithParam<Formulation> {};

TEST_P(ClosedForms, MatchTheDirectSolutionOfTheEquationsOfMotion) {
  const ThreeMassSystem sys(test::tustin());
  const ThreeMassDynamics dyn(sys, GetParam());
  for (double gasForce : {0.0, 1000.0, 4800.0}) {
    for (double vc : {6.5, 3.0, -1.0}) {
      const Vector4 direct = solveDirectly(sys, GetParam(), gasForce, vc);
      const double ac = dyn.confluenceAcceleration(gasForce, vc);
      EXPECT_NEAR(ac, direct[2], 1e-9 * (1 + std::abs(direct[2])));
      EXPECT_NEAR(dyn.pistonAcceleration(gasForce, vc, ac), direct[0], 1e-9 * (1 + std::abs(direct[0])));
      EXPECT_NEAR(dyn.payloadAcceleration(gasForce, vc, ac), direct[1], 1e-9 * (1 + std::abs(direct[1])));
      EXPECT_NEAR(dyn.lineTension(vc, ac), direct[3], 1e-9 * (1 + std::abs(direct[3])));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formulations, ClosedForms, ::testing::Values(Formulation::Report, Formulation::Consistent),
                         [](const auto& testInfo) { return std::string(toString(testInfo.param)); });

TEST(ThreeMassSystem, TerminalVelocityBalancesWeightWithDrag) {
  const ThreeMassSystem sys(test::tustin());
  EXPECT_NEAR(sys.parachute().drag(sys.terminalVelocity()), sys.suspendedWeight(), 1e-12 * sys.suspendedWeight());
  EXPECT_NEAR(test::inches(sys.terminalVelocity()), 256.1, 0.05);  // report: 256 in/s (21.3 ft/s)
}

TEST(ThreeMassSystem, DragOpposesMotionInBothDirections) {
  const ThreeMassSystem sys(test::tustin());
  EXPECT_GT(sys.parachute().drag(2.0), 0.0);
  EXPECT_LT(sys.parachute().drag(-2.0), 0.0);
  EXPECT_LT(sys.parachute().dragPower(-2.0), 0.0);
}

TEST(ThreeMassSystem, ApparentMassIsAirInAHemisphere) {
  const Scenario s = test::tustin();
  const ThreeMassSystem sys(s);
  const double r = s.parachute.diameter / 2;
  EXPECT_DOUBLE_EQ(sys.parachute().apparentMass(), 2.0 / 3.0 * M_PI * r * r * r * s.environment.airDensity);
}

TEST(ThreeMassSystem, PorosityCorrectedApparentMassScalesTheHemisphereDown) {
  Scenario s = test::tustin();
  const double hemisphere = ThreeMassSystem(s).parachute().apparentMass();
  s.parachute.apparentMass = ApparentMassModel::PorosityCorrected;
  s.parachute.porosity = 0;
  EXPECT_DOUBLE_EQ(ThreeMassSystem(s).parachute().apparentMass(), hemisphere);  // solid cloth: the report's
  double previous = hemisphere;
  for (double porosity : {0.1, 0.2, 0.3, 0.4, 0.5}) {
    s.parachute.porosity = porosity;
    const double mass = ThreeMassSystem(s).parachute().apparentMass();
    EXPECT_LT(mass, previous) << porosity;
    EXPECT_GT(mass, 0) << porosity;
    previous = mass;
  }
  // The correlation's value at 30 %: 1 − 0.4395 − 0.0233775 + 0.0340902.
  EXPECT_NEAR(Parachute::porosityFactor(0.3), 0.5712127, 1e-7);
}

}  // namespace
}  // namespace prsls
