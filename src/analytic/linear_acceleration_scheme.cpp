#include "analytic/linear_acceleration_scheme.hpp"

#include "scenario/input_error.hpp"

#include <algorithm>
#include <cmath>

#include "analytic/adaptive_scheme.hpp"
#include "analytic/descent.hpp"

namespace prsls {
namespace {
/// s; rows of the locked descent, which has no stations (the piston no longer moves).
constexpr double kLockedOutputInterval = 1e-3;
}  // namespace

/// One trial time step's solution for the canopy and the piston it implies.
struct LinearAccelerationScheme::Trial {
  double confluenceVelocity, confluenceDisplacement, confluenceAcceleration;
  double pistonAcceleration, pistonDisplacement;
};

LinearAccelerationScheme::LinearAccelerationScheme(const ThreeMassSystem& system, Formulation formulation,
                                                   SchemeSettings settings)
    : system_(system), dynamics_(system, formulation), settings_(settings), initialKineticEnergy_(0) {
  initialKineticEnergy_ = initialStation().kineticEnergy;
}

Station LinearAccelerationScheme::initialStation() const {
  ThreeMassMotion motion;
  motion.confluenceVelocity = system_.terminalVelocity();
  motion.payloadVelocity = -system_.terminalVelocity();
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

std::optional<LinearAccelerationScheme::Trial> LinearAccelerationScheme::solveCanopy(const Station& previous,
                                                                                       double gasForce,
                                                                                       double dt) const {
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
  bool converged = false;
  for (int iteration = 0; iteration < settings_.maxFixedPointIterations; ++iteration) {
    trial.confluenceVelocity = a + trial.confluenceAcceleration * dt / 2.0;
    trial.confluenceDisplacement = b + trial.confluenceVelocity * dt / 3.0;
    trial.confluenceAcceleration = dynamics_.confluenceAcceleration(gasForce, trial.confluenceVelocity);
    if (!std::isfinite(trial.confluenceDisplacement)) break;
    if (std::abs(trial.confluenceDisplacement - previousDisplacement) < settings_.displacementTolerance) {
      converged = true;
      break;
    }
    previousDisplacement = trial.confluenceDisplacement;
  }
  if (!converged || !std::isfinite(trial.confluenceAcceleration)) return std::nullopt;
  trial.pistonAcceleration =
      dynamics_.pistonAcceleration(gasForce, trial.confluenceVelocity, trial.confluenceAcceleration);
  trial.pistonDisplacement = m.pistonDisplacement + m.pistonVelocity * dt +
                             (2.0 * m.pistonAcceleration + trial.pistonAcceleration) * dt * dt / 6.0;
  if (!std::isfinite(trial.pistonDisplacement)) return std::nullopt;
  return trial;
}

SchemeSettings SchemeSettings::forScenario(const Scenario& scenario, const ThreeMassSystem& system) {
  SchemeSettings settings;
  if (scenario.simulation.scheme == Scheme::Listing) return settings;
  const double stroke = scenario.retractor.stroke;
  settings.displacementTolerance = 1e-10 * stroke;
  settings.bracketTimeStep = true;
  // Nominal time per station: the stroke's duration under the opening acceleration over the
  // number of stations. Starting from rest, the first stations would otherwise take time steps
  // that scale with the square root of the piston step, and cost the scheme its second order.
  const ThreeMassDynamics dynamics(system, scenario.simulation.formulation);
  const double force = system.gas().force(0);
  const double opening =
      dynamics.pistonAcceleration(force, system.terminalVelocity(),
                                  dynamics.confluenceAcceleration(force, system.terminalVelocity()));
  const double duration = opening > 0 ? std::sqrt(2 * stroke / opening) : scenario.simulation.maxTime;
  settings.maxTimeStep = 2 * duration * scenario.simulation.pistonStep / stroke;
  return settings;
}

std::optional<Station> LinearAccelerationScheme::advance(const Station& previous, double target, double increment,
                                                         int* trials) const {
  int spent = 0;
  auto station = advanceSplitting(previous, target, increment, 0, &spent);
  if (trials) *trials = spent;
  if (!station) return std::nullopt;
  station->step = previous.step + 1;
  station->timeStep = station->time - previous.time;
  return station;
}

std::optional<Station> LinearAccelerationScheme::advanceSplitting(const Station& previous, double target,
                                                                  double increment, int depth, int* trials) const {
  auto station = advanceOnce(previous, target, increment, trials);
  if (!station || settings_.maxTimeStep <= 0 || station->timeStep <= settings_.maxTimeStep ||
      depth >= settings_.maxSplitDepth)
    return station;
  const double middle = target - increment / 2;
  auto half = advanceSplitting(previous, middle, increment / 2, depth + 1, trials);
  if (!half) return std::nullopt;
  return advanceSplitting(*half, target, increment / 2, depth + 1, trials);
}

std::optional<Station> LinearAccelerationScheme::advanceOnce(const Station& previous, double target,
                                                             double increment, int* trials) const {
  const double gasForce = system_.gas().force(target);
  double dt = settings_.initialTimeStep;
  // Once a step overshoots, [short, long] brackets the answer (a zero step misses by about
  // −increment). The listing has no bracket; the refined scheme closes it by regula falsi,
  // because the listing's update converges only slowly when the piston starts from rest.
  double shortStep = 0, shortMiss = -increment;
  double longStep = 0, longMiss = 0;
  int sameEndInARow = 0;
  int trial = 0;
  for (; trial < settings_.maxTimeStepTrials && dt >= settings_.minTimeStep && std::isfinite(dt); ++trial) {
    const auto solved = solveCanopy(previous, gasForce, dt);
    if (!solved) {  // the fixed point diverges at this step size (the listing would hang)
      dt /= 2.0;
      continue;
    }
    const double miss = solved->pistonDisplacement - target;
    if (std::abs(miss) <= settings_.displacementTolerance && miss < increment) {
      *trials += trial + 1;
      return completeStation(previous, target, gasForce, dt, *solved);
    }
    if (!settings_.bracketTimeStep) {
      // The listing: halve on a large overshoot, else rescale the step by the miss (a Newton
      // step for 1/Δt when the piston moves steadily).
      dt = miss >= increment ? dt / 2.0 : dt - dt * miss / increment;
      continue;
    }
    if (miss > 0) {
      sameEndInARow = longStep > 0 && longMiss > 0 ? sameEndInARow + 1 : 0;
      longStep = dt;
      longMiss = miss;
      if (sameEndInARow > 0) shortMiss /= 2;  // Illinois: keep regula falsi from stalling on one end
    } else {
      sameEndInARow = 0;
      shortStep = dt;
      shortMiss = miss;
      if (longStep > 0) longMiss /= 2;
    }
    if (longStep > 0) {
      dt = shortStep - shortMiss * (longStep - shortStep) / (longMiss - shortMiss);
      if (!(dt > shortStep && dt < longStep)) dt = (shortStep + longStep) / 2;
    } else {
      dt -= dt * miss / increment;
    }
  }
  *trials += trial;
  return std::nullopt;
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
  // Trapezoidal quadrature of the drag power: second order, like the scheme itself.
  const Parachute& parachute = system_.parachute();
  s.dragWork = previous.dragWork +
               dt / 2.0 * (parachute.dragPower(p.confluenceVelocity) + parachute.dragPower(m.confluenceVelocity));
  closeEnergyLedger(system_, initialKineticEnergy_, s);
  return s;
}

void requireThreeMassScenario(const Scenario& scenario) {
  const auto extensions = beyondThreeMassModel(scenario);
  if (!extensions.empty())
    throw InputError(scenario.sourceFile, 0, extensions.front().key,
                     extensions.front().description +
                         " is not in the report's three-mass model the analytic engines solve; "
                         "expected it absent, or run the multibody engine (--engine simbody)");
}

Scenario threeMassReduction(Scenario scenario) {
  scenario.retractor.valveOpeningTime = 0;
  scenario.retractor.valveModel = ValveModel::PressureRamp;
  scenario.parachute.canopyWeight = 0;
  return scenario;
}

RunResult runAnalytic(const Scenario& scenario) {
  requireThreeMassScenario(scenario);
  if (scenario.simulation.scheme == Scheme::Adaptive) return runAdaptive(scenario);
  return runAnalytic(scenario, SchemeSettings::forScenario(scenario, ThreeMassSystem(scenario)));
}

RunResult runAnalytic(const Scenario& scenario, const SchemeSettings& settings) {
  const ThreeMassSystem system(scenario);
  const LinearAccelerationScheme scheme(system, scenario.simulation.formulation, settings);
  RunResult run = beginRun(scenario, system, "analytic", scenario.simulation.formulation);
  const double step = scenario.simulation.pistonStep;
  const double stroke = scenario.retractor.stroke;
  const std::optional<double>& activationHeight = scenario.simulation.activationHeight;
  // The last station sits on the stroke itself (the listing writes one beyond it).
  const long stations = static_cast<long>(std::ceil(stroke / step - 1e-9));
  // A row per station (a few hundred bytes each), bounded: a millionth-of-the-stroke step
  // grows the history as it goes instead of claiming it all at once.
  run.history.reserve(static_cast<std::size_t>(std::min(stations, 100000L)) + 4);
  run.history.push_back(scheme.initialStation());
  double previousTarget = 0;
  for (long i = 1; i <= stations; ++i) {
    const double target = std::min(static_cast<double>(i) * step, stroke);
    int trials = 0;
    auto next = scheme.advance(run.history.back(), target, target - previousTarget, &trials);
    if (!next) {
      const Station& last = run.history.back();
      run.endReason = EndReason::Stalled;
      run.stall = RunResult::Stall{last.time, last.motion.pistonDisplacement, target, trials};
      return run;
    }
    if (activationHeight) {
      if (auto contact = groundContactWithinStep(system, run.history.back(), *next, *activationHeight);
          contact && contact->time <= scenario.simulation.maxTime) {
        run.history.push_back(*contact);
        run.impact = RunResult::Impact{contact->time, std::abs(contact->motion.payloadVelocity), ImpactPhase::Retracting};
        run.endReason = EndReason::Touchdown;
        return run;
      }
    }
    if (next->time > scenario.simulation.maxTime) {
      run.endReason = EndReason::MaxTime;
      return run;
    }
    run.history.push_back(*next);
    previousTarget = target;
  }
  run.endReason = EndReason::FullStroke;
  if (activationHeight)
    lockAndDescend(system, *activationHeight, scenario.simulation.maxTime, kLockedOutputInterval, run);
  return run;
}

}  // namespace prsls
