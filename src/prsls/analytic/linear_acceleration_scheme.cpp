#include "prsls/analytic/linear_acceleration_scheme.hpp"

#include "prsls/analytic/detail/landing.hpp"

#include "prsls/results/detail/three_mass_rows.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/output_units.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <limits>
#include <sstream>

#include "prsls/analytic/adaptive_scheme.hpp"
#include "prsls/analytic/detail/descent.hpp"

namespace prsls {
namespace {
/// s; rows of the locked descent, which has no stations (the piston no longer moves).
constexpr double kLockedOutputInterval = 1e-3;
}  // namespace

/// One trial time step's solution for the canopy and the piston it implies.
struct LinearAccelerationScheme::Trial {
  double confluenceVelocity, confluenceDisplacement, confluenceAcceleration;
  double pistonAcceleration, pistonDisplacement;
  double pistonVelocity;  ///< at the step's end (the scheme's trapezoid)
};

namespace {

/// Brent's cycle detection for a deterministic iteration: true once a value repeats exactly,
/// which proves the iteration would go round for ever. Costs one comparison per iterate.
class RepeatDetector {
public:
  bool repeats(double value) {
    if (seen_ && value == anchor_) return true;
    if (!seen_ || ++sinceAnchor_ == span_) {
      anchor_ = value;
      seen_ = true;
      sinceAnchor_ = 0;
      span_ *= 2;
    }
    return false;
  }

private:
  double anchor_ = 0;
  bool seen_ = false;
  long span_ = 1, sinceAnchor_ = 0;
};

std::string inches(double meters) {
  std::ostringstream text;
  text.precision(6);
  text << report_units::inches(meters) << " in";
  return text.str();
}

}  // namespace

LinearAccelerationScheme::LinearAccelerationScheme(const ThreeMassSystem& system, Formulation formulation,
                                                   SchemeSettings settings)
    : system_(system), dynamics_(system, formulation), settings_(settings), initialKineticEnergy_(0) {
  initialKineticEnergy_ = initialStation().kineticEnergy;
}

Station LinearAccelerationScheme::initialStation() const {
  ThreeMassMotion motion;
  motion.confluenceVelocity = system_.steadyDescentSpeed();
  motion.payloadVelocity = -system_.steadyDescentSpeed();
  Trial trial{};
  trial.confluenceVelocity = motion.confluenceVelocity;
  trial.confluenceAcceleration = dynamics_.confluenceAcceleration(system_.gas().force(0), motion.confluenceVelocity);
  trial.pistonAcceleration = dynamics_.pistonAcceleration(system_.gas().force(0), motion.confluenceVelocity,
                                                          trial.confluenceAcceleration);
  // A zero-length step from a state with no history: velocities and displacements stay put.
  Station rest;
  rest.motion = motion;
  rest.motion.pistonAcceleration = trial.pistonAcceleration;
  rest.motion.confluenceAcceleration = trial.confluenceAcceleration;
  rest.motion.payloadAcceleration =
      dynamics_.payloadAcceleration(system_.gas().force(0), motion.confluenceVelocity, trial.confluenceAcceleration);
  Station station = completeStation(rest, 0.0, system_.gas().force(0), 0.0, trial);
  station.kineticEnergy = system_.kineticEnergy(station.motion);
  station.energyResidual = 0;
  return station;
}

std::optional<LinearAccelerationScheme::Trial> LinearAccelerationScheme::listingTrial(const Station& previous,
                                                                                     double gasForce, double dt,
                                                                                     std::string* why) const {
  const ThreeMassMotion& m = previous.motion;
  // Linear acceleration over the step: v = A + a·Δt/2, x = B + v·Δt/3 with a the end value.
  const double a = m.confluenceVelocity + m.confluenceAcceleration * dt / 2.0;
  const double b = m.confluenceDisplacement + 2.0 * m.confluenceVelocity * dt / 3.0 +
                   m.confluenceAcceleration * dt * dt / 6.0;
  Trial trial{};
  // Predictor: constant acceleration over the step.
  trial.confluenceVelocity = m.confluenceVelocity + m.confluenceAcceleration * dt;
  trial.confluenceDisplacement = b + trial.confluenceVelocity * dt / 3.0;
  trial.confluenceAcceleration = dynamics_.confluenceAcceleration(gasForce, trial.confluenceVelocity);
  double previousDisplacement = trial.confluenceDisplacement;
  RepeatDetector cycle;
  for (long iteration = 0;; ++iteration) {
    if (iteration >= settings_.maxFixedPointIterations) {
      *why = "the canopy's fixed point had not converged after " + std::to_string(iteration) + " iterations";
      return std::nullopt;
    }
    // Each iterate follows from the acceleration alone: a repeat is a cycle the listing never leaves.
    if (cycle.repeats(trial.confluenceAcceleration)) {
      *why = "the canopy's fixed point repeats without converging";
      return std::nullopt;
    }
    trial.confluenceVelocity = a + trial.confluenceAcceleration * dt / 2.0;
    trial.confluenceDisplacement = b + trial.confluenceVelocity * dt / 3.0;
    trial.confluenceAcceleration = dynamics_.confluenceAcceleration(gasForce, trial.confluenceVelocity);
    // A non-finite iterate never passes the listing's test again: it would loop for ever.
    if (!std::isfinite(trial.confluenceDisplacement) || !std::isfinite(trial.confluenceAcceleration)) {
      *why = "the canopy's fixed point diverges at this time step";
      return std::nullopt;
    }
    if (std::abs(trial.confluenceDisplacement - previousDisplacement) < settings_.displacementTolerance) break;
    previousDisplacement = trial.confluenceDisplacement;
  }
  trial.pistonAcceleration =
      dynamics_.pistonAcceleration(gasForce, trial.confluenceVelocity, trial.confluenceAcceleration);
  trial.pistonDisplacement = m.pistonDisplacement + m.pistonVelocity * dt +
                             (2.0 * m.pistonAcceleration + trial.pistonAcceleration) * dt * dt / 6.0;
  trial.pistonVelocity = m.pistonVelocity + dt * (m.pistonAcceleration + trial.pistonAcceleration) / 2.0;
  if (!std::isfinite(trial.pistonDisplacement)) {
    *why = "the piston's displacement is not finite at this time step";
    return std::nullopt;
  }
  return trial;
}

LinearAccelerationScheme::Trial LinearAccelerationScheme::exactTrial(const Station& previous, double gasForce,
                                                                     double dt) const {
  const ThreeMassMotion& m = previous.motion;
  // The canopy's end airspeed u = v + w solves u = A + w + (Δt/2)·(K − c·u|u|), the right side
  // falling in u: one root, u = 2S/(1 + √(1 + 2c·Δt·|S|)) with S = A + w + K·Δt/2 (the
  // quadratic's stable form); the velocity over the ground is u − w.
  const double forcing = dynamics_.confluenceForcing(gasForce), c = dynamics_.confluenceDragRate();
  const double a = m.confluenceVelocity + m.confluenceAcceleration * dt / 2.0;
  const double b = m.confluenceDisplacement + 2.0 * m.confluenceVelocity * dt / 3.0 +
                   m.confluenceAcceleration * dt * dt / 6.0;
  const double wind = system_.verticalWind();
  const double sum = system_.canopyAirspeed(a) + forcing * dt / 2.0;
  Trial trial{};
  const double airspeed = 2.0 * sum / (1.0 + std::sqrt(1.0 + 2.0 * c * dt * std::abs(sum)));
  trial.confluenceVelocity = airspeed - wind;
  trial.confluenceDisplacement = b + trial.confluenceVelocity * dt / 3.0;
  trial.confluenceAcceleration = dynamics_.confluenceAcceleration(gasForce, trial.confluenceVelocity);
  trial.pistonAcceleration =
      dynamics_.pistonAcceleration(gasForce, trial.confluenceVelocity, trial.confluenceAcceleration);
  trial.pistonDisplacement = m.pistonDisplacement + m.pistonVelocity * dt +
                             (2.0 * m.pistonAcceleration + trial.pistonAcceleration) * dt * dt / 6.0;
  trial.pistonVelocity = m.pistonVelocity + dt * (m.pistonAcceleration + trial.pistonAcceleration) / 2.0;
  return trial;
}

SchemeSettings SchemeSettings::forScenario(const Scenario& scenario, const ThreeMassSystem& system) {
  SchemeSettings settings;
  if (scenario.simulation.scheme == Scheme::Listing) return settings;
  const double stroke = scenario.retractor.stroke;
  settings.displacementTolerance = 1e-10 * stroke;
  settings.refined = true;
  // Nominal time per station: the stroke's duration under the opening acceleration over the
  // number of stations. Starting from rest, the first stations would otherwise take time steps
  // that scale with the square root of the piston step, and cost the scheme its second order.
  const ThreeMassDynamics dynamics(system, scenario.simulation.formulation);
  const double force = system.gas().force(0);
  const double opening =
      dynamics.pistonAcceleration(force, system.steadyDescentSpeed(),
                                  dynamics.confluenceAcceleration(force, system.steadyDescentSpeed()));
  const double duration = opening > 0 ? std::sqrt(2 * stroke / opening) : scenario.simulation.maxTime;
  settings.maxTimeStep = 2 * duration * scenario.simulation.pistonStep / stroke;
  return settings;
}

LinearAccelerationScheme::Advance LinearAccelerationScheme::advance(const Station& previous, double target,
                                                                    double increment, double horizon,
                                                                    long* trials) const {
  Advance result = advanceSplitting(previous, target, increment, horizon, 0, trials);
  if (result.station) {
    result.station->step = previous.step + 1;
    result.station->timeStep = result.station->time - previous.time;
  }
  return result;
}

LinearAccelerationScheme::Advance LinearAccelerationScheme::advanceSplitting(const Station& previous, double target,
                                                                             double increment, double horizon,
                                                                             int depth, long* trials) const {
  Advance whole = settings_.refined ? advanceRefined(previous, target, increment, horizon, trials)
                                    : advanceListing(previous, target, increment, horizon, trials);
  if (!whole.station || settings_.maxTimeStep <= 0 || whole.station->timeStep <= settings_.maxTimeStep ||
      depth >= settings_.maxSplitDepth)
    return whole;
  const double middle = target - increment / 2;
  Advance half = advanceSplitting(previous, middle, increment / 2, horizon, depth + 1, trials);
  if (!half.station) return half;
  return advanceSplitting(*half.station, target, increment / 2, horizon - (half.station->time - previous.time),
                          depth + 1, trials);
}

LinearAccelerationScheme::Advance LinearAccelerationScheme::advanceListing(const Station& previous, double target,
                                                                           double increment, double horizon,
                                                                           long* trials) const {
  const double gasForce = system_.gas().force(target);
  const std::string iteration = "the listing's time-step search for the station at " + inches(target);
  double dt = settings_.initialTimeStep;
  RepeatDetector cycle;  // each trial follows from its time step alone
  for (long trial = 0; trial < settings_.maxTimeStepTrials; ++trial) {
    if (cycle.repeats(dt)) {
      *trials += trial;
      return {std::nullopt, diagnose(previous, target, horizon, iteration, settings_.maxTimeStepTrials,
                                     "its time step repeats after " + std::to_string(trial) +
                                         " trials without meeting the 1e-5 in tolerance (the listing would "
                                         "loop for ever here)")};
    }
    std::string why;
    const auto solved = listingTrial(previous, gasForce, dt, &why);
    if (!solved) {
      *trials += trial + 1;
      return {std::nullopt, diagnose(previous, target, horizon, iteration, settings_.maxTimeStepTrials,
                                     why + " (trial " + std::to_string(trial + 1) + ", time step " +
                                         std::to_string(dt) + " s; the listing would loop for ever here)")};
    }
    const double miss = solved->pistonDisplacement - target;
    if (std::abs(miss) <= settings_.displacementTolerance && miss < increment) {
      *trials += trial + 1;
      return {completeStation(previous, target, gasForce, dt, *solved), std::nullopt};
    }
    // The listing: halve on a large overshoot, else rescale the step by the miss (a Newton
    // step for 1/Δt when the piston moves steadily).
    dt = miss >= increment ? dt / 2.0 : dt - dt * miss / increment;
  }
  *trials += settings_.maxTimeStepTrials;
  return {std::nullopt, diagnose(previous, target, horizon, iteration, settings_.maxTimeStepTrials,
                                 "it had not met the 1e-5 in tolerance after " +
                                     std::to_string(settings_.maxTimeStepTrials) + " trials")};
}

LinearAccelerationScheme::Advance LinearAccelerationScheme::advanceRefined(const Station& previous, double target,
                                                                           double increment, double horizon,
                                                                           long* trials) const {
  const double gasForce = system_.gas().force(target);
  const double tolerance = settings_.displacementTolerance;
  const auto missAt = [&](double dt) { return exactTrial(previous, gasForce, dt).pistonDisplacement - target; };
  // Bracket the first time step that reaches the station: [short, long] with a miss below and
  // above it. A zero step misses by about −increment.
  double shortStep = 0, shortMiss = previous.motion.pistonDisplacement - target;
  double longStep = 0, longMiss = 0;
  double dt = std::min(settings_.initialTimeStep, horizon);
  constexpr int kBracketTrials = 400, kSolveTrials = 200;
  int trial = 0;
  for (; trial < kBracketTrials && longStep == 0; ++trial) {
    const Trial t = exactTrial(previous, gasForce, dt);
    const double miss = t.pistonDisplacement - target;
    if (std::abs(miss) <= tolerance) {
      *trials += trial + 1;
      return {completeStation(previous, target, gasForce, dt, t), std::nullopt};
    }
    if (miss > 0) {
      longStep = dt;
      longMiss = miss;
      break;
    }
    shortStep = dt;
    shortMiss = miss;
    // Short of the station and no longer rising at the step's end, or out of time: the station
    // is reached, if at all, at or before the highest point of the steps up to this one.
    if (t.pistonVelocity <= 0 || dt >= horizon) {
      const Peak peak = peakWithin(previous, gasForce, dt);
      if (peak.displacement < target - tolerance) {
        *trials += trial + 1;
        return {std::nullopt, diagnose(previous, target, horizon, "the refined time-step search for the station at " +
                                                                      inches(target),
                                       kBracketTrials, "no time step up to " + std::to_string(dt) + " s reaches it")};
      }
      if (shortStep >= peak.step) shortStep = 0, shortMiss = previous.motion.pistonDisplacement - target;
      longStep = peak.step;
      longMiss = peak.displacement - target;
      if (std::abs(longMiss) <= tolerance) {
        *trials += trial + 1;
        return {completeStation(previous, target, gasForce, longStep, exactTrial(previous, gasForce, longStep)),
                std::nullopt};
      }
      break;
    }
    // Rescale by the miss as the listing does (never less than 10 % longer), within the horizon.
    dt = std::min(horizon, dt * std::max(1.1, std::min(4.0, 1.0 - miss / increment)));
  }
  if (longStep == 0) {
    *trials += trial;
    return {std::nullopt, diagnose(previous, target, horizon, "the refined time-step search for the station at " +
                                                                  inches(target),
                                   kBracketTrials, "no bracket after " + std::to_string(trial) + " trials")};
  }
  // Regula falsi with the Illinois modification, which keeps it from stalling on one end.
  int sameEndInARow = 0;
  for (int k = 0; k < kSolveTrials; ++k) {
    dt = shortStep - shortMiss * (longStep - shortStep) / (longMiss - shortMiss);
    if (!(dt > shortStep && dt < longStep)) dt = (shortStep + longStep) / 2;
    const double miss = missAt(dt);
    if (std::abs(miss) <= tolerance || longStep - shortStep <= 1e-15 * longStep) {
      *trials += trial + k + 1;
      return {completeStation(previous, target, gasForce, dt, exactTrial(previous, gasForce, dt)), std::nullopt};
    }
    if (miss > 0) {
      sameEndInARow = sameEndInARow > 0 ? sameEndInARow + 1 : 1;
      longStep = dt;
      longMiss = miss;
      if (sameEndInARow > 1) shortMiss /= 2;
    } else {
      sameEndInARow = sameEndInARow < 0 ? sameEndInARow - 1 : -1;
      shortStep = dt;
      shortMiss = miss;
      if (sameEndInARow < -1) longMiss /= 2;
    }
  }
  *trials += trial + kSolveTrials;
  return {std::nullopt, diagnose(previous, target, horizon,
                                 "the refined time-step search for the station at " + inches(target), kSolveTrials,
                                 "regula falsi had not met the tolerance")};
}

LinearAccelerationScheme::Peak LinearAccelerationScheme::peakWithin(const Station& previous, double gasForce,
                                                                    double upTo) const {
  const auto reached = [&](double dt) { return exactTrial(previous, gasForce, dt).pistonDisplacement; };
  // A geometric grid down from `upTo` to a vanishing step, then golden section about the best
  // point: y is smooth in log Δt.
  constexpr int kGrid = 90;
  Peak best{upTo, reached(upTo)};
  int bestIndex = 0;
  for (int k = 1; k <= kGrid; ++k) {
    const double dt = upTo * std::pow(0.5, k);
    const double y = reached(dt);
    if (y > best.displacement) best = {dt, y}, bestIndex = k;
  }
  double lo = bestIndex < kGrid ? best.step / 2 : 0.0, hi = bestIndex > 0 ? std::min(upTo, best.step * 2) : upTo;
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  for (int k = 0; k < 100 && hi - lo > 1e-14 * hi; ++k) {
    const double c = hi - ratio * (hi - lo), d = lo + ratio * (hi - lo);
    if (reached(c) >= reached(d))
      hi = d;
    else
      lo = c;
  }
  const double middle = (lo + hi) / 2;
  if (reached(middle) > best.displacement) best = {middle, reached(middle)};
  return best;
}

LinearAccelerationScheme::Failure LinearAccelerationScheme::diagnose(const Station& previous, double target,
                                                                     double horizon, const std::string& iteration,
                                                                     long budget, const std::string& why) const {
  const double gasForce = system_.gas().force(target);
  const Peak peak = peakWithin(previous, gasForce, horizon);
  Failure failure;
  if (peak.displacement >= target - settings_.displacementTolerance) {
    failure.verdict = EndReason::IterationLimit;  // the iteration failed where the physics does not
    failure.limit = {iteration, budget, previous.time, previous.motion.pistonDisplacement,
                     why + "; yet the station is within reach (a time step of " + std::to_string(peak.step) +
                         " s gets the piston there)"};
    return failure;
  }
  const Trial atPeak = exactTrial(previous, gasForce, peak.step);
  if (peak.step >= horizon && atPeak.pistonVelocity > 0) {
    failure.verdict = EndReason::MaxTime;  // still rising when max_time comes
    return failure;
  }
  failure.verdict = EndReason::Stalled;
  RunResult::Stall& stall = failure.stall;
  const bool advanced = peak.displacement > previous.motion.pistonDisplacement;
  stall.time = previous.time + (advanced ? peak.step : 0.0);
  stall.pistonDisplacement = std::max(peak.displacement, previous.motion.pistonDisplacement);
  stall.targetDisplacement = target;
  stall.pistonForce = system_.gas().force(stall.pistonDisplacement);
  stall.lineTension =
      advanced ? dynamics_.lineTension(atPeak.confluenceVelocity, atPeak.confluenceAcceleration) : previous.lineTension;
  stall.holdingForce = system_.mechanicalAdvantage() * stall.lineTension + system_.pistonWeight();
  stall.establishedBy = "over every time step from the station at " + inches(previous.motion.pistonDisplacement) +
                        " (t = " + std::to_string(previous.time) + " s) up to max_time, the scheme's piston "
                        "displacement peaks at " + inches(stall.pistonDisplacement) +
                        ", short of the next station at " + inches(target);
  return failure;
}

Station LinearAccelerationScheme::completeStation(const Station& previous, double target, double gasForce,
                                                  double dt, const Trial& trial) const {
  const ThreeMassMotion& p = previous.motion;
  Station s;
  s.step = previous.step + (dt > 0 ? 1 : 0);
  s.time = previous.time + dt;
  s.timeStep = dt;

  ThreeMassMotion& m = s.motion;
  m.confluenceVelocity = trial.confluenceVelocity;
  m.confluenceDisplacement = dt > 0 ? trial.confluenceDisplacement : p.confluenceDisplacement;
  m.confluenceAcceleration = trial.confluenceAcceleration;
  m.pistonAcceleration = trial.pistonAcceleration;
  m.pistonDisplacement = dt > 0 ? trial.pistonDisplacement : p.pistonDisplacement;
  m.pistonVelocity = p.pistonVelocity + dt * (p.pistonAcceleration + m.pistonAcceleration) / 2.0;
  m.payloadAcceleration = dynamics_.payloadAcceleration(gasForce, m.confluenceVelocity, m.confluenceAcceleration);
  m.payloadVelocity = p.payloadVelocity + (p.payloadAcceleration + m.payloadAcceleration) * dt / 2.0;
  m.payloadDisplacement =
      p.payloadDisplacement + p.payloadVelocity * dt + (2.0 * p.payloadAcceleration + m.payloadAcceleration) * dt * dt / 6.0;

  // The listing evaluates the gas at the station, not at the displacement the step reached.
  fillMotionColumns(system_, target, s);
  s.gasForce = gasForce;
  s.lineTension = dynamics_.lineTension(m.confluenceVelocity, m.confluenceAcceleration);

  s.gasWork = system_.gas().work(m.pistonDisplacement);
  addAirWorkOverStep(system_, previous, dt, s);
  closeEnergyLedger(system_, initialKineticEnergy_, s);
  return s;
}

void requireThreeMassScenario(const Scenario& scenario) {
  const auto extensions = beyondThreeMassModel(scenario);
  if (!extensions.empty())
    throw InputError(scenario.sourceFile, scenario.lineOf(extensions.front().key), extensions.front().key,
                     extensions.front().description +
                         " is not in the report's three-mass model the analytic engines solve; "
                         "expected it absent, or run the multibody engine (--engine simbody)");
  if (const ThreeMassSystem system(scenario); !(system.steadyDescentSpeed() > 0)) {
    std::ostringstream speeds;
    speeds.precision(4);
    speeds << report_units::feet(scenario.wind.vertical) << " ft/s at or above the terminal velocity, "
           << report_units::feet(system.terminalVelocity()) << " ft/s";
    throw InputError(scenario.sourceFile, scenario.lineOf("wind.vertical"), "wind.vertical",
                     "an updraft of " + speeds.str() + ": the system never comes down; expected less");
  }
}

Scenario threeMassReduction(Scenario scenario) {
  scenario.retractor.valveOpeningTime = 0;
  scenario.retractor.valveModel = ValveModel::PressureRamp;
  scenario.parachute.canopyWeight = 0;
  for (const ScenarioExtension& extension : beyondThreeMassModel(scenario))
    if (extension.key == "environment.density") scenario.environment.density = DensityReference::DropZone;
  return scenario;
}

RunResult runAnalytic(const Scenario& scenario) {
  requireThreeMassScenario(scenario);
  const ThreeMassSystem system(scenario);
  RunResult run = scenario.simulation.scheme == Scheme::Adaptive
                      ? runAdaptive(scenario)
                      : runAnalytic(scenario, SchemeSettings::forScenario(scenario, system));
  followLanding(scenario, system, run);
  return run;
}

namespace {

/// The station schemes' run. `stopsAtGround`: the scenario's activation height ends it; else
/// it goes on past the ground, and `toGround`, when given, receives the run that stops there,
/// forked from it at the station that reaches the ground (the stations before do not depend
/// on where the ground is).
RunResult runStations(const Scenario& scenario, const SchemeSettings& settings, bool stopsAtGround,
                      RunResult* toGround) {
  const ThreeMassSystem system(scenario);
  const LinearAccelerationScheme scheme(system, scenario.simulation.formulation, settings);
  RunResult run = beginRun(scenario, system, "analytic", scenario.simulation.formulation);
  const double step = scenario.simulation.pistonStep;
  const double stroke = scenario.retractor.stroke;
  const double maxTime = scenario.simulation.maxTime;
  const std::optional<double>& activationHeight = scenario.simulation.activationHeight;
  // The last station sits on the stroke itself (the listing writes one beyond it).
  const long stations = static_cast<long>(std::ceil(stroke / step - 1e-9));
  // A row per station (a few hundred bytes each), bounded: a millionth-of-the-stroke step
  // grows the history as it goes instead of claiming it all at once.
  run.history.reserve(static_cast<std::size_t>(std::min(stations, 100000L)) + 4);
  run.history.push_back(scheme.initialStation());
  bool forked = toGround == nullptr || !activationHeight;
  // Ends the run that stops at the ground as `run` ends, where it has not met the ground.
  const auto endTogether = [&] {
    if (forked) return;
    *toGround = run;
    if (run.endReason == EndReason::FullStroke)
      lockAndDescend(system, *activationHeight, maxTime, kLockedOutputInterval, *toGround);
    forked = true;
  };
  double previousTarget = 0;
  for (long i = 1; i <= stations; ++i) {
    const double target = std::min(static_cast<double>(i) * step, stroke);
    long trials = 0;
    const Station& last = run.history.back();
    auto next = scheme.advance(last, target, target - previousTarget, maxTime - last.time, &trials);
    if (next.failure) {
      run.endReason = next.failure->verdict;
      if (run.endReason == EndReason::Stalled) {
        run.stall = next.failure->stall;
        run.stall->iterations = trials;
      } else if (run.endReason == EndReason::IterationLimit) {
        run.iterationLimit = next.failure->limit;
      }
      endTogether();
      return run;
    }
    if (activationHeight && (stopsAtGround || !forked)) {
      if (auto contact = groundContactWithinStep(system, run.history.back(), *next.station, *activationHeight);
          contact && contact->time <= maxTime) {
        RunResult& landed = stopsAtGround ? run : *toGround;
        if (!stopsAtGround) landed = run;
        landed.history.push_back(*contact);
        landed.impact = RunResult::Impact{contact->time, std::abs(contact->motion.payloadVelocity), ImpactPhase::Retracting,
                                          "payload", std::abs(contact->motion.payloadVelocity)};
        landed.endReason = EndReason::Touchdown;
        if (stopsAtGround) return run;
        forked = true;
      }
    }
    if (next.station->time > maxTime) {
      run.endReason = EndReason::MaxTime;
      endTogether();
      return run;
    }
    noteLeastSpeedWithinStep(run.history.back(), *next.station, run);
    run.history.push_back(*next.station);
    previousTarget = target;
  }
  run.endReason = EndReason::FullStroke;
  if (activationHeight && stopsAtGround) lockAndDescend(system, *activationHeight, maxTime, kLockedOutputInterval, run);
  endTogether();
  return run;
}

}  // namespace

RunResult runAnalytic(const Scenario& scenario, const SchemeSettings& settings) {
  const ThreeMassSystem system(scenario);
  if (pistonStaysOnBottomStop(system, scenario.simulation.formulation))
    return runOnBottomStop(scenario, system, true, kLockedOutputInterval);
  return runStations(scenario, settings, true, nullptr);
}

GroundRuns runStationsToGroundAndPast(const Scenario& scenario) {
  if (!scenario.simulation.activationHeight)
    throw std::invalid_argument("runStationsToGroundAndPast needs an activation height");
  requireThreeMassScenario(scenario);
  GroundRuns runs;
  if (const ThreeMassSystem system(scenario); pistonStaysOnBottomStop(system, scenario.simulation.formulation)) {
    runs.toGround = runOnBottomStop(scenario, system, true, kLockedOutputInterval);
    runs.pastGround = runOnBottomStop(scenario, system, false, kLockedOutputInterval);
    return runs;
  }
  runs.pastGround = runStations(scenario, SchemeSettings::forScenario(scenario, ThreeMassSystem(scenario)), false,
                                &runs.toGround.emplace());
  return runs;
}

}  // namespace prsls
