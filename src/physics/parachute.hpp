#pragma once
/// @file
/// The parachute lumped at the confluence point: quadratic drag with a constant drag
/// coefficient and the apparent mass of the air in a hemisphere of the nominal diameter
/// (shared/docs/model.md §4). SI units; velocities positive downward (the seed's yc).

#include <cmath>

#include "scenario/scenario.hpp"

namespace prsls {

class Parachute {
public:
  Parachute(const Scenario::Parachute& parachute, double airDensity);

  /// Drag force opposing a velocity: C1·v·|v|, positive (upward) for a descending canopy.
  double drag(double downwardVelocity) const { return dragConstant_ * downwardVelocity * std::abs(downwardVelocity); }
  /// Power of the drag on the canopy, never positive.
  double dragPower(double downwardVelocity) const { return -drag(downwardVelocity) * downwardVelocity; }
  /// Steady descent speed under a suspended weight.
  double terminalVelocity(double suspendedWeight) const;

  /// C1 = ρ·π·rp²·CD/2, N per (m/s)².
  double dragConstant() const { return dragConstant_; }
  /// Mc = (2/3)·π·ρ·rp³, kg.
  double apparentMass() const { return apparentMass_; }

private:
  double dragConstant_;
  double apparentMass_;
};

}  // namespace prsls
