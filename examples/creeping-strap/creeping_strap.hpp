#pragma once
/// @file
/// A strap that creeps: a spring k in series with a dashpot c (a Maxwell element) between two
/// bodies along the vertical, the way a nylon strap under a steady load slowly lengthens. Its
/// rest length L0 is a continuous state of its own, dL0/dt = T/c; its tension T = k·(ℓ − L0)
/// while taut, zero when slack (a strap never pushes). Its power on the bodies, −T·dℓ/dt, goes
/// to two ledger channels: the spring's, −d(½k·s²)/dt with s = ℓ − L0 (so that its work is
/// minus the change of the stored energy), and the creep's, −T²/c (never positive). SI units;
/// z up, as in the model's URDF frames.

#include <prsls/multibody/force_elements.hpp>

namespace example {

class CreepingStrap : public SimTK::Force::Custom::Implementation, public prsls::multibody::ContinuousStates {
public:
  struct Properties {
    double stiffness = 0;           ///< k, N/m
    double creepDamping = 0;        ///< c, N·s/m: the series dashpot
    double initialRestLength = 0;   ///< L0 at valve opening, m
  };
  /// `forces` is the subsystem the strap's state lives in.
  CreepingStrap(prsls::multibody::VerticalSpan span, Properties properties, SimTK::SubsystemIndex forces)
      : span_(span), properties_(properties), forces_(forces) {}
  CreepingStrap(const CreepingStrap&) = delete;  // its power views refer to it
  CreepingStrap& operator=(const CreepingStrap&) = delete;

  /// L0, m.
  double restLength(const SimTK::State& state) const { return state.getZ(forces_)[z_]; }
  /// s = ℓ − L0, m (negative when slack).
  double stretch(const SimTK::State& state) const { return span_.length(state) - restLength(state); }
  /// T, N, pulling the two bodies together.
  double tension(const SimTK::State& state) const {
    const double s = stretch(state);
    return s > 0 ? properties_.stiffness * s : 0;
  }
  /// dL0/dt = T/c, m/s.
  double restLengthRate(const SimTK::State& state) const { return tension(state) / properties_.creepDamping; }
  /// ds/dt, m/s (state at Velocity).
  double stretchRate(const SimTK::State& state) const { return span_.rate(state) - restLengthRate(state); }
  /// dT/dt, N/s.
  double tensionRate(const SimTK::State& state) const {
    return stretch(state) > 0 ? properties_.stiffness * stretchRate(state) : 0;
  }

  void realizeTopology(SimTK::State& state) const override {
    z_ = state.allocateZ(forces_, SimTK::Vector(1, properties_.initialRestLength));
  }
  void realizeAcceleration(const SimTK::State& state) const override {
    state.updZDot(forces_)[z_] = restLengthRate(state);
  }
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    const double t = tension(state);
    span_.lower.applyForceToBodyPoint(state, SimTK::Vec3(0), SimTK::Vec3(0, 0, t), bodyForces);
    span_.upper.applyForceToBodyPoint(state, SimTK::Vec3(0), SimTK::Vec3(0, 0, -t), bodyForces);
  }
  // Its energy is not a function of the positions alone (it depends on L0): none to Simbody;
  // the ledger keeps the spring's work instead.
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

  // The rest length as the engine's continuous state: sampled, interpolated and restored at events.
  std::size_t stateCount() const override { return 1; }
  void readStates(const SimTK::State& state, double* values) const override { values[0] = restLength(state); }
  void readStateRates(const SimTK::State& state, double* rates) const override { rates[0] = restLengthRate(state); }
  void writeStates(SimTK::State& state, const double* values) const override { state.updZ(forces_)[z_] = values[0]; }

  /// The spring's power −T·ds/dt and the creep's −T²/c, W, with their rates, W/s.
  double springPower(const SimTK::State& state) const { return -tension(state) * stretchRate(state); }
  double springPowerRate(const SimTK::State& state) const {
    const double stretchAcceleration = span_.acceleration(state) - tensionRate(state) / properties_.creepDamping;
    return -tensionRate(state) * stretchRate(state) - tension(state) * stretchAcceleration;
  }
  double creepPower(const SimTK::State& state) const {
    const double t = tension(state);
    return -t * t / properties_.creepDamping;
  }
  double creepPowerRate(const SimTK::State& state) const {
    return -2 * tension(state) * tensionRate(state) / properties_.creepDamping;
  }
  const prsls::multibody::PowerSource& elasticPower() const { return elastic_; }
  const prsls::multibody::PowerSource& creepingPower() const { return creep_; }

private:
  using Power = prsls::multibody::PowerOf<CreepingStrap>;
  prsls::multibody::VerticalSpan span_;
  Properties properties_;
  SimTK::SubsystemIndex forces_;
  mutable SimTK::ZIndex z_;  // set once, at topology
  Power elastic_{*this, &CreepingStrap::springPower, &CreepingStrap::springPowerRate};
  Power creep_{*this, &CreepingStrap::creepPower, &CreepingStrap::creepPowerRate};
};

}  // namespace example
