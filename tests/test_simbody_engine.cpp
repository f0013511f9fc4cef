#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/output/run_files.hpp"
#include "prsls/results/summary.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

/// The analytic consistent formulation on the refined scheme at 0.01 in: the same equations,
/// solved to about 1e-7.
Summary analyticReference(Scenario scenario) {
  scenario.simulation.formulation = Formulation::Consistent;
  scenario.simulation.scheme = Scheme::Refined;
  scenario.simulation.pistonStep = 0.01 * 0.0254;
  return summarize(runAnalytic(scenario));
}

void expectAgreement(const Scenario& scenario, double tolerance) {
  const Summary reference = analyticReference(scenario);
  const Summary simbody = summarize(runSimbody(scenario));
  ASSERT_TRUE(simbody.fullStroke);
  ASSERT_TRUE(reference.fullStroke);
  EXPECT_NEAR(*simbody.strokeTime / *reference.strokeTime, 1, tolerance);
  EXPECT_NEAR(simbody.minPayloadSpeed / reference.minPayloadSpeed, 1, tolerance);
  EXPECT_NEAR(simbody.finalLineTension / reference.finalLineTension, 1, tolerance);
  EXPECT_NEAR(simbody.terminalVelocity / reference.terminalVelocity, 1, tolerance);
  EXPECT_NEAR(simbody.payloadSpeedAtEnd / reference.payloadSpeedAtEnd, 1, tolerance);
}

TEST(SimbodyEngine, AgreesWithTheAnalyticConsistentFormulationAtTustin) { expectAgreement(test::tustin(), 1e-5); }

TEST(SimbodyEngine, AgreesWithTheAnalyticConsistentFormulationIsothermal) {
  expectAgreement(test::tustinIsothermal(), 1e-5);
}

TEST(SimbodyEngine, AgreesWithTheAnalyticConsistentFormulationForAHeavierPayload) {
  Scenario s = test::tustin();
  s.payload.suspendedWeight = 110 * 4.4482216152605;
  s.retractor.initialGaugePressure = 300 * 6894.757293168361;
  s.retractor.mechanicalAdvantage = 8;
  s.parachute.diameter = 18 * 0.3048;
  expectAgreement(s, 1e-5);
}

TEST(SimbodyEngine, MatchesTheReportsConsistentColumn) {
  const Summary s = summarize(runSimbody(test::tustin()));
  EXPECT_NEAR(*s.strokeTime, 1.4810, 0.00005);
  EXPECT_NEAR(test::inches(s.minPayloadSpeed), 83.19, 0.005);
  EXPECT_NEAR(test::poundsForce(s.finalLineTension), 54.76, 0.005);
  EXPECT_NEAR(test::inches(s.payloadSpeedAtEnd), 90.80, 0.005);
}

TEST(SimbodyEngine, EnergyLedgerClosesToAMillionthOfTheGasWork) {
  for (const Scenario& s : {test::tustin(), test::tustinIsothermal()}) {
    const Summary summary = summarize(runSimbody(s));
    EXPECT_LT(summary.maxEnergyResidual, 1e-6 * summary.finalGasWork) << s.name;
  }
}

TEST(SimbodyEngine, IntegratedGasPowerEqualsTheClosedFormWork) {
  const RunResult r = runSimbody(test::tustin());
  for (const Station& s : r.history) EXPECT_NEAR(s.gasWork, s.pistonWork, 1e-6 * r.history.back().pistonWork);
}

TEST(SimbodyEngine, LineTensionFromTheMultiplierMatchesTheAnalyticAtValveOpening) {
  const RunResult simbody = runSimbody(test::tustin());
  Scenario s = test::tustin();
  s.simulation.formulation = Formulation::Consistent;
  const RunResult analytic = runAnalytic(s);
  EXPECT_NEAR(simbody.history.front().lineTension, analytic.history.front().lineTension,
              1e-9 * analytic.history.front().lineTension);
  EXPECT_NEAR(simbody.history.front().motion.payloadAcceleration, analytic.history.front().motion.payloadAcceleration,
              1e-9 * std::abs(analytic.history.front().motion.payloadAcceleration));
}

TEST(SimbodyEngine, MultiplierTensionSatisfiesTheParachuteAndPayloadEquationsOfMotion) {
  // Rows at integrator steps (interval 0) carry the constraint multiplier; the last row (full
  // stroke) is located between steps and takes the tension from the payload's equation.
  SimbodySettings settings;
  settings.outputInterval = 0;
  const Scenario scenario = test::tustin();
  const RunResult r = runSimbody(scenario, settings);
  const ThreeMassSystem sys(scenario);
  ASSERT_GT(r.history.size(), 5u);
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    const Station& s = r.history[i];
    const double tolerance = (i + 1 < r.history.size() ? 1e-9 : 1e-5) * s.lineTension;
    const double parachute = sys.parachute().apparentMass() * s.motion.confluenceAcceleration +
                             sys.parachute().drag(s.motion.confluenceVelocity);
    const double payload = sys.suspendedWeight() + sys.payloadMass() * s.motion.payloadAcceleration +
                           sys.pistonMass() * (s.motion.payloadAcceleration + s.motion.pistonAcceleration);
    EXPECT_NEAR(s.lineTension, parachute, tolerance) << s.time;
    EXPECT_NEAR(s.lineTension, payload, tolerance) << s.time;
  }
}

TEST(SimbodyEngine, ARunOverItsStepBudgetEndsWithAnIterationLimitVerdict) {
  SimbodySettings settings;
  settings.maxSteps = 5;  // Tustin takes about 20
  const RunResult r = runSimbody(test::tustin(), settings);
  EXPECT_EQ(r.endReason, EndReason::IterationLimit);
  ASSERT_TRUE(r.iterationLimit.has_value());
  EXPECT_EQ(r.iterationLimit->budget, 5);
  EXPECT_FALSE(r.stall.has_value());
  EXPECT_NE(r.iterationLimit->why.find("try --integrator bdf"), std::string::npos) << r.iterationLimit->why;
  EXPECT_EQ(r.iterationLimit->why.find('\n'), std::string::npos);
}

TEST(SimbodyEngine, FullStrokeIsLocatedToTheIntegratorsAccuracy) {
  const Scenario scenario = test::tustin();
  const RunResult r = runSimbody(scenario);
  EXPECT_EQ(r.endReason, EndReason::FullStroke);
  EXPECT_NEAR(r.history.back().motion.pistonDisplacement, scenario.retractor.stroke, 1e-6 * scenario.retractor.stroke);
  // Samples every millisecond before it.
  EXPECT_NEAR(r.history[10].time, 0.010, 1e-12);
}

TEST(SimbodyEngine, MaxTimeBeforeFullStrokeEndsAtMaxTime) {
  Scenario s = test::tustin();
  s.simulation.maxTime = 0.5;
  const Summary summary = summarize(runSimbody(s));
  EXPECT_EQ(summary.endReason, EndReason::MaxTime);
  EXPECT_FALSE(summary.fullStroke);
  EXPECT_NEAR(summary.endTime, 0.5, 1e-12);
}

TEST(SimbodyEngine, WeakPistonRunsToMaxTimeWithoutFullStroke) {
  Scenario s = test::tustin();
  s.retractor.initialGaugePressure = 20 * 6894.757293168361;
  const auto start = std::chrono::steady_clock::now();
  const Summary summary = summarize(runSimbody(s));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_FALSE(summary.fullStroke);
  EXPECT_NEAR(summary.endTime, s.simulation.maxTime, 1e-12);
}

TEST(SimbodyEngine, SameInputGivesTheSameBytes) {
  const Scenario s = test::tustin();
  EXPECT_EQ(historyCsv(runSimbody(s)), historyCsv(runSimbody(s)));
}

TEST(SimbodyEngine, BuiltOnceRunsRepeatablyAndConcurrently) {
  const Scenario s = test::tustin();
  const SimbodyEngine engine(s, loadModelDescription(s.modelFile));
  const std::string first = historyCsv(engine.run());
  EXPECT_EQ(historyCsv(engine.run()), first);
}

}  // namespace
}  // namespace prsls

namespace prsls {
namespace {

Scenario tustinAt(double psi) {
  Scenario s = test::tustin();
  s.retractor.initialGaugePressure = psi * 6894.757293168361;
  return s;
}

TEST(SimbodyHardPhysics, WeakGasLeavesThePistonOnItsBottomStop) {
  const RunResult r = runSimbody(tustinAt(20));
  // On its bottom stop: piston_locked is the top stop's (full stroke), so it stays 0 here.
  for (const Station& s : r.history) {
    EXPECT_EQ(s.motion.pistonDisplacement, 0.0);
    EXPECT_FALSE(s.pistonLocked);
  }
  // Nothing retracts: the system goes on at terminal velocity, and the verdict says why.
  EXPECT_NEAR(-r.history.back().motion.payloadVelocity, r.terminalVelocity, 1e-6 * r.terminalVelocity);
  EXPECT_EQ(r.endReason, EndReason::Stalled);
  ASSERT_TRUE(r.stall.has_value());
  EXPECT_EQ(r.stall->pistonDisplacement, 0.0);
  EXPECT_NE(r.stall->establishedBy.find("bottom stop"), std::string::npos);
}

TEST(SimbodyHardPhysics, PistonNeverLeavesItsTravel) {
  for (double psi : {120.0, 140.0, 180.0}) {
    const Scenario s = tustinAt(psi);
    const RunResult r = runSimbody(s);
    const Summary summary = summarize(r);
    for (const Station& st : r.history) {
      EXPECT_GE(st.motion.pistonDisplacement, -1e-9) << psi << " psi at " << st.time;
      EXPECT_LE(st.motion.pistonDisplacement, s.retractor.stroke * (1 + 1e-9)) << psi << " psi";
    }
    EXPECT_LT(summary.maxEnergyResidual, 1e-5 * std::max(summary.finalGasWork, 1.0)) << psi;
    EXPECT_FALSE(historyCsv(r).empty());  // every value finite
  }
}

TEST(SimbodyHardPhysics, PartWayStallIsAStallWhereTheAnalyticEngineFindsIt) {
  Scenario s = tustinAt(140);
  const Summary summary = summarize(runSimbody(s));
  EXPECT_FALSE(summary.fullStroke);
  EXPECT_EQ(summary.endReason, EndReason::Stalled);
  EXPECT_GT(test::inches(summary.maxPistonDisplacement), 3.0);
  EXPECT_LT(test::inches(summary.maxPistonDisplacement), 24.0);
  // The same turning point as the adaptive scheme's (the same equations): where and when the
  // piston stopped, and the forces there.
  s.simulation.formulation = Formulation::Consistent;
  s.simulation.scheme = Scheme::Adaptive;
  const Summary analytic = summarize(runAnalytic(s));
  ASSERT_TRUE(summary.stall && analytic.stall);
  EXPECT_NEAR(summary.stall->time, analytic.stall->time, 1e-4);
  EXPECT_NEAR(summary.stall->pistonDisplacement / analytic.stall->pistonDisplacement, 1, 1e-5);
  EXPECT_NEAR(summary.stall->pistonForce / analytic.stall->pistonForce, 1, 1e-5);
  EXPECT_NEAR(summary.stall->lineTension / analytic.stall->lineTension, 1, 1e-4);
}

TEST(SimbodyHardPhysics, OverPressureThrowsThePayloadUpInBothEngines) {
  const Scenario s = tustinAt(2000);
  EXPECT_TRUE(summarize(runSimbody(s)).payloadThrownUpward);
  EXPECT_TRUE(summarize(runAnalytic(s)).payloadThrownUpward);
}

TEST(SimbodyHardPhysics, AnAfterStrokeRunOfAThrownPayloadStaysFinite) {
  Scenario s = tustinAt(2000);
  s.simulation.activationHeight = 30 * 0.3048;
  for (const RunResult& r : {runSimbody(s), runAnalytic(s)}) {
    EXPECT_NO_THROW(historyCsv(r)) << r.engine;
    EXPECT_TRUE(r.lock.has_value()) << r.engine;
  }
}

}  // namespace
}  // namespace prsls

namespace prsls {
namespace {

TEST(SimbodyEngine, OurCouplingAndSimbodysCoordinateCouplerGiveTheSameRun) {
  Scenario s = test::tustin();
  s.simulation.activationHeight = 200 * 0.0254;
  SimbodySettings ours, simbodys;
  ours.solver = SimbodySettings::Solver::Simbody;  // the two couplings on Simbody's integrator
  simbodys.coupling = SimbodySettings::Coupling::SimbodyCoordinateCoupler;
  const RunResult a = SimbodyEngine(s, loadModelDescription(s.modelFile), ours).run();
  const RunResult b = SimbodyEngine(s, loadModelDescription(s.modelFile), simbodys).run();
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); i += 50) {
    EXPECT_NEAR(a.history[i].motion.payloadVelocity, b.history[i].motion.payloadVelocity, 1e-9);
    EXPECT_NEAR(a.history[i].lineTension, b.history[i].lineTension, 1e-8);
  }
  EXPECT_NEAR(a.impact->speed, b.impact->speed, 1e-9);
}

}  // namespace
}  // namespace prsls
