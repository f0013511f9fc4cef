#pragma once
/// @file
/// The analytic engine's air where it follows the canopy's altitude (`environment.density:
/// altitude`, docs/theory.md §2), on the adaptive scheme. Heights above the ground: the
/// canopy's h_c = H + ℓ − yc (H the activation height, ℓ the bundled model's canopy distance),
/// the cylinder's h_p = H + yp. With r(h) = ρ(h)/ρ0 the density relative to the drop zone's:
///   drag C1·r(h_c)·u|u|,  apparent mass Mc(h_c) = Mc0·r(h_c),
///   the line tension's velocity part V = C1·r·u|u| − ½·Mc0·r'(h_c)·ẏc²  (Tc = V + Mc·ÿc),
///   the gas force gains A·(p0 − p(h_p))  (the ambient at the cylinder's height),
/// the kinetic energy ½·Mc(h_c)·ẏc² for the canopy's air. After the lock the body falls as one,
///   (Mp + Mpist + Mc(h_c))·ẍ = W − C1·r·u|u| + ½·Mc0·r'·ẋ²   (x the drop, down positive),
/// integrated (no closed form). SI units, scenario.hpp's signs.

#include <optional>

#include "prsls/environment/detail/air_column.hpp"
#include "prsls/physics/three_mass_system.hpp"
#include "prsls/results/run_result.hpp"
#include "prsls/scenario/scenario.hpp"

namespace prsls {

class AirAtAltitude {
public:
  /// The scenario must read its air at altitude and have an activation height.
  AirAtAltitude(const Scenario& scenario, const ThreeMassSystem& system);

  double canopyHeight(double confluenceDisplacement) const { return canopyStart_ - confluenceDisplacement; }
  double densityRatio(double confluenceDisplacement) const { return air_.densityRatio(canopyHeight(confluenceDisplacement)); }
  /// Mc(h_c), kg, and dMc/dh, kg/m.
  double apparentMass(double confluenceDisplacement) const;
  double apparentMassSlope(double confluenceDisplacement) const;
  /// The canopy's drag C1·r·u|u|, N, and its power −C1·r·|u|³ and the wind's C1·r·u|u|·w, W.
  double canopyDrag(double confluenceDisplacement, double confluenceVelocity) const;
  double dragPower(double confluenceDisplacement, double confluenceVelocity) const;
  double windPower(double confluenceDisplacement, double confluenceVelocity) const;
  /// V = C1·r·u|u| − ½·Mc'(h)·ẏc², N.
  double velocityTension(double confluenceDisplacement, double confluenceVelocity) const;
  /// A·(p0 − p(h_p)), N: what the gas law's force (net of the drop zone's ambient) gains.
  double ambientCorrection(double payloadDisplacement) const;
  /// Its rate of work on the piston's travel, W: the correction times ẏ.
  double ambientPower(double payloadDisplacement, double pistonVelocity) const {
    return ambientCorrection(payloadDisplacement) * pistonVelocity;
  }
  /// The three masses' kinetic energy with the canopy's air at its height, J.
  double kineticEnergy(const ThreeMassMotion& motion) const;
  /// The terminal velocity through the canopy's air at valve opening, VT·r(h_c0)^−½, and the
  /// steady descent over the ground then, less the vertical wind.
  double terminalVelocity() const;
  double steadyDescentSpeed() const { return terminalVelocity() - system_.verticalWind(); }

  const ThreeMassSystem& system() const { return system_; }

private:
  const ThreeMassSystem& system_;
  environment::AirColumn air_;
  double canopyStart_;   ///< m above ground at valve opening
  double payloadStart_;  ///< m above ground at valve opening (the activation height)
};

/// The columns that follow from the motion at altitude (the gas state `gas` at the piston's
/// displacement, the drag, the tension from the canopy's own equation) and the ledger, the gas
/// work the gas law's plus `ambientWork` (the integral of the ambient's correction).
void completeAtAltitude(const AirAtAltitude& air, const GasState& gas, double ambientWork, double initialKineticEnergy,
                        Station& station);

/// The lock at the run's last station (full stroke), the momentum shared with the canopy's air
/// at its height, and the locked descent integrated, a row every `outputInterval`, to the ground
/// at `activationHeight` or to `maxTime`. Sets run.lock, run.impact and run.endReason.
void lockAndDescendAtAltitude(const AirAtAltitude& air, double activationHeight, double maxTime, double outputInterval,
                              RunResult& run);

/// The run of a piston the gas cannot lift, at altitude (runOnBottomStop's, the descent
/// integrated).
RunResult runOnBottomStopAtAltitude(const Scenario& scenario, const AirAtAltitude& air, bool stopsAtGround,
                                    double outputInterval);

/// Whether the gas cannot lift the piston off its bottom stop at valve opening, at altitude.
bool pistonStaysOnBottomStopAtAltitude(const AirAtAltitude& air, Formulation formulation);

}  // namespace prsls
