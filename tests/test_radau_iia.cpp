// The direct solver's stiff integrator (numerics/detail/radau_iia.hpp) against closed forms:
// its order, a stiff problem's accuracy and cost, a lightly damped stiff oscillator (the elastic
// lines' kind), a law with a jump held and turned at its switch, the quadratures beside the
// coupled components, and its bounds; and its small dense LU (numerics/detail/dense_lu.hpp).

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <vector>

#include "prsls/numerics/detail/dense_lu.hpp"
#include "prsls/numerics/detail/radau_iia.hpp"

namespace prsls::numerics {
namespace {

TEST(DenseLu, SolvesSeededSystemsToRoundingAndRefusesASingularOne) {
  std::mt19937 random(20260415);
  std::uniform_real_distribution<double> entry(-1, 1);
  for (std::size_t n : {1u, 3u, 16u, 40u}) {
    std::vector<double> a(n * n), ar(n * n), ai(n * n), x(n), xr(n), xi(n);
    for (std::size_t k = 0; k < n * n; ++k) a[k] = entry(random), ar[k] = entry(random), ai[k] = entry(random);
    for (std::size_t k = 0; k < n; ++k) x[k] = entry(random), xr[k] = entry(random), xi[k] = entry(random);
    std::vector<double> b(n, 0.0), br(n, 0.0), bi(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        b[i] += a[i * n + j] * x[j];
        const std::complex<double> product = std::complex<double>(ar[i * n + j], ai[i * n + j]) * std::complex<double>(xr[j], xi[j]);
        br[i] += product.real(), bi[i] += product.imag();
      }
    DenseLu real;
    ComplexDenseLu complex;
    ASSERT_TRUE(real.factor(n, a));
    ASSERT_TRUE(complex.factor(n, ar, ai));
    real.solve(b.data());
    complex.solve(br.data(), bi.data());
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_NEAR(b[k], x[k], 1e-11) << n;
      EXPECT_NEAR(br[k], xr[k], 1e-11) << n;
      EXPECT_NEAR(bi[k], xi[k], 1e-11) << n;
    }
  }
  DenseLu singular;
  EXPECT_FALSE(singular.factor(2, {1, 2, 2, 4}));
  ComplexDenseLu complexSingular;
  EXPECT_FALSE(complexSingular.factor(2, {1, 2, 2, 4}, {0, 0, 0, 0}));
}

/// Settings with these tolerances (relative, absolute).
RadauIIA::Settings tolerances(double relative, double absolute) {
  RadauIIA::Settings settings;
  settings.relativeTolerance = relative;
  settings.absoluteTolerance = absolute;
  return settings;
}

/// Steps to `end` (bounded).
void runTo(RadauIIA& radau, double end) {
  for (int i = 0; i < 100000 && radau.time() < end; ++i) radau.step(end);
}

/// x'' = −x with the work-like quadrature w' = x²: x = cos t, w = t/2 + sin 2t/4.
void oscillator(double, const double* y, double* rate) {
  rate[0] = y[1];
  rate[1] = -y[0];
  rate[2] = y[0] * y[0];
}

/// The largest error at t = 2 of the oscillator's coordinate and rate on fixed steps of h (the
/// quadrature is as accurate as Newton's stopping test, which this loose tolerance leaves wide).
double fixedStepError(double h) {
  RadauIIA::Settings settings;
  settings.relativeTolerance = settings.absoluteTolerance = 1.0;  // the error test never binds
  settings.initialStep = settings.maxStep = h;
  RadauIIA radau(3, 2, oscillator, settings);
  const double start[3] = {1, 0, 0};
  radau.initialize(0, start);
  double t = 0;
  for (int i = 0; i < 1000 && t < 2 - 1e-12; ++i) t = radau.step(2.0);
  EXPECT_DOUBLE_EQ(t, 2.0);
  const std::vector<double>& y = radau.state();
  return std::max(std::abs(y[0] - std::cos(2.0)), std::abs(y[1] + std::sin(2.0)));
}

TEST(RadauIIA, IsOfOrderFiveAtTheStepsEnds) {
  // Radau IIA of three stages is of order 2s − 1 = 5: halving the step divides the error by 32.
  const double coarse = fixedStepError(0.2), fine = fixedStepError(0.1);
  EXPECT_LT(fine, 1e-8);
  EXPECT_NEAR(std::log2(coarse / fine), 5.0, 0.25);
}

TEST(RadauIIA, SolvesAStiffProblemInFewStepsToItsTolerance) {
  // Prothero and Robinson's problem, y' = λ·(y − cos t) − sin t, λ = −10⁶: y = cos t. An
  // explicit method would need 10⁷ steps over [0, 10]; with the quadrature w' = y, w = sin t.
  const double lambda = -1e6;
  RadauIIA radau(
      2, 1,
      [lambda](double t, const double* y, double* rate) {
        rate[0] = lambda * (y[0] - std::cos(t)) - std::sin(t);
        rate[1] = y[0];
      },
      tolerances(1e-8, 1e-10));
  const double start[2] = {1, 0};
  radau.initialize(0, start);
  double worst = 0;
  for (int i = 0; i < 100000 && radau.time() < 10; ++i) {
    const double t = radau.step(10.0);
    worst = std::max({worst, std::abs(radau.state()[0] - std::cos(t)), std::abs(radau.state()[1] - std::sin(t))});
  }
  EXPECT_DOUBLE_EQ(radau.time(), 10.0);
  EXPECT_LT(worst, 1e-8);
  EXPECT_LT(radau.counts().accepted, 400u);
}

/// x'' + 2ζω·x' + ω²·x = 0, ω = 3000 rad/s, ζ = 0.05 (a line segment's ring), from x = 1 mm at
/// rest, over 20 periods, with the work-like quadrature w' = x²: the largest error of x against
/// the closed form, and the run's counts.
double dampedOscillatorError(bool secondOrder, RadauIIA::Counts& counts, double& work) {
  const double omega = 3000, zeta = 0.05, amplitude = 1e-3;
  const double damped = omega * std::sqrt(1 - zeta * zeta);
  const auto exact = [&](double t) {
    return amplitude * std::exp(-zeta * omega * t) * (std::cos(damped * t) + zeta * omega / damped * std::sin(damped * t));
  };
  RadauIIA::Settings settings = tolerances(1e-10, 1e-12);
  settings.secondOrder = secondOrder;
  RadauIIA radau(
      3, 2,
      [&](double, const double* y, double* rate) {
        rate[0] = y[1];
        rate[1] = -2 * zeta * omega * y[1] - omega * omega * y[0];
        rate[2] = y[0] * y[0];
      },
      settings);
  const double start[3] = {amplitude, 0, 0};
  radau.initialize(0, start);
  const double end = 20 * 2 * M_PI / damped;
  double worst = 0;
  for (int i = 0; i < 100000 && radau.time() < end; ++i) {
    const double t = radau.step(end);
    worst = std::max(worst, std::abs(radau.state()[0] - exact(t)));
  }
  EXPECT_DOUBLE_EQ(radau.time(), end);
  counts = radau.counts();
  work = radau.state()[2];
  return worst / amplitude;
}

TEST(RadauIIA, FollowsALightlyDampedStiffOscillator) {
  RadauIIA::Counts counts;
  double work = 0;
  EXPECT_LT(dampedOscillatorError(false, counts, work), 1e-8);
  // About 140 steps a period at this tolerance, few of them failed.
  EXPECT_LT(counts.accepted, 4000u);
  EXPECT_LT(counts.rejected, counts.accepted / 20);
}

TEST(RadauIIA, TheSecondOrderFormSolvesTheSameSystems) {
  // Eliminating the coordinates from the iteration matrices changes rounding only, which the
  // error control may turn into a step more or less: the answer to the tolerance, as many steps.
  RadauIIA::Counts full, reduced;
  double fullWork = 0, reducedWork = 0;
  dampedOscillatorError(false, full, fullWork);
  EXPECT_LT(dampedOscillatorError(true, reduced, reducedWork), 1e-8);
  EXPECT_NEAR(static_cast<double>(reduced.accepted), static_cast<double>(full.accepted), 0.01 * static_cast<double>(full.accepted));
  // The work to what the tolerance reaches (1e-10 asked is 2e-8 a step to the controller): the
  // two builds CI makes differ by 2e-8 here.
  EXPECT_NEAR(reducedWork, fullWork, 1e-6 * std::abs(fullWork));
  RadauIIA::Settings odd;
  odd.secondOrder = true;
  EXPECT_THROW(RadauIIA(3, 3, oscillator, odd), std::invalid_argument);
}

/// A mass in free flight into a unilateral spring-damper and out again: x'' = −ω²·x − c·x' where
/// x > 0, else 0 (the force jumps by c·x' at both ends of the contact). From x = −0.5 at 1/s:
/// contact at t = 0.5 s, out at 0.5 + π/ω_d with x' = −exp(−ζωπ/ω_d), free again to t = 1.5 + π/ω_d.
struct Contact {
  static constexpr double omega = 100, zeta = 0.1, damping = 2 * zeta * omega;
  const std::vector<signed char>* branches = nullptr;  ///< held by the integrator, or by sign
  /// x'' at x, x', in contact or not.
  static double acceleration(double x, double v, bool on) { return on ? -omega * omega * x - damping * v : 0.0; }
  void rate(const double* y, double* out) const {
    out[0] = y[1];
    out[1] = acceleration(y[0], y[1], branches ? (*branches)[0] == 1 : y[0] > 0);
  }
  static double damped() { return omega * std::sqrt(1 - zeta * zeta); }
  static double end() { return 1.5 + M_PI / damped(); }
  static double exitSpeed() { return -std::exp(-zeta * omega * M_PI / damped()); }
};

RadauIIA::Counts runContact(bool switches, std::vector<double>& end) {
  Contact contact;
  RadauIIA radau(2, 2, [&contact](double, const double* y, double* rate) { contact.rate(y, rate); },
                 tolerances(1e-10, 1e-12));
  if (switches) {
    radau.setSwitches(1, [](double, const double* y, double* g) { g[0] = y[0]; });
    contact.branches = &radau.branches();
  }
  const double start[2] = {-0.5, 1.0};
  radau.initialize(0, start);
  runTo(radau, Contact::end());
  end = radau.state();
  return radau.counts();
}

TEST(RadauIIA, HoldsABranchThroughEachStepAndTurnsItWhereItsSwitchChangesSign) {
  std::vector<double> held, bySign;
  const RadauIIA::Counts turning = runContact(true, held), straddling = runContact(false, bySign);
  EXPECT_NEAR(held[0], Contact::exitSpeed() * 1.0, 1e-9);  // a second of free flight after
  EXPECT_NEAR(held[1], Contact::exitSpeed(), 1e-9);
  EXPECT_EQ(turning.turns, 2u);  // into the contact and out of it
  // Steps across the jumps fail and shrink, again and again: the same answer at a cost.
  EXPECT_NEAR(bySign[1], Contact::exitSpeed(), 1e-7);
  EXPECT_LT(3 * turning.rejected, straddling.rejected);
  EXPECT_LT(turning.evaluations, straddling.evaluations);
}

/// Two such masses apart (x₁, x₂, then their rates), into their contacts at 0.5 s and 0.75 s: each
/// switch's law reads its own mass's columns only.
RadauIIA::Counts runTwoContacts(bool columns, std::vector<double>& end) {
  const std::vector<signed char>* branches = nullptr;
  RadauIIA radau(
      4, 4,
      [&branches](double, const double* y, double* rate) {
        for (std::size_t i = 0; i < 2; ++i) {
          rate[i] = y[2 + i];
          rate[2 + i] = Contact::acceleration(y[i], y[2 + i], (*branches)[i] == 1);
        }
      },
      tolerances(1e-10, 1e-12));
  radau.setSwitches(2, [](double, const double* y, double* g) { g[0] = y[0], g[1] = y[1]; });
  branches = &radau.branches();
  if (columns) radau.setSwitchColumns({{0, 2}, {1, 3}});
  const double start[4] = {-0.5, -0.75, 1.0, 1.0};
  radau.initialize(0, start);
  runTo(radau, Contact::end());
  end = radau.state();
  return radau.counts();
}

TEST(RadauIIA, ATurnReevaluatesOnlyTheColumnsItsSwitchReads) {
  std::vector<double> targeted, whole;
  const RadauIIA::Counts partial = runTwoContacts(true, targeted), full = runTwoContacts(false, whole);
  EXPECT_EQ(partial.turns, 4u);
  EXPECT_GT(partial.partialJacobians, 0u);
  EXPECT_EQ(full.partialJacobians, 0u);
  // The same closed forms: a second and three quarters of one of free flight after the contacts.
  EXPECT_NEAR(targeted[2], Contact::exitSpeed(), 1e-9);
  EXPECT_NEAR(targeted[3], Contact::exitSpeed(), 1e-9);
  EXPECT_NEAR(targeted[0], Contact::exitSpeed() * 1.0, 1e-9);
  EXPECT_NEAR(targeted[1], Contact::exitSpeed() * 0.75, 1e-9);
  EXPECT_LT(partial.evaluations, full.evaluations);
}

TEST(RadauIIA, RefusesSwitchColumnsOutsideTheCoupledComponents) {
  RadauIIA radau(3, 2, [](double, const double* y, double* rate) { rate[0] = y[1], rate[1] = -y[0], rate[2] = 1; },
                 tolerances(1e-8, 1e-10));
  radau.setSwitches(1, [](double, const double* y, double* g) { g[0] = y[0]; });
  EXPECT_THROW(radau.setSwitchColumns({{2}}), std::invalid_argument);
  EXPECT_THROW(radau.setSwitchColumns({{0}, {1}}), std::invalid_argument);
  EXPECT_NO_THROW(radau.setSwitchColumns({{0, 1}}));
}

TEST(RadauIIA, QuadraturesTogetherAreHeldToTheirLargestNotEachToItsOwnSize) {
  // The oscillator x = cos t with two works beside it, a large smooth one (∫1 = t) and a small
  // one of three times the frequency (∫10⁻⁶·x³): apart, the small one is held to its own size and
  // holds the steps; together, each is held to the largest work's tolerance (a ledger's terms,
  // to its largest).
  const auto run = [](bool together, std::vector<double>& end) {
    RadauIIA::Settings settings = tolerances(1e-8, 1e-16);
    settings.quadraturesTogether = together;
    RadauIIA radau(
        4, 2,
        [](double, const double* y, double* rate) {
          rate[0] = y[1], rate[1] = -y[0], rate[2] = 1, rate[3] = 1e-6 * y[0] * y[0] * y[0];
        },
        settings);
    const double start[4] = {1, 0, 0, 0};
    radau.initialize(0, start);
    runTo(radau, 20.0);
    end = radau.state();
    return radau.counts().accepted;
  };
  std::vector<double> apart, together;
  const std::size_t stepsApart = run(false, apart), stepsTogether = run(true, together);
  const double small = 1e-6 * (std::sin(20.0) - std::pow(std::sin(20.0), 3) / 3);  // ∫₀²⁰ 10⁻⁶·cos³ t dt
  EXPECT_NEAR(together[2], 20.0, 1e-12);
  EXPECT_NEAR(together[3], small, 1e-6 * 20);  // to the largest work's tolerance
  EXPECT_NEAR(apart[3], small, 1e-6 * std::abs(small));
  EXPECT_LT(3 * stepsTogether, 2 * stepsApart);
}

TEST(RadauIIA, StepsEndAtTheEndTimeAskedAndIntegrateTheQuadratures) {
  RadauIIA::Settings settings;
  RadauIIA radau(3, 2, oscillator, settings);
  const double start[3] = {1, 0, 0};
  radau.initialize(0, start);
  for (double end : {1e-3, 0.25, 0.2500001, 1.0}) {
    double t = radau.time();
    for (int i = 0; i < 10000 && t < end; ++i) {
      t = radau.step(end);
      EXPECT_LE(t, end);
    }
    EXPECT_DOUBLE_EQ(t, end);
  }
  EXPECT_NEAR(radau.state()[0], std::cos(1.0), 1e-8);
  EXPECT_NEAR(radau.state()[2], 0.5 + std::sin(2.0) / 4, 1e-8);
  EXPECT_THROW(radau.step(0.5), std::invalid_argument);
}

TEST(RadauIIA, GivesUpAfterItsStepBudget) {
  RadauIIA::Settings settings;
  settings.maxStep = 1e-3;
  settings.maxSteps = 50;
  RadauIIA radau(3, 2, oscillator, settings);
  const double start[3] = {1, 0, 0};
  radau.initialize(0, start);
  EXPECT_THROW(
      {
        for (int i = 0; i < 100; ++i) radau.step(1.0);
      },
      std::runtime_error);
}

}  // namespace
}  // namespace prsls::numerics
