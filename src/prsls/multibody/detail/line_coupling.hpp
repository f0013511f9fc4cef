#pragma once
/// @file
/// A line of variable length between two bodies' origins, for models whose bodies slide in a
/// plane: the retractor's line from the payload to the canopy, shortened by N × the piston's
/// travel. A holonomic constraint on slider coordinates,
///   Φ(q) = |Δr| − ℓ0 + Σ c_j·q_j = 0,   Δr = r_upper − r_lower = Δr0 + Σ_k s_k·q_k·a_k,
/// where the k run over the sliders that carry either end (s_k = +1 for the upper end's, −1 for
/// the lower end's, a_k each slider's axis in Ground; a slider carrying both cancels out) and
/// the j over the terms that shorten the line. Its rates, with e = Δr/|Δr|:
///   Φ̇ = e·Δṙ + Σ c_j·q̇_j,
///   Φ̈ = e·Δr̈ + (|Δṙ|² − (e·Δṙ)²)/|Δr| + Σ c_j·q̈_j,
/// and its generalized forces λ·∂Φ/∂q: λ·s_k·(e·a_k) on the ends' sliders, λ·c_j on the terms.
/// With Simbody's sign (the linear coupling's), the line's tension is the multiplier's force on
/// a term divided by that term's coefficient: positive when it pulls.

#include <Simbody.h>

#include <vector>

namespace prsls::multibody {

class LineLengthCoupling : public SimTK::Constraint::Custom::Implementation {
public:
  struct Slider {
    SimTK::MobilizedBody body;
    SimTK::Vec3 axis;        ///< in Ground
    double coefficient = 0;  ///< s_k for an end's slider, c_j for a term
    bool term = false;
  };
  /// `separation` Δr0 (m, in Ground) and `length` ℓ0 (m) at valve opening.
  LineLengthCoupling(SimTK::SimbodyMatterSubsystem& matter, std::vector<Slider> sliders, SimTK::Vec3 separation, double length);
  Implementation* clone() const override { return new LineLengthCoupling(*this); }

  void calcPositionErrors(const SimTK::State& state, const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>&,
                          const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& constrainedQ,
                          SimTK::Array_<SimTK::Real>& perr) const override;
  void calcPositionDotErrors(const SimTK::State& state, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                             const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& constrainedQDot,
                             SimTK::Array_<SimTK::Real>& pverr) const override;
  void calcPositionDotDotErrors(const SimTK::State& state,
                                const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& constrainedQDotDot,
                                SimTK::Array_<SimTK::Real>& paerr) const override;
  void addInPositionConstraintForces(const SimTK::State& state, const SimTK::Array_<SimTK::Real>& multipliers,
                                     SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                     SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qForces) const override;

  const std::vector<Slider>& sliders() const { return sliders_; }
  /// Δr from slider coordinates and their rates (in the sliders' order).
  SimTK::Vec3 separation(const std::vector<double>& q) const;
  SimTK::Vec3 separationRate(const std::vector<double>& u) const;
  /// ∂Φ̇/∂u for each slider, at coordinates q: its row of the constraint's velocity matrix.
  std::vector<double> velocityRow(const std::vector<double>& q) const;
  /// Φ and Φ̈ at coordinates, rates and accelerations.
  double violation(const std::vector<double>& q) const;
  double violationAcceleration(const std::vector<double>& q, const std::vector<double>& u, const std::vector<double>& udot) const;
  /// The sliders' coordinates, rates and accelerations in a state (accelerations: realized to Acceleration).
  std::vector<double> coordinates(const SimTK::State& state) const;
  std::vector<double> rates(const SimTK::State& state) const;
  std::vector<double> accelerations(const SimTK::State& state) const;

private:
  std::vector<Slider> sliders_;
  SimTK::Vec3 separation0_;
  double length0_;
};

}  // namespace prsls::multibody
