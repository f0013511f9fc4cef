#pragma once
/// @file
/// Ground contact: a force element between a point of a body and the ground, with the contact
/// law behind an interface. Every body of a model can touch the ground; one body is the ground
/// reference (the model's `ground_reference` role, by default the payload), whose height above
/// the ground at valve opening is the scenario's activation height, so that the ground plane
/// lies at z = z_reference(0) − h in Ground (z up) for every body.
///
/// A rigid stop (the law here) is an event, not a force: the first body whose contact point
/// reaches the plane ends the run there, located on the dense output. A compliant law (a pad,
/// an airbag) pushes with push(penetration, rate) and reports its power to the ledger.

#include <Simbody.h>

#include <memory>
#include <string>

#include "prsls/multibody/force_elements.hpp"
#include "prsls/physics/landing_pad.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls::multibody {

/// How a body meets the ground. Penetration d ≥ 0 below the plane, m; its rate, m/s.
class ContactLaw {
public:
  virtual ~ContactLaw() = default;
  /// The law's name, as a model or a report gives it ("rigid").
  virtual const char* name() const = 0;
  /// A rigid law stops the run at first contact (an event); others push.
  virtual bool rigid() const = 0;
  /// The ground's push on the body, N, up; zero out of contact (and always, for a rigid law).
  virtual double push(double penetration, double penetrationRate) const = 0;
};

/// A rigid ground: the run ends where a body first reaches it (today's touchdown).
class RigidStop final : public ContactLaw {
public:
  const char* name() const override { return "rigid"; }
  bool rigid() const override { return true; }
  double push(double, double) const override { return 0; }
};

/// One body's contact point (its origin, or `depthBelowOrigin` m below it) against the ground
/// plane at `groundLevel` (m, z in Ground). As a Simbody force, the law's push on the body at
/// that point; its power push·ż goes to the ledger channel "ground_contact" when the law pushes.
class GroundContactForce : public SimTK::Force::Custom::Implementation,
                           public PowerSource,
                           public SliderForce,
                           public SliderPower {
public:
  GroundContactForce(std::string bodyName, SimTK::MobilizedBody body, double depthBelowOrigin, double groundLevel,
                     std::shared_ptr<const ContactLaw> law)
      : bodyName_(std::move(bodyName)), body_(body), depth_(depthBelowOrigin), groundLevel_(groundLevel),
        law_(std::move(law)) {}

  const std::string& bodyName() const { return bodyName_; }
  const SimTK::MobilizedBody& body() const { return body_; }
  const ContactLaw& law() const { return *law_; }
  /// Height of the contact point above the plane, m (negative: below it); state at Position.
  double clearance(const SimTK::State& state) const;
  /// The contact point's height in Ground from its body's origin height, m.
  double pointHeight(double originHeight) const { return originHeight - depth_; }
  /// Its clearance from the body's origin height (m, in Ground): for interpolated instants.
  double clearanceAt(double originHeight) const { return pointHeight(originHeight) - groundLevel_; }
  /// Its vertical velocity, m/s (up positive); state at Velocity.
  double verticalVelocity(const SimTK::State& state) const { return body_.getBodyOriginVelocity(state)[2]; }

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  double calcPower(const SimTK::State& state) const override;
  double calcPowerRate(const SimTK::State& state) const override;
  /// The plain form of a rigid contact, which pushes nothing (the engine stops at it); a
  /// compliant law's push has none.
  PRSLS_INTERNAL bool hasPlainForm() const override { return law_->rigid(); }
  PRSLS_INTERNAL void addLoads(const SliderMotion&, SliderLoads&) const override {}
  PRSLS_INTERNAL double power(const SliderMotion&) const override { return 0; }
  PRSLS_INTERNAL double powerRate(const SliderMotion&) const override { return 0; }

private:
  double pushNow(const SimTK::State& state) const;
  std::string bodyName_;
  SimTK::MobilizedBody body_;
  double depth_;        ///< m, of the contact point below the body's origin
  double groundLevel_;  ///< m, z of the ground plane in Ground
  std::shared_ptr<const ContactLaw> law_;
};

/// The landing pad under the ground reference (physics/landing_pad.hpp) as a force element:
/// once the landing has begun (the engine says so at first contact), the pad's push on the
/// body at its origin, up, with the crush d = groundLevel − z; its power F·ż goes to the
/// ledger's "pad" channel. Its auxiliary states: the bag's gas mass (integrated), three latches
/// the engine sets at events (begun, vent open, plateau spent) and the soil's damping, set at
/// contact; constant in between.
class PadContactForce : public SimTK::Force::Custom::Implementation, public PowerSource, public ContinuousStates {
public:
  PadContactForce(SimTK::SubsystemIndex forces, SimTK::MobilizedBody body, double groundLevel, LandingPadLaw law)
      : forces_(forces), body_(body), groundLevel_(groundLevel), law_(std::move(law)) {}

  const LandingPadLaw& law() const { return law_; }
  const SimTK::MobilizedBody& body() const { return body_; }
  /// m, positive once the body's origin is below the ground plane; state at Position.
  double crush(const SimTK::State& state) const { return groundLevel_ - body_.getBodyOriginLocation(state)[2]; }
  /// The pad's state besides the crush, from the auxiliary states.
  PadState padState(const SimTK::State& state) const;
  bool begun(const SimTK::State& state) const { return z(state, kBegun) > 0.5; }
  /// The latches, set between steps (the integrator is then re-initialized from the state).
  void begin(SimTK::State& state, double contactSpeed) const;
  void openVent(SimTK::State& state) const { updZ(state, kVentOpen) = 1; }
  void spendPlateau(SimTK::State& state) const { updZ(state, kPlateauSpent) = 1; }
  /// Fresh cells meet the payload again at the crushed cells' end.
  void resumePlateau(SimTK::State& state) const { updZ(state, kPlateauSpent) = 0; }
  /// The pad's push now, N, up (zero before the landing begins).
  double push(const SimTK::State& state) const;
  /// The bag's gauge pressure now, Pa (zero before the landing begins).
  double bagGauge(const SimTK::State& state) const;
  /// d/dt of a quantity of the law `of(crush, crushRate, padState)` along the motion (one-sided
  /// in the crush, on the side it is heading; central in its rate and in the bag's gas mass);
  /// state at Acceleration.
  template <typename Of>
  double rateOf(const SimTK::State& state, Of of) const;
  double pushRate(const SimTK::State& state) const;
  double bagGaugeRate(const SimTK::State& state) const;

  void realizeTopology(SimTK::State& state) const override;
  void realizeAcceleration(const SimTK::State& state) const override;
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  double calcPower(const SimTK::State& state) const override;
  double calcPowerRate(const SimTK::State& state) const override;
  std::size_t stateCount() const override { return kStates; }
  void readStates(const SimTK::State& state, double* values) const override;
  void readStateRates(const SimTK::State& state, double* rates) const override;
  void writeStates(SimTK::State& state, const double* values) const override;

private:
  enum : int { kBagMass, kBegun, kVentOpen, kPlateauSpent, kSoilDamping, kStates };
  double z(const SimTK::State& state, int i) const { return state.getZ(forces_)[firstZ_ + i]; }
  double& updZ(SimTK::State& state, int i) const { return state.updZ(forces_)[firstZ_ + i]; }
  double bagRate(const SimTK::State& state) const;
  SimTK::SubsystemIndex forces_;
  SimTK::MobilizedBody body_;
  double groundLevel_;  ///< m, z of the ground plane in Ground
  LandingPadLaw law_;
  mutable SimTK::ZIndex firstZ_;  // set once, at topology
};

/// Fires when a contact point reaches the ground plane (its clearance falls through zero); the
/// engine acts on it. The witness of the payload's origin is the payload slider's coordinate
/// above its ground level, as the ground event always was.
class ContactEvent : public SimTK::TriggeredEventHandler {
public:
  explicit ContactEvent(const GroundContactForce& contact);
  SimTK::Real getValue(const SimTK::State& state) const override { return contact_.clearance(state); }
  void handleEvent(SimTK::State&, SimTK::Real, bool& shouldTerminate) const override { shouldTerminate = true; }

private:
  const GroundContactForce& contact_;
};

}  // namespace prsls::multibody

PRSLS_PUBLIC_END
