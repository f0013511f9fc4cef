#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/results/summary.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

using test::inches;
using test::poundsForce;

Summary run(Scenario scenario, Formulation formulation, double pistonStepInches, Scheme scheme = Scheme::Listing) {
  scenario.simulation.formulation = formulation;
  scenario.simulation.scheme = scheme;
  scenario.simulation.pistonStep = pistonStepInches * 0.0254;
  return summarize(runAnalytic(scenario));
}

// The report's published numbers (docs/theory.md §11), to their printed precision.
TEST(AnalyticEngine, ReproducesTheReportAtTustin) {
  const Summary s = summarize(runAnalytic(test::tustin()));
  EXPECT_EQ(s.endReason, EndReason::FullStroke);
  EXPECT_EQ(s.steps, 240);  // 24 in in 0.1 in stations, none beyond the stroke
  EXPECT_NEAR(inches(s.terminalVelocity), 256.1, 0.05);
  EXPECT_NEAR(poundsForce(s.initialLineTension), 107.9, 0.05);
  EXPECT_NEAR(inches(s.minPayloadSpeed), 81.3, 0.05);
  EXPECT_NEAR(poundsForce(s.finalLineTension), 54.7, 0.05);
  ASSERT_TRUE(s.strokeTime.has_value());
  EXPECT_NEAR(*s.strokeTime, 1.468, 0.0005);
  // The report: the payload speed rises slightly after its minimum, before full stroke.
  EXPECT_GT(s.payloadSpeedAtEnd, s.minPayloadSpeed);
}

struct TightSolution {
  Formulation formulation;
  double strokeTime, minPayloadSpeedInS, finalTensionLbf, endSpeedInS;
};
inline void PrintTo(const TightSolution& c, std::ostream* os) { *os << toString(c.formulation); }


class TightTolerance : public ::testing::TestWithParam<TightSolution> {};

// docs/theory.md §11's tight-tolerance solution of the continuous equations, to its printed digits.
TEST_P(TightTolerance, FineStepMatchesTheContinuousSolution) {
  const TightSolution& expected = GetParam();
  const Summary s = run(test::tustin(), expected.formulation, 0.01);
  ASSERT_TRUE(s.strokeTime.has_value());
  EXPECT_NEAR(*s.strokeTime, expected.strokeTime, 0.00005);
  EXPECT_NEAR(inches(s.minPayloadSpeed), expected.minPayloadSpeedInS, 0.005);
  EXPECT_NEAR(poundsForce(s.finalLineTension), expected.finalTensionLbf, 0.005);
  EXPECT_NEAR(inches(s.payloadSpeedAtEnd), expected.endSpeedInS, 0.005);
}

INSTANTIATE_TEST_SUITE_P(Tustin, TightTolerance,
                         ::testing::Values(TightSolution{Formulation::Report, 1.4682, 81.33, 54.74, 88.99},
                                           TightSolution{Formulation::Consistent, 1.4810, 83.19, 54.76, 90.80}),
                         [](const auto& testInfo) { return std::string(toString(testInfo.param.formulation)); });

TEST(AnalyticEngine, PistonInertiaDefectLowersTheMinimumSpeedByAboutTwoPercent) {
  const Summary seed = run(test::tustin(), Formulation::Report, 0.1);
  const Summary consistent = run(test::tustin(), Formulation::Consistent, 0.1);
  const double relative = (consistent.minPayloadSpeed - seed.minPayloadSpeed) / consistent.minPayloadSpeed;
  EXPECT_NEAR(relative, 0.0224, 0.002);
  EXPECT_NEAR(*consistent.strokeTime - *seed.strokeTime, 1.4810 - 1.4682, 0.0005);
}

TEST(AnalyticEngine, IsothermalEndsMarkedlySlower) {
  const Summary adiabatic = summarize(runAnalytic(test::tustin()));
  const Summary isothermal = summarize(runAnalytic(test::tustinIsothermal()));
  EXPECT_LT(isothermal.payloadSpeedAtEnd, 0.6 * adiabatic.payloadSpeedAtEnd);
  EXPECT_GT(isothermal.finalGasWork, adiabatic.finalGasWork);
}

TEST(AnalyticEngine, SIUnitsGiveTheSameResult) {
  const RunResult imperial = runAnalytic(test::tustin());
  const RunResult si = runAnalytic(loadScenarioFile(test::sourcePath("tests/data/tustin-si.yaml")));
  ASSERT_EQ(imperial.history.size(), si.history.size());
  for (std::size_t i = 0; i < si.history.size(); i += 20) {
    const Station& a = imperial.history[i];
    const Station& b = si.history[i];
    EXPECT_NEAR(a.time, b.time, 1e-9 * imperial.history.back().time);
    EXPECT_NEAR(a.motion.payloadVelocity, b.motion.payloadVelocity, 1e-9 * imperial.terminalVelocity);
    EXPECT_NEAR(a.lineTension, b.lineTension, 1e-9 * imperial.history.front().lineTension);
  }
}

/// Successive changes of a result at Δy, Δy/2, Δy/4 shrink by 2^order.
double convergenceRatio(Formulation formulation, Scheme scheme, double (*metric)(const Summary&)) {
  const double q1 = metric(run(test::tustin(), formulation, 0.4, scheme));
  const double q2 = metric(run(test::tustin(), formulation, 0.2, scheme));
  const double q3 = metric(run(test::tustin(), formulation, 0.1, scheme));
  return (q1 - q2) / (q2 - q3);
}
double strokeTime(const Summary& s) { return *s.strokeTime; }
double endSpeed(const Summary& s) { return s.payloadSpeedAtEnd; }

TEST(AnalyticEngine, RefinedSchemeIsSecondOrderInThePistonStep) {
  for (Formulation formulation : {Formulation::Report, Formulation::Consistent}) {
    for (auto metric : {strokeTime, endSpeed}) {
      const double ratio = convergenceRatio(formulation, Scheme::Refined, metric);
      EXPECT_GT(ratio, 3.5) << toString(formulation);
      EXPECT_LT(ratio, 5.0) << toString(formulation);
    }
  }
}

// The listing's first station starts from rest, so its time step goes as √Δy and its local
// error as Δy^1.5: the listing converges at order 1.5 (ratio 2^1.5 ≈ 2.8), not 2.
TEST(AnalyticEngine, ListingSchemeConvergesAtOrderOneAndAHalf) {
  for (Formulation formulation : {Formulation::Report, Formulation::Consistent}) {
    const double ratio = convergenceRatio(formulation, Scheme::Listing, strokeTime);
    EXPECT_GT(ratio, 2.3) << toString(formulation);
    EXPECT_LT(ratio, 3.3) << toString(formulation);
  }
}

TEST(AnalyticEngine, RefinedAndListingSchemesAgreeAtAFineStep) {
  const Summary listing = run(test::tustin(), Formulation::Consistent, 0.01, Scheme::Listing);
  const Summary refined = run(test::tustin(), Formulation::Consistent, 0.01, Scheme::Refined);
  EXPECT_NEAR(*listing.strokeTime, *refined.strokeTime, 2e-5);
  EXPECT_NEAR(inches(listing.payloadSpeedAtEnd), inches(refined.payloadSpeedAtEnd), 0.01);
}

TEST(AnalyticEngine, ConsistentEnergyLedgerClosesBelowAThousandthOfTheGasWork) {
  for (Scheme scheme : {Scheme::Listing, Scheme::Refined}) {
    const Summary s = run(test::tustin(), Formulation::Consistent, 0.1, scheme);
    EXPECT_LT(s.maxEnergyResidual, 1e-3 * s.finalGasWork) << toString(scheme);
  }
}

TEST(AnalyticEngine, ConsistentEnergyResidualFallsFourfoldWhenTheStepIsHalved) {
  const Summary coarse = run(test::tustin(), Formulation::Consistent, 0.1, Scheme::Refined);
  const Summary fine = run(test::tustin(), Formulation::Consistent, 0.05, Scheme::Refined);
  const double ratio = coarse.maxEnergyResidual / fine.maxEnergyResidual;
  EXPECT_GT(ratio, 3.5);
  EXPECT_LT(ratio, 4.5);
}

TEST(AnalyticEngine, SeedEnergyResidualDoesNotVanishWithTheStep) {
  const Summary coarse = run(test::tustin(), Formulation::Report, 0.1, Scheme::Refined);
  const Summary fine = run(test::tustin(), Formulation::Report, 0.05, Scheme::Refined);
  // The piston-inertia defect is in the equations, not the steps: the residual stays.
  EXPECT_GT(fine.maxEnergyResidual, 0.9 * coarse.maxEnergyResidual);
  EXPECT_GT(coarse.maxEnergyResidual, 1e-3 * coarse.finalGasWork);
}

TEST(AnalyticEngine, LastStationSitsOnTheStrokeWhenTheStepDoesNotDivideIt) {
  Scenario s = test::tustin();
  s.simulation.pistonStep = 0.07 * 0.0254;
  const RunResult r = runAnalytic(s);
  EXPECT_EQ(r.endReason, EndReason::FullStroke);
  EXPECT_NEAR(r.history.back().motion.pistonDisplacement, s.retractor.stroke, 2.6e-7);
  EXPECT_EQ(r.history.size(), 344u);  // ceil(24 / 0.07) stations after the first
}

TEST(AnalyticEngine, MaxTimeEndsTheRunBeforeTheStationThatPassesIt) {
  Scenario s = test::tustin();
  s.simulation.maxTime = 0.5;
  const RunResult r = runAnalytic(s);
  EXPECT_EQ(r.endReason, EndReason::MaxTime);
  EXPECT_LE(r.history.back().time, 0.5);
  EXPECT_GT(r.history.back().time, 0.49);
}

TEST(AnalyticEngine, TooLittlePressureStallsWithAVerdictNotAHang) {
  Scenario s = test::tustin();
  s.retractor.initialGaugePressure = 20 * 6894.757293168361;
  const auto start = std::chrono::steady_clock::now();
  const RunResult r = runAnalytic(s);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_EQ(r.endReason, EndReason::Stalled);
  ASSERT_TRUE(r.stall.has_value());
  EXPECT_LT(r.stall->pistonDisplacement, s.retractor.stroke);
  EXPECT_GT(r.stall->targetDisplacement, r.stall->pistonDisplacement);
}

TEST(AnalyticEngine, PartWayStallKeepsTheStationsReached) {
  Scenario s = test::tustin();
  s.retractor.initialGaugePressure = 140 * 6894.757293168361;
  for (Scheme scheme : {Scheme::Listing, Scheme::Refined}) {
    s.simulation.scheme = scheme;
    const RunResult r = runAnalytic(s);
    EXPECT_EQ(r.endReason, EndReason::Stalled);
    EXPECT_GT(r.history.size(), 20u);
    EXPECT_LT(r.history.back().motion.pistonDisplacement, 0.5 * s.retractor.stroke);
  }
}

TEST(AnalyticEngine, OverPressureThrowsThePayloadUpAndDragKeepsItsSign) {
  Scenario s = test::tustin();
  s.retractor.initialGaugePressure = 2000 * 6894.757293168361;
  const RunResult r = runAnalytic(s);
  EXPECT_TRUE(summarize(r).payloadThrownUpward);
  for (const Station& station : r.history)
    EXPECT_GE(station.parachuteForce * station.motion.confluenceVelocity, 0.0) << station.step;
}

TEST(AnalyticEngine, StartsFromTerminalDescentWithLineTensionAboveWeight) {
  const RunResult r = runAnalytic(test::tustin());
  const Station& first = r.history.front();
  EXPECT_EQ(first.time, 0.0);
  EXPECT_DOUBLE_EQ(first.motion.confluenceVelocity, -first.motion.payloadVelocity);
  EXPECT_NEAR(poundsForce(first.parachuteForce), 62.5, 1e-9);
}

}  // namespace
}  // namespace prsls

namespace prsls {
namespace {

Summary adaptive(Formulation formulation, Scenario s = test::tustin()) {
  s.simulation.formulation = formulation;
  s.simulation.scheme = Scheme::Adaptive;
  return summarize(runAnalytic(s));
}

TEST(AdaptiveScheme, AgreesWithTheStationSchemeAtAFineStepToAMillionth) {
  for (Formulation formulation : {Formulation::Report, Formulation::Consistent}) {
    const Summary fast = adaptive(formulation);
    const Summary fine = run(test::tustin(), formulation, 0.002, Scheme::Refined);
    EXPECT_NEAR(*fast.strokeTime / *fine.strokeTime, 1, 1e-6) << toString(formulation);
    EXPECT_NEAR(fast.minPayloadSpeed / fine.minPayloadSpeed, 1, 1e-6);
    EXPECT_NEAR(fast.finalLineTension / fine.finalLineTension, 1, 1e-6);
    EXPECT_NEAR(fast.payloadSpeedAtEnd / fine.payloadSpeedAtEnd, 1, 1e-6);
    EXPECT_NEAR(fast.initialLineTension / fine.initialLineTension, 1, 1e-12);
  }
}

TEST(AdaptiveScheme, LocatesTheMinimumSpeedAndClosesTheLedger) {
  const Summary s = adaptive(Formulation::Consistent);
  EXPECT_NEAR(inches(s.minPayloadSpeed), 83.19, 0.005);
  EXPECT_LT(s.maxEnergyResidual, 1e-6 * s.finalGasWork);
}

TEST(AdaptiveScheme, LandsAndStallsLikeTheOtherSchemes) {
  Scenario s = test::tustin();
  s.simulation.activationHeight = 200 * 0.0254;
  const Summary landing = adaptive(Formulation::Consistent, s);
  ASSERT_TRUE(landing.impact.has_value());
  EXPECT_NEAR(inches(landing.impact->speed), 174.7, 0.05);
  s.simulation.activationHeight = 120 * 0.0254;
  EXPECT_NEAR(inches(adaptive(Formulation::Consistent, s).impact->speed), 108.6, 0.05);
  Scenario weak = test::tustin();
  weak.retractor.initialGaugePressure = 140 * 6894.757293168361;
  EXPECT_EQ(adaptive(Formulation::Report, weak).endReason, EndReason::Stalled);
}

}  // namespace
}  // namespace prsls
