#include "prsls/analytic/detail/descent.hpp"

#include <cmath>
#include <limits>

#include "prsls/results/detail/three_mass_rows.hpp"
#include "prsls/util/bracket.hpp"
#include "prsls/numerics/dense_output.hpp"
#include "prsls/physics/locked_descent.hpp"

namespace prsls {
namespace {

/// One coordinate over a step with linearly varying acceleration.
struct LinearAccelerationPath {
  double x0, v0, a0, a1, dt;
  double position(double t) const {
    return x0 + v0 * t + a0 * t * t / 2 + (dt > 0 ? (a1 - a0) * t * t * t / (6 * dt) : 0);
  }
  double velocity(double t) const { return v0 + a0 * t + (dt > 0 ? (a1 - a0) * t * t / (2 * dt) : 0); }
  double acceleration(double t) const { return a0 + (dt > 0 ? (a1 - a0) * t / dt : 0); }
};

/// Fills the columns that follow from the motion (forces, line, gas state, ledger but drag),
/// the gas state the piston's displacement gives.
void completeFromMotion(const ThreeMassSystem& system, const GasState& gas, double initialKineticEnergy, Station& s) {
  fillMotionColumns(system, gas, s);
  s.gasWork = s.pistonWork;
  // The canopy's own equation of motion: tension − drag = Mc·ÿc (positive down).
  s.lineTension = s.parachuteForce + system.parachute().apparentMass() * s.motion.confluenceAcceleration;
  closeEnergyLedger(system, initialKineticEnergy, s);
}

double initialKineticEnergyOf(const ThreeMassSystem& system, const RunResult& run) {
  return system.kineticEnergy(run.history.front().motion);
}

}  // namespace

Station interpolateWithinStep(const ThreeMassSystem& system, const Station& p, const Station& n, double tau) {
  const double dt = n.time - p.time;
  const auto path = [dt](double x0, double v0, double a0, double a1) { return LinearAccelerationPath{x0, v0, a0, a1, dt}; };
  const ThreeMassMotion& a = p.motion;
  const ThreeMassMotion& b = n.motion;
  const auto piston = path(a.pistonDisplacement, a.pistonVelocity, a.pistonAcceleration, b.pistonAcceleration);
  const auto payload = path(a.payloadDisplacement, a.payloadVelocity, a.payloadAcceleration, b.payloadAcceleration);
  const auto canopy =
      path(a.confluenceDisplacement, a.confluenceVelocity, a.confluenceAcceleration, b.confluenceAcceleration);
  Station s = n;
  s.time = p.time + tau;
  s.timeStep = tau;
  s.motion = {piston.position(tau),  piston.velocity(tau),  piston.acceleration(tau),
              payload.position(tau), payload.velocity(tau), payload.acceleration(tau),
              canopy.position(tau),  canopy.velocity(tau),  canopy.acceleration(tau)};
  addAirWorkOverStep(system, p, tau, s);
  s.impactWork = p.impactWork;
  const double initialKineticEnergy = p.kineticEnergy - p.energyResidual - totalWork(p);
  completeFromMotion(system, system.gas().stateAt(s.motion.pistonDisplacement), initialKineticEnergy, s);
  return s;
}

void noteLeastSpeedWithinStep(const Station& p, const Station& n, RunResult& run) {
  const double dt = n.time - p.time;
  if (!(dt > 0)) return;
  const LinearAccelerationPath payload{p.motion.payloadDisplacement, p.motion.payloadVelocity,
                                       p.motion.payloadAcceleration, n.motion.payloadAcceleration, dt};
  const auto at = [&](double t) {
    const double tau = t - p.time;
    return numerics::Kinematic{payload.position(tau), payload.velocity(tau), payload.acceleration(tau)};
  };
  const auto least = numerics::timeOfLeastSpeed(p.time, at(p.time), n.time, at(n.time), at);
  if (!least) return;
  const numerics::Kinematic k = at(*least);
  run.noteLeastPayloadSpeed({*least, std::abs(k.rate), -k.value});
}

std::optional<Station> groundContactWithinStep(const ThreeMassSystem& system, const Station& previous,
                                               const Station& next, double activationHeight) {
  // Height above ground: activationHeight + yp (yp up).
  const auto height = [&](const Station& s) { return activationHeight + s.motion.payloadDisplacement; };
  if (height(next) > 0 || height(previous) <= 0) return std::nullopt;
  const double dt = next.time - previous.time;
  // The crossing by bisection on the step's cubic: the height is continuous, positive at the
  // start, non-positive at the end; 60 halvings reach double precision in time.
  const double hi = util::bisectBracket(
      0, dt, [&](double t) { return height(interpolateWithinStep(system, previous, next, t)) > 0; }, 60,
      [&](double) { return 1e-15 * (1 + next.time); });
  return interpolateWithinStep(system, previous, next, hi);
}

namespace {

/// The locked body's mass: payload, piston and the canopy's apparent mass.
double lockedMass(const ThreeMassSystem& system) {
  return system.payloadMass() + system.pistonMass() + system.parachute().apparentMass();
}

/// The common velocity (up positive) after the inelastic lock: the momentum up of payload,
/// piston at its absolute speed and canopy (its velocity is down-positive), over the mass.
double velocityUpAfterLock(const ThreeMassSystem& system, const ThreeMassMotion& m) {
  const double momentum = system.payloadMass() * m.payloadVelocity +
                          system.pistonMass() * (m.payloadVelocity + m.pistonVelocity) -
                          system.parachute().apparentMass() * m.confluenceVelocity;
  return momentum / lockedMass(system);
}

LockedDescent lockedDescentOf(const ThreeMassSystem& system, const ThreeMassMotion& m) {
  return LockedDescent(lockedMass(system), system.suspendedWeight(), system.parachute().dragConstant(),
                       -velocityUpAfterLock(system, m), system.verticalWind());
}

/// The most rows a locked descent writes: its interval widens past a thousand seconds.
constexpr double kMaxLockedRows = 1e6;

/// Follows the locked body from `from` (a row whose velocities are the common ones, its works
/// those the descent adds to) a row every `outputInterval` to the ground at `activationHeight`
/// or to `maxTime`, its own instant first when `startRow`; the impact's phase is `phase`. Sets
/// run.impact and run.endReason.
void followLockedDescent(const ThreeMassSystem& system, const Station& from, const LockedDescent& descent,
                         std::optional<double> activationHeight, double maxTime, double outputInterval,
                         ImpactPhase phase, bool startRow, RunResult& run) {
  const ThreeMassMotion& m = from.motion;
  const double totalMass = lockedMass(system);
  const double speedAtStart = m.confluenceVelocity;
  const double initialKineticEnergy = initialKineticEnergyOf(system, run);
  const GasState lockedGas = system.gas().stateAt(m.pistonDisplacement);  // the piston stays there
  const double touchdown = activationHeight ? from.time + descent.timeToDrop(*activationHeight + m.payloadDisplacement)
                                            : std::numeric_limits<double>::infinity();
  const auto stateAt = [&](double t) {
    const double since = t - from.time;
    Station s = from;
    s.step = run.history.back().step + 1;
    s.time = t;
    s.timeStep = t - run.history.back().time;
    const double x = descent.drop(since), v = descent.speed(since), a = descent.acceleration(since);
    s.motion.pistonAcceleration = 0;
    s.motion.payloadDisplacement = m.payloadDisplacement - x;
    s.motion.payloadVelocity = -v;
    s.motion.payloadAcceleration = -a;
    s.motion.confluenceDisplacement = m.confluenceDisplacement + x;
    s.motion.confluenceVelocity = v;
    s.motion.confluenceAcceleration = a;
    // Energy of the locked body: the air's work is what the weight's work does not account for.
    // Of it, a vertical wind does w·∫C1·u|u| dt, the drag's impulse from the momentum balance
    // M·du/dt = W − C1·u|u|: W·τ − M·(u − u0), u = s + w the airspeed.
    const double windWork =
        system.verticalWind() * (system.suspendedWeight() * since - totalMass * (v - speedAtStart));
    s.dragWork = from.dragWork + 0.5 * totalMass * (v * v - speedAtStart * speedAtStart) - system.suspendedWeight() * x -
                 windWork;
    setWindWork(system, windWorkOf(system, from) + windWork, s);
    completeFromMotion(system, lockedGas, initialKineticEnergy, s);
    return s;
  };
  if (startRow) run.history.push_back(stateAt(from.time));
  const double interval = std::max(outputInterval, (maxTime - from.time) / kMaxLockedRows);
  const long maxRows = static_cast<long>(std::ceil((maxTime - from.time) / interval)) + 2;
  // The rows to come, at once (a row every millisecond of a descent that may last seconds).
  const double rowsUntil = std::min(touchdown, maxTime) - from.time;
  if (rowsUntil > 0) run.history.reserve(run.history.size() + static_cast<std::size_t>(std::min(rowsUntil / interval, kMaxLockedRows)) + 4);
  for (long k = 1; k <= maxRows; ++k) {
    const double t = from.time + static_cast<double>(k) * interval;
    if (t >= touchdown && touchdown <= maxTime) {
      run.history.push_back(stateAt(touchdown));
      const double speed = descent.speed(touchdown - from.time);
      run.impact = RunResult::Impact{touchdown, speed, phase, "payload", speed};
      run.endReason = EndReason::Touchdown;
      return;
    }
    if (t >= maxTime) {
      run.history.push_back(stateAt(maxTime));
      run.endReason = EndReason::MaxTime;
      return;
    }
    run.history.push_back(stateAt(t));
  }
  run.endReason = EndReason::MaxTime;
}

}  // namespace

LockedTail lockedTailOf(const ThreeMassSystem& system, const Station& atStroke, double maxTime) {
  return LockedTail{atStroke.time, -atStroke.motion.payloadDisplacement, maxTime, lockedDescentOf(system, atStroke.motion)};
}

void lockAndDescend(const ThreeMassSystem& system, double activationHeight, double maxTime, double outputInterval,
                    RunResult& run) {
  const Station atStroke = run.history.back();
  const ThreeMassMotion& m = atStroke.motion;
  const Station locked = lockedRow(atStroke, velocityUpAfterLock(system, m),
                                   [&](const ThreeMassMotion& motion) { return system.kineticEnergy(motion); }, run);
  // The lock itself: a row at the same instant with the velocities after the impulse, after the
  // pre-lock row, so the jump in speed shows.
  followLockedDescent(system, locked, lockedDescentOf(system, m), activationHeight, maxTime, outputInterval,
                      ImpactPhase::AfterStroke, true, run);
}

bool pistonStaysOnBottomStop(const ThreeMassSystem& system, Formulation formulation) {
  const ThreeMassDynamics dynamics(system, formulation);
  const double descent = system.steadyDescentSpeed(), gas = system.gas().force(0);
  return dynamics.pistonAcceleration(gas, descent, dynamics.confluenceAcceleration(gas, descent)) < 0;
}

RunResult runOnBottomStop(const Scenario& scenario, const ThreeMassSystem& system, bool stopsAtGround,
                          double outputInterval) {
  RunResult run = beginRun(scenario, system, "analytic", scenario.simulation.formulation);
  const double descentSpeed = system.steadyDescentSpeed();
  Station start;
  start.motion.payloadVelocity = -descentSpeed;
  start.motion.confluenceVelocity = descentSpeed;
  setWindWork(system, 0.0, start);
  completeFromMotion(system, system.gas().stateAt(0), system.kineticEnergy(start.motion), start);
  run.history.push_back(start);
  const LockedDescent descent(lockedMass(system), system.suspendedWeight(), system.parachute().dragConstant(),
                              descentSpeed, system.verticalWind());
  std::optional<double> ground;
  if (stopsAtGround && scenario.simulation.activationHeight) ground.emplace(*scenario.simulation.activationHeight);
  followLockedDescent(system, start, descent, ground, scenario.simulation.maxTime, outputInterval,
                      ImpactPhase::Retracting, false, run);
  noteStallOnBottomStop(system, start, run);
  return run;
}

void noteStallOnBottomStop(const ThreeMassSystem& system, const Station& start, RunResult& run) {
  if (run.endReason != EndReason::Touchdown) run.endReason = EndReason::Stalled;
  RunResult::Stall stall;
  stall.targetDisplacement = system.stroke();
  stall.pistonForce = start.gasForce;
  stall.lineTension = start.lineTension;
  stall.holdingForce = system.mechanicalAdvantage() * start.lineTension + system.pistonWeight();
  stall.iterations = static_cast<long>(run.history.size()) - 1;
  stall.establishedBy = "the piston stayed on its bottom stop to the end of the run: the gas never outweighed the "
                        "line's pull and its own weight";
  run.stall = stall;
}

}  // namespace prsls
