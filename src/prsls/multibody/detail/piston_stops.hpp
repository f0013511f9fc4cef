#pragma once
/// @file
/// The piston's stops in the multibody engine. At full stroke (with a ground to reach) and on
/// falling back into the cylinder, the piston hits a stop and stays: its slider is locked and
/// an inelastic impulse stops it relative to the cylinder. On its bottom stop it stays while
/// the stop pushes and is released when the stop would have to pull.

#include <Simbody.h>

#include "prsls/multibody/detail/assembled_system.hpp"

namespace prsls::multibody {

/// Locks the piston's slider at `stop` (m) and applies the inelastic impulse that stops it
/// relative to the cylinder. The impulse is internal, so the new speeds are the mass-matrix
/// projection of the old onto the constraints (pulleys and lock):
///   u⁺ = u⁻ − M⁻¹Gᵀ(GM⁻¹Gᵀ)⁻¹G·u⁻,
/// which keeps the momentum and loses the least kinetic energy any inelastic lock can.
SimTK::State lockPiston(const AssembledSystem& system, const SimTK::State& atStop, double stop);

/// The inelastic impulse onto the constraints in force in `state` (the couplings it enables, a
/// locked piston): a line jerking taut. The same projection as the lock's.
SimTK::State projectOntoConstraints(const AssembledSystem& system, const SimTK::State& state);

/// The force a locked piston's stop exerts on it along its travel, N (positive: pushing it
/// toward retraction), from the lock's prescribed-motion multiplier; the state is realized
/// through Acceleration.
double stopReaction(const AssembledSystem& system, const SimTK::State& state);

}  // namespace prsls::multibody
