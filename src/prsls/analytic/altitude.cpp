#include "prsls/analytic/detail/altitude.hpp"

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "prsls/analytic/detail/descent.hpp"
#include "prsls/results/detail/three_mass_rows.hpp"
#include "prsls/scenario/detail/bundled_model.hpp"
#include "prsls/util/bracket.hpp"

namespace prsls {

AirAtAltitude::AirAtAltitude(const Scenario& scenario, const ThreeMassSystem& system)
    : system_(system),
      air_(scenario.environment.dropZoneElevation, scenario.environment.temperatureOffset),
      canopyStart_(scenario.simulation.activationHeight.value_or(0) + kBundledCanopyDistance),
      payloadStart_(scenario.simulation.activationHeight.value_or(0)) {
  if (!scenario.simulation.activationHeight)
    throw std::invalid_argument("the air at altitude needs an activation height (the ground its heights count from)");
}

double AirAtAltitude::apparentMass(double yc) const { return system_.parachute().apparentMass() * densityRatio(yc); }

double AirAtAltitude::apparentMassSlope(double yc) const {
  return system_.parachute().apparentMass() * air_.densityRatioSlope(canopyHeight(yc));
}

double AirAtAltitude::canopyDrag(double yc, double vc) const { return densityRatio(yc) * system_.canopyDrag(vc); }

double AirAtAltitude::dragPower(double yc, double vc) const { return densityRatio(yc) * system_.canopyDragPower(vc); }

double AirAtAltitude::windPower(double yc, double vc) const { return densityRatio(yc) * system_.windPower(vc); }

double AirAtAltitude::velocityTension(double yc, double vc) const {
  return canopyDrag(yc, vc) - 0.5 * apparentMassSlope(yc) * vc * vc;
}

double AirAtAltitude::ambientCorrection(double yp) const {
  return system_.gas().pistonArea() * air_.pressureBelowGround(payloadStart_ + yp);
}

double AirAtAltitude::kineticEnergy(const ThreeMassMotion& m) const {
  const double canopy = 0.5 * (apparentMass(m.confluenceDisplacement) - system_.parachute().apparentMass()) *
                        m.confluenceVelocity * m.confluenceVelocity;
  return system_.kineticEnergy(m) + canopy;
}

double AirAtAltitude::terminalVelocity() const {
  return system_.terminalVelocity() / std::sqrt(air_.densityRatio(canopyStart_));
}

void completeAtAltitude(const AirAtAltitude& air, const GasState& gas, double ambientWork, double initialKineticEnergy,
                        Station& s) {
  const ThreeMassSystem& system = air.system();
  const ThreeMassMotion& m = s.motion;
  fillMotionColumns(system, gas, s);
  s.gasForce += air.ambientCorrection(m.payloadDisplacement);
  s.pistonWork += ambientWork;
  s.gasWork = s.pistonWork;
  s.parachuteForce = air.canopyDrag(m.confluenceDisplacement, m.confluenceVelocity);
  // The canopy's own equation of motion: tension − V = Mc(h)·ÿc (positive down).
  s.lineTension = air.velocityTension(m.confluenceDisplacement, m.confluenceVelocity) +
                  air.apparentMass(m.confluenceDisplacement) * m.confluenceAcceleration;
  closeEnergyLedger(system, initialKineticEnergy, s, air.kineticEnergy(m));
  // The sheaves take their share of the ambient's work too (the friction follows the gas force,
  // correction included, while it exceeds the seal's: wherever the piston advances).
  if (!system.friction().frictionless()) {
    const double share = -(1 - system.friction().reevingEfficiency()) * ambientWork;
    s.frictionWork += share;
    s.energyResidual -= share;
  }
}

namespace {

namespace odeint = boost::numeric::odeint;

/// The locked body's drop since the lock, its speed down over the ground, and the air's work.
using LockedState = std::array<double, 4>;
enum : std::size_t { kDrop, kSpeed, kDragWork, kWindWork };

/// Steps of a locked descent at most: it is smooth, a few hundred do.
constexpr long kMaxLockedSteps = 200000;
/// Rows of a locked descent at most: the interval widens past a thousand seconds.
constexpr double kMaxLockedRows = 1e6;

/// Follows the locked body from `from` (a row whose velocities are the common ones) a row every
/// `outputInterval` to the ground at `activationHeight` or to `maxTime`, its own instant first
/// when `startRow`; the impact's phase is `phase`. Sets run.impact and run.endReason.
void followLockedDescentAtAltitude(const AirAtAltitude& air, const Station& from, std::optional<double> activationHeight,
                                   double maxTime, double outputInterval, ImpactPhase phase, bool startRow,
                                   RunResult& run) {
  const ThreeMassSystem& system = air.system();
  const ThreeMassMotion& m = from.motion;
  const double initialKineticEnergy = air.kineticEnergy(run.history.front().motion);
  const GasState lockedGas = system.gas().stateAt(m.pistonDisplacement);  // the piston stays there
  const double ambientWork = from.gasWork - system.gas().stateAt(m.pistonDisplacement).work;
  const double bodyMass = system.payloadMass() + system.pistonMass();
  // Its drop to the ground: the payload's height at `from`.
  const double dropToGround = activationHeight ? *activationHeight + m.payloadDisplacement : std::numeric_limits<double>::infinity();
  const auto rates = [&](const LockedState& x, LockedState& dxdt, double) {
    const double yc = m.confluenceDisplacement + x[kDrop], v = x[kSpeed];
    dxdt[kDrop] = v;
    dxdt[kSpeed] = (system.suspendedWeight() - air.canopyDrag(yc, v) + 0.5 * air.apparentMassSlope(yc) * v * v) /
                   (bodyMass + air.apparentMass(yc));
    dxdt[kDragWork] = air.dragPower(yc, v);
    dxdt[kWindWork] = air.windPower(yc, v);
  };
  const auto rowAt = [&](double t, const LockedState& x) {
    LockedState r;
    rates(x, r, t);
    Station s = from;
    s.step = run.history.back().step + 1;
    s.time = t;
    s.timeStep = t - run.history.back().time;
    s.motion.pistonAcceleration = 0;
    s.motion.payloadDisplacement = m.payloadDisplacement - x[kDrop];
    s.motion.payloadVelocity = -x[kSpeed];
    s.motion.payloadAcceleration = -r[kSpeed];
    s.motion.confluenceDisplacement = m.confluenceDisplacement + x[kDrop];
    s.motion.confluenceVelocity = x[kSpeed];
    s.motion.confluenceAcceleration = r[kSpeed];
    s.dragWork = from.dragWork + x[kDragWork];
    setWindWork(system, windWorkOf(system, from) + x[kWindWork], s);
    completeAtAltitude(air, lockedGas, ambientWork, initialKineticEnergy, s);
    return s;
  };
  LockedState x{0, m.confluenceVelocity, 0, 0};
  if (startRow) run.history.push_back(rowAt(from.time, x));
  const double interval = std::max(outputInterval, (maxTime - from.time) / kMaxLockedRows);
  auto stepper = odeint::make_dense_output(1e-10, 1e-10, odeint::runge_kutta_dopri5<LockedState>());
  stepper.initialize(x, from.time, std::min(1e-3, std::max(maxTime - from.time, 1e-9)));
  long nextRow = 1;
  for (long pass = 0; pass < kMaxLockedSteps; ++pass) {
    const auto [t0, t1] = stepper.do_step(rates);
    const auto stateAt = [&](double t) {
      LockedState s;
      stepper.calc_state(t, s);
      return s;
    };
    std::optional<double> ground;
    if (stepper.current_state()[kDrop] >= dropToGround)
      ground = util::bisectBracket(t0, t1, [&](double t) { return stateAt(t)[kDrop] < dropToGround; }, 100,
                                   [](double t) { return 1e-15 * (1 + t); });
    const double end = std::min({t1, maxTime, ground.value_or(t1)});
    for (double t = from.time + static_cast<double>(nextRow) * interval; t < end; t = from.time + static_cast<double>(++nextRow) * interval)
      run.history.push_back(rowAt(t, stateAt(t)));
    if (ground && *ground <= maxTime) {
      run.history.push_back(rowAt(*ground, stateAt(*ground)));
      const double speed = run.history.back().motion.confluenceVelocity;
      run.impact = RunResult::Impact{*ground, speed, phase, "payload", speed};
      run.endReason = EndReason::Touchdown;
      return;
    }
    if (t1 >= maxTime) {
      run.history.push_back(rowAt(maxTime, stateAt(maxTime)));
      run.endReason = EndReason::MaxTime;
      return;
    }
  }
  run.endReason = EndReason::IterationLimit;
}

}  // namespace

void lockAndDescendAtAltitude(const AirAtAltitude& air, double activationHeight, double maxTime, double outputInterval,
                              RunResult& run) {
  const ThreeMassSystem& system = air.system();
  const Station atStroke = run.history.back();
  const ThreeMassMotion& m = atStroke.motion;
  const double mc = air.apparentMass(m.confluenceDisplacement);
  const double momentum = system.payloadMass() * m.payloadVelocity +
                          system.pistonMass() * (m.payloadVelocity + m.pistonVelocity) - mc * m.confluenceVelocity;
  const Station locked = lockedRow(atStroke, momentum / (system.payloadMass() + system.pistonMass() + mc),
                                   [&](const ThreeMassMotion& motion) { return air.kineticEnergy(motion); }, run);
  followLockedDescentAtAltitude(air, locked, activationHeight, maxTime, outputInterval, ImpactPhase::AfterStroke, true, run);
}

bool pistonStaysOnBottomStopAtAltitude(const AirAtAltitude& air, Formulation formulation) {
  const ThreeMassDynamics dynamics(air.system(), formulation);
  const double descent = air.steadyDescentSpeed();
  const double gas = air.system().gas().force(0) + air.ambientCorrection(0);
  const double tension0 = air.velocityTension(0, descent), mc = air.apparentMass(0);
  const double tension = tension0 + mc * dynamics.confluenceAccelerationWith(gas, tension0, mc);
  return dynamics.pistonAccelerationFor(gas, tension) < 0;
}

RunResult runOnBottomStopAtAltitude(const Scenario& scenario, const AirAtAltitude& air, bool stopsAtGround,
                                    double outputInterval) {
  const ThreeMassSystem& system = air.system();
  RunResult run = beginRun(scenario, system, "analytic", scenario.simulation.formulation);
  run.terminalVelocity = air.terminalVelocity();
  const double descentSpeed = air.steadyDescentSpeed();
  Station start;
  start.motion.payloadVelocity = -descentSpeed;
  start.motion.confluenceVelocity = descentSpeed;
  setWindWork(system, 0.0, start);
  completeAtAltitude(air, system.gas().stateAt(0), 0.0, air.kineticEnergy(start.motion), start);
  run.history.push_back(start);
  std::optional<double> ground;
  if (stopsAtGround && scenario.simulation.activationHeight) ground.emplace(*scenario.simulation.activationHeight);
  followLockedDescentAtAltitude(air, start, ground, scenario.simulation.maxTime, outputInterval, ImpactPhase::Retracting,
                                false, run);
  noteStallOnBottomStop(system, start, run);
  return run;
}

}  // namespace prsls
