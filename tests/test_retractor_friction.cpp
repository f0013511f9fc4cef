// The retractor's seal and sheave friction (physics/retractor_friction.hpp): the reeving's
// efficiency against its closed form, the friction's work against the integrals it must
// equal, and what it does to the Tustin drop.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/multibody/model_description.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/physics/retractor_friction.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/input_error.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

constexpr double kPound = 4.4482216152605;  // N per lbf

Scenario withFriction(double sheaveEfficiency, double sealFrictionPounds) {
  Scenario s = test::tustin();
  s.simulation.formulation = Formulation::Consistent;
  s.retractor.sheaveEfficiency = sheaveEfficiency;
  s.retractor.sealFriction = sealFrictionPounds * kPound;
  return s;
}

TEST(ReevingEfficiency, IsTheGeometricSeriesClosedForm) {
  // N parts carrying T/e, T/e², …: η = N / Σ e⁻ⁱ = N·eᴺ·(1 − e)/(1 − eᴺ).
  for (int parts : {1, 2, 10, 24})
    for (double e : {0.9, 0.98, 0.995}) {
      const double closedForm = parts * std::pow(e, parts) * (1 - e) / (1 - std::pow(e, parts));
      EXPECT_NEAR(RetractorFriction::reevingEfficiency(e, parts), closedForm, 1e-13) << parts << " " << e;
    }
  EXPECT_DOUBLE_EQ(RetractorFriction::reevingEfficiency(1.0, 10), 1.0);
  EXPECT_DOUBLE_EQ(RetractorFriction::reevingEfficiency(0.97, 1), 0.97);
}

TEST(RetractorFriction, OpposesRetractionAtRestAndTurnsSmoothlyWhenThePistonGoesBack) {
  const RetractorFriction friction(10.0, 0.99, 10, 1e-3);
  EXPECT_EQ(friction.opposedDirection(0.0), 1);
  EXPECT_EQ(friction.opposedDirection(2.0), 1);
  EXPECT_EQ(friction.opposedDirection(-1e-3), -1);
  EXPECT_EQ(friction.opposedDirection(-1.0), -1);
  EXPECT_NEAR(friction.opposedDirection(-0.5e-3), 0, 1e-15);
  for (double u : {-0.9e-3, -0.5e-3, -0.1e-3}) {  // the slope is the difference quotient's limit
    const double h = 1e-9;
    const double quotient = (friction.opposedDirection(u + h) - friction.opposedDirection(u - h)) / (2 * h);
    EXPECT_NEAR(friction.opposedDirectionSlope(u), quotient, 1e-5 * std::abs(quotient)) << u;
  }
  // The seal's share, then the sheaves' share of what the seal leaves.
  EXPECT_DOUBLE_EQ(friction.magnitude(1000.0), 10 + (1 - friction.reevingEfficiency()) * 990);
  EXPECT_DOUBLE_EQ(friction.magnitude(5.0), 10);
}

TEST(RetractorFriction, SealFrictionDoesMinusItsForceTimesTheStroke) {
  // The piston never moves back, so the friction is the seal's whole force the whole way.
  const Scenario s = withFriction(1.0, 10);
  const RunResult run = runSimbody(s);
  ASSERT_EQ(run.endReason, EndReason::FullStroke);
  const double expected = -s.retractor.sealFriction * s.retractor.stroke;
  EXPECT_NEAR(run.history.back().frictionWork, expected, 1e-9 * std::abs(expected));  // a linear invariant: the integrator keeps it to rounding
}

TEST(RetractorFriction, SheaveFrictionTakesItsShareOfTheGasWork) {
  // Without a seal the friction is (1 − η)·F_gas for the whole stroke, so its work is
  // −(1 − η) times the gas's: the gas work is the integral of the gas force.
  const Scenario s = withFriction(0.99, 0);
  const RunResult run = runSimbody(s);
  const double share = 1 - RetractorFriction::reevingEfficiency(0.99, s.retractor.mechanicalAdvantage);
  const Station& end = run.history.back();
  EXPECT_NEAR(end.frictionWork, -share * end.gasWork, 1e-9 * share * end.gasWork);
}

TEST(RetractorFriction, TheLedgerClosesAndTheFrictionNeverGivesEnergyBack) {
  for (ValveModel valve : {ValveModel::PressureRamp, ValveModel::Orifice}) {
    Scenario s = withFriction(0.99, 10);
    s.retractor.valveModel = valve;
    s.retractor.valveOpeningTime = 0.1;
    s.retractor.valveFlowDiameter = 0.25 * 0.0254;
    s.retractor.valveDischargeCoefficient = 0.6;
    s.retractor.cylinderDeadVolume = 2 * std::pow(0.0254, 3);
    const RunResult run = runSimbody(s);
    const Summary summary = summarize(run);
    EXPECT_LT(summary.maxEnergyResidual, 1e-6 * summary.finalGasWork) << toString(valve);
    for (std::size_t i = 1; i < run.history.size(); ++i)
      EXPECT_LE(run.history[i].frictionWork, run.history[i - 1].frictionWork) << run.history[i].time;
    EXPECT_LT(run.history.back().frictionWork, -0.01 * summary.finalGasWork) << toString(valve);
  }
}

TEST(RetractorFriction, AFrictionlessScenarioRunsExactlyAsAModelWithoutTheElement) {
  const Scenario s = withFriction(1.0, 0);
  std::string text = test::slurp(test::sourcePath("models/prsls.urdf"));
  const std::string element = R"(<prsls:force type="retractor_friction" joint="piston_slide"/>)";
  ASSERT_NE(text.find(element), std::string::npos);
  text.erase(text.find(element), element.size());
  const RunResult without = SimbodyEngine(s, loadModelDescriptionText(text, "without.urdf")).run();
  const RunResult with = runSimbody(s);
  ASSERT_EQ(with.history.size(), without.history.size());
  for (std::size_t i = 0; i < with.history.size(); ++i) {
    EXPECT_EQ(with.history[i].lineTension, without.history[i].lineTension);
    EXPECT_EQ(with.history[i].motion.payloadVelocity, without.history[i].motion.payloadVelocity);
  }
}

TEST(RetractorFriction, TradesTheTensionPeakForAHarderLanding) {
  // Friction takes the reeving's share off the line's pull: the peak and the final tension
  // fall with η, and the payload is slowed less, later.
  const Summary frictionless = summarize(runSimbody(withFriction(1.0, 0)));
  const Summary rubbing = summarize(runSimbody(withFriction(0.99, 0)));
  const double eta = RetractorFriction::reevingEfficiency(0.99, 10);
  EXPECT_NEAR(rubbing.peakLineTension / frictionless.peakLineTension, eta, 0.01);
  EXPECT_NEAR(rubbing.finalLineTension / frictionless.finalLineTension, eta, 0.01);
  EXPECT_GT(rubbing.payloadSpeedAtEnd, frictionless.payloadSpeedAtEnd);
  EXPECT_GT(*rubbing.strokeTime, *frictionless.strokeTime);
}

TEST(RetractorFriction, AModelWithoutTheElementIsRefusedWhenTheScenarioHasFriction) {
  Scenario s = withFriction(0.99, 0);
  try {
    SimbodyEngine(s, loadModelDescription(test::sourcePath("models/payload-pod.urdf")));
    FAIL() << "expected the pod model, which has no friction element, to be refused";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("retractor_friction"), std::string::npos) << error.what();
  }
}

TEST(RetractorFriction, TheAnalyticEngineAgreesWithTheSimbodyElement) {
  // Two implementations: the analytic engines take the gas force net of the friction in the
  // three closed-form accelerations; Simbody applies the element on the piston's slider.
  Scenario s = withFriction(0.99, 10);
  s.simulation.pistonStep = 0.01 * 0.0254;
  const Summary analytic = summarize(runAnalytic(s));
  const Summary simbody = summarize(runSimbody(s));
  for (const auto& [a, b] : {std::pair{*analytic.strokeTime, *simbody.strokeTime},
                             std::pair{analytic.minPayloadSpeed, simbody.minPayloadSpeed},
                             std::pair{analytic.peakLineTension, simbody.peakLineTension},
                             std::pair{analytic.finalLineTension, simbody.finalLineTension},
                             std::pair{analytic.payloadSpeedAtEnd, simbody.payloadSpeedAtEnd}})
    EXPECT_NEAR(a / b, 1, 1e-4);
  EXPECT_LT(analytic.maxEnergyResidual, 1e-5 * analytic.finalGasWork);
}

TEST(RetractorFriction, IsPartOfTheThreeMassModelSoEngineAutoKeepsTheAnalyticEngine) {
  EXPECT_TRUE(beyondThreeMassModel(withFriction(0.98, 10)).empty());
  const auto dir = test::scratchFolder("prsls-friction-");
  const test::Outcome o =
      test::runPrsls({"run", test::sourcePath("assets/scenarios/tustin-1994-04-20-friction.yaml"), "--out", dir.string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(test::slurp(dir / "summary.json").find("\"engine\": \"analytic\""), std::string::npos);
  EXPECT_NE(test::slurp(dir / "history.csv").find("retractor_friction_work_inlbf"), std::string::npos);
}

}  // namespace
}  // namespace prsls
