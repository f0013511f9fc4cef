#include "prsls/physics/three_mass_rows.hpp"
#include "prsls/analytic/adaptive_scheme.hpp"

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdio>

#include "prsls/analytic/descent.hpp"
#include "prsls/numerics/dense_output.hpp"
#include "prsls/physics/three_mass_system.hpp"

namespace prsls {
namespace {

namespace odeint = boost::numeric::odeint;

/// y, ẏ, yp, ẏp, yc, ẏc and the drag's work (the ledger's one path-dependent term).
using StateVector = std::array<double, 7>;
enum : std::size_t { kY, kV, kYp, kVp, kYc, kVc, kDragWork };

/// s; rows of the locked descent after full stroke.
constexpr double kLockedOutputInterval = 1e-3;

struct Equations {
  const ThreeMassSystem& system;
  const ThreeMassDynamics& dynamics;

  void operator()(const StateVector& x, StateVector& dxdt, double /*t*/) const {
    const double force = system.gas().force(x[kY]);
    const double ac = dynamics.confluenceAcceleration(force, x[kVc]);
    dxdt[kY] = x[kV];
    dxdt[kV] = dynamics.pistonAcceleration(force, x[kVc], ac);
    dxdt[kYp] = x[kVp];
    dxdt[kVp] = dynamics.payloadAcceleration(force, x[kVc], ac);
    dxdt[kYc] = x[kVc];
    dxdt[kVc] = ac;
    dxdt[kDragWork] = system.parachute().dragPower(x[kVc]);
  }
};

/// "2.5e-08": a step size in a message.
std::string shortNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

}  // namespace

RunResult runAdaptive(const Scenario& scenario, const AdaptiveSettings& settings) {
  const ThreeMassSystem system(scenario);
  const ThreeMassDynamics dynamics(system, scenario.simulation.formulation);
  const Equations equations{system, dynamics};
  RunResult run = beginRun(scenario, system, "analytic", scenario.simulation.formulation);

  const double vt = system.terminalVelocity();
  StateVector x{0, 0, 0, -vt, 0, vt, 0};
  double initialKineticEnergy = 0;
  const auto stationAt = [&](const StateVector& state, double t) {
    StateVector rate;
    equations(state, rate, t);
    Station s;
    s.step = run.history.empty() ? 0 : run.history.back().step + 1;
    s.time = t;
    s.timeStep = run.history.empty() ? 0 : t - run.history.back().time;
    s.motion = {state[kY], state[kV], rate[kV], state[kYp], state[kVp], rate[kVp], state[kYc], state[kVc], rate[kVc]};
    fillMotionColumns(system, state[kY], s);
    s.lineTension = dynamics.lineTension(state[kVc], rate[kVc]);
    s.gasWork = s.pistonWork;
    s.dragWork = state[kDragWork];
    closeEnergyLedger(system, initialKineticEnergy, s);
    return s;
  };
  initialKineticEnergy = system.kineticEnergy(stationAt(x, 0).motion);
  run.history.push_back(stationAt(x, 0));

  auto stepper = odeint::make_dense_output(settings.absoluteTolerance, settings.relativeTolerance,
                                           odeint::runge_kutta_dopri5<StateVector>());
  const double maxTime = scenario.simulation.maxTime, stroke = scenario.retractor.stroke;
  const std::optional<double>& ground = scenario.simulation.activationHeight;
  stepper.initialize(x, 0.0, std::min(1e-3, maxTime));
  StateVector at;
  const auto stateAt = [&](double t) {
    stepper.calc_state(t, at);
    return at;
  };
  /// The time in [lo, hi] where `value` (of the dense state) crosses zero going from ≤ 0 to > 0.
  const auto locate = [&](double lo, double hi, auto value) {
    for (int i = 0; i < 100 && hi - lo > 1e-15 * (1 + hi); ++i) {
      const double mid = (lo + hi) / 2;
      (value(stateAt(mid), mid) > 0 ? hi : lo) = mid;
    }
    return hi;
  };
  run.endReason = EndReason::MaxTime;
  // Each pass is one accepted step; the bound guards against a step size collapsing.
  // Tustin takes about 90 steps and the stiffest plausible retractor a few thousand; a budget
  // 200,000 steps deep bounds a run (and its history) at seconds and about 100 MB.
  constexpr long kMaxSteps = 200000;
  bool ended = false;
  for (long pass = 0; pass < kMaxSteps && !ended; ++pass) {
    const auto [t0, t1] = stepper.do_step(equations);
    const StateVector x0 = stateAt(t0), x1 = stepper.current_state();
    StateVector rate0, rate1;
    equations(x0, rate0, t0);
    equations(x1, rate1, t1);
    double tEnd = std::min(t1, maxTime);
    EndReason reason = t1 >= maxTime ? EndReason::MaxTime : EndReason::FullStroke;
    bool ends = t1 >= maxTime;
    if (x1[kY] >= stroke) {
      const double t = locate(t0, t1, [&](const StateVector& s, double) { return s[kY] - stroke; });
      if (t <= tEnd) tEnd = t, reason = EndReason::FullStroke, ends = true;
    }
    if (x1[kV] < 0 && x0[kV] >= 0) {  // the piston turns back: it cannot reach full stroke
      const double t = locate(t0, t1, [&](const StateVector& s, double) { return -s[kV]; });
      if (t < tEnd) tEnd = t, reason = EndReason::Stalled, ends = true;
    }
    if (ground && -x1[kYp] >= *ground) {
      const double t = locate(t0, t1, [&](const StateVector& s, double) { return -s[kYp] - *ground; });
      if (t <= tEnd) tEnd = t, reason = EndReason::Touchdown, ends = true;
    }
    // The payload's least speed inside the step, on the dense output: a row there, unless the
    // run ends in this step before it (then it is no part of the run).
    const auto payloadAt = [&](double t) {
      const StateVector s = stateAt(t);
      StateVector r;
      equations(s, r, t);
      return numerics::Kinematic{s[kYp], s[kVp], r[kVp]};
    };
    if (const auto tMin = numerics::timeOfLeastSpeed(t0, {x0[kYp], x0[kVp], rate0[kVp]}, t1,
                                                     {x1[kYp], x1[kVp], rate1[kVp]}, payloadAt);
        tMin && (ends ? *tMin < tEnd : *tMin < maxTime)) {
      run.history.push_back(stationAt(stateAt(*tMin), *tMin));
      run.noteLeastPayloadSpeed({*tMin, std::abs(run.history.back().motion.payloadVelocity),
                                 -run.history.back().motion.payloadDisplacement});
    }
    if (!ends) {
      run.history.push_back(stationAt(x1, t1));
      continue;
    }
    const Station last = stationAt(tEnd == t1 ? x1 : stateAt(tEnd), tEnd);
    run.history.push_back(last);
    run.endReason = reason;
    if (reason == EndReason::Stalled) {
      RunResult::Stall stall;
      stall.time = last.time;
      stall.pistonDisplacement = last.motion.pistonDisplacement;
      stall.targetDisplacement = stroke;
      stall.pistonForce = last.gasForce;
      stall.lineTension = last.lineTension;
      stall.iterations = pass + 1;
      stall.establishedBy = "the piston's velocity relative to the cylinder reaches zero short of the stroke, "
                            "its acceleration pointing back into the cylinder";
      run.stall = stall;
    }
    if (reason == EndReason::Touchdown)
      run.impact = RunResult::Impact{last.time, std::abs(last.motion.payloadVelocity), ImpactPhase::Retracting};
    if (reason == EndReason::FullStroke && ground)
      lockAndDescend(system, *ground, maxTime, kLockedOutputInterval, run);
    ended = true;
  }
  if (!ended) {
    const Station& last = run.history.back();
    run.endReason = EndReason::IterationLimit;
    run.iterationLimit = RunResult::IterationLimit{
        "the adaptive scheme's Dormand-Prince steps", kMaxSteps, last.time, last.motion.pistonDisplacement,
        "the error control held the step to " + shortNumber(last.timeStep) + " s (a stiff model: a very light piston?)"};
  }
  return run;
}

}  // namespace prsls
