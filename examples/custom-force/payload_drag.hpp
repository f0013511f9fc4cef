#pragma once
/// @file
/// Aerodynamic drag on the payload itself (a bluff pallet falls at a few ft/s but is large):
/// F = −c·v·|v| along the vertical, c = ½·ρ·CD·A. One physical idea, its power −c·v²·|v| to a
/// ledger channel of its own, "payload_drag". SI units; z up, as in the model's URDF frames.

#include <cmath>

#include "prsls/multibody/force_elements.hpp"

namespace example {

class PayloadDrag : public SimTK::Force::Custom::Implementation, public prsls::multibody::PowerSource {
public:
  /// `dragConstant` c = ½·ρ·CD·A, N·s²/m², must be positive.
  PayloadDrag(SimTK::MobilizedBody body, double dragConstant) : body_(body), c_(dragConstant) {}

  /// Vertical velocity of the body, m/s (up positive).
  double velocity(const SimTK::State& state) const { return body_.getBodyOriginVelocity(state)[2]; }
  /// The drag, N (up positive: it opposes the motion).
  double force(const SimTK::State& state) const {
    const double v = velocity(state);
    return -c_ * v * std::abs(v);
  }

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    body_.applyForceToBodyPoint(state, SimTK::Vec3(0), SimTK::Vec3(0, 0, force(state)), bodyForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

  /// F·v = −c·v²·|v| (never positive), W.
  double calcPower(const SimTK::State& state) const override { return force(state) * velocity(state); }
  /// d(−c·v²|v|)/dt = −3c·v·|v|·a, W/s.
  double calcPowerRate(const SimTK::State& state) const override {
    const double v = velocity(state), a = body_.getBodyOriginAcceleration(state)[2];
    return -3 * c_ * v * std::abs(v) * a;
  }

private:
  SimTK::MobilizedBody body_;
  double c_;
};

}  // namespace example
