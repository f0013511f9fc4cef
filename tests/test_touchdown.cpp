#include <gtest/gtest.h>

#include <iomanip>
#include <sstream>

#include <cmath>
#include <limits>

#include "prsls/analytic/detail/descent.hpp"
#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/physics/locked_descent.hpp"
#include "prsls/results/summary.hpp"
#include "test_support.hpp"
#include "prsls/touchdown/activation_study.hpp"

namespace prsls {
namespace {

using test::inches;

/// RK4 on M·ds/dt = W − C1·s|s|, dx/dt = s: an independent check of the closed forms.
struct Numerical {
  double speed, drop;
};
Numerical integrate(double mass, double weight, double c1, double s0, double t) {
  const int n = 20000;
  const double h = t / n;
  double s = s0, x = 0;
  const auto f = [&](double v) { return (weight - c1 * v * std::abs(v)) / mass; };
  for (int i = 0; i < n; ++i) {
    const double k1 = f(s), k2 = f(s + h / 2 * k1), k3 = f(s + h / 2 * k2), k4 = f(s + h * k3);
    const double l1 = s, l2 = s + h / 2 * k1, l3 = s + h / 2 * k2, l4 = s + h * k3;
    s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    x += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
  }
  return {s, x};
}

class LockedDescentBranches : public ::testing::TestWithParam<double> {};

TEST_P(LockedDescentBranches, ClosedFormMatchesNumericalIntegration) {
  const double mass = 53.0, weight = 278.0, c1 = 6.5;  // about Tustin, SI
  const double s0 = GetParam() * std::sqrt(weight / c1);
  const LockedDescent descent(mass, weight, c1, s0);
  for (double t : {0.1, 0.7, 2.5}) {
    const Numerical reference = integrate(mass, weight, c1, s0, t);
    EXPECT_NEAR(descent.speed(t), reference.speed, 1e-9 * std::abs(s0) + 1e-9);
    EXPECT_NEAR(descent.drop(t), reference.drop, 1e-9 * (1 + std::abs(reference.drop)));
    if (reference.drop > 0) {
      EXPECT_NEAR(descent.timeToDrop(descent.drop(t)), t, 1e-9 * t);
    }
  }
}

// Slower than terminal, faster, exactly terminal, and thrown upward.
INSTANTIATE_TEST_SUITE_P(InitialSpeeds, LockedDescentBranches, ::testing::Values(0.65, 1.8, 1.0, -0.4));

Scenario tustinConsistent(Scheme scheme = Scheme::Refined) {
  Scenario s = test::tustin();
  s.simulation.formulation = Formulation::Consistent;
  s.simulation.scheme = scheme;
  s.simulation.pistonStep = 0.01 * 0.0254;
  return s;
}

double momentumUp(const ThreeMassSystem& sys, const Station& s) {
  const ThreeMassMotion& m = s.motion;
  return sys.payloadMass() * m.payloadVelocity + sys.pistonMass() * (m.payloadVelocity + m.pistonVelocity) -
         sys.parachute().apparentMass() * m.confluenceVelocity;
}

/// The last row before the lock and the first after it.
std::pair<Station, Station> aroundTheLock(const RunResult& r) {
  for (std::size_t i = 1; i < r.history.size(); ++i)
    if (r.history[i].pistonLocked && !r.history[i - 1].pistonLocked) return {r.history[i - 1], r.history[i]};
  ADD_FAILURE() << "no lock";
  return {};
}

TEST(Touchdown, LockConservesMomentumInBothEngines) {
  Scenario s = tustinConsistent();
  s.simulation.activationHeight = 200 * 0.0254;
  const ThreeMassSystem sys(s);
  for (const RunResult& r : {runAnalytic(s), runSimbody(s)}) {
    const auto [before, after] = aroundTheLock(r);
    EXPECT_NEAR(before.time, after.time, 1e-12) << r.engine;
    EXPECT_NEAR(momentumUp(sys, after), momentumUp(sys, before), 1e-9 * std::abs(momentumUp(sys, before))) << r.engine;
    EXPECT_LT(after.kineticEnergy, before.kineticEnergy) << r.engine;  // inelastic
    EXPECT_NEAR(after.motion.pistonVelocity, 0, 1e-12) << r.engine;
    EXPECT_NEAR(after.motion.confluenceVelocity, -after.motion.payloadVelocity, 1e-9) << r.engine;
  }
}

TEST(Touchdown, PayloadSpeedsUpSharplyAtTheLock) {
  Scenario s = tustinConsistent();
  s.simulation.activationHeight = 200 * 0.0254;
  const Summary summary = summarize(runAnalytic(s));
  ASSERT_TRUE(summary.lock.has_value());
  EXPECT_NEAR(inches(summary.lock->payloadSpeedBefore), 90.80, 0.01);
  EXPECT_NEAR(inches(summary.lock->payloadSpeedAfter), 168.0, 0.05);
}

struct ReportedImpact {
  double heightInches, speedInS;
  ImpactPhase phase;
};

void PrintTo(const ReportedImpact& impact, std::ostream* out) {
  *out << impact.heightInches << " in, " << impact.speedInS << " in/s";
}

class ReportedImpacts : public ::testing::TestWithParam<ReportedImpact> {};

TEST_P(ReportedImpacts, BothEnginesLandAsTheIssueSays) {
  Scenario s = tustinConsistent();
  s.simulation.activationHeight = GetParam().heightInches * 0.0254;
  const Summary analytic = summarize(runAnalytic(s));
  const Summary simbody = summarize(runSimbody(s));
  for (const Summary& summary : {analytic, simbody}) {
    ASSERT_TRUE(summary.impact.has_value());
    EXPECT_EQ(summary.endReason, EndReason::Touchdown);
    EXPECT_EQ(summary.impact->phase, GetParam().phase);
    EXPECT_NEAR(inches(summary.impact->speed), GetParam().speedInS, 0.05);
  }
  EXPECT_NEAR(simbody.impact->speed / analytic.impact->speed, 1, 1e-5);
  EXPECT_NEAR(simbody.impact->time / analytic.impact->time, 1, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Tustin, ReportedImpacts,
                         ::testing::Values(ReportedImpact{120, 108.6, ImpactPhase::Retracting},
                                           ReportedImpact{163.9, 83.19, ImpactPhase::Retracting},
                                           ReportedImpact{200, 174.7, ImpactPhase::AfterStroke}),
                         // Named by the case: gtest's default prints the struct's bytes, padding
                         // included, which differ from run to run and so break ctest's discovery.
                         [](const ::testing::TestParamInfo<ReportedImpact>& instance) {
                           std::ostringstream height;
                           height << std::fixed << std::setprecision(1) << instance.param.heightInches;
                           std::string name = "ActivatedAt" + height.str() + "in";
                           for (char& c : name)
                             if (c == '.') c = '_';
                           return name;
                         });

TEST(Touchdown, EnergyLedgerClosesThroughTheLock) {
  Scenario s = tustinConsistent();
  s.simulation.activationHeight = 230 * 0.0254;
  const Summary analytic = summarize(runAnalytic(s));
  const Summary simbody = summarize(runSimbody(s));
  EXPECT_LT(analytic.maxEnergyResidual, 1e-4 * analytic.finalGasWork);
  EXPECT_LT(simbody.maxEnergyResidual, 1e-6 * simbody.finalGasWork);
  EXPECT_GT(simbody.lock->energyLoss, 0);
}

/// One run that never meets the ground, for the curve.
RunResult unlimitedDescent(Scenario s, bool simbody) {
  s.simulation.activationHeight = 1e9;
  return simbody ? runSimbody(s) : runAnalytic(s);
}

TEST(ImpactCurve, MatchesTheTouchdownOfADedicatedRun) {
  const Scenario s = tustinConsistent();
  const RunResult once = unlimitedDescent(s, false);
  const ImpactCurve curve(once);
  for (double inchesHigh : {50.0, 150.0, 188.0, 195.0, 300.0}) {
    Scenario own = s;
    own.simulation.activationHeight = inchesHigh * 0.0254;
    const Summary dedicated = summarize(runAnalytic(own));
    const auto point = curve.at(inchesHigh * 0.0254);
    ASSERT_TRUE(point.has_value());
    EXPECT_NEAR(point->speed / dedicated.impact->speed, 1, 1e-6) << inchesHigh;
    EXPECT_EQ(point->phase, dedicated.impact->phase) << inchesHigh;
  }
}

TEST(ImpactCurve, JumpsAtFullStrokeFromTheStrokeSpeedToTheLockSpeed) {
  const Scenario s = tustinConsistent();
  const RunResult run = unlimitedDescent(s, false);
  const ImpactCurve curve(run);
  ASSERT_TRUE(curve.dropAtFullStroke().has_value());
  const double cliff = *curve.dropAtFullStroke();
  const auto below = curve.at(cliff - 1e-6), above = curve.at(cliff + 1e-6);
  EXPECT_EQ(below->phase, ImpactPhase::Retracting);
  EXPECT_EQ(above->phase, ImpactPhase::AfterStroke);
  EXPECT_NEAR(below->speed, run.lock->payloadSpeedBefore, 1e-6 * below->speed);
  EXPECT_NEAR(above->speed, run.lock->payloadSpeedAfter, 1e-5 * above->speed);
}

TEST(ImpactCurve, WithoutRetractionTheCanopyLandsAtTerminalVelocity) {
  const RunResult run = unlimitedDescent(tustinConsistent(), false);
  const ImpactCurve curve(run);
  EXPECT_NEAR(curve.at(1e-9)->speed, run.terminalVelocity, 1e-6 * run.terminalVelocity);
  // And a locked system already at terminal velocity stays there.
  const ThreeMassSystem sys(test::tustin());
  const LockedDescent steady(sys.payloadMass() + sys.pistonMass() + sys.parachute().apparentMass(),
                             sys.suspendedWeight(), sys.parachute().dragConstant(), sys.terminalVelocity());
  EXPECT_NEAR(steady.speed(3.0), sys.terminalVelocity(), 1e-12 * sys.terminalVelocity());
}

TEST(ActivationStudy, FindsTheOptimumWindowAndRobustHeight) {
  for (bool simbody : {false, true}) {
    const RunResult run = unlimitedDescent(tustinConsistent(), simbody);
    const ImpactCurve curve(run);
    ActivationRequest request{12 * 0.0254, 250 * 0.0254, 0.0254, 12 * 0.0254, 10 * 0.3048};
    const ActivationStudy study = studyActivation(curve, request);
    EXPECT_NEAR(inches(study.optimal.activationHeight), 163.9, 0.1) << simbody;
    EXPECT_NEAR(inches(study.optimal.speed), 83.19, 0.01) << simbody;
    ASSERT_EQ(study.window.size(), 1u);
    EXPECT_NEAR(study.window[0].second, *curve.dropAtFullStroke(), 1e-6);
    EXPECT_NEAR(curve.at(study.window[0].first)->speed, 10 * 0.3048, 1e-6);
    // The robust height keeps the worst of ±E below the cliff, so its worst is retracting.
    EXPECT_LT(study.robust.activationHeight + request.altimeterError, *curve.dropAtFullStroke());
    EXPECT_GE(study.robust.speed, study.optimal.speed);
  }
}

/// The closed-form tail (a run to full stroke and the locked descent after it) against the
/// same descent as rows of a run to max_time, height by height and on a fine grid.
void expectTailMatchesRows(const Scenario& scenario) {
  Scenario toStroke = scenario;
  toStroke.simulation.activationHeight.reset();
  const RunResult stroke = runAnalytic(toStroke);
  ASSERT_EQ(stroke.endReason, EndReason::FullStroke);
  const ImpactCurve closed(stroke, lockedTailOf(ThreeMassSystem(toStroke), stroke.history.back(), toStroke.simulation.maxTime));
  const RunResult rows = unlimitedDescent(scenario, false);
  const ImpactCurve sampled(rows);
  EXPECT_EQ(closed.dropAtFullStroke(), sampled.dropAtFullStroke());
  EXPECT_NEAR(closed.reach(), sampled.reach(), 1e-9 * sampled.reach());
  const double step = 0.1 * 0.0254;
  const long count = static_cast<long>(closed.reach() / step) - 1;
  const std::vector<double> grid = closed.speedsOnGrid(0, step, count);
  for (long k = 1; k < count; k += 7) {
    const double height = static_cast<double>(k) * step;
    const auto a = closed.at(height), b = sampled.at(height);
    ASSERT_TRUE(a && b) << height;
    EXPECT_EQ(a->phase, b->phase) << inches(height) << " in";
    EXPECT_NEAR(a->speed, b->speed, 1e-9 * b->speed + 1e-12) << inches(height) << " in";
    EXPECT_NEAR(grid[static_cast<std::size_t>(k)], a->speed, 1e-12 * a->speed + 1e-12) << inches(height) << " in";
  }
}

TEST(ImpactCurve, ClosedFormLockedDescentMatchesTheRowsOfALongerRun) { expectTailMatchesRows(tustinConsistent()); }

// Found by comparing the pressure-weight grid's sweep.csv before and after the closed-form
// tail: a light payload on a strong retractor drops further while retracting (66 in) than
// where the piston locks (57.5 in); heights in between are first reached on the way down
// during the retraction, not after the lock.
TEST(ImpactCurve, ALightPayloadThatDropsFurtherThanWhereItLocksIsFoundOnTheRetraction) {
  Scenario light = tustinConsistent();
  light.payload.suspendedWeight = 50 * 4.4482216152605;  // lbf
  expectTailMatchesRows(light);
  const RunResult stroke = runAnalytic(light);
  const ImpactCurve curve(stroke, lockedTailOf(ThreeMassSystem(light), stroke.history.back(), light.simulation.maxTime));
  const auto beyondTheLock = curve.at(*curve.dropAtFullStroke() + 0.05);
  ASSERT_TRUE(beyondTheLock.has_value());
  EXPECT_EQ(beyondTheLock->phase, ImpactPhase::Retracting);
}

TEST(LockedDescent, SpeedAtADropIsTheSpeedAtTheTimeOfThatDrop) {
  for (double start : {0.65, 1.8, 1.0, -0.4}) {
    const double mass = 53.0, weight = 278.0, c1 = 6.5;
    const LockedDescent descent(mass, weight, c1, start * std::sqrt(weight / c1));
    for (double x : {0.01, 0.5, 3.0, 40.0})
      EXPECT_NEAR(descent.speedAtDrop(x), descent.speed(descent.timeToDrop(x)), 1e-12 * descent.terminalVelocity())
          << start << " " << x;
  }
}

// The robust search fills only the band of the fine grid where a candidate can win; against a
// brute-force search over every 0.1 in height (each window's maximum taken in full, the band's
// top at least the cliff margin below the cliff), it must pick the same height with the same
// worst impact, light payloads that rise and heavy ones, or find none where the brute force does.
TEST(ActivationStudy, TheRobustHeightIsTheBruteForceOneAcrossPressuresAndWeights) {
  int found = 0, none = 0;
  for (double margin : {0.0, 0.3048})
  for (double psi : {160.0, 220.0, 300.0})
    for (double lbf : {40.0, 62.5, 90.0}) {
      Scenario s = tustinConsistent();
      s.retractor.initialGaugePressure = psi * 6894.757293168;
      s.payload.suspendedWeight = lbf * 4.4482216152605;
      const RunResult run = unlimitedDescent(s, false);
      const ImpactCurve curve(run);
      if (!curve.dropAtFullStroke()) continue;
      ActivationRequest request{12 * 0.0254, *curve.dropAtFullStroke() + 60 * 0.0254, 0.0254, 12 * 0.0254, 10 * 0.3048, margin, 0};
      const ActivationStudy study = studyActivation(curve, request);
      const double highest = *curve.dropAtFullStroke() - margin - request.altimeterError;
      const double d = 0.1 * 0.0254, e = request.altimeterError;
      const double fineFrom = std::max(0.0, request.from - e), fineTo = std::min(curve.reach(), study.request.to + e);
      const long n = static_cast<long>((fineTo - fineFrom) / d) + 1;
      const std::vector<double> speeds = curve.speedsOnGrid(fineFrom, d, n);
      double best = std::numeric_limits<double>::infinity(), bestHeight = 0;
      for (long k = 0; k < n; ++k) {
        const double h = fineFrom + static_cast<double>(k) * d;
        if (h < request.from - 1e-12 || h > study.request.to + 1e-12 || h > highest + 1e-12) continue;
        double worst = -std::numeric_limits<double>::infinity();
        for (long i = 0; i < n; ++i) {
          const double hi = fineFrom + static_cast<double>(i) * d;
          if (hi <= h + e + 1e-12 && !(hi < h - e - 1e-12)) worst = std::max(worst, speeds[static_cast<std::size_t>(i)]);
        }
        if (worst < best) best = worst, bestHeight = h;
      }
      if (!std::isfinite(best)) {
        EXPECT_FALSE(study.robustFound) << psi << " psi, " << lbf << " lbf";
        ++none;
        continue;
      }
      ASSERT_TRUE(study.robustFound) << psi << " psi, " << lbf << " lbf";
      ++found;
      EXPECT_NEAR(study.robust.activationHeight, bestHeight, 1e-9) << psi << " psi, " << lbf << " lbf";  // the same grid point
      EXPECT_NEAR(study.robust.speed, best, 1e-12 * best) << psi << " psi, " << lbf << " lbf";
      EXPECT_LE(study.robust.activationHeight + request.altimeterError, *curve.dropAtFullStroke() - margin + 1e-9);
    }
  EXPECT_GE(found, 6);
  EXPECT_GE(none, 1);
}

// Found reading the adaptive scheme: in the step where a run ends (ground contact, full stroke,
// a stall) the payload's least speed inside the step was kept even when it came after the end,
// as a row after the last one and as the run's least speed.
TEST(Touchdown, NoRowAndNoLeastSpeedAfterTheEndOfTheRun) {
  int checked = 0;
  for (double inchesHigh = 40; inchesHigh <= 240; inchesHigh += 0.7) {
    Scenario s = tustinConsistent();
    s.simulation.scheme = Scheme::Adaptive;
    s.simulation.activationHeight = inchesHigh * 0.0254;
    const RunResult run = runAnalytic(s);
    for (std::size_t i = 1; i < run.history.size(); ++i)
      ASSERT_GE(run.history[i].time, run.history[i - 1].time) << inchesHigh << " in, row " << i;
    if (run.leastPayloadSpeed) {
      EXPECT_LE(run.leastPayloadSpeed->time, run.history.back().time) << inchesHigh << " in";
    }
    ++checked;
  }
  EXPECT_GT(checked, 250);
}

}  // namespace
}  // namespace prsls

#include "prsls/sweep/case_study.hpp"

namespace prsls {
namespace {

TEST(ActivationStudy, RunningEachHeightGivesTheOneRunStudyWhereTheAirDoesNotDependOnTheGround) {
  // In still air a run past the ground stands for every height: a run fired at each height must
  // give the same study, which checks the machinery that runs each height where it cannot.
  Scenario s = test::tustin();
  s.simulation.scheme = Scheme::Adaptive;
  s.simulation.formulation = Formulation::Consistent;
  const CaseDescent descent = caseDescent(Engine::Analytic, s);
  const ImpactCurve once(descent.run, descent.tail);
  const ImpactCurve each(impactsByRunOf(Engine::Analytic, s));
  ASSERT_TRUE(each.runsEachHeight());
  ASSERT_TRUE(once.dropAtFullStroke() && each.dropAtFullStroke());
  EXPECT_NEAR(*each.dropAtFullStroke(), *once.dropAtFullStroke(), 1e-9);
  ActivationRequest request = activationDefaults(once);
  request.altimeterSd = 0.1;
  const ActivationStudy a = studyActivation(once, request), b = studyActivation(each, request);
  ASSERT_EQ(a.grid.size(), b.grid.size());
  for (std::size_t i = 0; i < a.grid.size(); ++i) {
    EXPECT_NEAR(b.grid[i].speed / a.grid[i].speed, 1.0, 1e-7) << a.grid[i].activationHeight;
    EXPECT_EQ(b.grid[i].phase, a.grid[i].phase) << a.grid[i].activationHeight;
  }
  const double tenthInch = 0.00254;
  EXPECT_NEAR(b.optimal.activationHeight, a.optimal.activationHeight, 1e-3 * tenthInch);
  ASSERT_TRUE(a.robustFound && b.robustFound);
  EXPECT_NEAR(b.robust.activationHeight, a.robust.activationHeight, 1e-9);
  EXPECT_NEAR(b.robust.speed / a.robust.speed, 1.0, 1e-7);
  ASSERT_EQ(a.window.size(), b.window.size());
  for (std::size_t i = 0; i < a.window.size(); ++i) {
    EXPECT_NEAR(b.window[i].first, a.window[i].first, 1e-3 * tenthInch);
    EXPECT_NEAR(b.window[i].second, a.window[i].second, 1e-3 * tenthInch);
  }
  ASSERT_TRUE(a.mostProbable && b.mostProbable);
  EXPECT_NEAR(b.bestProbability, a.bestProbability, 1e-9);
}

}  // namespace
}  // namespace prsls
