// The extension bodies of issue 8: a canopy apart from the confluence point, elastic
// suspension lines of M segments, a valve that takes time to open.
#include <gtest/gtest.h>

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

#include "prsls/physics/three_mass_system.hpp"
#include "prsls/multibody/force_elements.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/results/summary.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

constexpr double kPound = 4.4482216152605;  // N per lbf

Scenario elastic() { return loadScenarioFile(test::sourcePath("assets/scenarios/tustin-1994-04-20-elastic.yaml")); }

/// The elastic model with its extensions turned as far off as its parameters go: riser and
/// lines `factor` times stiffer than nylon, critically damped and all but weightless; no
/// canopy fabric, an instantaneous valve.
Scenario nearlyRigid(double factor) {
  Scenario s = elastic();
  s.retractor.valveOpeningTime = 0;
  s.parachute.canopyWeight = 0;
  for (Scenario::ElasticLine* line : {&*s.suspensionLines, &*s.risers}) {
    line->elongationAtRatedLoad /= factor;
    line->dampingRatio = 1;
    line->weight = 1e-3 * kPound;
    line->segments = 1;
  }
  return s;
}

double worstRelativeDifference(const Summary& a, const Summary& b) {
  double worst = 0;
  for (const auto& [x, y] : {std::pair{*a.strokeTime, *b.strokeTime}, std::pair{a.minPayloadSpeed, b.minPayloadSpeed},
                             std::pair{a.finalLineTension, b.finalLineTension},
                             std::pair{a.payloadSpeedAtEnd, b.payloadSpeedAtEnd},
                             std::pair{a.peakLineTension, b.peakLineTension}})
    worst = std::max(worst, std::abs(x / y - 1));
  return worst;
}

TEST(ExtensionBodies, StiffLinesWithoutCanopyMassOrOpeningTimeReproduceTheThreeMassModel) {
  const Summary threeMass = summarize(runSimbody(test::tustin()));
  const Summary stiff = summarize(runSimbody(nearlyRigid(300)));
  ASSERT_TRUE(stiff.fullStroke);
  EXPECT_LT(worstRelativeDifference(stiff, threeMass), 1e-3);
}

TEST(ExtensionBodies, StifferLinesComeCloserToTheThreeMassModel) {
  const Summary threeMass = summarize(runSimbody(test::tustin()));
  double previous = 1;
  // The difference falls as 1/stiffness (1.6e-3, 5.4e-4, 1.7e-4, 7.0e-5 at 1, 3, 10 and 30
  // times nylon's) to a floor of about 2.5e-5 (the lines' residual weight, the integrators).
  for (double factor : {1.0, 3.0, 10.0, 30.0}) {
    const double difference = worstRelativeDifference(summarize(runSimbody(nearlyRigid(factor))), threeMass);
    EXPECT_LT(difference, previous / 2) << factor;
    previous = difference;
  }
}

TEST(ExtensionBodies, EnergyLedgerClosesWithElasticLinesAndTheirDamping) {
  for (int segments : {1, 4}) {
    Scenario s = elastic();
    for (Scenario::ElasticLine* line : {&*s.suspensionLines, &*s.risers}) {
      line->segments = segments;
      line->dampingRatio = 0.5;  // a damper that takes a visible share
    }
    const RunResult run = runSimbody(s);
    const Summary summary = summarize(run);
    EXPECT_LT(summary.maxEnergyResidual, 1e-6 * summary.finalGasWork) << segments;
    EXPECT_LT(run.history.back().dampingWork, -1e-4 * summary.finalGasWork) << segments;
    double largestElastic = 0;
    for (const Station& station : run.history) largestElastic = std::max(largestElastic, std::abs(station.elasticWork));
    EXPECT_GT(largestElastic, 1e-4 * summary.finalGasWork) << segments;
  }
}

/// Each doubling of a lumped line's segments (1, 2, 4, 8) changes the headline numbers less,
/// and the last by under 1e-3.
void expectConvergenceAsSegmentsAreAdded(Scenario s, std::optional<Scenario::ElasticLine> Scenario::*line) {
  std::vector<Summary> runs;
  for (int segments : {1, 2, 4, 8}) {
    (s.*line)->segments = segments;
    runs.push_back(summarize(runSimbody(s)));
  }
  double previous = 1;
  for (std::size_t i = 1; i < runs.size(); ++i) {
    const double change = worstRelativeDifference(runs[i], runs[i - 1]);
    EXPECT_LT(change, previous) << "segments doubled to " << (1 << i);
    previous = change;
  }
  EXPECT_LT(previous, 1e-3);
}

TEST(ExtensionBodies, LumpedSuspensionLinesConvergeAsSegmentsAreAdded) {
  expectConvergenceAsSegmentsAreAdded(elastic(), &Scenario::suspensionLines);
}

TEST(ExtensionBodies, ALumpedRiserConvergesAsSegmentsAreAdded) {
  // The shipped riser is short and light enough that its segments change nothing visible;
  // a long heavy one (a 12 ft, 2 lbf riser) is what the lumping is for.
  Scenario s = elastic();
  s.risers->length *= 4;
  s.risers->weight = 2 * kPound;
  expectConvergenceAsSegmentsAreAdded(s, &Scenario::risers);
}

TEST(ExtensionBodies, AFiniteValveOpeningLowersTheFirstTensionPeak) {
  for (Scenario s : {test::tustin(), elastic()}) {
    s.retractor.valveOpeningTime = 0;
    const Summary instantaneous = summarize(runSimbody(s));
    s.retractor.valveOpeningTime = 0.4;
    const Summary opening = summarize(runSimbody(s));
    EXPECT_LT(opening.peakLineTension, instantaneous.peakLineTension - 0.5 * kPound) << s.name;
    EXPECT_GT(*opening.strokeTime, *instantaneous.strokeTime) << s.name;
  }
}

TEST(ExtensionBodies, ThePayloadRestsOnItsStopUntilTheOpeningValveLiftsTheLoad) {
  Scenario s = test::tustin();
  s.retractor.valveOpeningTime = 0.1;
  const RunResult run = runSimbody(s);
  const ThreeMassSystem physics(s);
  for (const Station& station : run.history) {
    // The stop lets go once the gas carries the line's pull on the piston and its weight.
    if (station.gasForce >= physics.mechanicalAdvantage() * physics.suspendedWeight() + physics.pistonWeight()) break;
    EXPECT_EQ(station.motion.pistonDisplacement, 0) << station.time;
    EXPECT_NEAR(station.lineTension, physics.suspendedWeight(), 1e-6 * physics.suspendedWeight()) << station.time;
  }
}

/// Two free point masses on vertical sliders joined by a tension line, for the element alone.
class OneLine : public ::testing::Test {
protected:
  OneLine() {
    const SimTK::Body::Rigid body(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::UnitInertia(1)));
    const SimTK::Rotation up(SimTK::UnitVec3(SimTK::ZAxis), SimTK::XAxis);
    lower = SimTK::MobilizedBody::Slider(matter.Ground(), SimTK::Transform(up), body, SimTK::Transform(up));
    upper = SimTK::MobilizedBody::Slider(matter.Ground(), SimTK::Transform(up, SimTK::Vec3(0, 0, 2)), body,
                                         SimTK::Transform(up));
    line = new multibody::TensionLine({lower, upper}, {1000.0, 50.0, 0.01}, 2.0);
    SimTK::Force::Custom(forces, line);
    system.realizeTopology();
    state = system.getDefaultState();
  }
  /// Sets the upper body's height change and the bodies' speeds; returns the tension and the
  /// force the line applies to the lower body (up).
  std::pair<double, double> at(double lift, double upperSpeed) {
    upper.setOneQ(state, SimTK::MobilizerQIndex(0), lift);
    upper.setOneU(state, SimTK::MobilizerUIndex(0), upperSpeed);
    system.realize(state, SimTK::Stage::Dynamics);
    const auto& bodyForces = system.getRigidBodyForces(state, SimTK::Stage::Dynamics);
    return {line->tension(state), bodyForces[lower.getMobilizedBodyIndex()][1][2]};
  }

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody lower, upper;
  multibody::TensionLine* line = nullptr;
  SimTK::State state;
};

TEST_F(OneLine, ATautLineIsASpringAndDamper) {
  const auto [tension, force] = at(0.01, 0.1);  // stretch 0.02 m, opening at 0.1 m/s
  EXPECT_NEAR(tension, 1000 * 0.02 + 50 * 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(force, tension);
}

TEST_F(OneLine, ASlackLineCarriesNoForce) {
  const auto [tension, force] = at(-0.02, 1.0);  // 1 cm slack, closing no matter how fast it opens
  EXPECT_EQ(tension, 0);
  EXPECT_EQ(force, 0);
}

TEST_F(OneLine, ARecoilingLineNeverPushes) {
  const auto [tension, force] = at(0.0, -1.0);  // taut (1 cm), but its damper would push
  EXPECT_EQ(tension, 0);
  EXPECT_EQ(force, 0);
}

TEST_F(OneLine, ItsDamperNeverGivesEnergyBack) {
  for (double lift : {-0.02, 0.0, 0.005, 0.05})
    for (double speed : {-2.0, -0.3, 0.0, 0.3, 2.0}) {
      at(lift, speed);
      EXPECT_LE(line->dampingPower().calcPower(state), 0) << lift << " " << speed;
      // Spring and damper together are the line's whole power, −T·ṡ.
      EXPECT_NEAR(line->elasticPower().calcPower(state) + line->dampingPower().calcPower(state),
                  -line->tension(state) * speed, 1e-12);
    }
}

}  // namespace
}  // namespace prsls

namespace prsls {
namespace {

/// The Tustin retractor with its valve an orifice of `diameter` inches, fully open at once.
Scenario orifice(double diameterInches, double deadVolumeCubicInches) {
  Scenario s = test::tustin();
  s.simulation.formulation = Formulation::Consistent;
  s.retractor.valveModel = ValveModel::Orifice;
  s.retractor.valveFlowDiameter = diameterInches * 0.0254;
  s.retractor.valveDischargeCoefficient = 0.6;
  s.retractor.cylinderDeadVolume = deadVolumeCubicInches * std::pow(0.0254, 3);
  return s;
}

TEST(OrificeValve, ChokedFlowIsTheTextbookMassFlow) {
  // Choked (p_c/p_t = 14.7/234.7): ṁ = Cd·A·p_t/√(R·T_t)·√k·(2/(k+1))^((k+1)/(2(k−1))),
  // 0.6847·Cd·A·p_t/√(R·T_t) for k = 1.4.
  const Scenario s = orifice(0.25, 2);
  const ValveFlow valve(s);
  const GasCharge start = valve.initialCharge();
  const double area = M_PI * std::pow(0.25 * 0.0254, 2) / 4;
  const double expected = 0.6 * area * valve.tankPressure(start) / std::sqrt(287.05 * 288.15) * 0.684731;
  EXPECT_NEAR(valve.massFlow(start, 0.0, 0.0), expected, 2e-6 * expected);
}

TEST(OrificeValve, ACylinderHeldStillFillsToTheEnergyBalancesPressure) {
  // No work is done on a fixed volume: the gas's internal energy (p_t·V_t + p_c·V_c)/(k − 1)
  // stays, so both settle at (p_t0·V_t + p_a·V_d)/(V_t + V_d).
  const Scenario s = orifice(0.25, 20);
  const ValveFlow valve(s);
  GasCharge charge = valve.initialCharge();
  const double tank0 = valve.tankPressure(charge), ambient = valve.ambientPressure();
  const double vt = s.retractor.tankVolume, vd = s.retractor.cylinderDeadVolume;
  const auto add = [](GasCharge c, const GasCharge& rate, double h) {
    c.tankMass += h * rate.tankMass;
    c.cylinderMass += h * rate.cylinderMass;
    c.cylinderPressure += h * rate.cylinderPressure;
    return c;
  };
  const double h = 1e-6;
  for (int step = 0; step < 200000; ++step) {  // RK4 over 0.2 s, the piston at y = 0
    const GasCharge k1 = valve.rates(charge, 0, 0, 0), k2 = valve.rates(add(charge, k1, h / 2), 0, 0, 0);
    const GasCharge k3 = valve.rates(add(charge, k2, h / 2), 0, 0, 0), k4 = valve.rates(add(charge, k3, h), 0, 0, 0);
    charge = add(add(add(add(charge, k1, h / 6), k2, h / 3), k3, h / 3), k4, h / 6);
  }
  const double settled = (tank0 * vt + ambient * vd) / (vt + vd);
  EXPECT_NEAR(charge.cylinderPressure, settled, 1e-6 * settled);
  EXPECT_NEAR(valve.tankPressure(charge), settled, 1e-6 * settled);
}

TEST(OrificeValve, AWideValveWithoutDeadVolumeIsTheReportsGasLaw) {
  const Summary gasLaw = summarize(runSimbody(test::tustin()));
  const Summary wide = summarize(runSimbody(orifice(2.0, 1e-3)));
  EXPECT_LT(worstRelativeDifference(wide, gasLaw), 1e-3);
}

TEST(OrificeValve, ANarrowerValveLowersThePeakAndSlowsTheStroke) {
  double previousPeak = 1e9, previousStroke = 0;
  for (double diameter : {0.5, 0.2, 0.12}) {
    const Summary s = summarize(runSimbody(orifice(diameter, 2)));
    ASSERT_TRUE(s.strokeTime) << diameter;
    EXPECT_LT(s.peakLineTension, previousPeak) << diameter;
    EXPECT_GT(*s.strokeTime, previousStroke) << diameter;
    EXPECT_LT(s.maxEnergyResidual, 1e-6 * s.finalGasWork) << diameter;
    previousPeak = s.peakLineTension;
    previousStroke = *s.strokeTime;
  }
}

}  // namespace
}  // namespace prsls

namespace prsls {
namespace {

TEST(ExtensionBodies, CompareSaysWhatTheMultibodyModelAddsToTheThreeMasses) {
  const auto dir = test::scratchFolder("prsls-extension-");
  const test::Outcome o = test::runPrsls({"compare", test::sourcePath("assets/scenarios/tustin-1994-04-20-elastic.yaml"),
                                          "--out", (dir / "c").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const auto j = nlohmann::json::parse(test::slurp(dir / "c/comparison.json"));
  const auto& extensions = j["verdict"]["simbody_model_extensions"];
  ASSERT_EQ(extensions.size(), 5u) << extensions.dump();
  EXPECT_NE(extensions.dump().find("elastic suspension lines, 4 segment"), std::string::npos);
  EXPECT_NE(extensions.dump().find("an elastic riser, 2 segment"), std::string::npos);
  EXPECT_NE(extensions.dump().find("valve opening over 0.1 s"), std::string::npos);
  // The shipped three-mass model adds nothing: its differences are numerical.
  const test::Outcome plain = test::runPrsls(
      {"compare", test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"), "--out", (dir / "p").string()});
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_TRUE(nlohmann::json::parse(test::slurp(dir / "p/comparison.json"))["verdict"]["simbody_model_extensions"].empty());
}

}  // namespace
}  // namespace prsls

namespace prsls {
namespace {

TEST(ExtensionBodies, TheSuspensionLinesCarryWhatHangsBelowThemAtValveOpening) {
  const Scenario s = elastic();
  const RunResult run = runSimbody(s);
  ASSERT_TRUE(run.history.front().suspensionTension);
  // Payload and retractor, the whole riser, and the half segment of line lumped at the
  // confluence point.
  const double below =
      s.payload.suspendedWeight + s.risers->weight + s.suspensionLines->weight / s.suspensionLines->segments / 2;
  EXPECT_NEAR(*run.history.front().suspensionTension, below, 1e-9 * below);
  // The three-mass model has no lines of its own: they carry the line tension.
  for (const Station& station : runSimbody(test::tustin()).history) {
    EXPECT_FALSE(station.suspensionTension);
    EXPECT_EQ(station.suspensionLoad(), station.lineTension);
  }
}

}  // namespace
}  // namespace prsls

namespace prsls {
namespace {

/// The shipped riser model with one line of it replaced.
ModelDescription riserModelWith(const std::string& from, const std::string& to) {
  std::string text = test::slurp(test::sourcePath("models/canopy-riser.urdf"));
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return loadModelDescriptionText(text, "riser-variant.urdf");
}

constexpr const char* kRiserElement = R"(section="risers" link="riser_foot")";

/// The one-line error binding `model` to the elastic scenario gives, "" if none.
std::string bindingError(const Scenario& s, const ModelDescription& model) {
  try {
    SimbodyEngine engine(s, model);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(TensionLineSections, AnUnknownSectionIsRefusedNamingTheElement) {
  const std::string error = bindingError(elastic(), riserModelWith(kRiserElement, R"(section="riser" link="riser_foot")"));
  EXPECT_NE(error.find("riser-variant.urdf"), std::string::npos) << error;
  EXPECT_NE(error.find("prsls:force 'tension_line'"), std::string::npos) << error;
  EXPECT_NE(error.find("expected suspension_lines or risers"), std::string::npos) << error;
}

TEST(TensionLineSections, ARiserWithoutTheScenariosRisersSectionIsRefused) {
  Scenario s = elastic();
  s.risers.reset();
  const std::string error = bindingError(s, loadModelDescription(test::sourcePath("models/canopy-riser.urdf")));
  EXPECT_NE(error.find("needs the scenario's risers"), std::string::npos) << error;
}

TEST(TensionLineSections, TheModelsSegmentCountOverridesTheScenarios) {
  const ModelDescription model = riserModelWith(kRiserElement, std::string(kRiserElement) + R"( segments="5")");
  const auto extensions = modelExtensions(elastic(), model);
  EXPECT_NE(std::find(extensions.begin(), extensions.end(), "an elastic riser, 5 segment(s)"), extensions.end());
  // Five segments make four nodes of the riser's own, all of which the run carries.
  const Summary five = summarize(SimbodyEngine(elastic(), model).run());
  EXPECT_LT(five.maxEnergyResidual, 1e-6 * five.finalGasWork);
  for (const char* bad : {"0", "2.5", "x", "201"}) {
    const std::string error = bindingError(elastic(), riserModelWith(kRiserElement, std::string(kRiserElement) +
                                                                                        " segments=\"" + bad + "\""));
    EXPECT_NE(error.find("expected a whole number from 1 to 200"), std::string::npos) << bad << ": " << error;
  }
}

TEST(TensionLineSections, TheHistorysConfluencePointIsTheRisersUpperEnd) {
  // The pulleys move the riser's foot by N·y − yp; the confluence point, above the riser,
  // lags it by the riser's extra stretch, (T − T₀)/k when its damping and the foot's and
  // node's inertia are left out (they make the 10 % allowed here).
  const Scenario s = elastic();
  const RunResult run = runSimbody(s);
  const double n = s.retractor.mechanicalAdvantage, k = s.risers->stiffness();
  const double initialTension = run.history.front().lineTension;
  double worst = 0, largest = 0;
  for (const Station& station : run.history) {
    const ThreeMassMotion& m = station.motion;
    const double lag = n * m.pistonDisplacement - m.payloadDisplacement - m.confluenceDisplacement;
    const double stretch = (station.lineTension - initialTension) / k;
    worst = std::max(worst, std::abs(lag - stretch));
    largest = std::max(largest, std::abs(stretch));
  }
  EXPECT_GT(largest, 0.002);  // m: the riser's stretch is visible
  EXPECT_LT(worst, 0.1 * largest);
}

TEST(TensionLineSections, TheRiserCarriesThePayloadAndTheLinesCarryTheRiserToo) {
  // At valve opening each line's lowest segment holds what hangs below it: the riser the
  // payload and its own half segment at the foot; the lines that and the rest of the riser.
  Scenario s = elastic();
  const RunResult run = runSimbody(s);
  const double riserBelow = s.payload.suspendedWeight + s.risers->weight / s.risers->segments / 2;
  const double linesBelow =
      s.payload.suspendedWeight + s.risers->weight + s.suspensionLines->weight / s.suspensionLines->segments / 2;
  EXPECT_GT(linesBelow, riserBelow);
  ASSERT_TRUE(run.history.front().suspensionTension);
  EXPECT_NEAR(*run.history.front().suspensionTension, linesBelow, 1e-9 * linesBelow);
  // Nothing rings before the valve acts: the first rows stay at rest on the stretched lines.
  EXPECT_NEAR(run.history.front().lineTension, s.payload.suspendedWeight, 1e-9 * s.payload.suspendedWeight);
}

}  // namespace
}  // namespace prsls
