#pragma once
/// @file
/// The analytic engine's landing: after first contact, the payload on its pad
/// (physics/landing_pad.hpp) with the canopy released, integrated by Dormand–Prince with dense
/// output whatever the flight's scheme. SI units, scenario.hpp's sign conventions.
///
/// With the lines cut at touchdown the canopy only slows under its drag, Mc·ÿc = −C1·ẏc|ẏc|,
/// and no longer pulls on anything. The piston, if still free, is driven by its gas alone:
/// Mpist·(ÿp + ÿ) = F_drive − Wpist, and the payload (cylinder, tank) feels the gas's reaction:
/// Mp·ÿp = F_pad − F_drive − Wp (the consistent formulation's, in either formulation: the
/// report's piston equation is a flight's). The piston locks, inelastically, on its top stop at
/// full stroke or on its bottom stop, as in flight; locked, payload and piston move as one.
/// A valve that never opened leaves the piston locked where it is.

#include "prsls/physics/three_mass_system.hpp"
#include "prsls/results/run_result.hpp"
#include "prsls/scenario/scenario.hpp"

namespace prsls {

/// Follows `run`, which ended at touchdown, through the landing on the scenario's pad: its rows
/// after contact, run.landing, the pad's ledger channel. Nothing when there is no pad or the run
/// did not touch down.
void followLanding(const Scenario& scenario, const ThreeMassSystem& system, RunResult& run);

}  // namespace prsls
