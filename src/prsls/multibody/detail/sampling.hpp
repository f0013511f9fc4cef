#pragma once
/// @file
/// The multibody engine's rows: what the history needs of one instant (Snapshot), read off a
/// realized state or interpolated between two integrator steps, and the history row it maps to.
///
/// Rows between steps come from a quintic Hermite dense output (numerics/dense_output.hpp): each
/// slider coordinate from its value, rate and acceleration at both ends, each work integral from
/// the work, its power and the power's rate. A Simbody realization costs about 25 µs, far more
/// than the arithmetic, so samples realize nothing unless the line tension needs it.

#include <Simbody.h>

#include <vector>

#include "prsls/multibody/detail/assembled_system.hpp"
#include "prsls/numerics/dense_output.hpp"
#include "prsls/physics/valve_flow.hpp"
#include "prsls/results/run_result.hpp"

namespace prsls::multibody {

/// What the history needs of one instant: per body, its slider coordinate with rate and
/// acceleration; per ledger channel, the work done with its power and the power's rate; the
/// line tension.
struct Snapshot {
  double time = 0;
  std::vector<numerics::Kinematic> coordinates;  ///< AssembledSystem::bodies order
  std::vector<numerics::Kinematic> work;         ///< StandardWork order, then the extensions
  double lineTension = 0;
  double impactWork = 0;  ///< kinetic energy taken by the piston's lock (≤ 0)
  bool pistonLocked = false;  ///< on either stop (its slider locked)
  /// On its top stop at full stroke, which is what the history's piston_locked and a landing's
  /// phase (after the stroke) mean; the bottom stop (a valve still opening, a gas too weak to lift
  /// it) is not.
  bool onTopStop = false;
  /// The elements' continuous states (AssembledSystem::stateOwners, one after another), each with
  /// its rate; and the declared columns (AssembledSystem::columns), with their rates where known
  /// (NaN otherwise).
  std::vector<numerics::Kinematic> states, columns;
};

class Sampler {
public:
  explicit Sampler(const AssembledSystem& system);

  /// Reads a snapshot off a state, realizing it through Acceleration if needed.
  Snapshot capture(const SimTK::State& state) const;
  /// The snapshot at t between two captured ones; `pattern` is a state of the system to realize
  /// from where the tension needs it. Without `exact`, what needs the equations at the instant
  /// (rowsNeedEquations()) is left interpolated: for a snapshot made into a state, or completed
  /// by the direct solver's equations.
  Snapshot interpolate(const Snapshot& a, const Snapshot& b, double t, const SimTK::State& pattern,
                       bool exact = true) const;
  /// The same into `snap`, reusing its storage (samples are the engine's hot loop).
  void interpolateInto(const Snapshot& a, const Snapshot& b, double t, const SimTK::State& pattern, Snapshot& snap,
                       bool exact = true) const;
  /// Rows need the equations at their instant: the line tension where the payload's side carries
  /// more than gravity, the gas and the stops; declared columns without rates.
  bool rowsNeedEquations() const { return !system_.payloadSideClosed() || hasRatelessColumns_; }
  /// A state at the instant of `snap`, on the pattern of `pattern`: event rows and the lock
  /// start from the dense output's fifth-order state, not the integrator's third-order one.
  SimTK::State stateFrom(const Snapshot& snap, const SimTK::State& pattern) const;
  /// The same into `state`, a state of the system (no copy: the landing's many evaluations).
  void writeInto(const Snapshot& snap, SimTK::State& state) const;
  /// The history row of `snap`.
  Station toStation(const Snapshot& snap, int step, double previousTime, double initialKineticEnergy) const;
  /// Kinetic energy of every body, apparent mass included, J.
  double kineticEnergy(const Snapshot& snap) const;
  /// The line tension from the pulleys' multiplier (state realized through Acceleration).
  double tensionFromMultiplier(const SimTK::State& state) const;

private:
  /// Calls visit(i, velocity, acceleration) with each body's motion in Ground, composed from
  /// the sliders' rates (a body moves with its parent plus its own slide; none rotates).
  template <typename Visit>
  void forEachGroundMotion(const Snapshot& snap, Visit visit) const;

  const AssembledSystem& system_;
  /// A declared column without a rate: samples then realize their state to read it exactly (a
  /// line between steps tens of milliseconds apart is not the column).
  bool hasRatelessColumns_ = false;
};

}  // namespace prsls::multibody
