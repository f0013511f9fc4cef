#include "prsls/results/three_mass_rows.hpp"
#include "prsls/multibody/simbody_engine.hpp"

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "prsls/multibody/assembled_system.hpp"
#include "prsls/multibody/force_registry.hpp"
#include "prsls/multibody/piston_stops.hpp"
#include "prsls/multibody/sampling.hpp"
#include "prsls/numerics/dense_output.hpp"

namespace prsls {

using namespace SimTK;
using multibody::AssembledSystem;
using multibody::Sampler;
using multibody::Snapshot;

namespace {

/// A stall's evidence from the row `at` where it was established: the piston `reached` (m) of
/// the scenario's stroke, the forces there, and how the engine knows.
RunResult::Stall stallAt(const Station& at, double reached, const Scenario& scenario, const char* establishedBy) {
  RunResult::Stall stall;
  stall.time = at.time;
  stall.pistonDisplacement = reached;
  stall.targetDisplacement = scenario.retractor.stroke;
  stall.pistonForce = at.gasForce;
  stall.lineTension = at.lineTension;
  stall.holdingForce = scenario.retractor.mechanicalAdvantage * at.lineTension + scenario.retractor.pistonWeight;
  stall.establishedBy = establishedBy;
  return stall;
}

}  // namespace

struct SimbodyEngine::System {
  System(const Scenario& scenario, const ModelDescription& model, const SimbodySettings& settings)
      : assembled(scenario, model, settings), sampler(assembled) {}
  AssembledSystem assembled;
  Sampler sampler;
};

SimbodyEngine::SimbodyEngine(const Scenario& scenario, const ModelDescription& model, SimbodySettings settings)
    : system_(std::make_unique<System>(scenario, model, settings)) {}

SimbodyEngine::~SimbodyEngine() = default;

RunResult SimbodyEngine::run(const SimbodyForks& forks) const {
  const AssembledSystem& sys = system_->assembled;
  const Sampler& sampler = system_->sampler;
  RunResult run = beginRun(sys.scenario, sys.physics, "simbody", Formulation::Consistent);
  run.terminalVelocity = sys.terminalVelocity;
  run.extensionChannels = sys.extensionChannels;
  for (const multibody::ColumnSource& column : sys.columns) run.declaredColumns.push_back(column.column);

  const double maxTime = sys.scenario.simulation.maxTime;
  if (sys.settings.outputInterval > 0 && maxTime / sys.settings.outputInterval > kMaxHistoryRows)
    throw std::invalid_argument("an output interval of " + std::to_string(sys.settings.outputInterval) +
                                " s over max_time would write more than a million history rows");
  // Runge–Kutta–Fehlberg (order 5) takes the fewest realizations on this smooth problem, and
  // realizations are what a run costs.
  using Choice = SimbodySettings::Integrator;
  const bool implicit = sys.settings.integrator == Choice::CPodesBdf ||
                        (sys.settings.integrator == Choice::Automatic && sys.stiff);
  std::unique_ptr<Integrator> chosen;
  if (implicit)
    chosen = std::make_unique<CPodesIntegrator>(sys.system, CPodes::BDF, CPodes::Newton);
  else
    chosen = std::make_unique<RungeKuttaFeldbergIntegrator>(sys.system);
  Integrator& integrator = *chosen;
  const double accuracy = implicit ? sys.settings.bdfAccuracy : sys.settings.accuracy;
  integrator.setAccuracy(accuracy);
  integrator.setConstraintTolerance(accuracy);
  integrator.setFinalTime(maxTime);
  // Sampled rows are interpolated within steps (numerics/dense_output.hpp); the velocities' quintic
  // error grows as the fifth power of the step, so capping it keeps the rows' energy ledger
  // within 4e-7 of the gas work at Tustin (uncapped: 2e-6). Unsampled runs need no cap.
  if (sys.settings.outputInterval > 0 && sys.settings.maxStepWhenSampling > 0)
    integrator.setMaximumStepSize(sys.settings.maxStepWhenSampling);
  // Control comes back after every internal step; output samples in between come from the
  // dense output (a TimeStepper would cut every step at every sample time, and the
  // integrator's own interpolation copies a whole State per sample).
  integrator.setReturnEveryInternalStep(true);
  State start = sys.initialState();
  sys.system.realize(start, Stage::Acceleration);
  // A gas too weak to lift the piston leaves it on its bottom stop from the start.
  const bool startsOnStop = sys.piston.getOneUDot(start, MobilizerUIndex(0)) < 0;
  if (startsOnStop) {
    sys.piston.lockAt(start, 0.0, Motion::Position);
    sys.system.realize(start, Stage::Velocity);
  }
  integrator.initialize(start);

  const double stroke = sys.scenario.retractor.stroke;
  const std::optional<double>& activationHeight = sys.scenario.simulation.activationHeight;
  double impactWork = 0;
  bool onBottomStop = startsOnStop;
  Snapshot previous = sampler.capture(integrator.getState());
  const double initialKineticEnergy = sampler.kineticEnergy(previous);
  const double interval = sys.settings.outputInterval;
  // The sampled rows up to max_time, bounded (a row is a few hundred bytes), so that the
  // history is not copied as it grows: reallocation was an eighth of a 1 ms-row run.
  if (interval > 0) run.history.reserve(static_cast<std::size_t>(std::min(maxTime / interval, 2.0e4)) + 64);
  run.history.push_back(sampler.toStation(previous, 0, 0.0, initialKineticEnergy));
  // A run being recorded: its rows, their numbering and the next sample time. The run and the
  // runs forked from it (SimbodyForks) each have one.
  struct Recording {
    RunResult* run;
    int step = 0;
    long nextSample = 1;
  };
  Recording recording{&run};
  const auto add = [&](Recording& r, const Snapshot& snap) {
    r.run->history.push_back(sampler.toStation(snap, ++r.step, r.run->history.back().time, initialKineticEnergy));
  };
  Snapshot sample;
  const auto sampleUpTo = [&](Recording& r, const Snapshot& next, double until) {
    if (interval <= 0) return;
    for (double t = static_cast<double>(r.nextSample) * interval; t < until - 1e-12 && t <= maxTime;
         t = static_cast<double>(++r.nextSample) * interval) {
      sampler.interpolateInto(previous, next, t, integrator.getAdvancedState(), sample);
      add(r, sample);
    }
  };

  run.endReason = EndReason::MaxTime;
  // The piston stalls when it stops advancing short of the stroke: the first time its velocity
  // relative to the cylinder turns from retraction back into the cylinder, located on the dense
  // output. The run goes on (the piston falls back); if it never reaches the stroke after that,
  // that is the verdict, with this instant's evidence.
  const std::size_t pistonCoordinate = sys.indexOfBody(sys.piston);
  std::optional<RunResult::Stall> turnedBack;
  const auto noteTurnBack = [&](const Snapshot& from, const Snapshot& to) {
    const numerics::Kinematic& a = from.coordinates[pistonCoordinate];
    const numerics::Kinematic& b = to.coordinates[pistonCoordinate];
    if (turnedBack || from.pistonLocked || to.pistonLocked || !(a.rate > 0 && b.rate <= 0) || b.value >= stroke) return;
    double lo = from.time, hi = to.time;
    for (int i = 0; i < 80 && hi - lo > 1e-15 * (1 + hi); ++i) {
      const double mid = (lo + hi) / 2;
      (numerics::interpolateQuintic(from.time, a, to.time, b, mid).rate > 0 ? lo : hi) = mid;
    }
    const Station at = sampler.toStation(sampler.interpolate(from, to, hi, integrator.getAdvancedState()), 0, 0.0, 0.0);
    turnedBack = stallAt(at, at.motion.pistonDisplacement, sys.scenario,
                         "the piston's velocity relative to the cylinder turned back into the cylinder short of "
                         "the stroke, and the piston did not reach the stroke afterwards");
  };
  // The payload's least speed inside each step, on the dense output.
  const std::size_t payloadCoordinate = sys.indexOfBody(sys.payload);
  const auto noteLeastSpeed = [&](const Snapshot& from, const Snapshot& to) {
    const numerics::Kinematic& a = from.coordinates[payloadCoordinate];
    const numerics::Kinematic& b = to.coordinates[payloadCoordinate];
    const auto at = [&](double t) { return numerics::interpolateQuintic(from.time, a, to.time, b, t); };
    if (const auto least = numerics::timeOfLeastSpeed(from.time, a, to.time, b, at))
      run.noteLeastPayloadSpeed({*least, std::abs(at(*least).rate), -at(*least).value});
  };
  // Short of the stroke at the end: stalled if the piston stopped advancing (it turned back, or
  // never left its bottom stop once the valve was open), else still on its way at max_time.
  const auto conclude = [&](RunResult& r, std::optional<RunResult::Stall> turned, bool bottomStop, long passes) {
    if (r.endReason == EndReason::FullStroke || r.lock) return;
    if (!turned && bottomStop) {
      // The evidence from when the valve was fully open (valve opening, if instantaneous): from
      // then on the piston had the whole gas force and still did not move.
      const double open = sys.scenario.retractor.valveOpeningTime;
      const auto row = std::find_if(r.history.begin(), r.history.end(), [&](const Station& s) { return s.time >= open; });
      turned = stallAt(row == r.history.end() ? r.history.back() : *row, 0, sys.scenario,
                       "the piston stayed on its bottom stop to the end of the run: the gas never outweighed "
                       "the line's pull and its own weight");
    }
    if (turned) {
      turned->iterations = passes;
      r.stall = turned;
      if (r.endReason == EndReason::MaxTime) r.endReason = EndReason::Stalled;
    }
  };
  // The first crossing in the step from `previous` to `advanced`, located on the dense output to
  // double precision in time: the stroke and the bottom stop of a free piston, the ground at
  // payload coordinate *ground if there is one (kind None: a witness changed sign and back).
  struct Crossing {
    enum Kind { None, FullStroke, BottomStop, Ground } kind = None;
    double time = 0;
  };
  const auto firstCrossing = [&](const Snapshot& advanced, const double* ground) {
    struct Candidate {
      Crossing::Kind kind;
      std::size_t coordinate;
      double level, sign;
    };
    std::vector<Candidate> candidates;
    const bool pistonFree = !sys.piston.isLocked(integrator.getAdvancedState());
    const double pistonAtEnd = advanced.coordinates[pistonCoordinate].value;
    if (pistonFree && pistonAtEnd >= stroke) candidates.push_back({Crossing::FullStroke, pistonCoordinate, stroke, 1});
    if (pistonFree && pistonAtEnd < 0) candidates.push_back({Crossing::BottomStop, pistonCoordinate, 0, -1});
    if (ground && advanced.coordinates[payloadCoordinate].value <= *ground)
      candidates.push_back({Crossing::Ground, payloadCoordinate, *ground, -1});
    Crossing first;
    if (candidates.empty()) return first;
    first = {candidates.front().kind, advanced.time};
    for (const Candidate& c : candidates) {
      double lo = previous.time, hi = advanced.time;
      for (int i = 0; i < 80 && hi - lo > 1e-15 * (1 + hi); ++i) {
        const double mid = (lo + hi) / 2;
        const double q = numerics::interpolateQuintic(previous.time, previous.coordinates[c.coordinate], advanced.time,
                                                       advanced.coordinates[c.coordinate], mid)
                             .value;
        (c.sign * (q - c.level) < 0 ? lo : hi) = mid;
      }
      if (hi <= first.time) first = {c.kind, hi};
    }
    return first;
  };
  // The event's state from the dense output, realized: its accelerations and line tension are
  // then the equations' own at that state, not the interpolant's, whose accelerations are the
  // least accurate thing it carries.
  const auto stateAt = [&](const Snapshot& advanced, double time) {
    return sampler.stateFrom(sampler.interpolate(previous, advanced, time, integrator.getAdvancedState()),
                             integrator.getAdvancedState());
  };
  const auto eventAt = [&](const Snapshot& advanced, double time) {
    Snapshot event = sampler.capture(stateAt(advanced, time));
    event.impactWork = impactWork;
    return event;
  };
  const double groundLevel = activationHeight ? -*activationHeight : 0.0;
  const double* ground = activationHeight ? &groundLevel : nullptr;
  if (forks.atGround && forks.groundHeight && !(activationHeight && *activationHeight > *forks.groundHeight))
    throw std::invalid_argument("a run forked at a ground needs an activation height beyond that ground");
  const double forkedGroundLevel = forks.groundHeight ? -*forks.groundHeight : 0.0;
  // CPodes (BDF) finds a witness's root itself and ends the step there, so on it the run with
  // the ground takes a shorter last step than the run past it: no fork to the last bit.
  bool forkPending = forks.atGround && forks.groundHeight && !implicit;
  // Each pass is one internal step; the budget guards against an integrator held to tiny
  // steps (a model too stiff for it), which would otherwise run for hours.
  bool finished = false;
  long pass = 0;
  for (; pass < sys.settings.maxSteps && !finished; ++pass) {
    const Integrator::SuccessfulStepStatus status = integrator.stepTo(maxTime, Infinity);
    if (status == Integrator::StartOfContinuousInterval) continue;
    if (sys.settings.progress) sys.settings.progress(integrator.getTime(), maxTime);
    Snapshot advanced = sampler.capture(integrator.getAdvancedState());
    advanced.impactWork = impactWork;
    noteTurnBack(previous, advanced);
    noteLeastSpeed(previous, advanced);
    // A forked run to the ground ends in this step if the payload reaches it first: as the run
    // with that ground would, whose witness would have stopped the integrator here.
    if (forkPending && previous.coordinates[payloadCoordinate].value > forkedGroundLevel &&
        advanced.coordinates[payloadCoordinate].value <= forkedGroundLevel) {
      const Crossing first = firstCrossing(advanced, &forkedGroundLevel);
      if (first.kind == Crossing::Ground) {
        RunResult own = run;
        Recording forked = recording;
        forked.run = &own;
        const Snapshot event = eventAt(advanced, first.time);
        sampleUpTo(forked, advanced, event.time);
        add(forked, event);
        own.impact = RunResult::Impact{event.time, std::abs(event.coordinates[payloadCoordinate].rate),
                                       own.lock ? ImpactPhase::AfterStroke : ImpactPhase::Retracting};
        own.endReason = EndReason::Touchdown;
        own.integratorSteps = pass;
        conclude(own, turnedBack, onBottomStop, pass);
        *forks.atGround = std::move(own);
        forkPending = false;
      }
    }
    if (status == Integrator::ReachedEventTrigger) {
      // The step from `previous` to `advanced` holds a crossing; find which, and locate it on
      // the dense output to double precision in time.
      const Crossing crossing = firstCrossing(advanced, ground);
      if (crossing.kind == Crossing::None) {  // a witness changed sign and back within the step: nothing to do
        sampleUpTo(recording, advanced, advanced.time);
        previous = advanced;
        continue;
      }
      const Crossing::Kind first = crossing.kind;
      const State atEvent = stateAt(advanced, crossing.time);
      Snapshot event = sampler.capture(atEvent);
      event.impactWork = impactWork;
      sampleUpTo(recording, advanced, event.time);
      add(recording, event);
      const bool lockAtStroke = first == Crossing::FullStroke && activationHeight;
      if (lockAtStroke && forks.atFullStroke) {  // where the run without a ground ends
        *forks.atFullStroke = run;
        forks.atFullStroke->endReason = EndReason::FullStroke;
        forks.atFullStroke->integratorSteps = pass;
      }
      if (lockAtStroke || first == Crossing::BottomStop) {
        const double speedBefore = -sys.payload.getOneU(atEvent, MobilizerUIndex(0));
        const double energyBefore = sys.system.calcKineticEnergy(atEvent);
        const State locked = lockPiston(sys, atEvent, lockAtStroke ? stroke : 0.0);
        const double energyLoss = energyBefore - sys.system.calcKineticEnergy(locked);
        impactWork -= energyLoss;
        if (lockAtStroke)
          run.lock = RunResult::Lock{event.time, speedBefore, -sys.payload.getOneU(locked, MobilizerUIndex(0)), energyLoss};
        else
          onBottomStop = true;
        integrator.initialize(locked);
        previous = sampler.capture(locked);
        previous.impactWork = impactWork;
        add(recording, previous);
        continue;
      }
      if (first == Crossing::FullStroke) {
        run.endReason = EndReason::FullStroke;
      } else {
        run.impact = RunResult::Impact{event.time, std::abs(event.coordinates[payloadCoordinate].rate),
                                       run.lock ? ImpactPhase::AfterStroke : ImpactPhase::Retracting};
        run.endReason = EndReason::Touchdown;
      }
      finished = true;
      break;
    }
    if (onBottomStop) {
      // On its bottom stop the piston stays while the stop pushes; once the gas would lift it
      // (the stop would have to pull), it is released, at the reaction's zero between steps,
      // found by bisection on states from the dense output (the reaction is not linear in
      // time: a valve still opening makes it fall as a cubic).
      const double reaction = stopReaction(sys, integrator.getAdvancedState());
      if (reaction < 0) {
        double lo = previous.time, hi = advanced.time;
        for (int i = 0; i < 60 && hi - lo > 1e-14 * (1 + hi); ++i) {
          const double mid = (lo + hi) / 2;
          const State at = sampler.stateFrom(sampler.interpolate(previous, advanced, mid, integrator.getAdvancedState()),
                                         integrator.getAdvancedState());
          (stopReaction(sys, at) > 0 ? lo : hi) = mid;
        }
        const double release = hi;
        const Snapshot atRelease = sampler.interpolate(previous, advanced, release, integrator.getAdvancedState());
        sampleUpTo(recording, advanced, release);
        State freed = sampler.stateFrom(atRelease, integrator.getAdvancedState());
        sys.piston.unlock(freed);
        sys.system.realize(freed, Stage::Velocity);
        integrator.initialize(freed);
        onBottomStop = false;
        previous = sampler.capture(freed);
        previous.impactWork = impactWork;
        continue;
      }
    }
    sampleUpTo(recording, advanced, advanced.time);
    const bool last = status == Integrator::EndOfSimulation || advanced.time >= maxTime;
    if ((interval <= 0 || last) && advanced.time > run.history.back().time) add(recording, advanced);
    if (last) finished = true;
    previous = advanced;
  }
  run.integratorSteps = pass;
  if (!finished) {
    const Station& last = run.history.back();
    std::ostringstream why;
    why << "the " << (implicit ? "BDF" : "Runge-Kutta-Fehlberg") << " integrator reached only t = " << last.time
        << " s of max_time " << maxTime << " s: the model is too stiff or too fast for it"
        << (implicit ? "" : " (try --integrator bdf)");
    run.endReason = EndReason::IterationLimit;
    run.iterationLimit = RunResult::IterationLimit{"the Simbody engine's integrator steps", sys.settings.maxSteps,
                                                   last.time, last.motion.pistonDisplacement, why.str()};
    return run;
  }
  conclude(run, turnedBack, onBottomStop, pass);
  return run;
}

std::vector<std::string> modelExtensions(const Scenario& scenario, const ModelDescription& model) {
  std::vector<std::string> extensions;
  if (model.links.size() > 3) {
    std::string names;
    for (const auto& link : model.links)
      if (link.name != "payload" && link.name != "piston") names += (names.empty() ? "" : ", ") + link.name;
    extensions.push_back(std::to_string(model.links.size()) + " bodies instead of three (" + names + ")");
  }
  // Each type says whether it belongs to the three-mass model (the analytic engines have those
  // too) and, if not, what it adds.
  for (const auto& force : model.forces) {
    const multibody::ForceType* type = multibody::findForceType(force.type);
    if (!type || type->threeMassModel) continue;
    extensions.push_back(type->describe ? type->describe(scenario, model, force) : "a " + force.type + " force element");
  }
  for (const ScenarioExtension& extension : beyondThreeMassModel(scenario)) extensions.push_back(extension.description);
  return extensions;
}

RunResult runSimbody(const Scenario& scenario, const SimbodySettings& settings, const SimbodyForks& forks) {
  return SimbodyEngine(scenario, loadModelDescription(scenario.modelFile), settings).run(forks);
}

}  // namespace prsls
