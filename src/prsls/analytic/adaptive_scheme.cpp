#include "prsls/analytic/adaptive_scheme.hpp"

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <utility>
#include <stdexcept>

#include "prsls/results/detail/three_mass_rows.hpp"
#include "prsls/util/bracket.hpp"
#include "prsls/analytic/detail/altitude.hpp"
#include "prsls/analytic/detail/descent.hpp"
#include "prsls/numerics/dense_output.hpp"
#include "prsls/physics/three_mass_system.hpp"

namespace prsls {
namespace {

namespace odeint = boost::numeric::odeint;

bool atAltitude(const Scenario& scenario) { return scenario.environment.density == DensityReference::Altitude; }

/// y, ẏ, yp, ẏp, yc, ẏc and the air's work (the ledger's path-dependent terms): the drag's, a
/// vertical wind's and, with the air read at altitude, the ambient's on the piston beyond the
/// gas law's (each identically zero without its cause, so the step control sees what it saw
/// without it).
using StateVector = std::array<double, 9>;
enum : std::size_t { kY, kV, kYp, kVp, kYc, kVc, kDragWork, kWindWork, kAmbientWork };

/// s; rows of the locked descent after full stroke.
constexpr double kLockedOutputInterval = 1e-3;

struct Equations {
  const ThreeMassSystem& system;
  const ThreeMassDynamics& dynamics;
  const AirAtAltitude* air = nullptr;  ///< the air at altitude (analytic/detail/altitude.hpp), or none

  void operator()(const StateVector& x, StateVector& dxdt, double /*t*/) const {
    evaluate(x, dxdt);
  }
  /// The rates at `x`; returns the gas's pressure ratio there (what a row's gas state needs).
  double evaluate(const StateVector& x, StateVector& dxdt) const {
    const double pressureRatio = system.gas().pressureRatio(x[kY]);
    if (air) return evaluateAtAltitude(x, dxdt, pressureRatio);
    const double force = system.gas().forceAtPressureRatio(pressureRatio);
    const double ac = dynamics.confluenceAcceleration(force, x[kVc]);
    dxdt[kY] = x[kV];
    dxdt[kV] = dynamics.pistonAcceleration(force, x[kVc], ac);
    dxdt[kYp] = x[kVp];
    dxdt[kVp] = dynamics.payloadAcceleration(force, x[kVc], ac);
    dxdt[kYc] = x[kVc];
    dxdt[kVc] = ac;
    dxdt[kDragWork] = system.canopyDragPower(x[kVc]);
    dxdt[kWindWork] = system.windPower(x[kVc]);
    dxdt[kAmbientWork] = 0;
    return pressureRatio;
  }
  /// The same with the canopy's drag and air, and the cylinder's ambient, at their heights.
  double evaluateAtAltitude(const StateVector& x, StateVector& dxdt, double pressureRatio) const {
    const double force = system.gas().forceAtPressureRatio(pressureRatio) + air->ambientCorrection(x[kYp]);
    const double velocityTension = air->velocityTension(x[kYc], x[kVc]), apparentMass = air->apparentMass(x[kYc]);
    const double ac = dynamics.confluenceAccelerationWith(force, velocityTension, apparentMass);
    const double tension = velocityTension + apparentMass * ac;
    dxdt[kY] = x[kV];
    dxdt[kV] = dynamics.pistonAccelerationFor(force, tension);
    dxdt[kYp] = x[kVp];
    dxdt[kVp] = dynamics.payloadAccelerationFor(force, tension);
    dxdt[kYc] = x[kVc];
    dxdt[kVc] = ac;
    dxdt[kDragWork] = air->dragPower(x[kYc], x[kVc]);
    dxdt[kWindWork] = air->windPower(x[kYc], x[kVc]);
    dxdt[kAmbientWork] = air->ambientPower(x[kYp], x[kV]);
    return pressureRatio;
  }
};

/// The equations as the stepper calls them, keeping the last evaluation: Dormand-Prince's last
/// stage of an accepted step is the rates at its end, which the rows need again.
struct RememberingEquations {
  const Equations& equations;
  StateVector lastState{}, lastRate{};
  double lastPressureRatio = 1;
  void operator()(const StateVector& x, StateVector& dxdt, double /*t*/) {
    lastPressureRatio = equations.evaluate(x, dxdt);
    lastState = x;
    lastRate = dxdt;
  }
  /// The rates at `x`, and the gas's pressure ratio: the last evaluation's when it was there.
  double ratesAt(const StateVector& x, StateVector& dxdt) const {
    if (!(x == lastState)) return equations.evaluate(x, dxdt);
    dxdt = lastRate;
    return lastPressureRatio;
  }
};

/// "2.5e-08": a step size in a message.
std::string shortNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

/// Where and why a run ends inside a step, if it does.
struct StepEnd {
  double time = 0;
  EndReason reason = EndReason::MaxTime;
  bool ends = false;
};

/// One accepted step: its end state and rates, the instants inside it where something that
/// ends a run happens (located on the dense output) and the payload's least speed there.
struct Step {
  long pass = 0;
  double t1 = 0;
  StateVector end{}, endRate{};
  double endPressureRatio = 1;
  std::optional<double> fullStroke, turnBack, ground, leastSpeed;

  /// The end of a run that stops at the ground (`withGround`) or goes on past it, given
  /// max_time. Full stroke and ground contact at one instant: full stroke (the lock first).
  StepEnd endFor(bool withGround, double maxTime) const {
    StepEnd e{std::min(t1, maxTime), t1 >= maxTime ? EndReason::MaxTime : EndReason::FullStroke, t1 >= maxTime};
    if (fullStroke && *fullStroke <= e.time) e = {*fullStroke, EndReason::FullStroke, true};
    if (turnBack && *turnBack < e.time) e = {*turnBack, EndReason::Stalled, true};
    if (withGround && ground && *ground <= e.time) e = {*ground, EndReason::Touchdown, true};
    return e;
  }
};

/// The adaptive scheme's integration. One integration can feed two runs: the steps do not
/// depend on where the ground is, so the run that stops at the ground is the one that goes
/// on past it up to the step that reaches the ground, and ends inside that step.
class AdaptiveIntegration {
public:
  AdaptiveIntegration(const Scenario& scenario, const AdaptiveSettings& settings)
      : scenario_(scenario),
        system_(scenario),
        dynamics_(system_, scenario.simulation.formulation),
        air_(atAltitude(scenario) ? std::optional<AirAtAltitude>(std::in_place, scenario, system_) : std::nullopt),
        equations_{system_, dynamics_, air_ ? &*air_ : nullptr},
        stepper_(odeint::make_dense_output(settings.absoluteTolerance, settings.relativeTolerance,
                                           odeint::runge_kutta_dopri5<StateVector>())) {}

  /// Integrates to the end of `primary`, which the ground ends when `primaryStopsAtGround`.
  /// `toGround`, when given, receives the run that stops at the ground, forked from `primary`
  /// at the step that ends it.
  void integrate(RunResult& primary, bool primaryStopsAtGround, RunResult* toGround) {
    const double descent = air_ ? air_->steadyDescentSpeed() : system_.steadyDescentSpeed();
    StateVector x{0, 0, 0, -descent, 0, descent, 0, 0, 0};
    StateVector rate;
    const double pressureRatio = equations_.evaluate(x, rate);
    const ThreeMassMotion start = stationAt(x, rate, pressureRatio, 0, primary).motion;
    initialKineticEnergy_ = air_ ? air_->kineticEnergy(start) : system_.kineticEnergy(start);
    primary.history.reserve(128);  // a Tustin run takes about 90 steps; more grow as they come
    primary.history.push_back(stationAt(x, rate, pressureRatio, 0, primary));

    const double maxTime = scenario_.simulation.maxTime, stroke = scenario_.retractor.stroke;
    const std::optional<double>& ground = scenario_.simulation.activationHeight;
    stepper_.initialize(x, 0.0, std::min(1e-3, maxTime));
    /// The time in [lo, hi] where `value` (of the dense state) crosses zero going from ≤ 0 to > 0.
    const auto locate = [&](double lo, double hi, auto value) {
      return util::bisectBracket(lo, hi, [&](double t) { return !(value(stateAt(t)) > 0); }, 100,
                                 [](double t) { return 1e-15 * (1 + t); });
    };
    StateVector previousEnd = x, previousRate = rate;
    bool forked = toGround == nullptr;
    primary.endReason = EndReason::MaxTime;
    // Each pass is one accepted step; the bound guards against a step size collapsing.
    // Tustin takes about 90 steps and the stiffest plausible retractor a few thousand; a budget
    // 200,000 steps deep bounds a run (and its history) at seconds and about 100 MB.
    RememberingEquations stepped{equations_};
    for (long pass = 0; pass < kMaxSteps; ++pass) {
      Step step;
      step.pass = pass;
      const auto [t0, t1] = stepper_.do_step(std::ref(stepped));
      step.t1 = t1;
      // The step starts where the last one ended (the stepper's own state), at its rates.
      const StateVector x0 = previousEnd, rate0 = previousRate;
      step.end = stepper_.current_state();
      step.endPressureRatio = stepped.ratesAt(step.end, step.endRate);
      previousEnd = step.end;
      previousRate = step.endRate;
      const StateVector& x1 = step.end;
      if (x1[kY] >= stroke) step.fullStroke = locate(t0, t1, [&](const StateVector& s) { return s[kY] - stroke; });
      if (x1[kV] < 0 && x0[kV] >= 0)  // the piston turns back: it cannot reach full stroke
        step.turnBack = locate(t0, t1, [&](const StateVector& s) { return -s[kV]; });
      if (ground && -x1[kYp] >= *ground)
        step.ground = locate(t0, t1, [&](const StateVector& s) { return -s[kYp] - *ground; });
      const auto payloadAt = [&](double t) {
        const StateVector s = stateAt(t);
        StateVector r;
        equations_(s, r, t);
        return numerics::Kinematic{s[kYp], s[kVp], r[kVp]};
      };
      step.leastSpeed = numerics::timeOfLeastSpeed(t0, {x0[kYp], x0[kVp], rate0[kVp]}, t1,
                                                   {x1[kYp], x1[kVp], step.endRate[kVp]}, payloadAt);
      if (!forked) {
        if (const StepEnd end = step.endFor(true, maxTime); end.ends) {
          *toGround = primary;  // the two share every row before this step
          addStep(*toGround, end, step, true);
          forked = true;
        }
      }
      if (addStep(primary, step.endFor(primaryStopsAtGround, maxTime), step, primaryStopsAtGround)) return;
    }
    const Station& last = primary.history.back();
    primary.endReason = EndReason::IterationLimit;
    primary.iterationLimit = RunResult::IterationLimit{
        "the adaptive scheme's Dormand-Prince steps", kMaxSteps, last.time, last.motion.pistonDisplacement,
        "the error control held the step to " + shortNumber(last.timeStep) + " s (a stiff model: a very light piston?)"};
    if (!forked) *toGround = primary;
  }

  const ThreeMassSystem& system() const { return system_; }
  /// The run's steady descent through the air: at the canopy's height with the air at altitude.
  double terminalVelocity() const { return air_ ? air_->terminalVelocity() : system_.terminalVelocity(); }

private:
  static constexpr long kMaxSteps = 200000;

  StateVector stateAt(double t) const {
    StateVector s;
    stepper_.calc_state(t, s);
    return s;
  }

  /// The row at `state`, with its rates and the gas's pressure ratio there.
  Station stationAt(const StateVector& state, const StateVector& rate, double pressureRatio, double t,
                    const RunResult& run) const {
    Station s;
    s.step = run.history.empty() ? 0 : run.history.back().step + 1;
    s.time = t;
    s.timeStep = run.history.empty() ? 0 : t - run.history.back().time;
    s.motion = {state[kY], state[kV], rate[kV], state[kYp], state[kVp], rate[kVp], state[kYc], state[kVc], rate[kVc]};
    if (air_) {
      s.dragWork = state[kDragWork];
      setWindWork(system_, state[kWindWork], s);
      completeAtAltitude(*air_, system_.gas().stateAt(state[kY], pressureRatio), state[kAmbientWork], initialKineticEnergy_, s);
      return s;
    }
    fillMotionColumns(system_, system_.gas().stateAt(state[kY], pressureRatio), s);
    s.lineTension = dynamics_.lineTension(state[kVc], rate[kVc]);
    s.gasWork = s.pistonWork;
    s.dragWork = state[kDragWork];
    setWindWork(system_, state[kWindWork], s);
    closeEnergyLedger(system_, initialKineticEnergy_, s);
    return s;
  }
  Station stationAt(const StateVector& state, double t, const RunResult& run) const {
    StateVector rate;
    const double pressureRatio = equations_.evaluate(state, rate);
    return stationAt(state, rate, pressureRatio, t, run);
  }

  /// Adds an accepted step's rows to `run`, which ends at `end` or goes on; true when it ends.
  /// A run `toGround` that reaches full stroke in this step locks and descends to the ground.
  bool addStep(RunResult& run, const StepEnd& end, const Step& step, bool toGround) const {
    const double maxTime = scenario_.simulation.maxTime;
    const std::optional<double>& ground = scenario_.simulation.activationHeight;
    // The payload's least speed inside the step is a row, unless the run ends in this step
    // before it (then it is no part of the run).
    if (step.leastSpeed && (end.ends ? *step.leastSpeed < end.time : *step.leastSpeed < maxTime)) {
      run.history.push_back(stationAt(stateAt(*step.leastSpeed), *step.leastSpeed, run));
      run.noteLeastPayloadSpeed({*step.leastSpeed, std::abs(run.history.back().motion.payloadVelocity),
                                 -run.history.back().motion.payloadDisplacement});
    }
    if (!end.ends) {
      run.history.push_back(stationAt(step.end, step.endRate, step.endPressureRatio, step.t1, run));
      return false;
    }
    run.history.push_back(end.time == step.t1 ? stationAt(step.end, step.endRate, step.endPressureRatio, end.time, run)
                                              : stationAt(stateAt(end.time), end.time, run));
    const Station& last = run.history.back();
    run.endReason = end.reason;
    if (end.reason == EndReason::Stalled) {
      RunResult::Stall stall;
      stall.time = last.time;
      stall.pistonDisplacement = last.motion.pistonDisplacement;
      stall.targetDisplacement = scenario_.retractor.stroke;
      stall.pistonForce = last.gasForce;
      stall.lineTension = last.lineTension;
      stall.holdingForce = system_.mechanicalAdvantage() * last.lineTension + system_.pistonWeight();
      stall.iterations = step.pass + 1;
      stall.establishedBy = "the piston's velocity relative to the cylinder reaches zero short of the stroke, "
                            "its acceleration pointing back into the cylinder";
      run.stall = stall;
    }
    if (end.reason == EndReason::Touchdown)
      run.impact = RunResult::Impact{last.time, std::abs(last.motion.payloadVelocity), ImpactPhase::Retracting, "payload",
                                     std::abs(last.motion.payloadVelocity)};
    if (end.reason == EndReason::FullStroke && toGround && ground) {
      if (air_)
        lockAndDescendAtAltitude(*air_, *ground, maxTime, kLockedOutputInterval, run);
      else
        lockAndDescend(system_, *ground, maxTime, kLockedOutputInterval, run);
    }
    return true;
  }

  using Stepper = decltype(odeint::make_dense_output(1.0, 1.0, odeint::runge_kutta_dopri5<StateVector>()));
  const Scenario& scenario_;
  ThreeMassSystem system_;
  ThreeMassDynamics dynamics_;
  std::optional<AirAtAltitude> air_;  // before equations_, which point at it
  Equations equations_;
  Stepper stepper_;
  double initialKineticEnergy_ = 0;
};

}  // namespace

RunResult runAdaptive(const Scenario& scenario, const AdaptiveSettings& settings) {
  if (atAltitude(scenario)) {
    const ThreeMassSystem system(scenario);
    const AirAtAltitude air(scenario, system);
    if (pistonStaysOnBottomStopAtAltitude(air, scenario.simulation.formulation))
      return runOnBottomStopAtAltitude(scenario, air, true, kLockedOutputInterval);
  } else if (const ThreeMassSystem system(scenario); pistonStaysOnBottomStop(system, scenario.simulation.formulation)) {
    return runOnBottomStop(scenario, system, true, kLockedOutputInterval);
  }
  AdaptiveIntegration integration(scenario, settings);
  RunResult run = beginRun(scenario, integration.system(), "analytic", scenario.simulation.formulation);
  run.terminalVelocity = integration.terminalVelocity();
  integration.integrate(run, true, nullptr);
  return run;
}

GroundRuns runAdaptiveToGroundAndPast(const Scenario& scenario, const AdaptiveSettings& settings) {
  if (!scenario.simulation.activationHeight)
    throw std::invalid_argument("runAdaptiveToGroundAndPast needs an activation height");
  if (atAltitude(scenario))
    throw std::invalid_argument("with the air read at altitude no run past the ground stands for the run to it");
  GroundRuns runs;
  if (const ThreeMassSystem system(scenario); pistonStaysOnBottomStop(system, scenario.simulation.formulation)) {
    runs.toGround = runOnBottomStop(scenario, system, true, kLockedOutputInterval);
    runs.pastGround = runOnBottomStop(scenario, system, false, kLockedOutputInterval);
    return runs;
  }
  AdaptiveIntegration integration(scenario, settings);
  runs.pastGround = beginRun(scenario, integration.system(), "analytic", scenario.simulation.formulation);
  integration.integrate(runs.pastGround, false, &runs.toGround.emplace());
  return runs;
}

}  // namespace prsls
