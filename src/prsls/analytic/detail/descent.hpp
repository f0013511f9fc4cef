#pragma once
/// @file
/// The analytic engine's drop to the ground: ground contact within a station (on the scheme's
/// own interpolant, acceleration linear in time), and after full stroke the piston's lock and
/// the locked descent in closed form (physics/locked_descent.hpp).
///
/// Lock rule, both formulations: the piston stops on its top stop without rebound, an
/// inelastic impulse internal to the system, so the physical momentum
/// Mp·ẏp + Mpist·(ẏp + ẏ) − Mc·ẏc (up positive, the canopy's apparent mass included) is kept
/// while the line becomes a fixed length and everything moves with one velocity. The seed
/// formulation's ẏ is read, as everywhere in the ledger, as the piston's speed relative to
/// the cylinder.

#include <optional>

#include "prsls/physics/locked_descent.hpp"
#include "prsls/physics/three_mass_system.hpp"
#include "prsls/results/run_result.hpp"

namespace prsls {

/// The state at time `tau` into the step from `previous` to `next` (0 ≤ tau ≤ next − previous),
/// with each coordinate's acceleration linear in time over the step, as the scheme assumes.
Station interpolateWithinStep(const ThreeMassSystem& system, const Station& previous, const Station& next,
                              double tau);

/// Notes in `run` the payload's least speed inside the step from `previous` to `next`, on the
/// scheme's interpolant, when it lies inside the step (RunResult::noteLeastPayloadSpeed).
void noteLeastSpeedWithinStep(const Station& previous, const Station& next, RunResult& run);

/// The first state in the step from `previous` to `next` at which the payload has dropped
/// `activationHeight`, or nullopt if it does not get there within the step.
std::optional<Station> groundContactWithinStep(const ThreeMassSystem& system, const Station& previous,
                                               const Station& next, double activationHeight);

/// The lock at `atStroke` (a full-stroke station) and the locked descent after it, to
/// `maxTime`: what lockAndDescend follows row by row, in closed form for an impact curve.
LockedTail lockedTailOf(const ThreeMassSystem& system, const Station& atStroke, double maxTime);

/// The lock's row: `atStroke` with every body at the common velocity `commonVelocityUp` (the
/// piston at rest on the cylinder). Notes run.lock and the kinetic energy the lock takes (the
/// impact channel), `kineticEnergy` of the locked motion being what is left.
template <typename KineticEnergy>
Station lockedRow(const Station& atStroke, double commonVelocityUp, KineticEnergy kineticEnergy, RunResult& run) {
  Station locked = atStroke;
  locked.pistonLocked = true;
  locked.motion.pistonVelocity = 0;
  locked.motion.payloadVelocity = commonVelocityUp;
  locked.motion.confluenceVelocity = -commonVelocityUp;
  const double lossOfKineticEnergy = atStroke.kineticEnergy - kineticEnergy(locked.motion);
  run.lock = RunResult::Lock{atStroke.time, -atStroke.motion.payloadVelocity, -commonVelocityUp, lossOfKineticEnergy};
  locked.impactWork = atStroke.impactWork - lossOfKineticEnergy;
  return locked;
}

/// Locks the piston at the run's last station (full stroke) and follows the locked descent,
/// a row every `outputInterval`, to ground contact at `activationHeight` or to `maxTime`.
/// Sets run.lock, and run.impact / run.endReason.
void lockAndDescend(const ThreeMassSystem& system, double activationHeight, double maxTime, double outputInterval,
                    RunResult& run);

/// Whether the gas cannot lift the piston off its bottom stop at valve opening: with the whole
/// system descending steadily, the piston's acceleration relative to the cylinder is negative
/// (the gas's driving force short of N line tensions and the piston's weight). The multibody
/// engine's criterion, on this formulation's equations.
bool pistonStaysOnBottomStop(const ThreeMassSystem& system, Formulation formulation);

/// The run of a piston the gas cannot lift: it stays on its bottom stop, the line keeps its
/// length, and the system descends as one body at terminal velocity under its steady load (the
/// line tension is the suspended weight), a row every `outputInterval`, to the ground at the
/// scenario's activation height when `stopsAtGround` or to max_time. The verdict is a stall
/// (touchdown when the ground comes first) with its evidence, as the multibody engine gives it.
RunResult runOnBottomStop(const Scenario& scenario, const ThreeMassSystem& system, bool stopsAtGround,
                          double outputInterval);
/// The verdict of such a run once its descent is followed from `start`: a stall (touchdown when
/// the ground came first) with its evidence.
void noteStallOnBottomStop(const ThreeMassSystem& system, const Station& start, RunResult& run);

}  // namespace prsls
