// The landing on a pad: a honeycomb's crush and deceleration are the closed form's, a pad too
// thin bottoms out and says so, an unvented airbag stops where its adiabatic gas has taken the
// payload's energy, and the ledger closes with the pad's work as its own channel for any pad.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "prsls/engines/run_engine.hpp"
#include "prsls/physics/three_mass_system.hpp"
#include "prsls/results/detail/landing_recorder.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/sweep/cushion.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

constexpr double kInch = 0.0254, kPsi = 6894.757293168361, kSquareFoot = 0.09290304;

/// The Tustin retractor and canopy (consistent, adaptive) with `landing` and `trigger` sections.
Scenario tustinLanding(const std::string& landing, const std::string& trigger,
                       const std::string& simulation = "  max_time: 4 s\n") {
  std::string text = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  text = text.substr(0, text.find("simulation:"));
  return loadScenarioText(text + "landing:\n" + landing + (trigger.empty() ? "" : "trigger:\n" + trigger) +
                              "simulation:\n" + simulation,
                          "t.yaml");
}

/// The valve never fires: payload and piston land locked together at the terminal velocity.
Scenario lockedOnHoneycomb(double thicknessInches) {
  std::ostringstream pad;
  pad << "  pad: honeycomb\n  pad_area: 0.25 ft^2\n  pad_thickness: " << thicknessInches << " in\n  crush_stress: 10 psi\n";
  return tustinLanding(pad.str(), "  sensor: none\n");
}

TEST(HoneycombLanding, MatchesTheClosedFormWithThePistonLockedAndTheCanopyReleased) {
  const Scenario s = lockedOnHoneycomb(30);
  const ThreeMassSystem system(s);
  const RunResult run = runEngine(Engine::Analytic, s);
  ASSERT_TRUE(run.landing.has_value());
  const RunResult::Landing& l = *run.landing;
  const double mass = system.payloadMass() + system.pistonMass();
  const double deceleration = 10 * kPsi * 0.25 * kSquareFoot / mass - system.gravity();
  const double v = l.contactSpeed;
  EXPECT_NEAR(l.strokeUsed, v * v / (2 * deceleration), 1e-9 * l.strokeUsed);
  EXPECT_NEAR(l.peakDeceleration, deceleration, 1e-9 * deceleration);
  EXPECT_NEAR(l.meanDeceleration, deceleration, 1e-9 * deceleration);
  EXPECT_NEAR(*l.firstStopTime - l.contactTime, v / deceleration, 1e-9);
  EXPECT_FALSE(l.bottomedOut);
  EXPECT_EQ(l.endedBy, "rest");  // it stops on a honeycomb that holds it
  EXPECT_NEAR(l.energyAbsorbed, 10 * kPsi * 0.25 * kSquareFoot * l.strokeUsed, 1e-9 * l.energyAbsorbed);
  EXPECT_NEAR(v, system.terminalVelocity(), 1e-4);  // the drop without retraction
}

TEST(HoneycombLanding, APadTooThinBottomsOutAndSaysSo) {
  const RunResult thin = runEngine(Engine::Analytic, lockedOnHoneycomb(6));
  ASSERT_TRUE(thin.landing.has_value());
  EXPECT_TRUE(thin.landing->bottomedOut);
  EXPECT_GT(thin.landing->strokeUsed, 0.7 * 6 * kInch);
  EXPECT_GT(thin.landing->peakDeceleration, 10 * 9.80665);  // the densified pad's spike
  const Summary summary = summarize(thin);
  ASSERT_TRUE(summary.landing.has_value());
  EXPECT_TRUE(summary.landing->bottomedOut);
}

TEST(HoneycombLanding, APayloadThrownUpByThePistonsLockComesBackToRestOnTheCrushedCells) {
  // Found by hand (a 3 ft/s updraft: a slow contact before full stroke, the canopy released):
  // the piston locked while the payload crushed, its impulse threw the payload up, and the
  // honeycomb, still counted as crushing, pushed it up at its plateau (17 g, to 59 in/s); once
  // spent, the payload fell back through the crushed cells' end with nothing under it. A lock
  // that throws the payload up spends the plateau; back at the crushed cells' end it crushes
  // fresh ones again and stops there.
  std::string text = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  text = text.substr(0, text.find("simulation:"));
  const Scenario s = loadScenarioText(text + "wind: {vertical: 3 ft/s}\nlanding:\n  pad: honeycomb\n  crush_stress: 8 psi\n"
                                             "  pad_area: 1 ft^2\n  pad_thickness: 6 in\n  follow_for: 0.4 s\n"
                                             "simulation:\n  scheme: adaptive\n  max_time: 4 s\n  activation_height: 10 ft\n",
                                      "t.yaml");
  SimbodySettings tight;
  tight.accuracy = 1e-12;
  const RunResult analytic = runEngine(Engine::Analytic, s), multibody = runEngine(Engine::Simbody, s, tight);
  for (const RunResult* run : {&analytic, &multibody}) {
    SCOPED_TRACE(run->engine);
    ASSERT_TRUE(run->landing.has_value());
    EXPECT_EQ(run->landing->endedBy, "rest");
    EXPECT_FALSE(run->landing->bottomedOut);
    const std::size_t crushColumn = run->declaredColumns.size() - 3, forceColumn = crushColumn + 1;
    bool thrownUp = false;
    double deepest = 0;
    for (const Station& row : run->history) {
      if (row.declaredValues.empty() || !(row.declaredValues[crushColumn] > 0)) continue;
      const double crush = row.declaredValues[crushColumn], push = row.declaredValues[forceColumn];
      thrownUp = thrownUp || (row.motion.payloadVelocity > 0 && push == 0);
      // Nothing pushes only above the crushed cells' end: deeper, the honeycomb crushes at σ·A.
      if (push == 0) {
        EXPECT_LE(crush, deepest + 1e-9) << row.time;
      } else {
        EXPECT_NEAR(push, 8 * kPsi * kSquareFoot, 1e-6) << row.time;
      }
      deepest = std::max(deepest, crush);
    }
    EXPECT_TRUE(thrownUp);
    EXPECT_LT(run->landing->peakDeceleration, 18 * 9.80665);  // the plateau's σ·A/m, no spike
  }
  EXPECT_NEAR(analytic.landing->strokeUsed, multibody.landing->strokeUsed, 1e-6 * kInch);
  ASSERT_TRUE(analytic.landing->timeToRest && multibody.landing->timeToRest);
  EXPECT_NEAR(*analytic.landing->timeToRest, *multibody.landing->timeToRest, 1e-9);
}

TEST(HoneycombLanding, TheFlightsOutputsStayTheFlights) {
  const Scenario s = tustinLanding("  pad: honeycomb\n  pad_area: 0.25 ft^2\n  pad_thickness: 30 in\n  crush_stress: 10 psi\n", "",
                                   "  max_time: 4 s\n  activation_height: 14 ft\n");
  Scenario bare = s;
  bare.landing = Scenario::Landing{};
  const Summary landed = summarize(runEngine(Engine::Analytic, s)), flown = summarize(runEngine(Engine::Analytic, bare));
  EXPECT_EQ(landed.peakPayloadDeceleration, flown.peakPayloadDeceleration);
  EXPECT_EQ(landed.impact->speed, flown.impact->speed);
  EXPECT_EQ(landed.minPayloadSpeed, flown.minPayloadSpeed);
  EXPECT_EQ(landed.outcome, flown.outcome);
  EXPECT_GT(landed.endTime, flown.endTime);  // the landing's rows follow
}

TEST(KeptCanopy, PullsOnThePayloadUntilItsLinesGoSlackAndTheyNeverPush) {
  const std::string pad = "  pad: honeycomb\n  pad_area: 0.25 ft^2\n  pad_thickness: 30 in\n  crush_stress: 10 psi\n";
  const std::string at = "  max_time: 4 s\n  activation_height: 14 ft\n";
  const RunResult cut = runEngine(Engine::Analytic, tustinLanding(pad, "", at));
  const RunResult kept = runEngine(Engine::Analytic, tustinLanding(pad + "  canopy_release: none\n", "", at));
  ASSERT_TRUE(cut.landing && kept.landing);
  bool pulled = false;
  for (const Station& row : kept.history)
    if (row.time >= kept.landing->contactTime) {
      EXPECT_GE(row.lineTension, 0);  // lines cannot push
      pulled = pulled || row.lineTension > 0;
    }
  EXPECT_TRUE(pulled);
  for (const Station& row : cut.history) {
    if (row.time > cut.landing->contactTime) {
      EXPECT_EQ(row.lineTension, 0);
    }
  }
  // The canopy's pull decelerates the payload with the pad: less crush, a higher peak.
  EXPECT_LT(kept.landing->strokeUsed, cut.landing->strokeUsed);
  EXPECT_GT(kept.landing->peakDeceleration, cut.landing->peakDeceleration);
  EXPECT_LT(summarize(kept).energyResidualShare, 1e-9);
}

TEST(AirbagLanding, UnventedGreatestCompressionMatchesTheEnergyBalanceOfItsAdiabaticGas) {
  const Scenario s = tustinLanding("  pad: airbag\n  bag_area: 1 ft^2\n  bag_height: 18 in\n  usable_stroke_fraction: 0.95\n"
                                   "  bag_initial_pressure: 0.5 psi\n  follow_for: 0.3 s\n",
                                   "  sensor: none\n");
  const ThreeMassSystem system(s);
  const RunResult run = runEngine(Engine::Analytic, s);
  ASSERT_TRUE(run.landing.has_value());
  const double mass = system.payloadMass() + system.pistonMass(), weight = system.suspendedWeight();
  const double area = kSquareFoot, height = 18 * kInch, gamma = 1.4, ambient = s.environment.ambientPressure;
  const double p0 = ambient + 0.5 * kPsi, kinetic = 0.5 * mass * run.landing->contactSpeed * run.landing->contactSpeed;
  // The gas's work on the payload over a crush d: A·∫(p − p_amb), p = p0·(h/(h − d))^γ.
  const auto padWork = [&](double d) {
    return area * (p0 * height / (gamma - 1) * (std::pow(height / (height - d), gamma - 1) - 1) - ambient * d);
  };
  double lo = 0, hi = 0.95 * height;
  for (int i = 0; i < 200; ++i) {
    const double mid = (lo + hi) / 2;
    (padWork(mid) < kinetic + weight * mid ? lo : hi) = mid;
  }
  EXPECT_NEAR(run.landing->strokeUsed, lo, 1e-9 * lo);
  EXPECT_GT(run.landing->reboundHeight, 0);  // an unvented bag gives the energy back
  EXPECT_FALSE(run.landing->bottomedOut);
}

TEST(AirbagLanding, AVentThatBurstsTakesEnergyAndTheBagBouncesLess) {
  const std::string bag = "  pad: airbag\n  bag_area: 1 ft^2\n  bag_height: 18 in\n  usable_stroke_fraction: 0.95\n  follow_for: 1 s\n";
  const RunResult shut = runEngine(Engine::Analytic, tustinLanding(bag, "  sensor: none\n"));
  const RunResult vented =
      runEngine(Engine::Analytic, tustinLanding(bag + "  vent_area: 1 in^2\n  vent_burst_pressure: 0.5 psi\n", "  sensor: none\n"));
  ASSERT_TRUE(shut.landing && vented.landing);
  EXPECT_NEAR(shut.landing->energyAbsorbed, 0, 1e-6);  // the gas gives back what it takes
  EXPECT_GT(vented.landing->energyAbsorbed, 10);
  EXPECT_LT(vented.landing->reboundHeight, shut.landing->reboundHeight);
}

// Any pad, any height: the ledger's residual stays a rounding error of its largest term.
TEST(LandingLedger, ClosesWithThePadsWorkAsItsOwnChannelForEveryDraw) {
  std::mt19937_64 draws(20261218);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int draw = 0; draw < 24; ++draw) {
    std::ostringstream pad, simulation;
    if (draw % 2 == 0)
      pad << "  pad: honeycomb\n  pad_area: " << 0.1 + 0.4 * unit(draws) << " ft^2\n  pad_thickness: " << 3 + 20 * unit(draws)
          << " in\n  crush_stress: " << 5 + 20 * unit(draws) << " psi\n";
    else
      pad << "  pad: airbag\n  bag_area: " << 0.5 + unit(draws) << " ft^2\n  bag_height: " << 8 + 20 * unit(draws)
          << " in\n  vent_area: " << 2 * unit(draws) << " in^2\n  vent_burst_pressure: " << unit(draws) << " psi\n";
    pad << "  follow_for: 0.5 s\n";
    simulation << "  max_time: 4 s\n  activation_height: " << 4 + 20 * unit(draws) << " ft\n";
    const RunResult run = runEngine(Engine::Analytic, tustinLanding(pad.str(), "", simulation.str()));
    SCOPED_TRACE(pad.str() + simulation.str());
    ASSERT_TRUE(run.landing.has_value());
    const Summary summary = summarize(run);
    EXPECT_LT(summary.energyResidualShare, 1e-8);
    EXPECT_EQ(run.extensionChannels.back(), "pad");
    EXPECT_NEAR(-run.history.back().extensionWork.back(), run.landing->energyAbsorbed, 1e-12);
    // The filter smooths the peak but rings over a plateau's edges (a Butterworth's few per cent).
    EXPECT_LT(run.landing->peakLoadFactorFiltered, 1.1 * run.landing->peakLoadFactor);
  }
}

// The multibody engine lands on the same pads through its own force element and integrator:
// every landing output agrees with the analytic engine's on seeded designs and pads, at tight
// accuracy.
TEST(LandingEngines, AgreeOnEveryLandingOutputOverSeededDesignsAndPads) {
  std::mt19937_64 draws(27);
  std::uniform_real_distribution<double> unit(0, 1);
  SimbodySettings tight;
  tight.accuracy = 1e-12;
  for (int draw = 0; draw < 9; ++draw) {
    std::ostringstream pad, simulation;
    if (draw % 3 == 0)
      pad << "  pad: honeycomb\n  pad_area: " << 0.15 + 0.35 * unit(draws) << " ft^2\n  pad_thickness: " << 4 + 26 * unit(draws)
          << " in\n  crush_stress: " << 5 + 15 * unit(draws) << " psi\n";
    else if (draw % 3 == 2)
      pad << "  surface: soil\n  soil_stiffness: " << 200 + 2000 * unit(draws) << " lbf/in\n  soil_exponent: "
          << 1 + unit(draws) << "\n  soil_restitution: " << 0.1 + 0.8 * unit(draws) << "\n";
    else
      pad << "  pad: airbag\n  bag_area: " << 0.5 + unit(draws) << " ft^2\n  bag_height: " << 10 + 14 * unit(draws)
          << " in\n  vent_area: " << 2 * unit(draws) << " in^2\n  vent_burst_pressure: " << unit(draws) << " psi\n";
    pad << "  follow_for: 0.5 s\n";
    if (draw >= 5) pad << "  canopy_release: none\n";  // the canopy kept: its lines taut, then slack
    simulation << "  max_time: 4 s\n  activation_height: " << 6 + 14 * unit(draws) << " ft\n";
    std::string text = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
    text = text.substr(0, text.find("simulation:"));
    const std::string pressure = std::to_string(190 + 80 * unit(draws));
    text.replace(text.find("220 psi"), 7, pressure + " psi");
    // Every other draw in a steady vertical wind: slower and faster contacts, locks mid-crush.
    const std::string wind = draw % 2 ? "wind: {vertical: " + std::to_string(-4 + 8 * unit(draws)) + " ft/s}\n" : "";
    const Scenario s = loadScenarioText(text + wind + "landing:\n" + pad.str() + "simulation:\n" + simulation.str(), "t.yaml");
    SCOPED_TRACE(pressure + " psi\n" + wind + pad.str() + simulation.str());
    const RunResult a = runEngine(Engine::Analytic, s), b = runEngine(Engine::Simbody, s, tight);
    ASSERT_TRUE(a.landing && b.landing);
    const RunResult::Landing &x = *a.landing, &y = *b.landing;
    const auto relative = [](double p, double q) { return std::abs(p - q) / std::max(std::abs(p), 1e-300); };
    EXPECT_LT(relative(x.contactSpeed, y.contactSpeed), 1e-6);
    EXPECT_LT(relative(x.peakDeceleration, y.peakDeceleration), 1e-6);
    EXPECT_LT(relative(x.peakLoadFactor, y.peakLoadFactor), 1e-6);
    EXPECT_LT(relative(x.peakLoadFactorFiltered, y.peakLoadFactorFiltered), 1e-6);
    EXPECT_LT(relative(x.meanDeceleration, y.meanDeceleration), 1e-6);
    EXPECT_NEAR(x.strokeUsed, y.strokeUsed, 1e-6 * kInch);
    EXPECT_NEAR(x.reboundHeight, y.reboundHeight, 1e-6 * kInch);
    ASSERT_EQ(x.firstStopTime.has_value(), y.firstStopTime.has_value());
    if (x.firstStopTime) {
      EXPECT_NEAR(*x.firstStopTime, *y.firstStopTime, 1e-6);
    }
    ASSERT_EQ(x.timeToRest.has_value(), y.timeToRest.has_value());
    if (x.timeToRest) {
      EXPECT_NEAR(*x.timeToRest, *y.timeToRest, 1e-6);
    }
    const double contactEnergy = 0.5 * a.suspendedMass * x.contactSpeed * x.contactSpeed;
    EXPECT_NEAR(x.energyAbsorbed, y.energyAbsorbed, 1e-6 * contactEnergy);
    EXPECT_EQ(x.bottomedOut, y.bottomedOut);
    EXPECT_EQ(x.endedBy, y.endedBy);
    EXPECT_LT(summarize(b).energyResidualShare, 1e-6);  // the multibody ledger closes too
  }
}

TEST(CfcFilter, PassesAConstantAndHalvesThePowerAtItsCornerOf100Hz) {
  const double interval = LandingRecorder::kSampleInterval;
  const std::vector<double> flat(2000, 3.5);
  for (double value : cfcFilter(flat, interval, 60, 3.5, 3.5)) EXPECT_NEAR(value, 3.5, 1e-12);
  std::vector<double> sine(20000);
  for (std::size_t k = 0; k < sine.size(); ++k) sine[k] = std::sin(2 * M_PI * 100 * interval * static_cast<double>(k));
  const std::vector<double> filtered = cfcFilter(sine, interval, 60, 0, 0);
  double amplitude = 0;
  for (std::size_t k = 5000; k < 15000; ++k) amplitude = std::max(amplitude, std::abs(filtered[k]));
  EXPECT_NEAR(amplitude, 1 / std::sqrt(2.0), 0.01);  // CFC 60 is −3 dB at 100 Hz
}

TEST(LandingKeys, AnotherPadsKeyAndAnUnknownReleaseAreRefusedByName) {
  try {
    tustinLanding("  pad: honeycomb\n  pad_area: 1 ft^2\n  pad_thickness: 6 in\n  crush_stress: 40 psi\n  bag_height: 8 in\n", "");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "landing.bag_height");
  }
  try {
    tustinLanding("  pad: airbag\n  bag_area: 1 ft^2\n  bag_height: 8 in\n  canopy_release: later\n", "");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "landing.canopy_release");
  }
}

Scenario honeycombPallet() {
  return loadScenarioFile(test::sourcePath("assets/scenarios/heavy-pallet-2000lbf-honeycomb.yaml"));
}

TEST(Cushion, OnTheBundledPalletEachThicknessIsTheLeastThatDoesNotBottomOut) {
  const Scenario s = honeycombPallet();
  const CushionStudy study = studyCushion(s, 10);
  const ThreeMassSystem system(s);
  EXPECT_NEAR(study.crushStress * study.area, 10 * (system.payloadMass() + system.pistonMass()) * 9.80665, 1e-6);
  for (const CushionLanding* l : {&study.withRetraction, &study.withoutRetraction}) {
    EXPECT_FALSE(l->bottomedOut);
    EXPECT_LE(l->peakLoadFactor, 10 * (1 + 1e-9));
    Scenario thinner = s;
    thinner.landing.padArea = study.area;
    thinner.landing.padThickness = 0.999 * l->thickness;
    if (l->activationHeight) {
      thinner.simulation.activationHeight = l->activationHeight;
    } else {
      thinner.simulation.activationHeight.reset();
      thinner.trigger.sensor = TriggerSensor::None;
    }
    EXPECT_TRUE(runEngine(Engine::Analytic, thinner).landing->bottomedOut);  // a hair thinner bottoms out
  }
  // Without retraction: the locked pallet at its terminal velocity, the closed form's crush.
  const double v = study.withoutRetraction.contactSpeed;
  const double deceleration = study.crushStress * study.area / (system.payloadMass() + system.pistonMass()) - system.gravity();
  EXPECT_NEAR(study.withoutRetraction.thickness, v * v / (2 * deceleration) / 0.7, 1e-7);
  EXPECT_GT(study.thicknessSaved(), 0.5 * study.withoutRetraction.thickness);  // the retractor's point
}

TEST(Cushion, TheCommandWritesTheThicknessesAndRefusesAnotherPad) {
  const auto dir = test::scratchFolder("cushion-");
  const test::Outcome o = test::runPrsls({"cushion", test::sourcePath("assets/scenarios/heavy-pallet-2000lbf-honeycomb.yaml"),
                                          "--g-limit", "10", "--out", (dir / "c").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string json = test::slurp(dir / "c/cushion.json");
  for (const char* key : {"thickness_with_retraction_in", "thickness_without_retraction_in", "pad_area_ft2", "share_saved"})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  EXPECT_NE(o.out.find("the retractor saves"), std::string::npos);
  const test::Outcome refused = test::runPrsls({"cushion", test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"), "--out",
                                                (dir / "t").string()});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("landing.pad: expected honeycomb"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "t"));
}

TEST(NoRetraction, IsTheDropWhoseValveNeverFires) {
  const auto dir = test::scratchFolder("no-retraction-");
  const std::string pallet = test::sourcePath("assets/scenarios/heavy-pallet-2000lbf-honeycomb.yaml");
  const test::Outcome o = test::runPrsls({"run", pallet, "--no-retraction", "--out", (dir / "r").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  Scenario s = honeycombPallet();
  s.simulation.activationHeight.reset();
  s.trigger.sensor = TriggerSensor::None;
  const RunResult run = runEngine(Engine::Analytic, s);
  ASSERT_TRUE(run.landing.has_value());
  const std::string json = test::slurp(dir / "r/summary.json");
  const std::size_t key = json.find("\"pad_stroke_used_in\": ");
  ASSERT_NE(key, std::string::npos) << json;
  EXPECT_NEAR(std::stod(json.substr(key + 22)), run.landing->strokeUsed / kInch, 1e-12 * run.landing->strokeUsed / kInch);
  EXPECT_NE(json.find("\"trigger_fired\": false"), std::string::npos);
  EXPECT_NEAR(run.landing->contactSpeed, ThreeMassSystem(s).terminalVelocity(), 1e-4);
}

// Regression: `prsls compare` matched the landing's rows (the piston locking after contact, its
// acceleration jumping when the lines are cut) as piston stations, a deviation of the column's
// whole range; the flight's rows only are stations.
TEST(CompareLanding, MatchesTheFlightsPistonStationsOnly) {
  const auto dir = test::scratchFolder("compare-landing-");
  const test::Outcome o = test::runPrsls({"compare", test::sourcePath("assets/scenarios/heavy-pallet-2000lbf-honeycomb.yaml"),
                                          "--out", (dir / "c").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string json = test::slurp(dir / "c/comparison.json");
  for (const char* column : {"piston_acc_in_s2", "piston_vel_in_s", "payload_acc_in_s2", "line_tension_lbf"}) {
    const std::size_t entry = json.find(std::string("\"") + column + "\": {");
    ASSERT_NE(entry, std::string::npos) << column;
    const std::size_t at = json.find("\"numerical_relative\": ", entry);
    EXPECT_LT(std::stod(json.substr(at + 22)), 1e-3) << column;
  }
}

/// The cells of a CSV line.
std::vector<std::string> cellsOf(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

TEST(SweepLanding, AMonteCarloOnAPadFlagsEachCaseAndCountsTheShareOverTheGLimit) {
  const auto dir = test::scratchFolder("sweep-landing-");
  std::string plan = test::slurp(test::sourcePath("assets/sweeps/heavy-pallet-honeycomb-monte-carlo.yaml"));
  plan.replace(plan.find("samples: 500"), 12, "samples: 40");
  plan.replace(plan.find("base: ../scenarios/"), 19, "base: " + test::sourcePath("assets/scenarios") + "/");
  std::ofstream(dir / "mc.yaml") << plan;
  const test::Outcome o = test::runPrsls({"sweep", (dir / "mc.yaml").string(), "--g-limit", "9.9", "--out", (dir / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  std::ifstream csv(dir / "out/sweep.csv");
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = cellsOf(line);
  const auto column = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t peak = column("landing_peak_load_factor"), overG = column("over_g");
  const std::size_t stroke = column("pad_stroke_used_in"), bottomed = column("pad_bottomed_out");
  ASSERT_LT(bottomed, header.size());
  long over = 0, out = 0, rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> cells = cellsOf(line);
    ++rows;
    EXPECT_EQ(cells[overG] == "true", std::stod(cells[peak]) > 9.9) << line;
    EXPECT_EQ(cells[bottomed] == "true", std::stod(cells[stroke]) > 0.7 * 6) << line;
    over += cells[overG] == "true";
    out += cells[bottomed] == "true";
  }
  EXPECT_EQ(rows, 40);
  EXPECT_GT(over, 0);  // the scatter in crush stress puts some over
  const std::string json = test::slurp(dir / "out/sweep.json");
  EXPECT_NE(json.find("\"over_g\": " + std::to_string(over) + ","), std::string::npos) << json.substr(json.find("\"landing\""), 200);
  EXPECT_NE(json.find("\"bottomed_out\": " + std::to_string(out) + ","), std::string::npos);
  EXPECT_NE(o.out.find("on the pad: " + std::to_string(over) + " of 40 over 9.9 g"), std::string::npos) << o.out;
}

}  // namespace
}  // namespace prsls
