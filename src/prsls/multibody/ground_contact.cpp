#include "prsls/multibody/ground_contact.hpp"

namespace prsls::multibody {

using namespace SimTK;

double GroundContactForce::clearance(const State& state) const {
  return clearanceAt(body_.getBodyOriginLocation(state)[2]);
}

double GroundContactForce::pushNow(const State& state) const {
  if (law_->rigid()) return 0;
  const double penetration = -clearance(state);
  return penetration > 0 ? law_->push(penetration, -verticalVelocity(state)) : 0;
}

void GroundContactForce::calcForce(const State& state, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&, Vector&) const {
  const double push = pushNow(state);
  if (push != 0) body_.applyForceToBodyPoint(state, Vec3(0, 0, -depth_), Vec3(0, 0, push), bodyForces);
}

double GroundContactForce::calcPower(const State& state) const { return pushNow(state) * verticalVelocity(state); }

double GroundContactForce::calcPowerRate(const State& state) const {
  // d(F·ż)/dt = Ḟ·ż + F·z̈ with Ḟ = ∂F/∂d·ḋ + ∂F/∂ḋ·d̈, by central differences of the law.
  const double push = pushNow(state);
  if (push == 0) return 0;
  const double penetration = -clearance(state), rate = -verticalVelocity(state);
  const double acceleration = body_.getBodyOriginAcceleration(state)[2];
  const double h = 1e-7 * (1 + penetration), k = 1e-7 * (1 + std::abs(rate));
  const double byDepth = (law_->push(penetration + h, rate) - law_->push(std::max(penetration - h, 0.0), rate)) /
                         (penetration + h - std::max(penetration - h, 0.0));
  const double byRate = (law_->push(penetration, rate + k) - law_->push(penetration, rate - k)) / (2 * k);
  const double pushRate = byDepth * rate + byRate * -acceleration;
  return pushRate * verticalVelocity(state) + push * acceleration;
}

PadState PadContactForce::padState(const State& state) const {
  PadState pad;
  pad.bagGasMass = z(state, kBagMass);
  pad.ventOpen = z(state, kVentOpen) > 0.5;
  pad.plateauSpent = z(state, kPlateauSpent) > 0.5;
  pad.soilDamping = z(state, kSoilDamping);
  return pad;
}

void PadContactForce::begin(State& state, double contactSpeed) const {
  const PadState initial = law_.initialState(contactSpeed);
  updZ(state, kSoilDamping) = initial.soilDamping;
  updZ(state, kBagMass) = initial.bagGasMass;
  updZ(state, kVentOpen) = initial.ventOpen ? 1 : 0;
  updZ(state, kPlateauSpent) = 0;
  updZ(state, kBegun) = 1;
}

double PadContactForce::push(const State& state) const {
  return begun(state) ? law_.force(crush(state), -body_.getBodyOriginVelocity(state)[2], padState(state)) : 0.0;
}

double PadContactForce::bagRate(const State& state) const {
  return begun(state) ? law_.bagMassRate(crush(state), padState(state)) : 0.0;
}

void PadContactForce::realizeTopology(State& state) const {
  firstZ_ = state.allocateZ(forces_, Vector(kStates, 0.0));
}

void PadContactForce::realizeAcceleration(const State& state) const {
  Vector& zdot = state.updZDot(forces_);
  zdot[firstZ_ + kBagMass] = bagRate(state);
  for (int i = kBegun; i < kStates; ++i) zdot[firstZ_ + i] = 0;
}

void PadContactForce::calcForce(const State& state, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&, Vector&) const {
  const double force = push(state);
  if (force != 0) body_.applyForceToBodyPoint(state, Vec3(0), Vec3(0, 0, force), bodyForces);
}

double PadContactForce::calcPower(const State& state) const { return push(state) * body_.getBodyOriginVelocity(state)[2]; }

template <typename Of>
double PadContactForce::rateOf(const State& state, Of of) const {
  if (!begun(state)) return 0;
  const double d = crush(state), velocity = body_.getBodyOriginVelocity(state)[2], rate = -velocity;
  const PadState pad = padState(state);
  const double h = 1e-7 * (1e-3 + std::abs(d));
  // One-sided, on the side the crush is heading: the law steps from nothing to its push where
  // the pad meets the ground (and the densified spring has a kink), and the rate is the law's
  // along the motion.
  const double byCrush =
      velocity < 0 ? (of(d + h, rate, pad) - of(d, rate, pad)) / h : (of(d, rate, pad) - of(d - h, rate, pad)) / h;
  double byRate = 0;
  if (law_.soil()) {
    const double k = 1e-7 * (1e-3 + std::abs(rate));
    byRate = (of(d, rate + k, pad) - of(d, rate - k, pad)) / (2 * k);
  }
  double byMass = 0;
  if (law_.kind() == LandingPad::Airbag) {
    const double k = 1e-7 * pad.bagGasMass;
    PadState more = pad, less = pad;
    more.bagGasMass += k;
    less.bagGasMass -= k;
    byMass = (of(d, rate, more) - of(d, rate, less)) / (2 * k);
  }
  const double crushAcceleration = byRate != 0 ? -body_.getBodyOriginAcceleration(state)[2] : 0.0;
  return byCrush * rate + byRate * crushAcceleration + byMass * bagRate(state);
}

double PadContactForce::pushRate(const State& state) const {
  return rateOf(state, [this](double d, double rate, const PadState& pad) { return law_.force(d, rate, pad); });
}

double PadContactForce::bagGauge(const State& state) const {
  return begun(state) ? law_.bagGaugePressure(crush(state), padState(state)) : 0.0;
}

double PadContactForce::bagGaugeRate(const State& state) const {
  return rateOf(state, [this](double d, double, const PadState& pad) { return law_.bagGaugePressure(d, pad); });
}

double PadContactForce::calcPowerRate(const State& state) const {
  // d(F·ż)/dt = Ḟ·ż + F·z̈.
  if (!begun(state)) return 0;
  return pushRate(state) * body_.getBodyOriginVelocity(state)[2] + push(state) * body_.getBodyOriginAcceleration(state)[2];
}

void PadContactForce::readStates(const State& state, double* values) const {
  for (int i = 0; i < kStates; ++i) values[i] = z(state, i);
}

void PadContactForce::readStateRates(const State& state, double* rates) const {
  rates[0] = bagRate(state);
  for (int i = kBegun; i < kStates; ++i) rates[i] = 0;
}

void PadContactForce::writeStates(State& state, const double* values) const {
  for (int i = 0; i < kStates; ++i) updZ(state, i) = values[i];
}

ContactEvent::ContactEvent(const GroundContactForce& contact)
    : TriggeredEventHandler(Stage::Position), contact_(contact) {
  getTriggerInfo().setTriggerOnRisingSignTransition(false);
  // Simbody is asked only which step holds the crossing; the engine locates it on the dense
  // output (as for the piston's stops).
  getTriggerInfo().setRequiredLocalizationTimeWindow(1e9);
}

}  // namespace prsls::multibody
