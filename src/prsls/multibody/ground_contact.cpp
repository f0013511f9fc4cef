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

ContactEvent::ContactEvent(const GroundContactForce& contact)
    : TriggeredEventHandler(Stage::Position), contact_(contact) {
  getTriggerInfo().setTriggerOnRisingSignTransition(false);
  // Simbody is asked only which step holds the crossing; the engine locates it on the dense
  // output (as for the piston's stops).
  getTriggerInfo().setRequiredLocalizationTimeWindow(1e9);
}

}  // namespace prsls::multibody
