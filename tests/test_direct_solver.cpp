// The multibody engine's direct solver: a slider model's equations assembled once and solved
// without Simbody's realizations (multibody/detail/slider_equations.hpp), held to Simbody's own
// realization of the same system, and its runs to Simbody's runs and the analytic engine's.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/multibody/detail/assembled_system.hpp"
#include "prsls/multibody/detail/piston_stops.hpp"
#include "prsls/multibody/detail/sampling.hpp"
#include "prsls/multibody/detail/slider_equations.hpp"
#include "prsls/multibody/model_description.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "design_space.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

using multibody::AssembledSystem;
using multibody::SliderEquations;

Scenario shipped(const std::string& name) { return loadScenarioFile(test::sourcePath("assets/scenarios/" + name)); }

/// |a − b| within `relative` of the larger magnitude (or of `floor`).
::testing::AssertionResult near(double a, double b, double relative, double floor) {
  const double scale = std::max({std::abs(a), std::abs(b), floor});
  if (std::abs(a - b) <= relative * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " vs " << b << " (difference " << a - b << ", scale " << scale << ")";
}

TEST(DirectSolver, SaysWhyAModelNeedsSimbody) {
  const auto why = [](const std::string& name) {
    const Scenario scenario = shipped(name);
    const AssembledSystem system(scenario, loadModelDescription(scenario.modelFile), SimbodySettings{});
    return SliderEquations::whyNotDirect(system);
  };
  EXPECT_EQ(why("tustin-1994-04-20.yaml"), "");
  EXPECT_EQ(why("tustin-1994-04-20-friction.yaml"), "");
  EXPECT_EQ(why("heavy-pallet-2000lbf.yaml"), "");
  EXPECT_EQ(why("tustin-1994-04-20-elastic.yaml"), "");  // on BDF
  EXPECT_EQ(why("tustin-1994-04-20-pod.yaml"), "");  // its spring-damper mount too
  EXPECT_EQ(why("tustin-1994-04-20-wind.yaml"), "");  // the planar model: its line and columns too
  EXPECT_NE(why("heavy-pallet-2000lbf-5000ft-altitude.yaml").find("phantom"), std::string::npos);
  EXPECT_NE(why("heavy-pallet-2000lbf-honeycomb.yaml"), "");
}

/// At seeded states (coordinates, rates on the couplings, the piston free or locked, times
/// through the valve's opening), the direct equations' accelerations, line tension, every
/// ledger channel's power and power rate and the declared columns are Simbody's realization's,
/// to rounding; on the planar model too (the line's row and bias at each state, the turbulent
/// wind, the swing's columns).
TEST(DirectSolver, TheDirectEquationsAreSimbodysAtSeededStates) {
  for (const std::string name : {"tustin-1994-04-20.yaml", "tustin-1994-04-20-friction.yaml", "heavy-pallet-2000lbf.yaml",
                                 "tustin-1994-04-20-isothermal.yaml", "cargo-1500lbf.yaml", "tustin-1994-04-20-wind.yaml",
                                 "tustin-1994-04-20-elastic.yaml"}) {
    SCOPED_TRACE(name);
    Scenario scenario = shipped(name);
    if (name == "tustin-1994-04-20.yaml") scenario.retractor.valveOpeningTime = 0.05;  // the opening's rate terms too
    const AssembledSystem system(scenario, loadModelDescription(scenario.modelFile), SimbodySettings{});
    ASSERT_EQ(SliderEquations::whyNotDirect(system), "");
    const SliderEquations equations(system);
    SliderEquations::Workspace workspace(equations);
    const multibody::Sampler sampler(system);
    std::mt19937_64 draw(29);
    std::uniform_real_distribution<double> unit(-1, 1);
    for (int k = 0; k < 40; ++k) {
      SCOPED_TRACE(k);
      const bool locked = k % 3 == 2;
      SimTK::State state = system.initialState();
      state.setTime(0.1 * (1 + unit(draw)));
      for (const multibody::BodyRecord& body : system.bodies()) {
        body.mobilizedBody.setOneQ(state, SimTK::MobilizerQIndex(0), 0.3 * unit(draw));
        body.mobilizedBody.setOneU(state, SimTK::MobilizerUIndex(0), 20 * unit(draw));
      }
      if (locked) {
        const double at = system.piston().getOneQ(state, SimTK::MobilizerQIndex(0));
        state = multibody::lockPiston(system, state, at);
      } else {
        state = multibody::projectOntoConstraints(system, state);
      }
      const multibody::Snapshot simbody = sampler.capture(state);
      std::vector<double> q, u, works(system.workChannels(), 0.0);
      for (const auto& c : simbody.coordinates) q.push_back(c.value), u.push_back(c.rate);
      equations.accelerations(state.getTime(), q.data(), u.data(), locked, workspace);
      multibody::Snapshot direct;
      equations.snapshot(workspace, works.data(), locked, direct);
      for (std::size_t i = 0; i < q.size(); ++i)
        EXPECT_TRUE(near(direct.coordinates[i].secondRate, simbody.coordinates[i].secondRate, 1e-11, 1.0)) << "body " << i;
      EXPECT_TRUE(near(direct.lineTension, simbody.lineTension, 1e-11, 1.0));
      for (std::size_t c = 0; c < works.size(); ++c) {
        EXPECT_TRUE(near(direct.work[c].rate, simbody.work[c].rate, 1e-11, 1.0)) << "channel " << c;
        EXPECT_TRUE(near(direct.work[c].secondRate, simbody.work[c].secondRate, 1e-9, 1.0)) << "channel " << c;
      }
      ASSERT_EQ(direct.columns.size(), simbody.columns.size());
      for (std::size_t c = 0; c < direct.columns.size(); ++c) {
        EXPECT_TRUE(near(direct.columns[c].value, simbody.columns[c].value, 1e-11, 1.0)) << "column " << c;
        if (!std::isnan(simbody.columns[c].rate)) {
          EXPECT_TRUE(near(direct.columns[c].rate, simbody.columns[c].rate, 1e-10, 1.0)) << "column " << c;
        }
      }
      EXPECT_EQ(direct.pistonLocked, simbody.pistonLocked);
      if (locked) {
        EXPECT_TRUE(near(equations.stopReaction(workspace), multibody::stopReaction(system, state), 1e-11, 1.0));
      }
      EXPECT_EQ(direct.onTopStop, simbody.onTopStop);
    }
  }
}


/// The records of a model's bodies by their handles' implementations: each found, at any of a
/// few hundred seeded layouts of the objects in memory, and an object not among them not found.
TEST(DirectSolver, TheBodyLookupFindsEveryRecordAndNothingElse) {
  std::mt19937_64 draw(31);
  std::vector<double> arena(4096);
  for (int layout = 0; layout < 300; ++layout) {
    SCOPED_TRACE(layout);
    const std::size_t count = 1 + draw() % 40, stride = 1 + draw() % 8;
    std::vector<const void*> implementations;
    for (std::size_t r = 0; r < count; ++r) implementations.push_back(&arena[(r * stride) % arena.size()]);
    const multibody::SliderBodyLookup lookup(implementations);
    for (std::size_t r = 0; r < count; ++r) {
      std::size_t found = count;
      ASSERT_TRUE(lookup.find(implementations[r], found));
      EXPECT_EQ(found, r);
    }
    std::size_t found = 0;
    EXPECT_FALSE(lookup.find(&arena[arena.size() - 1], found));
  }
}

/// Which columns each of the elastic lines' switches reads, as the stiff integrator is told
/// (so that a turn re-evaluates those columns of its Jacobian only): at seeded states, moving a
/// coordinate or a rate outside a switch's list leaves its switching function as it was, and
/// each list holds a column that moves it.
TEST(DirectSolver, EachLineSwitchReadsTheColumnsItsIntegratorIsTold) {
  const Scenario scenario = shipped("tustin-1994-04-20-elastic.yaml");
  const AssembledSystem system(scenario, loadModelDescription(scenario.modelFile), SimbodySettings{});
  const SliderEquations equations(system);
  SliderEquations::Workspace workspace(equations);
  const std::vector<std::vector<std::size_t>> columns = equations.switchColumns();
  const std::size_t bodies = system.bodies().size(), switches = equations.switches();
  ASSERT_EQ(switches, 2u * 6u);  // two a segment: four of the lines, two of the riser
  ASSERT_EQ(columns.size(), switches);
  std::mt19937_64 draw(37);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<double> y(2 * bodies), before(switches), after(switches);
  for (int k = 0; k < 20; ++k) {
    for (double& value : y) value = 0.3 * unit(draw);
    equations.switchesAt(0.2, y.data(), y.data() + bodies, workspace, before.data());
    for (std::size_t j = 0; j < y.size(); ++j) {
      const double saved = y[j];
      y[j] += 0.01;
      equations.switchesAt(0.2, y.data(), y.data() + bodies, workspace, after.data());
      y[j] = saved;
      for (std::size_t s = 0; s < switches; ++s) {
        const bool listed = std::find(columns[s].begin(), columns[s].end(), j) != columns[s].end();
        if (!listed) {
          EXPECT_EQ(after[s], before[s]) << "switch " << s << ", column " << j;
        }
      }
    }
  }
  for (std::size_t s = 0; s < switches; ++s) {
    ASSERT_FALSE(columns[s].empty());
    bool moves = false;
    for (std::size_t j : columns[s]) {
      y[j] += 0.01;
      equations.switchesAt(0.2, y.data(), y.data() + bodies, workspace, after.data());
      y[j] -= 0.01;
      equations.switchesAt(0.2, y.data(), y.data() + bodies, workspace, before.data());
      moves = moves || after[s] != before[s];
    }
    EXPECT_TRUE(moves) << "switch " << s;
  }
}

/// The gas law's force is kept for the displacement last asked (an evaluation's force and power
/// share it): two retractors of different pressures evaluated in turn at the same state each
/// get their own, the forces of each evaluated alone.
TEST(DirectSolver, TwoRetractorsEvaluatedInTurnKeepEachItsOwnGasForce) {
  Scenario low = shipped("tustin-1994-04-20.yaml"), high = low;
  high.retractor.initialGaugePressure *= 1.5;
  const ModelDescription model = loadModelDescription(low.modelFile);
  const AssembledSystem lowSystem(low, model, SimbodySettings{}), highSystem(high, model, SimbodySettings{});
  const SliderEquations lowEquations(lowSystem), highEquations(highSystem);
  SliderEquations::Workspace lowWork(lowEquations), highWork(highEquations);
  const std::size_t bodies = lowSystem.bodies().size(), piston = lowSystem.pistonIndex();
  std::vector<double> q(bodies, 0.0), u(bodies, 1.0);
  q[piston] = 0.2;
  lowEquations.accelerations(0.3, q.data(), u.data(), false, lowWork);
  const double lowAlone = lowWork.forces[piston];
  highEquations.accelerations(0.3, q.data(), u.data(), false, highWork);
  const double highAlone = highWork.forces[piston];
  ASSERT_GT(highAlone, lowAlone);
  for (int k = 0; k < 3; ++k) {
    lowEquations.accelerations(0.3, q.data(), u.data(), false, lowWork);
    highEquations.accelerations(0.3, q.data(), u.data(), false, highWork);
    EXPECT_EQ(lowWork.forces[piston], lowAlone);
    EXPECT_EQ(highWork.forces[piston], highAlone);
  }
}

SimbodySettings onSimbody() {
  SimbodySettings settings;
  settings.solver = SimbodySettings::Solver::Simbody;
  return settings;
}

Summary onAnalytic(Scenario s) {
  s.simulation.formulation = Formulation::Consistent;
  s.simulation.scheme = Scheme::Adaptive;
  return summarize(runAnalytic(s));
}

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

/// On the shipped rigid scenarios, to full stroke and to the ground (14 ft), the direct run's
/// stroke time, end speed, gas work and impact speed are the analytic engine's tight solution to
/// 1e-9, and nearer it than Simbody's default run (Runge–Kutta–Fehlberg at 1e-6), which is
/// within 1e-6 of both: the new answer is the better one.
TEST(DirectSolver, ARunIsTheAnalyticTightSolutionAndNearerItThanSimbodysDefault) {
  for (const std::string name : {"tustin-1994-04-20.yaml", "tustin-1994-04-20-friction.yaml", "heavy-pallet-2000lbf.yaml"}) {
    for (const bool toGround : {false, true}) {
      SCOPED_TRACE(name + (toGround ? " to the ground" : ""));
      Scenario scenario = shipped(name);
      scenario.simulation.activationHeight = toGround ? std::optional<double>(14 * 0.3048) : std::nullopt;
      const Summary direct = summarize(runSimbody(scenario)), simbody = summarize(runSimbody(scenario, onSimbody()));
      const Summary analytic = onAnalytic(scenario);
      ASSERT_EQ(direct.endReason, analytic.endReason);
      ASSERT_EQ(simbody.endReason, analytic.endReason);
      std::vector<std::pair<double, std::pair<double, double>>> figures = {
          {analytic.endTime, {direct.endTime, simbody.endTime}},
          {analytic.finalGasWork, {direct.finalGasWork, simbody.finalGasWork}},
          {analytic.payloadSpeedAtEnd, {direct.payloadSpeedAtEnd, simbody.payloadSpeedAtEnd}}};
      if (toGround) figures.push_back({analytic.impact->speed, {direct.impact->speed, simbody.impact->speed}});
      double directWorst = 0, simbodyWorst = 0;
      for (const auto& [reference, answers] : figures) {
        directWorst = std::max(directWorst, relative(answers.first, reference));
        simbodyWorst = std::max(simbodyWorst, relative(answers.second, reference));
      }
      EXPECT_LT(directWorst, 1e-9);
      EXPECT_LT(simbodyWorst, 1e-6);
      EXPECT_LT(directWorst, simbodyWorst);
      EXPECT_LT(direct.maxEnergyResidual, 1e-9 * std::abs(direct.finalGasWork));
    }
  }
}

/// Over seeded retractors from 20 to 5000 lbf dropped from 14 ft (design_space.hpp), the direct
/// solver reaches Simbody's verdict and impact, and the analytic engine's to 1e-7; its ledger
/// closes to 1e-8 of the gas's work.
TEST(DirectSolver, SeededRetractorsLandAsOnSimbodyAndTheAnalyticEngine) {
  for (long i = 0; i < 60; ++i) {
    test::RetractorDraw draw = test::plausibleRetractor(20261218, i);
    Scenario& s = draw.scenario;
    s.simulation.activationHeight = 14 * 0.3048;
    SCOPED_TRACE(s.name);
    const Summary direct = summarize(runSimbody(s)), simbody = summarize(runSimbody(s, onSimbody()));
    const Summary analytic = onAnalytic(s);
    ASSERT_EQ(direct.endReason, simbody.endReason);
    ASSERT_EQ(direct.impact.has_value(), simbody.impact.has_value());
    if (direct.impact) {
      EXPECT_EQ(direct.impact->body, simbody.impact->body);
      EXPECT_EQ(direct.impact->phase, simbody.impact->phase);
      EXPECT_LT(relative(direct.impact->speed, simbody.impact->speed), 1e-5);
    }
    EXPECT_LT(relative(direct.endTime, simbody.endTime), 1e-5);
    // The analytic engine has no canopy's height: where a long retraction pulls the canopy to
    // the ground before the payload lands (a model of the draw's, not of a real drop), only the
    // multibody engines see it.
    if (!direct.impact || direct.impact->body == direct.impact->reference) {
      ASSERT_EQ(direct.endReason, analytic.endReason);
      if (direct.impact) {
        EXPECT_EQ(direct.impact->phase, analytic.impact->phase);
        EXPECT_LT(relative(direct.impact->speed, analytic.impact->speed), 1e-7);
      }
      EXPECT_LT(relative(direct.endTime, analytic.endTime), 1e-7);
    }
    const double scale = std::max(std::abs(direct.finalGasWork), s.payload.suspendedWeight * s.retractor.stroke);
    EXPECT_LT(direct.maxEnergyResidual, 1e-8 * scale);
  }
}

TEST(DirectSolver, AskedForOnAModelItCannotRunItRefusesNamingWhy) {
  Scenario orifice = shipped("tustin-1994-04-20.yaml");
  orifice.retractor.valveModel = ValveModel::Orifice;
  orifice.retractor.valveFlowDiameter = 0.25 * 0.0254;
  orifice.retractor.valveDischargeCoefficient = 0.6;
  orifice.retractor.cylinderDeadVolume = 2 * 0.0254 * 0.0254 * 0.0254;
  SimbodySettings direct;
  direct.solver = SimbodySettings::Solver::Direct;
  try {
    runSimbody(orifice, direct);
    FAIL() << "ran";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("states of its own"), std::string::npos) << e.what();
  }
  // Automatic runs it on Simbody's integrators, as before.
  EXPECT_EQ(runSimbody(orifice, SimbodySettings{}).endReason, runSimbody(orifice, onSimbody()).endReason);
}

/// The elastic Tustin (4-segment lines, an elastic riser, 0.1 s opening: stiff) on the direct
/// solver's Radau IIA: the instants and speeds the run's steps carry (full stroke, the speed
/// there, the least speed, the gas's work) are Simbody's BDF run at accuracy 1e-11 to 5e-10, and
/// nearer it than Simbody's BDF at its default; the ledger closes to 1e-9 of the gas's work.
/// (Rows' peaks are another matter: the lines' tension jumps as a segment snaps taut, so a peak
/// read off 1 ms rows moves with where the steps fall, some 3e-7 among all integrators.)
TEST(DirectSolver, TheElasticLinesOnRadauAreNearerTheConvergedAnswerThanSimbodysBdf) {
  const Scenario elastic = shipped("tustin-1994-04-20-elastic.yaml");
  SimbodySettings tight = onSimbody();
  tight.bdfAccuracy = 1e-11;
  const Summary direct = summarize(runSimbody(elastic)), reference = summarize(runSimbody(elastic, tight)),
                simbody = summarize(runSimbody(elastic, onSimbody()));
  ASSERT_EQ(direct.endReason, reference.endReason);
  ASSERT_EQ(simbody.endReason, reference.endReason);
  const auto worst = [&](const Summary& run) {
    return std::max({relative(*run.strokeTime, *reference.strokeTime),
                     relative(run.payloadSpeedAtEnd, reference.payloadSpeedAtEnd),
                     relative(run.minPayloadSpeed, reference.minPayloadSpeed),
                     relative(run.finalGasWork, reference.finalGasWork)});
  };
  EXPECT_LT(worst(direct), 5e-10);
  EXPECT_LT(worst(direct), worst(simbody));
  EXPECT_LT(direct.maxEnergyResidual, 1e-9 * direct.finalGasWork);
}


/// After full stroke the elastic lines go slack and snap taut again, time after time (the
/// tension jumps by c·ṡ as a segment snaps taut): the run past the stroke, which the activation
/// study reads, turns each line's branch where its switch changes sign. Over a second of it, its
/// payload speed on every 1 ms row is Simbody's BDF run at accuracy 1e-10 to 2e-8 of the
/// largest speed, a hundred times nearer it than Simbody's BDF at its default; its ledger closes
/// to 1e-8 of the gas's work, closer than the reference's.
TEST(DirectSolver, TheElasticLinesSnappingTautAfterTheStrokeAreTurnedAtEachSwitch) {
  Scenario elastic = shipped("tustin-1994-04-20-elastic.yaml");
  elastic.simulation.activationHeight = 1e4;  // on past the stroke, as the study's run
  elastic.simulation.maxTime = 2.6;            // s: a second of the lines' snapping
  SimbodySettings tight = onSimbody();
  tight.bdfAccuracy = 1e-10;
  const RunResult direct = runSimbody(elastic), reference = runSimbody(elastic, tight), simbody = runSimbody(elastic, onSimbody());
  ASSERT_EQ(direct.history.size(), reference.history.size());
  ASSERT_EQ(simbody.history.size(), reference.history.size());
  ASSERT_GT(direct.history.back().time, 2.59);
  double largest = 0;
  for (const Station& row : reference.history) largest = std::max(largest, std::abs(row.motion.payloadVelocity));
  const auto worst = [&](const RunResult& run) {
    double difference = 0;
    for (std::size_t i = 0; i < run.history.size(); ++i)
      difference = std::max(difference, std::abs(run.history[i].motion.payloadVelocity - reference.history[i].motion.payloadVelocity));
    return difference / largest;
  };
  EXPECT_LT(worst(direct), 2e-8);
  EXPECT_LT(100 * worst(direct), worst(simbody));  // 9e-9 against 3e-6
  const auto residual = [](const RunResult& run) {
    double most = 0;
    for (const Station& row : run.history) most = std::max(most, std::abs(row.energyResidual));
    return most / std::abs(run.history.back().gasWork);
  };
  EXPECT_LT(residual(direct), 1e-8);
  EXPECT_LT(residual(direct), residual(reference));
}

/// The planar model in the shipped 15 kn wind (Dryden turbulence, a gust): the direct run's
/// impact, drift and swing are Simbody's tight run's (accuracy 1e-12, projected onto the line at
/// every step) to 1e-7 and nearer it than Simbody's default run; its ledger closes to 1e-8 of the
/// gas's work.
TEST(DirectSolver, ThePlanarDriftAndSwingAreSimbodysTightRuns) {
  const Scenario wind = shipped("tustin-1994-04-20-wind.yaml");
  SimbodySettings tight = onSimbody();
  tight.accuracy = 1e-12;  // at 1e-10 it is itself 1.3e-7 from its converged answer
  const RunResult direct = runSimbody(wind), reference = runSimbody(wind, tight), simbody = runSimbody(wind, onSimbody());
  ASSERT_TRUE(direct.impact && reference.impact && simbody.impact && direct.drift && reference.drift && simbody.drift);
  const auto worst = [&](const RunResult& run) {
    return std::max({relative(run.impact->speed, reference.impact->speed), relative(run.impact->time, reference.impact->time),
                     relative(run.drift->horizontalSpeed, reference.drift->horizontalSpeed),
                     relative(run.drift->distance, reference.drift->distance),
                     relative(run.drift->swingAngle, reference.drift->swingAngle)});
  };
  EXPECT_LT(worst(direct), 1e-7);
  EXPECT_LT(worst(direct), worst(simbody));
  // The line integrated without projection keeps its length: were it to stretch or sag, the
  // swing and the drift would part from the projected run's above; and the ledger closes.
  double largest = 0;
  for (const Station& row : direct.history) largest = std::max(largest, std::abs(row.energyResidual));
  EXPECT_LT(largest, 1e-8 * std::abs(direct.history.back().gasWork));
}

}  // namespace
}  // namespace prsls
