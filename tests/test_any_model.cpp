// One engine for any model: roles instead of link names, clusters of canopies, ground contact
// for every body.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/output/run_files.hpp"
#include "prsls/physics/parachute.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/input_error.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string replacedEverywhere(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
  return text;
}

std::string exactly(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

/// Writes `model` and `scenario` (whose model: line names model.urdf) into `folder`, loads it.
Scenario writeAndLoad(const fs::path& folder, const std::string& model, const std::string& scenario) {
  std::ofstream(folder / "model.urdf") << model;
  std::ofstream(folder / "scenario.yaml") << "model: model.urdf\n" << scenario;
  return loadScenarioFile((folder / "scenario.yaml").string());
}

const std::string kSingleCanopy = "parachute:\n  diameter: 14 ft\n  drag_coefficient: 0.75\n";

/// prsls.urdf with a second canopy, canopy_b, rigidly tied to the first (the pulleys' third body).
std::string clusterModel() {
  std::string model = test::slurp(test::sourcePath("models/prsls.urdf"));
  return replaced(model, "</robot>", R"(
  <link name="canopy_b"/>
  <joint name="canopy_b_slide" type="prismatic">
    <parent link="world"/>
    <child link="canopy_b"/>
    <origin xyz="0 0 8" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>
  <prsls:coupling name="tie">
    <prsls:term joint="canopy_b_slide" coefficient="1"/>
    <prsls:term joint="parachute_slide" coefficient="-1"/>
  </prsls:coupling>
  <prsls:force type="parachute_drag" link="canopy_b"/>
  <prsls:apparent_mass link="canopy_b"/>
</robot>
)");
}

/// Two canopies, each with half the drag area (the diameter over √2) and, stated, half the air.
std::string halfCanopies(double apparentMass) {
  const std::string entry = "    diameter: " + exactly(14 / std::sqrt(2.0)) + " ft\n    drag_coefficient: 0.75\n" +
                            "    apparent_mass: " + exactly(apparentMass / 2) + " kg\n";
  return "parachutes:\n  - link: parachute\n" + entry + "  - link: canopy_b\n" + entry;
}

double relative(double a, double b) { return std::abs(a - b) / std::max(1e-12, std::max(std::abs(a), std::abs(b))); }

TEST(Cluster, TwoCanopiesOfHalfTheDragAreaAndHalfTheAirFlyAsTheOneTheyHalve) {
  const fs::path dir = test::scratchFolder("prsls-cluster-");
  const Scenario single = test::tustin();
  const double air = Parachute(single.parachute, single.environment.airDensity).apparentMass();
  const std::string tustin = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  const Scenario cluster = writeAndLoad(dir, clusterModel(), replaced(tustin, kSingleCanopy, halfCanopies(air)));
  SimbodySettings tight;
  tight.accuracy = 1e-12;
  // One integrator for both (the cluster's canopy columns are read off Simbody states).
  tight.solver = SimbodySettings::Solver::Simbody;
  // Rows between steps are the dense output's, whose accelerations (the line tension) are good to
  // the step's fifth power: short steps, so that the rows are the runs' own and not the two
  // systems' different step sequences.
  tight.maxStepWhenSampling = 2e-3;
  const RunResult one = runSimbody(single, tight), two = runSimbody(cluster, tight);
  ASSERT_EQ(one.endReason, two.endReason);
  ASSERT_EQ(one.history.size(), two.history.size());
  double worst = 0;
  for (std::size_t i = 0; i < one.history.size(); ++i) {
    const Station &a = one.history[i], &b = two.history[i];
    EXPECT_NEAR(a.time, b.time, 1e-9 * a.time) << i;  // rows every millisecond, and the full stroke
    for (const auto& [x, y] : {std::pair{a.motion.pistonDisplacement, b.motion.pistonDisplacement},
                               {a.motion.payloadVelocity, b.motion.payloadVelocity},
                               {a.motion.confluenceVelocity, b.motion.confluenceVelocity},
                               {a.lineTension, b.lineTension},
                               {a.parachuteForce, b.parachuteForce},
                               {a.gasWork, b.gasWork}})
      worst = std::max(worst, relative(x, y));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(relative(*summarize(one).strokeTime, *summarize(two).strokeTime), 1e-9);
  EXPECT_NEAR(one.terminalVelocity, two.terminalVelocity, 1e-12 * one.terminalVelocity);
}

TEST(Cluster, EachCanopyCarriesItsShareOfTheLineAndTheSharesMakeTheLine) {
  const fs::path dir = test::scratchFolder("prsls-cluster-");
  const std::string tustin = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  // A 14 ft canopy and a 10 ft one, their air by the hemisphere rule.
  const Scenario s = writeAndLoad(dir, clusterModel(),
                                  replaced(tustin, kSingleCanopy,
                                           "parachutes:\n  - link: parachute\n    diameter: 14 ft\n    drag_coefficient: 0.75\n"
                                           "  - link: canopy_b\n    diameter: 10 ft\n    drag_coefficient: 0.75\n"));
  const RunResult run = runSimbody(s);
  ASSERT_EQ(run.declaredColumns.size(), 2u);
  EXPECT_EQ(run.declaredColumns[0].name, "parachute_line_tension");
  EXPECT_EQ(run.declaredColumns[1].name, "canopy_b_line_tension");
  const double rho = s.environment.airDensity;
  const Parachute big(s.cluster[0].parachute, rho), small(s.cluster[1].parachute, rho);
  for (std::size_t i = 0; i < run.history.size(); i += 25) {
    const Station& row = run.history[i];
    EXPECT_NEAR(row.declaredValues[0] + row.declaredValues[1], row.lineTension, 1e-6 * row.lineTension) << "row " << i;
    // Tied together, each carries its own drag less its own air's inertia (positive down):
    // T = C1·v² + Mc·a, its own share of what the line holds (a: the row's, interpolated between
    // steps, good to a few millionths).
    const double v = row.motion.confluenceVelocity, a = row.motion.confluenceAcceleration;
    EXPECT_NEAR(row.declaredValues[0], big.drag(v) + big.apparentMass() * a, 1e-5 * row.lineTension) << "row " << i;
    EXPECT_NEAR(row.declaredValues[1], small.drag(v) + small.apparentMass() * a, 1e-5 * row.lineTension) << "row " << i;
  }
  // The cluster descends as its equivalent canopy: Σ C1 v² = W.
  const double c1 = 0.5 * s.environment.airDensity * 0.75 * M_PI * (std::pow(14 * 0.3048 / 2, 2) + std::pow(10 * 0.3048 / 2, 2));
  EXPECT_NEAR(run.terminalVelocity, std::sqrt(s.payload.suspendedWeight / c1), 1e-9 * run.terminalVelocity);
}

TEST(Cluster, AModelWithTwoCanopiesNeedsTheScenariosListOfThem) {
  const fs::path dir = test::scratchFolder("prsls-cluster-");
  const Scenario s = writeAndLoad(dir, clusterModel(), test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml")));
  try {
    runSimbody(s);
    FAIL() << "a two-canopy model ran with one parachute";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("parachutes:"), std::string::npos) << error.what();
  }
}

TEST(Cluster, AnEntryForALinkWithoutACanopyIsRefusedNamingTheLink) {
  const fs::path dir = test::scratchFolder("prsls-cluster-");
  const std::string tustin = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  const Scenario s = writeAndLoad(dir, test::slurp(test::sourcePath("models/prsls.urdf")),
                                  replaced(tustin, kSingleCanopy,
                                           "parachutes:\n  - link: parachute\n    diameter: 14 ft\n    drag_coefficient: 0.75\n"
                                           "  - link: piston\n    diameter: 10 ft\n    drag_coefficient: 0.75\n"));
  try {
    runSimbody(s);
    FAIL() << "an entry on the piston was taken for a canopy";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("link 'piston'"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("no parachute_drag element"), std::string::npos) << error.what();
  }
}

TEST(Cluster, ParachuteAndParachutesTogetherAreRefused) {
  const std::string tustin = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  try {
    loadScenarioText(tustin + "parachutes:\n  - link: parachute\n    diameter: 14 ft\n    drag_coefficient: 0.75\n", "both.yaml", "");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("not both"), std::string::npos) << error.what();
  }
}

TEST(Cluster, AnApparentMassIsAModelsWordOrAMass) {
  const std::string tustin = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  const Scenario stated = loadScenarioText(replaced(tustin, kSingleCanopy, kSingleCanopy + "  apparent_mass: 2 slug\n"), "s.yaml", "");
  ASSERT_TRUE(stated.parachute.apparentMassGiven);
  EXPECT_NEAR(*stated.parachute.apparentMassGiven, 2 * 14.5939029372, 1e-6);
  EXPECT_NEAR(Parachute(stated.parachute, 1.2).apparentMass(), 2 * 14.5939029372, 1e-6);
  try {
    loadScenarioText(replaced(tustin, kSingleCanopy, kSingleCanopy + "  apparent_mass: heavy\n"), "s.yaml", "");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("parachute.apparent_mass"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("or a mass"), std::string::npos) << error.what();
  }
}

TEST(Roles, ALinkCalledOtherwisePlaysThePayloadByItsRole) {
  const fs::path dir = test::scratchFolder("prsls-roles-");
  std::string model = replacedEverywhere(test::slurp(test::sourcePath("models/prsls.urdf")), "\"payload", "\"pallet");
  model = replaced(model, "</robot>", "  <prsls:role name=\"payload\" link=\"pallet\"/>\n</robot>\n");
  const Scenario renamed = writeAndLoad(dir, model, test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml")));
  const RunResult a = runSimbody(test::tustin()), b = runSimbody(renamed);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    EXPECT_EQ(a.history[i].motion.payloadVelocity, b.history[i].motion.payloadVelocity) << i;
    EXPECT_EQ(a.history[i].lineTension, b.history[i].lineTension) << i;
  }
}

TEST(Roles, AnUnknownRoleIsRefusedNamingIt) {
  std::string model = test::slurp(test::sourcePath("models/prsls.urdf"));
  model = replaced(model, "</robot>", "  <prsls:role name=\"canopy\" link=\"parachute\"/>\n</robot>\n");
  try {
    loadModelDescriptionText(model, "roles.urdf");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("prsls:role 'canopy'"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("unknown role"), std::string::npos) << error.what();
  }
}

/// The pod scenario (a 2 kg pod on a spring 1 m below the payload), fired `height` above the ground.
Scenario podAt(const fs::path& dir, const std::string& height, const std::string& extraModel = "") {
  std::string model = test::slurp(test::sourcePath("models/payload-pod.urdf"));
  if (!extraModel.empty()) model = replaced(model, "</robot>", extraModel + "\n</robot>\n");
  const std::string scenario = replaced(test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20-pod.yaml")),
                                        "model: models/payload-pod.urdf\n", "");
  return writeAndLoad(dir, model, replaced(scenario, "  max_time: 4 s\n", "  max_time: 4 s\n  activation_height: " + height + "\n"));
}

TEST(GroundContact, APodBelowThePayloadTouchesFirstAndTheImpactIsAtItsContact) {
  const fs::path dir = test::scratchFolder("prsls-contact-");
  const RunResult run = runSimbody(podAt(dir, "6 ft"));
  ASSERT_EQ(run.endReason, EndReason::Touchdown);
  ASSERT_TRUE(run.impact);
  EXPECT_EQ(run.impact->body, "pod");
  EXPECT_EQ(run.impact->reference, "payload");
  // The pod hangs 1 m below the payload (its mount stretches a few millimetres more as it
  // decelerates): the payload has dropped 6 ft less that metre when the pod lands.
  const double drop = -run.history.back().motion.payloadDisplacement;
  EXPECT_NEAR(drop, 6 * 0.3048 - 1.0, 0.03);
  EXPECT_NEAR(run.impact->speed, std::abs(run.history.back().motion.payloadVelocity), 1e-9);
  EXPECT_GT(run.impact->bodySpeed, 0);
}

TEST(GroundContact, TheGroundReferenceRoleSaysWhoseHeightTheActivationHeightIs) {
  const fs::path dir = test::scratchFolder("prsls-contact-");
  const RunResult run = runSimbody(podAt(dir, "6 ft", "  <prsls:role name=\"ground_reference\" link=\"pod\"/>"));
  ASSERT_TRUE(run.impact);
  EXPECT_EQ(run.impact->body, "pod");
  EXPECT_EQ(run.impact->reference, "pod");
  // 6 ft below the pod now: the payload drops the full 6 ft (to the mount's change) as the pod lands.
  EXPECT_NEAR(-run.history.back().motion.payloadDisplacement, 6 * 0.3048, 0.03);
  EXPECT_EQ(run.impact->speed, run.impact->bodySpeed);
}

TEST(GroundContact, ACanopyPulledPastThePayloadToTheGroundIsWarnedOf) {
  // N × stroke = 40 ft against the bundled model's 8 m from the payload to the canopy, fired at
  // 14 ft: the retraction pulls the canopy down past the payload and into the ground first
  // (6 of 60 seeded designs did so without a word).
  Scenario s = test::tustin();
  s.retractor.mechanicalAdvantage = 20;
  s.retractor.initialGaugePressure = 600 * 6894.757293168;
  s.simulation.activationHeight = 14 * 0.3048;
  const Summary summary = summarize(runSimbody(s));
  ASSERT_TRUE(summary.impact);
  EXPECT_TRUE(summary.impact->bodyIsCanopy);
  const std::vector<std::string> warnings = summaryWarnings(summary);
  EXPECT_TRUE(std::any_of(warnings.begin(), warnings.end(),
                          [](const std::string& w) { return w.find("canopy") != std::string::npos; }));
  // The report's Tustin lands on its payload, and no such word.
  Scenario tustin = test::tustin();
  tustin.simulation.activationHeight = 120 * 0.0254;
  const Summary landed = summarize(runSimbody(tustin));
  ASSERT_TRUE(landed.impact);
  EXPECT_FALSE(landed.impact->bodyIsCanopy);
  for (const std::string& w : summaryWarnings(landed)) EXPECT_EQ(w.find("canopy"), std::string::npos) << w;
}

TEST(GroundContact, ThePayloadOfTheReportsModelTouchesAsItAlwaysDid) {
  Scenario s = test::tustin();
  s.simulation.activationHeight = 120 * 0.0254;
  const RunResult run = runSimbody(s);
  ASSERT_TRUE(run.impact);
  EXPECT_EQ(run.impact->body, "payload");
  EXPECT_EQ(run.impact->speed, run.impact->bodySpeed);
  // The ground is 120 in below the payload's start: the last row is there.
  EXPECT_NEAR(run.history.back().motion.payloadDisplacement, -120 * 0.0254, 1e-9);
}

}  // namespace
}  // namespace prsls
