#pragma once
/// @file
/// The air a canopy carries, where its density follows the canopy's altitude
/// (`environment.density: altitude`). The apparent mass Mc(h) = m0·r(h), r = ρ(h)/ρ0 the density
/// relative to the drop zone's and m0 the apparent mass there, is no constant a Simbody body can
/// hold, so the air is a body of its own: a phantom of mass m0 on a free translation from
/// Ground, held by a nonholonomic constraint to move at g(h) = √r(h) times the canopy's velocity,
///   v_air − g(h)·v_canopy = 0   (three equations, in Ground; h the canopy's height above ground).
/// (The canopy's own body keeps a constant part of the air, below.) The kinetic energy of the
/// two, ½·m0·r(h)·|v|², is the canopy's apparent mass at its altitude, ½·Mc(h)·|v|²,
/// and the constraint is workless (its power λ·(v_air − g·v_canopy) vanishes), so the ledger
/// closes with that kinetic energy and no channel of its own. The canopy then feels
///   −Mc(h)·a − ½·Ṁc·v,   Ṁc = m0·r'(h)·ḣ,
/// the apparent-mass force whose work is the change of ½·Mc·|v|² (docs/theory.md §2). The
/// phantom weighs nothing (WeightOfMatter leaves it out) and takes no force but the
/// constraint's. Its forces on the bodies are ∂verr/∂v transposed times the multipliers:
/// +λ on the phantom, −g·λ on the canopy. SI units, Ground's frame (z up).

#include <Simbody.h>

#include "prsls/environment/detail/air_column.hpp"

namespace prsls::multibody {

class ApparentAirCoupling : public SimTK::Constraint::Custom::Implementation {
public:
  /// `groundHeight`: z in Ground of the ground the heights count from (m). `baseRatio` r_b:
  /// the density ratio the canopy's own body holds (the phantom carries the rest, m0·(r − r_b),
  /// as a body of mass m0·(1 − r_b) at g = √((r − r_b)/(1 − r_b)) times its velocity: a canopy
  /// body with no air of its own would have no mass).
  ApparentAirCoupling(SimTK::SimbodyMatterSubsystem& matter, const SimTK::MobilizedBody& phantom,
                      const SimTK::MobilizedBody& canopy, const environment::AirColumn& air, double groundHeight,
                      double baseRatio);
  Implementation* clone() const override { return new ApparentAirCoupling(*this); }

  void calcVelocityErrors(const SimTK::State& state, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& V_AB,
                          const SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& constrainedU,
                          SimTK::Array_<SimTK::Real>& verr) const override;
  void calcVelocityDotErrors(const SimTK::State& state, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& A_AB,
                             const SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& constrainedUDot,
                             SimTK::Array_<SimTK::Real>& vaerr) const override;
  void addInVelocityConstraintForces(const SimTK::State& state, const SimTK::Array_<SimTK::Real>& multipliers,
                                     SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& bodyForcesInA,
                                     SimTK::Array_<SimTK::Real, SimTK::ConstrainedUIndex>& mobilityForces) const override;

  /// g at the canopy's height `height` (m above ground), and dg/dh (1/m); 0 at and above the
  /// height where r falls to r_b (a canopy risen 1 km).
  double speedRatio(double height) const;
  double speedRatioSlope(double height) const;
  /// The canopy's height above ground in a state (realized to Position).
  double canopyHeight(const SimTK::State& state) const;

private:
  static constexpr int kPhantom = 0, kCanopy = 1;  // ConstrainedBodyIndex
  SimTK::MobilizedBody canopy_;
  const environment::AirColumn& air_;
  double groundHeight_;
  double baseRatio_;
};

}  // namespace prsls::multibody
