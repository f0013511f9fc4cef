#include "prsls/analytic/detail/landing.hpp"

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <functional>

#include "prsls/physics/landing_pad.hpp"
#include "prsls/results/detail/landing_recorder.hpp"
#include "prsls/results/detail/three_mass_rows.hpp"
#include "prsls/util/bracket.hpp"

namespace prsls {
namespace {

namespace odeint = boost::numeric::odeint;

/// yp, ẏp, y, ẏ, yc, ẏc, the bag's gas mass, and the drag's and the pad's work.
using LandingState = std::array<double, 9>;
enum : std::size_t { kYp, kVp, kY, kV, kYc, kVc, kBag, kDragWork, kPadWork };

enum class PistonHold { Free, TopStop, BottomStop };

/// A step's accelerations and the pad's push at a state.
struct Rates {
  double payload = 0, piston = 0, canopy = 0, padForce = 0, gasForce = 0, bagRate = 0;
};

/// At most this many accepted steps or events in a landing: an airbag that bounces for the
/// whole follow takes a few thousand.
constexpr long kMaxLandingSteps = 400000;

class Landing {
public:
  Landing(const Scenario& scenario, const ThreeMassSystem& system, RunResult& run)
      : scenario_(scenario), system_(system), pad_(scenario.landing, scenario.environment.ambientPressure,
                                                     scenario.environment.airTemperature),
        run_(run),
        stepper_(odeint::make_dense_output(1e-12, 1e-10, odeint::runge_kutta_dopri5<LandingState>())) {}

  void follow();

private:
  Rates ratesAt(const LandingState& x) const;
  void derivatives(const LandingState& x, LandingState& dxdt) const;
  LandingState stateAt(double t) const {
    LandingState s;
    stepper_.calc_state(t, s);
    return s;
  }
  LandingRecorder::Kinematics kinematicsAt(const LandingState& x) const {
    return {contactYp_ - x[kYp], x[kVp], ratesAt(x).payload};
  }
  Station stationAt(const LandingState& x, double t) const;
  void addRow(const LandingState& x, double t) { run_.history.push_back(stationAt(x, t)); }
  /// Locks the piston on a stop (inelastic: the momentum of piston and payload kept).
  void lock(LandingState& x, PistonHold hold);

  const Scenario& scenario_;
  const ThreeMassSystem& system_;
  LandingPadLaw pad_;
  RunResult& run_;
  using Stepper = decltype(odeint::make_dense_output(1.0, 1.0, odeint::runge_kutta_dopri5<LandingState>()));
  Stepper stepper_;
  PadState padState_;
  PistonHold hold_ = PistonHold::Free;
  double contactYp_ = 0, impactWork_ = 0, initialKineticEnergy_ = 0;
  std::size_t padChannel_ = 0;
};

Rates Landing::ratesAt(const LandingState& x) const {
  Rates r;
  PadState state = padState_;
  state.bagGasMass = x[kBag];
  const double crush = contactYp_ - x[kYp];
  r.padForce = pad_.force(crush, -x[kVp], state);
  r.bagRate = pad_.bagMassRate(crush, state);
  r.gasForce = system_.gas().force(x[kY]);
  const Parachute& canopy = system_.parachute();
  r.canopy = -canopy.drag(x[kVc]) / canopy.apparentMass();
  if (hold_ != PistonHold::Free) {
    r.payload = (r.padForce - system_.suspendedWeight()) / (system_.payloadMass() + system_.pistonMass());
    return r;
  }
  const double drive = system_.drivingForce(r.gasForce);
  r.payload = (r.padForce - drive - system_.payloadWeight()) / system_.payloadMass();
  r.piston = (drive - system_.pistonWeight()) / system_.pistonMass() - r.payload;
  return r;
}

void Landing::derivatives(const LandingState& x, LandingState& dxdt) const {
  const Rates r = ratesAt(x);
  dxdt[kYp] = x[kVp];
  dxdt[kVp] = r.payload;
  dxdt[kY] = hold_ == PistonHold::Free ? x[kV] : 0.0;
  dxdt[kV] = hold_ == PistonHold::Free ? r.piston : 0.0;
  dxdt[kYc] = x[kVc];
  dxdt[kVc] = r.canopy;
  dxdt[kBag] = r.bagRate;
  dxdt[kDragWork] = system_.parachute().dragPower(x[kVc]);
  dxdt[kPadWork] = r.padForce * x[kVp];
}

Station Landing::stationAt(const LandingState& x, double t) const {
  const Rates r = ratesAt(x);
  Station s;
  s.step = run_.history.back().step + 1;
  s.time = t;
  s.timeStep = t - run_.history.back().time;
  s.motion = {x[kY], x[kV], hold_ == PistonHold::Free ? r.piston : 0.0, x[kYp], x[kVp], r.payload, x[kYc], x[kVc], r.canopy};
  fillMotionColumns(system_, system_.gas().stateAt(x[kY]), s);
  s.lineTension = 0;
  s.suspensionTension = 0;
  s.gasWork = s.pistonWork;
  s.dragWork = x[kDragWork];
  s.impactWork = impactWork_;
  s.extensionWork = run_.history.back().extensionWork;
  s.extensionWork[padChannel_] = x[kPadWork];
  PadState state = padState_;
  state.bagGasMass = x[kBag];
  const double crush = contactYp_ - x[kYp];
  s.declaredValues = run_.history.back().declaredValues;
  const std::size_t first = run_.declaredColumns.size() - 3;
  s.declaredValues[first] = crush;
  s.declaredValues[first + 1] = r.padForce;
  s.declaredValues[first + 2] = pad_.bagGaugePressure(crush, state);
  s.pistonLocked = hold_ != PistonHold::Free;
  closeEnergyLedger(system_, initialKineticEnergy_, s);
  return s;
}

void Landing::lock(LandingState& x, PistonHold hold) {
  const double mp = system_.payloadMass(), mq = system_.pistonMass();
  const auto energy = [&](const LandingState& s) {
    ThreeMassMotion m;
    m.pistonVelocity = s[kV];
    m.payloadVelocity = s[kVp];
    m.confluenceVelocity = s[kVc];
    return system_.kineticEnergy(m);
  };
  const double before = energy(x);
  x[kVp] = (mq * (x[kVp] + x[kV]) + mp * x[kVp]) / (mp + mq);
  x[kV] = 0;
  if (hold == PistonHold::TopStop) x[kY] = system_.stroke();
  if (hold == PistonHold::BottomStop) x[kY] = 0;
  impactWork_ -= before - energy(x);
  hold_ = hold;
}

void Landing::follow() {
  const Station contact = run_.history.back();
  initialKineticEnergy_ = contact.kineticEnergy - contact.energyResidual - totalWork(contact);
  impactWork_ = contact.impactWork;
  contactYp_ = contact.motion.payloadDisplacement;
  // The ledger's new channel and the landing's columns, zero before contact.
  padChannel_ = run_.extensionChannels.size();
  run_.extensionChannels.push_back("pad");
  run_.declaredColumns.push_back({"pad_crush", units::Dimension::Length});
  run_.declaredColumns.push_back({"pad_force", units::Dimension::Force});
  run_.declaredColumns.push_back({"bag_gauge_pressure", units::Dimension::Pressure});
  for (Station& s : run_.history) {
    s.extensionWork.resize(run_.extensionChannels.size(), 0.0);
    s.declaredValues.resize(run_.declaredColumns.size(), 0.0);
  }
  padState_ = pad_.initialState(-contact.motion.payloadVelocity);
  const ThreeMassMotion& m = contact.motion;
  LandingState x{m.payloadDisplacement, m.payloadVelocity, m.pistonDisplacement, m.pistonVelocity,
                 m.confluenceDisplacement, m.confluenceVelocity, padState_.bagGasMass, contact.dragWork, 0.0};
  const double stroke = system_.stroke();
  if (contact.pistonLocked) hold_ = m.pistonDisplacement >= stroke ? PistonHold::TopStop : PistonHold::BottomStop;
  if (!scenario_.simulation.valveOpens && hold_ == PistonHold::Free) {
    lock(x, PistonHold::BottomStop);
    x[kY] = m.pistonDisplacement;  // where it is: the valve never opened
  }
  const double t0 = contact.time, end = t0 + scenario_.landing.followFor;
  // The contact speed is the payload's entering the pad (after a never-opened valve's piston joined it).
  LandingRecorder recorder(t0, -x[kVp], system_.gravity(), pad_.usableStroke(), m.payloadAcceleration);
  addRow(x, t0);  // after the lines are cut: the payload's acceleration is the pad's
  const char* endedBy = "follow_for";
  auto equations = [this](const LandingState& s, LandingState& d, double) { derivatives(s, d); };
  stepper_.initialize(x, t0, 1e-4);
  const double usable = pad_.usableStroke();
  for (long pass = 0; pass < kMaxLandingSteps; ++pass) {
    const std::pair<double, double> interval = stepper_.do_step(equations);
    const double a = interval.first, b = interval.second;
    double stepEnd = std::min(b, end);
    LandingState x0 = stateAt(a), x1 = stateAt(stepEnd);
    // The events of the step, each a witness that is positive before it; the first wins.
    enum Event { None, Stroke, Bottom, Release, Turn, Kink, Contact, Vent } first = None;
    double firstTime = stepEnd;
    const auto watch = [&](Event e, auto witness) {
      if (!(witness(x0) > 0) || witness(x1) > 0) return;
      const double at = util::bisectTime(a, stepEnd, [&](double t) { return witness(stateAt(t)) > 0; });
      if (at < firstTime || (first == None && at <= firstTime)) first = e, firstTime = at;
    };
    const auto crush = [&](const LandingState& s) { return contactYp_ - s[kYp]; };
    if (hold_ == PistonHold::Free) {
      watch(Stroke, [&](const LandingState& s) { return stroke - s[kY]; });
      watch(Bottom, [&](const LandingState& s) { return s[kY]; });
    }
    if (pad_.kind() == LandingPad::Honeycomb && !padState_.plateauSpent)
      watch(Turn, [&](const LandingState& s) { return -s[kVp]; });
    // The pad's law changes where it bottoms out and where the payload leaves or meets the ground.
    watch(Kink, [&](const LandingState& s) { return usable - crush(s); });
    watch(Kink, [&](const LandingState& s) { return crush(s) - usable; });
    watch(Contact, [&](const LandingState& s) { return crush(s); });
    watch(Contact, [&](const LandingState& s) { return -crush(s); });
    if (pad_.ventMayBurst(padState_))
      watch(Vent, [&](const LandingState& s) {
        PadState state = padState_;
        state.bagGasMass = s[kBag];
        return -pad_.ventBurstWitness(crush(s), state);
      });
    const LandingState atEnd = first == None ? x1 : stateAt(firstTime);
    const auto dense = [&](double t) { return kinematicsAt(stateAt(t)); };
    if (const std::optional<double> rest = recorder.addStretch(a, firstTime, dense)) {
      addRow(stateAt(*rest), *rest);
      endedBy = "rest";
      break;
    }
    addRow(atEnd, firstTime);
    if (first == None) {
      if (stepEnd >= end) break;
      continue;
    }
    LandingState next = atEnd;
    switch (first) {
      case Stroke: lock(next, PistonHold::TopStop); break;
      case Bottom: lock(next, PistonHold::BottomStop); break;
      case Turn: {
        padState_.plateauSpent = true;
        if (!(ratesAt(next).payload > 0)) {  // back down into a honeycomb that holds: at rest
          recorder.holdFrom(firstTime);
          endedBy = "rest";
        }
        break;
      }
      case Vent: padState_.ventOpen = true; break;
      default: break;
    }
    if (std::string(endedBy) == "rest") break;
    if (first == Stroke || first == Bottom) addRow(next, firstTime);  // the lock's jump in speed shows
    if (firstTime >= end) break;
    stepper_.initialize(next, firstTime, std::max(1e-9, (b - a) / 4));
  }
  const Station& last = run_.history.back();
  run_.landing = recorder.finish(-last.extensionWork[padChannel_], endedBy);
}

}  // namespace

void followLanding(const Scenario& scenario, const ThreeMassSystem& system, RunResult& run) {
  if (!scenario.landing.followed() || run.endReason != EndReason::Touchdown || run.history.empty()) return;
  Landing(scenario, system, run).follow();
}

}  // namespace prsls
