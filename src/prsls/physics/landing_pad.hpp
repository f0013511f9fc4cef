#pragma once
/// @file
/// What the payload lands on: a paper honeycomb or a vented airbag under it, between the
/// payload's base and a rigid ground. One law for every engine; SI units.
///
/// Sign conventions: the crush d ≥ 0 is how far the pad's bottom would be below the ground were
/// the pad not there, i.e. the payload's drop since first contact (m); its rate ḋ > 0 crushing.
/// The pad's force on the payload is up (positive) and zero out of contact (d < 0).
///
/// Honeycomb: while it crushes, a constant force σ·A (the plateau); past the usable stroke
/// f·thickness it has densified, and a stiff spring k·(d − f·t) adds to it (bottoming). It does
/// not spring back: once the payload first stops on it (ḋ falls to zero) the plateau is spent
/// (PadState::plateauSpent) and only the densified spring can push; a payload that stops before
/// densifying is held where it stopped (the engines end the landing there, at rest). An impulse
/// that throws a crushing payload up (the piston locking, the lines jerking taut) spends it too;
/// a payload that leaves it and comes back down to the crushed cells' end (PadState::crushedTo)
/// crushes fresh cells at the plateau again.
///
/// Airbag: a bag of constant footprint A and height h, V = A·(h − d), holding air that was at
/// the drop zone's temperature and the bag's initial pressure at contact. The gas in the bag
/// expands or is compressed adiabatically and reversibly whatever leaves through the vent
/// (venting carries gas away, not the remaining gas's entropy), so p = p0·(ρ/ρ0)^γ and
/// T = T0·(p/p0)^((γ−1)/γ): the bag's one state is its gas mass m, ρ = m/V. Once the gauge
/// pressure reaches the vent's burst pressure the vent stays open (PadState::ventOpen) and the
/// gas leaves through it as isentropic nozzle flow, choked or not (physics/valve_flow.hpp's
/// flow function): ṁ = −Cd·A_v·√(p·ρ)·Ψ(p_amb/p). The push is (p − p_amb)·A while the bag is
/// above ambient (a slack bag pulls nothing), plus the same bottoming spring past f·h.
///
/// Soil, without a pad (Hunt–Crossley): F = K·d_ref·(d/d_ref)^n·(1 + 1.5·α·ḋ), never pulling,
/// K the secant stiffness at d_ref = 1 in and α = (1 − e)/v0 from the coefficient of
/// restitution e at the contact speed v0 (Hunt and Crossley's e ≈ 1 − α·v0, good for e near 1).

#include "prsls/scenario/scenario.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

/// A pad's state besides the crush: the bag's gas, and the two latches events set.
struct PadState {
  double bagGasMass = 0;      ///< kg, airbag
  double soilDamping = 0;     ///< s/m, soil: Hunt–Crossley's α at this landing's contact speed
  bool ventOpen = false;      ///< airbag: the vent has burst
  bool plateauSpent = false;  ///< honeycomb: the payload has stopped on it (or been thrown up off it)
  /// m, honeycomb: the crush where it was spent, the crushed cells' end. A payload that leaves
  /// and comes back down meets fresh cells there, which crush at the plateau again.
  double crushedTo = 0;
};

class LandingPadLaw {
public:
  /// `ambientPressure` Pa and `airTemperature` K are the drop zone's.
  LandingPadLaw(const Scenario::Landing& landing, double ambientPressure, double airTemperature);

  LandingPad kind() const { return kind_; }
  bool soil() const { return soil_; }
  /// The state at first contact at `contactSpeed` (m/s, down).
  PadState initialState(double contactSpeed) const;
  /// The pad's (or the soil's) push on the payload, N, up, at a crush and its rate (m/s,
  /// positive crushing); 0 out of contact (a crush below zero).
  double force(double crush, double crushRate, const PadState& state) const;
  /// d(bag gas mass)/dt, kg/s: the vent's outflow (≤ 0); 0 without a bag or with the vent shut.
  double bagMassRate(double crush, const PadState& state) const;
  /// The bag's pressure over ambient, Pa (0 without a bag).
  double bagGaugePressure(double crush, const PadState& state) const;
  /// The bag's gas temperature, K (the air's without a bag).
  double bagTemperature(double crush, const PadState& state) const;
  /// The vent's burst as a witness: gauge pressure − burst pressure, Pa, rising through zero;
  /// none once open, unvented, or without a bag.
  bool ventMayBurst(const PadState& state) const { return kind_ == LandingPad::Airbag && ventArea_ > 0 && !state.ventOpen; }
  double ventBurstWitness(double crush, const PadState& state) const {
    return bagGaugePressure(crush, state) - burstPressure_;
  }
  /// A spent honeycomb's fresh cells met again as a witness, m, falling through zero where the
  /// payload comes back down to the crushed cells' end. It starts a picometre positive at the
  /// instant the plateau is spent, so that a payload thrown up and back within one integrator
  /// step is seen (a witness that starts at zero would be skipped there).
  bool mayMeetFreshCells(const PadState& state) const { return kind_ == LandingPad::Honeycomb && state.plateauSpent; }
  static double freshCellsWitness(double crush, const PadState& state) { return state.crushedTo + 1e-12 - crush; }
  /// m, where the pad bottoms out (its usable stroke).
  double usableStroke() const { return usableStroke_; }

private:
  double bagVolume(double crush) const;
  double bagPressure(double crush, const PadState& state) const;
  LandingPad kind_;
  bool soil_ = false;
  double soilForceAtReference_ = 0, soilExponent_ = 1.5, soilRestitution_ = 0.5;  ///< N at 1 in; n; e
  double plateauForce_ = 0;  ///< N, σ·A
  double usableStroke_ = 0;  ///< m
  double densifiedStiffness_ = 0;
  double bagArea_ = 0, bagHeight_ = 0, ventArea_ = 0, burstPressure_ = 0, gamma_ = 1.4;
  double ambientPressure_, airTemperature_;
  double initialPressure_ = 0, initialDensity_ = 0;  ///< absolute Pa; kg/m³, of the bag at contact
};

}  // namespace prsls

PRSLS_PUBLIC_END
