#include "prsls/analytic/detail/landing.hpp"

#include <Eigen/Dense>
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

/// yp, ẏp, y, ẏ, yc, ẏc, the bag's gas mass, and the drag's, the pad's and a vertical wind's
/// work (identically zero in still air, so the step control sees what it saw without it).
using LandingState = std::array<double, 10>;
enum : std::size_t { kYp, kVp, kY, kV, kYc, kVc, kBag, kDragWork, kPadWork, kWindWork };

enum class PistonHold { Free, TopStop, BottomStop };

/// The lines after contact: cut (the canopy released), taut (pulling) or slack.
enum class Lines { Cut, Taut, Slack };

/// A step's accelerations, the line's tension and the pad's push at a state.
struct Rates {
  double payload = 0, piston = 0, canopy = 0, tension = 0, padForce = 0, gasForce = 0, bagRate = 0;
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
        stepper_(odeint::make_dense_output(1e-12, 1e-10, odeint::runge_kutta_dopri5<LandingState>())) {
    // ½·Mp·ẏp² + ½·Mpist·(ẏp + ẏ)² + ½·Mc·ẏc².
    const double mp = system.payloadMass(), mq = system.pistonMass(), mc = system.parachute().apparentMass();
    Eigen::Matrix3d mass;
    mass << mp + mq, mq, 0, mq, mq, 0, 0, 0, mc;
    massInverse_ = mass.inverse();
    lines_ = scenario.landing.canopyRelease == CanopyRelease::None ? Lines::Taut : Lines::Cut;
  }

  void follow();

private:
  Rates ratesAt(const LandingState& x) const { return ratesAt(x, hold_); }
  /// The rates with the piston held as `hold` says (a piston on its bottom stop is released
  /// where, free, it would rise).
  Rates ratesAt(const LandingState& x, PistonHold hold) const;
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
  /// The constraints in force, as rows over the velocities (ẏp, ẏ, ẏc): the taut line
  /// ẏp − N·ẏ + ẏc = 0 (its multiplier is the line's tension) and the locked piston ẏ = 0.
  std::vector<Eigen::RowVector3d> constraintRows(PistonHold hold) const;
  std::vector<Eigen::RowVector3d> constraintRows() const { return constraintRows(hold_); }
  /// The inelastic impulse onto the constraints in force (a lock, a line jerking taut): the
  /// velocities' mass-weighted projection, which keeps the momentum the constraints allow; its
  /// loss of kinetic energy goes to the ledger's impact channel.
  void project(LandingState& x);
  /// Locks the piston on a stop.
  void lock(LandingState& x, PistonHold hold);
  /// The line goes slack at `x`: its slack is measured from here, growing.
  void slackenAt(const LandingState& x) {
    lines_ = Lines::Slack;
    gapAtSlack_ = x[kYc] + x[kYp] - system_.mechanicalAdvantage() * x[kY];
    gapSign_ = 1;
    const Rates r = ratesAt(x);
    gapSign_ = r.canopy + r.payload - system_.mechanicalAdvantage() * r.piston < 0 ? -1 : 1;
  }
  /// The line's slack, yc + yp − N·y, from where it went slack (m; its sign: gapSign_).
  double slack(const LandingState& x) const {
    return gapSign_ * (x[kYc] + x[kYp] - system_.mechanicalAdvantage() * x[kY] - gapAtSlack_);
  }

  const Scenario& scenario_;
  const ThreeMassSystem& system_;
  LandingPadLaw pad_;
  RunResult& run_;
  using Stepper = decltype(odeint::make_dense_output(1.0, 1.0, odeint::runge_kutta_dopri5<LandingState>()));
  Stepper stepper_;
  PadState padState_;
  PistonHold hold_ = PistonHold::Free;
  Lines lines_ = Lines::Cut;
  double gapAtSlack_ = 0, gapSign_ = 1;
  Eigen::Matrix3d massInverse_;  ///< of the kinetic energy in (ẏp, ẏ, ẏc), the canopy's apparent mass
  double contactYp_ = 0, impactWork_ = 0, initialKineticEnergy_ = 0;
  std::size_t padChannel_ = 0;
};

std::vector<Eigen::RowVector3d> Landing::constraintRows(PistonHold hold) const {
  std::vector<Eigen::RowVector3d> rows;
  if (lines_ == Lines::Taut) rows.emplace_back(1.0, -static_cast<double>(system_.mechanicalAdvantage()), 1.0);
  if (hold != PistonHold::Free) rows.emplace_back(0.0, 1.0, 0.0);
  return rows;
}

Rates Landing::ratesAt(const LandingState& x, PistonHold hold) const {
  Rates r;
  PadState state = padState_;
  state.bagGasMass = x[kBag];
  const double crush = contactYp_ - x[kYp];
  r.padForce = pad_.force(crush, -x[kVp], state);
  r.bagRate = pad_.bagMassRate(crush, state);
  r.gasForce = system_.gas().force(x[kY]);
  // The generalized forces on (yp, y, yc): weights, the pad, the gas between piston and
  // cylinder, the canopy's drag; the constraints' multipliers add the line's tension.
  const Eigen::Vector3d force(r.padForce - system_.suspendedWeight(), system_.drivingForce(r.gasForce) - system_.pistonWeight(),
                              -system_.canopyDrag(x[kVc]));
  Eigen::Vector3d acceleration = massInverse_ * force;
  const std::vector<Eigen::RowVector3d> rows = constraintRows(hold);
  if (!rows.empty()) {
    Eigen::MatrixXd g(rows.size(), 3);
    for (std::size_t i = 0; i < rows.size(); ++i) g.row(static_cast<Eigen::Index>(i)) = rows[i];
    const Eigen::MatrixXd gm = g * massInverse_;
    const Eigen::VectorXd multipliers = (gm * g.transpose()).ldlt().solve(-gm * force);
    acceleration = massInverse_ * (force + g.transpose() * multipliers);
    if (lines_ == Lines::Taut) r.tension = multipliers[0];
  }
  r.payload = acceleration[0];
  r.piston = hold == PistonHold::Free ? acceleration[1] : 0.0;
  r.canopy = acceleration[2];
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
  dxdt[kDragWork] = system_.canopyDragPower(x[kVc]);
  dxdt[kPadWork] = r.padForce * x[kVp];
  dxdt[kWindWork] = system_.windPower(x[kVc]);
}

Station Landing::stationAt(const LandingState& x, double t) const {
  const Rates r = ratesAt(x);
  Station s;
  s.step = run_.history.back().step + 1;
  s.time = t;
  s.timeStep = t - run_.history.back().time;
  s.motion = {x[kY], x[kV], hold_ == PistonHold::Free ? r.piston : 0.0, x[kYp], x[kVp], r.payload, x[kYc], x[kVc], r.canopy};
  fillMotionColumns(system_, system_.gas().stateAt(x[kY]), s);
  s.lineTension = r.tension;
  s.gasWork = s.pistonWork;
  s.dragWork = x[kDragWork];
  s.impactWork = impactWork_;
  s.extensionWork = run_.history.back().extensionWork;
  s.extensionWork[padChannel_] = x[kPadWork];
  setWindWork(system_, x[kWindWork], s);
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

void Landing::project(LandingState& x) {
  const auto energy = [&](const LandingState& s) {
    ThreeMassMotion m;
    m.pistonVelocity = s[kV];
    m.payloadVelocity = s[kVp];
    m.confluenceVelocity = s[kVc];
    return system_.kineticEnergy(m);
  };
  const double before = energy(x);
  const std::vector<Eigen::RowVector3d> rows = constraintRows();
  Eigen::MatrixXd g(rows.size(), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) g.row(static_cast<Eigen::Index>(i)) = rows[i];
  const Eigen::Vector3d u(x[kVp], x[kV], x[kVc]);
  const Eigen::MatrixXd mg = massInverse_ * g.transpose();
  const Eigen::Vector3d after = u - mg * (g * mg).ldlt().solve(g * u);
  x[kVp] = after[0];
  x[kV] = hold_ == PistonHold::Free ? after[1] : 0.0;
  x[kVc] = after[2];
  impactWork_ -= before - energy(x);
}

void Landing::lock(LandingState& x, PistonHold hold) {
  hold_ = hold;
  project(x);
  if (hold == PistonHold::TopStop) x[kY] = system_.stroke();
  if (hold == PistonHold::BottomStop) x[kY] = 0;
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
                 m.confluenceDisplacement, m.confluenceVelocity, padState_.bagGasMass, contact.dragWork, 0.0,
                 windWorkOf(system_, contact)};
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
    enum Event { None, Stroke, Bottom, Release, Turn, Recontact, Kink, Contact, Vent, Slacken, Tighten } first = None;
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
    // On its bottom stop (not a valve that never opened), the piston leaves it where the gas
    // would lift it: the stop would have to pull.
    if (hold_ == PistonHold::BottomStop && scenario_.simulation.valveOpens)
      watch(Release, [&](const LandingState& s) { return -ratesAt(s, PistonHold::Free).piston; });
    if (pad_.kind() == LandingPad::Honeycomb && !padState_.plateauSpent)
      watch(Turn, [&](const LandingState& s) { return -s[kVp]; });
    if (pad_.mayMeetFreshCells(padState_))
      watch(Recontact, [&](const LandingState& s) { return LandingPadLaw::freshCellsWitness(crush(s), padState_); });
    // The pad's law changes where it bottoms out and where the payload leaves or meets the ground.
    watch(Kink, [&](const LandingState& s) { return usable - crush(s); });
    watch(Kink, [&](const LandingState& s) { return crush(s) - usable; });
    watch(Contact, [&](const LandingState& s) { return crush(s); });
    watch(Contact, [&](const LandingState& s) { return -crush(s); });
    if (lines_ == Lines::Taut) watch(Slacken, [&](const LandingState& s) { return ratesAt(s).tension; });
    if (lines_ == Lines::Slack) watch(Tighten, [&](const LandingState& s) { return slack(s); });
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
    // The payload stops on a honeycomb, or an impulse throws it up: the plateau is spent there.
    const auto spendPlateau = [&](bool stopped) {
      padState_.plateauSpent = true;
      padState_.crushedTo = crush(next);
      if (stopped && !(ratesAt(next).payload > 0)) {  // back down into a honeycomb that holds: at rest
        recorder.holdFrom(firstTime);
        endedBy = "rest";
      }
    };
    const auto thrownUp = [&] {
      return pad_.kind() == LandingPad::Honeycomb && !padState_.plateauSpent && crush(next) >= 0 && next[kVp] >= 0;
    };
    switch (first) {
      case Stroke: lock(next, PistonHold::TopStop); break;
      case Bottom: lock(next, PistonHold::BottomStop); break;
      case Release: hold_ = PistonHold::Free; break;
      case Turn: spendPlateau(true); break;
      case Recontact: padState_.plateauSpent = false; break;
      case Vent: padState_.ventOpen = true; break;
      case Slacken: slackenAt(next); break;
      case Tighten: {
        lines_ = Lines::Taut;  // the line jerks taut: an inelastic impulse along it
        project(next);
        if (ratesAt(next).tension < 0) slackenAt(next);  // and pulls apart at once: slack again
        break;
      }
      default: break;
    }
    if ((first == Stroke || first == Bottom || first == Tighten) && thrownUp()) spendPlateau(next[kVp] == 0);
    if (std::string(endedBy) == "rest") break;
    if (first == Stroke || first == Bottom || first == Tighten) addRow(next, firstTime);  // the jump in speed shows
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
