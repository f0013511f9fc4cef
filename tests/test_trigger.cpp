// The trigger: an ideal one is today's run; a probe and a noise-free altimeter fire where the
// arithmetic of the steady descent says; a noisy altimeter's firing heights over many draws are
// those of an independent simulation of the sensor; one run past the ground answers every draw.
#include <gtest/gtest.h>

#include <sstream>

#include <cmath>
#include <random>
#include <string>

#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/engines/run_engine.hpp"
#include "prsls/physics/three_mass_system.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/touchdown/impact_curve.hpp"
#include "prsls/touchdown/trigger.hpp"
#include "prsls/output/run_files.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

/// The Tustin scenario (consistent, adaptive) with `trigger` and `simulation` sections.
Scenario tustinWith(const std::string& trigger, const std::string& simulation = "  max_time: 4 s\n") {
  std::string text = test::slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"));
  text = text.substr(0, text.find("simulation:"));
  return loadScenarioText(text + (trigger.empty() ? "" : "trigger:\n" + trigger) + "simulation:\n" + simulation, "t.yaml");
}

double terminalVelocity(const Scenario& s) { return ThreeMassSystem(s).terminalVelocity(); }

/// The analytic run past any ground of `s` with the valve opened by no sensor: the run an
/// activation study reads every draw's impact off.
RunResult runPastTheGround(const Scenario& s) { return runEngine(Engine::Analytic, pastAnyGround(s)); }
constexpr double kFoot = 0.3048;

TEST(Trigger, AnIdealTriggerIsTodaysRunToTheLastBit) {
  const Scenario plain = tustinWith("", "  max_time: 4 s\n  activation_height: 14 ft\n");
  const Scenario ideal = tustinWith("  sensor: ideal\n", "  max_time: 4 s\n  activation_height: 14 ft\n");
  const RunResult a = runEngine(Engine::Analytic, plain), b = runEngine(Engine::Analytic, ideal);
  ASSERT_TRUE(a.impact && b.impact);
  EXPECT_EQ(a.impact->speed, b.impact->speed);
  EXPECT_EQ(a.history.size(), b.history.size());
  EXPECT_FALSE(b.trigger.has_value());
}

TEST(Trigger, AProbeFiresAtItsLengthLessTheDescentDuringTheFiringDelay) {
  const Scenario s = tustinWith("  sensor: probe\n  length: 14 ft\n  firing_delay: 20 ms\n");
  const double vt = terminalVelocity(s);
  const TriggerFiring firing = fireTrigger(s, vt);
  EXPECT_TRUE(firing.fired);
  EXPECT_NEAR(firing.openingHeight, 14 * kFoot - vt * 0.020, 1e-9);
  EXPECT_NEAR(firing.openingTime - firing.decisionTime, 0.020, 1e-12);
  // The run opens the valve there and reports it.
  const RunResult run = runEngine(Engine::Analytic, s);
  ASSERT_TRUE(run.trigger.has_value());
  EXPECT_NEAR(run.trigger->openingHeight, firing.openingHeight, 1e-15);
  ASSERT_TRUE(run.impact.has_value());
  EXPECT_NEAR(-run.history.back().motion.payloadDisplacement, firing.openingHeight, 1e-9);  // it lands from there
}

TEST(Trigger, ANoiseFreeAltimeterFiresWhereTheSamplingArithmeticSays) {
  for (int confirm : {1, 2, 3}) {
    const Scenario s = tustinWith("  sensor: altimeter\n  threshold: 14 ft\n  sample_rate: 20 Hz\n  sample_phase: 13 ms\n"
                                  "  latency: 30 ms\n  firing_delay: 20 ms\n  confirm: " + std::to_string(confirm) + "\n",
                                  "  max_time: 4 s\n  start_height: 60 ft\n");
    const double vt = terminalVelocity(s), start = 60 * kFoot, threshold = 14 * kFoot;
    // Sample k reads H0 − VT·(0.013 + k/20); the first at or below the threshold is k0, the
    // decision is `confirm` − 1 samples later, the valve opens 50 ms after it.
    const double k0 = std::ceil(((start - threshold) / vt - 0.013) * 20);
    const double decision = 0.013 + (k0 + confirm - 1) / 20 + 0.030;
    const TriggerFiring firing = fireTrigger(s, vt);
    EXPECT_NEAR(firing.decisionTime, decision, 1e-12) << confirm;
    EXPECT_NEAR(firing.openingHeight, start - vt * (decision + 0.020), 1e-9) << confirm;
  }
}

/// The sensor simulated apart from the library: its own generator (minstd), its own normals
/// (Marsaglia's polar method), the same model.
double independentFiringHeight(std::minstd_rand& random, double vt, double start) {
  std::uniform_real_distribution<double> uniform(0, 1);
  const auto normal = [&] {
    for (;;) {
      const double u = 2 * uniform(random) - 1, v = 2 * uniform(random) - 1, r = u * u + v * v;
      if (r > 0 && r < 1) return u * std::sqrt(-2 * std::log(r) / r);
    }
  };
  const double period = 0.05, threshold = 14 * kFoot, white = 0.5 * kFoot, sigma = 0.3 * kFoot, tau = 0.5;
  const double rho = std::exp(-period / tau);
  const double phase = period * uniform(random);
  double correlated = sigma * normal();
  int confirmed = 0;
  for (int k = 0;; ++k) {
    const double time = phase + k * period;
    if (k > 0) correlated = rho * correlated + std::sqrt(1 - rho * rho) * sigma * normal();
    const double w = white * normal();
    const bool lost = uniform(random) < 0.01;
    if (lost) continue;
    double reading = start - vt * time + w + correlated;
    reading = std::round(reading / (0.1 * kFoot)) * (0.1 * kFoot);
    confirmed = reading <= threshold ? confirmed + 1 : 0;
    if (confirmed >= 2) {
      double delay;
      do delay = 0.020 + 0.005 * normal();
      while (delay < 0);
      return start - vt * (time + 0.030 + delay);
    }
  }
}

TEST(Trigger, ANoisyAltimetersFiringHeightsAreThoseOfAnIndependentSimulation) {
  const Scenario s = tustinWith("  sensor: altimeter\n  threshold: 14 ft\n  sample_rate: 20 Hz\n  latency: 30 ms\n"
                                "  noise: 0.5 ft\n  correlated_noise: 0.3 ft\n  correlation_time: 0.5 s\n  resolution: 0.1 ft\n"
                                "  dropout_probability: 0.01\n  confirm: 2\n  firing_delay: 20 ms\n  firing_delay_sd: 5 ms\n"
                                "  seed: 7\n",
                                "  max_time: 4 s\n  start_height: 60 ft\n");
  const double vt = terminalVelocity(s);
  constexpr int kDraws = 100000;
  double sum = 0, squares = 0, otherSum = 0, otherSquares = 0;
  std::minstd_rand random(12345);
  for (int d = 0; d < kDraws; ++d) {
    const double h = fireTrigger(s, vt, static_cast<std::uint64_t>(d)).openingHeight;
    sum += h;
    squares += h * h;
    const double g = independentFiringHeight(random, vt, 60 * kFoot);
    otherSum += g;
    otherSquares += g * g;
  }
  const double mean = sum / kDraws, sd = std::sqrt(squares / kDraws - mean * mean);
  const double otherMean = otherSum / kDraws, otherSd = std::sqrt(otherSquares / kDraws - otherMean * otherMean);
  // Two independent samples of 1e5: means within 5 standard errors of their difference, spreads
  // within 2 % (the sd's own standard error is about 0.2 % here).
  EXPECT_NEAR(mean, otherMean, 5 * std::sqrt(2.0 / kDraws) * sd) << mean / kFoot << " ft against " << otherMean / kFoot;
  EXPECT_NEAR(sd / otherSd, 1.0, 0.02) << sd / kFoot << " ft against " << otherSd / kFoot;
  EXPECT_GT(sd, 0.3 * kFoot);  // the noise shows: the firing height is not a point
}

TEST(Trigger, TheSameSeedAndDrawAreTheSameFiringAndAnotherSeedIsNot) {
  const std::string keys = "  sensor: altimeter\n  threshold: 14 ft\n  noise: 0.5 ft\n  firing_delay: 20 ms\n  firing_delay_sd: 5 ms\n";
  const Scenario a = tustinWith(keys + "  seed: 3\n"), b = tustinWith(keys + "  seed: 4\n");
  const double vt = terminalVelocity(a);
  EXPECT_EQ(fireTrigger(a, vt, 17).openingHeight, fireTrigger(a, vt, 17).openingHeight);
  EXPECT_NE(fireTrigger(a, vt, 17).openingHeight, fireTrigger(a, vt, 18).openingHeight);
  EXPECT_NE(fireTrigger(a, vt, 17).openingHeight, fireTrigger(b, vt, 17).openingHeight);
}

TEST(Trigger, OneRunPastTheGroundGivesEachDrawTheImpactOfItsOwnRun) {
  const Scenario s = tustinWith("  sensor: altimeter\n  threshold: 14 ft\n  noise: 1 ft\n  latency: 30 ms\n  seed: 5\n");
  const RunResult pastTheGround = runPastTheGround(s);
  const ImpactCurve curve(pastTheGround);  // it reads the run, which must outlive it
  const double vt = terminalVelocity(s);
  for (std::uint64_t d = 0; d < 12; ++d) {
    const TriggerFiring firing = fireTrigger(s, vt, d);
    Scenario own = s;
    own.trigger.sensor = TriggerSensor::Ideal;
    own.simulation.activationHeight = firing.openingHeight;
    const RunResult run = runEngine(Engine::Analytic, own);
    ASSERT_TRUE(run.impact.has_value()) << d;
    const auto fromCurve = curve.at(firing.openingHeight);
    ASSERT_TRUE(fromCurve.has_value()) << d;
    EXPECT_NEAR(fromCurve->speed, run.impact->speed, 1e-6 * run.impact->speed) << d;
    EXPECT_EQ(fromCurve->speed <= 3.048, run.impact->speed <= 3.048) << d;  // the same verdict
  }
}

TEST(Trigger, TheStudyFindsTheMostProbableThresholdAndCountsNeverFiredDrawsAsHard) {
  const Scenario s = tustinWith("  sensor: altimeter\n  threshold: 14 ft\n  noise: 0.5 ft\n  confirm: 2\n  seed: 9\n");
  const RunResult run = runPastTheGround(s);
  const TriggerStudy study = studyTrigger(ImpactCurve(run), s, run.terminalVelocity, 2 * kFoot, 30 * kFoot, kFoot, 200, 3.048);
  ASSERT_EQ(study.settings.size(), 29u);
  const TriggerSetting& best = study.settings[study.best];
  for (const TriggerSetting& setting : study.settings) {
    EXPECT_LE(setting.soft, best.soft);
    EXPECT_LE(setting.ciLow, setting.probability);
    EXPECT_GE(setting.ciHigh, setting.probability);
  }
  EXPECT_GT(best.probability, 0.9);
  // On a plateau of ties the best is its middle: as many tied settings on either side, give or take one.
  std::size_t left = 0, right = 0;
  while (study.best - left > 0 && study.settings[study.best - left - 1].soft == best.soft) ++left;
  while (study.best + right + 1 < study.settings.size() && study.settings[study.best + right + 1].soft == best.soft) ++right;
  EXPECT_LE(left > right ? left - right : right - left, 1u) << left << " tied below, " << right << " above";
  EXPECT_EQ(study.settings.front().soft, 0);  // 2 ft: fired too low to slow down
  EXPECT_EQ(study.settings.back().soft, 0);   // 30 ft: the piston locks far above the ground
}

TEST(Trigger, ASensorsHistoryStartsInSteadyDescentAtNegativeTimes) {
  // The run starts at the start height in steady descent; time zero stays at valve opening, the
  // rows before it uniform motion with the valve shut and the ledger not begun.
  const Scenario s = tustinWith("  sensor: altimeter\n  threshold: 14 ft\n  latency: 30 ms\n  firing_delay: 20 ms\n");
  const RunResult run = runEngine(Engine::Analytic, s);
  ASSERT_TRUE(run.trigger && run.trigger->fired);
  const std::string csv = historyCsv(run);
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(lines, line)) {
    std::vector<double> cells;
    std::istringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(std::stod(cell));
    rows.push_back(cells);
  }
  // Columns: step, time_s, dt_s, piston_force_lbf, piston_disp_in, confluence_disp_in, payload_disp_in.
  ASSERT_GT(rows.size(), run.history.size());
  const std::size_t before = rows.size() - run.history.size();
  const double vt = terminalVelocity(s), inch = 0.0254;
  EXPECT_NEAR(rows.front()[1], -run.trigger->openingTime, 1e-12);
  EXPECT_NEAR(rows.front()[6] * inch + run.trigger->openingHeight, startHeight(s, vt), 1e-9);  // the start height
  EXPECT_EQ(rows[before][0], 0.0);  // step 0 at valve opening, time zero
  EXPECT_EQ(rows[before][1], 0.0);
  for (std::size_t i = 0; i < before; ++i) {
    EXPECT_LT(rows[i][1], 0.0);
    EXPECT_EQ(rows[i][0], static_cast<double>(static_cast<long>(i) - static_cast<long>(before)));
    EXPECT_EQ(rows[i][3], 0.0);  // the valve shut: no gas force
    EXPECT_NEAR(rows[i][6] * inch, -vt * rows[i][1], 1e-9);  // uniform descent at the terminal velocity
    EXPECT_NEAR(rows[i + 1][1] - rows[i][1], rows[i + 1][2], 1e-12);  // dt is the time since the row before
  }
  // The ideal trigger's history starts at valve opening, as it always has.
  Scenario ideal = s;
  ideal.trigger.sensor = TriggerSensor::Ideal;
  ideal.simulation.activationHeight = 14 * kFoot;
  EXPECT_EQ(historyCsv(runEngine(Engine::Analytic, ideal)).find("\n-"), std::string::npos);
}

TEST(Trigger, AValveThatNeverOpensLandsAtTheTerminalVelocity) {
  const Scenario s = tustinWith("  sensor: none\n");
  const RunResult run = runEngine(Engine::Analytic, s);
  ASSERT_TRUE(run.trigger.has_value());
  EXPECT_FALSE(run.trigger->fired);
  ASSERT_TRUE(run.impact.has_value());
  EXPECT_NEAR(run.impact->speed, terminalVelocity(s), 1e-4);  // the gas acts for a microsecond at most
  const RunResult multibody = runEngine(Engine::Simbody, s);
  ASSERT_TRUE(multibody.impact.has_value());
  EXPECT_NEAR(multibody.impact->speed, terminalVelocity(s), 1e-4);
}

TEST(Trigger, AStudyOfMoreThanAHundredMillionFiringsIsRefusedByTheCommand) {
  const auto refused = test::runPrsls({"activation", test::sourcePath("assets/scenarios/tustin-1994-04-20-altimeter.yaml"),
                                       "--trigger-draws", "1000000", "--step", "0.01 in", "--no-plots", "--out",
                                       (test::scratchFolder("prsls-trigger-") / "out").string()});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("--trigger-draws: expected at most 1e8 firings"), std::string::npos) << refused.err;
}

/// The one-line refusal of the Tustin scenario with `trigger` (and `simulation`), or "".
std::string refusal(const std::string& trigger, const std::string& simulation = "  max_time: 4 s\n") {
  try {
    tustinWith(trigger, simulation);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(Trigger, EachSensorTakesItsOwnKeysOnlyAndNoActivationHeight) {
  EXPECT_NE(refusal("  sensor: probe\n  length: 14 ft\n  threshold: 14 ft\n").find("trigger.threshold: does not apply to sensor probe"),
            std::string::npos);
  EXPECT_NE(refusal("  sensor: ideal\n  noise: 1 ft\n").find("trigger.noise"), std::string::npos);
  EXPECT_NE(refusal("  sensor: altimeter\n  threshold: 14 ft\n", "  max_time: 4 s\n  activation_height: 14 ft\n")
                .find("simulation.activation_height"),
            std::string::npos);
  EXPECT_NE(refusal("  sensor: altimeter\n").find("trigger.threshold"), std::string::npos);
  EXPECT_NE(refusal("  sensor: altimeter\n  threshold: 14 ft\n  confirm: 1.5\n").find("trigger.confirm: expected a whole number"),
            std::string::npos);
  EXPECT_NE(refusal("  sensor: altimeter\n  threshold: 14 ft\n  sample_rate: 20 Hz\n  sample_phase: 60 ms\n")
                .find("trigger.sample_phase"),
            std::string::npos);
  EXPECT_NE(refusal("  sensor: radar\n").find("trigger.sensor"), std::string::npos);
}

}  // namespace
}  // namespace prsls
