#pragma once
/// @file
/// The report's three masses (piston, payload, confluence point) and their equations of
/// motion, derived once from a scenario; immutable. SI units, the seed's sign conventions
/// (scenario.hpp): y relative to the cylinder and positive in retraction, yp positive up,
/// yc positive down, N·y = yc + yp.

#include <cmath>

#include "prsls/physics/gas_law.hpp"
#include "prsls/physics/parachute.hpp"
#include "prsls/physics/retractor_friction.hpp"
#include "prsls/physics/three_mass_motion.hpp"
#include "prsls/scenario/scenario.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

class ThreeMassSystem {
public:
  explicit ThreeMassSystem(const Scenario& scenario);

  const GasLaw& gas() const { return gas_; }
  const Parachute& parachute() const { return parachute_; }
  int mechanicalAdvantage() const { return mechanicalAdvantage_; }
  double gravity() const { return gravity_; }
  double stroke() const { return stroke_; }
  /// Piston, cross member and top pulleys.
  double pistonMass() const { return pistonMass_; }
  double pistonWeight() const { return pistonWeight_; }
  /// Everything suspended except the piston: payload, cylinder, tank, lower pulleys.
  double payloadMass() const { return payloadMass_; }
  double payloadWeight() const { return payloadWeight_; }
  double suspendedWeight() const { return pistonWeight_ + payloadWeight_; }
  /// Steady descent speed of the whole system through the air before valve opening.
  double terminalVelocity() const { return parachute_.terminalVelocity(suspendedWeight()); }

  /// The air's vertical speed, m/s, up positive (`wind.vertical`): steady and uniform here (the
  /// analytic engine takes no gust or turbulence). Every velocity in ThreeMassMotion is over the
  /// ground; the canopy's drag acts on its speed through the air.
  double verticalWind() const { return verticalWind_; }
  /// The canopy's speed down through the air, m/s: u = ẏc + w.
  double canopyAirspeed(double confluenceVelocity) const { return confluenceVelocity + verticalWind_; }
  /// The steady descent over the ground before valve opening, m/s down: VT − w.
  double steadyDescentSpeed() const { return terminalVelocity() - verticalWind_; }
  /// The canopy's drag, N, pulling up when it descends through the air: C1·u·|u|.
  double canopyDrag(double confluenceVelocity) const { return parachute_.drag(canopyAirspeed(confluenceVelocity)); }
  /// What the air dissipates, W (≤ 0): −C1·|u|³, the drag's power on the canopy's motion
  /// through the air (the ledger's drag channel).
  double canopyDragPower(double confluenceVelocity) const {
    return parachute_.dragPower(canopyAirspeed(confluenceVelocity));
  }
  /// What the moving air does on the canopy, W: the drag's power on the air's own motion,
  /// C1·u·|u|·w (the ledger's wind channel). With it, drag and wind make the drag's power on
  /// the canopy's motion over the ground, −C1·u·|u|·ẏc.
  double windPower(double confluenceVelocity) const { return canopyDrag(confluenceVelocity) * verticalWind_; }

  /// The retractor's seal and sheave friction (none in the report's model).
  const RetractorFriction& friction() const { return friction_; }
  /// What of the gas force drives the pulleys once the friction has taken its share, N. The
  /// friction acts between piston and cylinder, as the gas does, so the equations of motion take
  /// this in place of the gas force. The analytic engines' piston only advances (ẏ ≥ 0), so the
  /// friction always opposes retraction there; exactly the gas force without friction (which
  /// skips the friction's arithmetic, F − 0 being F, at every stage of an integration).
  double drivingForce(double gasForce) const {
    return friction_.frictionless() ? gasForce : gasForce - friction_.magnitude(gasForce);
  }
  /// Work of the friction over the piston's first `pistonDisplacement` of travel, J (≤ 0):
  /// −(F_s·y + (1 − η)·(W(y) − F_s·y)), W the gas law's work, while the gas force exceeds the
  /// seal's friction (it does wherever the piston can advance).
  double frictionWork(double pistonDisplacement) const {
    if (friction_.frictionless()) return 0;  // not −0: the history's bytes stay the report's
    const double seal = friction_.sealFriction() * pistonDisplacement;
    return -(seal + (1 - friction_.reevingEfficiency()) * (gas_.work(pistonDisplacement) - seal));
  }

  /// Kinetic energy with the piston's absolute velocity ẏp + ẏ and the canopy's apparent mass.
  double kineticEnergy(const ThreeMassMotion& motion) const;
  /// Work of gravity since valve opening on payload and piston (the canopy is air).
  double gravityWork(const ThreeMassMotion& motion) const;

private:
  GasLaw gas_;
  Parachute parachute_;
  RetractorFriction friction_;
  int mechanicalAdvantage_;
  double gravity_;
  double stroke_;
  double pistonMass_, pistonWeight_;
  double payloadMass_, payloadWeight_;
  double verticalWind_;
};

/// The accelerations of the three masses for a gas force and a canopy velocity, by the
/// closed forms of the report (eqs. 19, 14a, 14b) or of the consistent formulation
/// (docs/theory.md §5). Drag keeps its sign: C1·u·|u|, u = ẏc + w the canopy's airspeed. The gas force given is the gas law's; the
/// equations take its driving part (ThreeMassSystem::drivingForce), net of any friction.
class ThreeMassDynamics {
public:
  ThreeMassDynamics(const ThreeMassSystem& system, Formulation formulation);

  /// ÿc (positive down) from eq. (19) or its consistent counterpart.
  double confluenceAcceleration(double gasForce, double confluenceVelocity) const;
  /// The same equation split as ÿc = forcing(F) − dragRate·u|u|: the part that does not
  /// depend on the canopy's speed, m/s², and the drag's coefficient c2/c3, 1/m (positive), so
  /// that schemes can solve the implicit canopy equation of a step in closed form.
  double confluenceForcing(double gasForce) const;
  double confluenceDragRate() const { return c2_ / c3_; }
  /// Line tension at the confluence point, Tc = C1·u·|u| + Mc·ÿc.
  double lineTension(double confluenceVelocity, double confluenceAcceleration) const;
  /// ÿp (positive up), eq. (14b), the same in both formulations.
  double payloadAcceleration(double gasForce, double confluenceVelocity, double confluenceAcceleration) const;
  /// ÿ relative to the cylinder: eq. (14a), or (F − N·Tc − Wpist)/Mpist − ÿp when consistent.
  double pistonAcceleration(double gasForce, double confluenceVelocity, double confluenceAcceleration) const;

  /// The same closed form where the canopy's air follows its altitude (`environment.density:
  /// altitude`, analytic/detail/altitude.hpp): the apparent mass `apparentMass` (kg) at the
  /// canopy's height and the line tension's part that does not depend on ÿc, `velocityTension`
  /// = C1(h)·u|u| − ½·Mc'(h)·ẏc² (N), in place of C1·u|u| and Mc:
  ///   ÿc = (c5·F + c4 − k2·V)/(Mc(h)·k2 + Mp·Mpist),
  /// k2 = c2/C1 (the drag's mass factor, each formulation's own), so that the tension is
  /// Tc = V + Mc(h)·ÿc.
  PRSLS_INTERNAL double confluenceAccelerationWith(double gasForce, double velocityTension, double apparentMass) const {
    return (c5_ * system_.drivingForce(gasForce) - dragMassFactor_ * velocityTension + c4_) /
           (apparentMass * dragMassFactor_ + massProduct_);
  }
  /// ÿp and ÿ for a line tension `tension` (N) at the confluence point.
  PRSLS_INTERNAL double payloadAccelerationFor(double gasForce, double tension) const;
  PRSLS_INTERNAL double pistonAccelerationFor(double gasForce, double tension) const;

  Formulation formulation() const { return formulation_; }
  const ThreeMassSystem& system() const { return system_; }

private:
  const ThreeMassSystem& system_;
  Formulation formulation_;
  // Coefficients of ÿc = (c5·F − c2·ẏc|ẏc| + c4)/c3 (the seed's C4 enters with its sign flipped);
  // c2 = C1·k2 and c3 = Mc·k2 + Mp·Mpist in both formulations.
  double c2_, c3_, c4_, c5_;
  double dragMassFactor_, massProduct_;  // k2, Mp·Mpist
};

// The accelerations are defined here, inline, because the integrators evaluate them at every
// stage of every step: inlined, one evaluation computes the line tension and the driving force
// once for all three (the same operations on the same operands, so the same bits).

inline double ThreeMassDynamics::confluenceAcceleration(double gasForce, double confluenceVelocity) const {
  const double airspeed = system_.canopyAirspeed(confluenceVelocity);
  return (c5_ * system_.drivingForce(gasForce) - c2_ * airspeed * std::abs(airspeed) + c4_) / c3_;
}

inline double ThreeMassDynamics::confluenceForcing(double gasForce) const {
  return (c5_ * system_.drivingForce(gasForce) + c4_) / c3_;
}

inline double ThreeMassDynamics::lineTension(double confluenceVelocity, double confluenceAcceleration) const {
  return system_.canopyDrag(confluenceVelocity) + system_.parachute().apparentMass() * confluenceAcceleration;
}

inline double ThreeMassDynamics::payloadAccelerationFor(double gasForce, double tension) const {
  const double n = system_.mechanicalAdvantage();
  return ((n + 1) * tension - system_.drivingForce(gasForce) - system_.payloadWeight()) / system_.payloadMass();
}

inline double ThreeMassDynamics::pistonAccelerationFor(double gasForce, double tension) const {
  const double n = system_.mechanicalAdvantage();
  const double netPistonForce = system_.drivingForce(gasForce) - n * tension - system_.pistonWeight();
  const double absoluteAcceleration = netPistonForce / system_.pistonMass();
  if (formulation_ == Formulation::Report) return absoluteAcceleration;
  return absoluteAcceleration - payloadAccelerationFor(gasForce, tension);
}

inline double ThreeMassDynamics::payloadAcceleration(double gasForce, double confluenceVelocity,
                                                     double confluenceAcceleration) const {
  return payloadAccelerationFor(gasForce, lineTension(confluenceVelocity, confluenceAcceleration));
}

inline double ThreeMassDynamics::pistonAcceleration(double gasForce, double confluenceVelocity,
                                                    double confluenceAcceleration) const {
  return pistonAccelerationFor(gasForce, lineTension(confluenceVelocity, confluenceAcceleration));
}

}  // namespace prsls

PRSLS_PUBLIC_END
