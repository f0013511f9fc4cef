#pragma once
/// @file
/// The multibody engine's direct solver: Dormand–Prince (order 5, Boost.Odeint's, error
/// controlled) on a slider model's equations solved directly (slider_equations.hpp), in place
/// of Simbody's integrator and realizations. The run (simbody_engine.cpp) drives it as it
/// drives Simbody's: a step at a time, re-initialized from a Simbody State at its events (the
/// piston's lock and release, made by Simbody's own projections), rows and events on the
/// quintic dense output between the steps' snapshots. Unlike Simbody's integrators it does
/// not stop a step at an event witness's root: the run finds every crossing on the dense
/// output anyway, so a step merely carries it, and the run with a ground and the one past it
/// take the same steps to the last bit.
///
/// A stiff model (elastic lines, springs) is integrated instead by Radau IIA of order 5
/// (numerics/detail/radau_iia.hpp) on plain arrays: L-stable, the Jacobian by differences of
/// the direct equations and reused while Newton contracts fast. It replaced CPodes' BDF driven on
/// the same equations, four fifths of whose time was its SimTK::Vector arithmetic (Debian's
/// SUNDIALS CVODE cannot share a process with Simbody: libSimTKmath exports SUNDIALS 2's N_V*
/// functions under the names CVODE 6 uses).
///
/// State vector: each slider's coordinate (m), then each one's rate (m/s), then each ledger
/// channel's work (J); a locked piston's coordinate and rate stay where its stop holds them.

#include <Simbody.h>

#include <memory>
#include <vector>

#include "prsls/multibody/detail/assembled_system.hpp"
#include "prsls/multibody/detail/sampling.hpp"
#include "prsls/multibody/detail/slider_equations.hpp"
#include "prsls/numerics/detail/radau_iia.hpp"

namespace prsls::multibody {

class DirectIntegrator {
public:
  /// Tolerances of the error control, relative and absolute (SI units of each state); steps at
  /// most `maxStep` s (0: no cap); `stiff`: Radau IIA instead of Dormand–Prince.
  DirectIntegrator(const AssembledSystem& system, const SliderEquations& equations, double relativeTolerance,
                   double absoluteTolerance, double maxStep, bool stiff = false);
  ~DirectIntegrator();
  DirectIntegrator(const DirectIntegrator&) = delete;
  DirectIntegrator& operator=(const DirectIntegrator&) = delete;

  /// Starts (again) from `state`: its time, coordinates, rates, works and the piston's lock.
  void initialize(const SimTK::State& state);
  /// One accepted step, ending at `endTime` if it would pass it; true when it ends there.
  bool step(double endTime);
  /// The instant the last initialize() or step() reached (from the left where the step turned a
  /// branch of a law with switches: the step's own law at its end).
  const Snapshot& snapshot() const { return current_; }
  /// Makes `snap` (the last step's end) the start of the next step: where that step turned a
  /// branch, its accelerations and power rates from the right (the impact's work kept).
  void continueFrom(Snapshot& snap) const;
  double time() const { return current_.time; }
  bool pistonLocked() const { return locked_; }
  /// A state of the system with the piston's lock as it is: states made from snapshots copy it.
  const SimTK::State& pattern() const { return pattern_; }
  /// The locked piston's stop reaction at an instant (slider_equations.hpp), N.
  double stopReaction(const Snapshot& snap);
  /// Completes an interpolated snapshot (Sampler::interpolateInto without `exact`) from the
  /// equations at its instant: the line tension and the declared columns without rates.
  void complete(Snapshot& snap);

private:
  class Stepper;
  void derivatives(const double* y, double* rate, double t);
  void derivatives(const std::vector<double>& y, std::vector<double>& rate, double t) { derivatives(y.data(), rate.data(), t); }
  /// The snapshot of state y at t on the held branches `held` (null: by the signs).
  void snapshotAt(const std::vector<double>& y, double t, const signed char* held, Snapshot& snap);
  /// The branches the stiff integrator holds now (null: none).
  const signed char* heldBranches() const;
  /// The equations at a snapshot's instant, into the workspace.
  void evaluateAt(const Snapshot& snap);

  const AssembledSystem& system_;
  const SliderEquations& equations_;
  std::unique_ptr<Stepper> stepper_;
  std::unique_ptr<numerics::RadauIIA> stiff_;
  SliderEquations::Workspace workspace_;
  /// The instant whose equations the workspace holds (its motion, loads and accelerations), if
  /// it holds one: an integrator's last evaluation is usually at the state its step ends in (a
  /// Radau step's rates there, Dormand–Prince's last stage), so the step's snapshot need not
  /// evaluate them again.
  struct WorkspaceInstant {
    bool valid = false, locked = false, byHeldBranches = false;
    double time = 0;
    std::vector<double> motion;          ///< coordinates, then rates
    std::vector<signed char> branches;   ///< the branches held there, where byHeldBranches
    bool matches(const double* y, double t, const signed char* held, bool pistonLocked, std::size_t size) const;
  };
  void noteWorkspace(const double* y, double t, const signed char* held);
  WorkspaceInstant inWorkspace_;
  std::size_t bodies_, channels_;
  bool locked_ = false, turned_ = false;
  double initialStep_;
  SimTK::State pattern_;
  Snapshot current_, rightLimit_;
  std::vector<double> powers_, interpolated_, completeQ_, completeU_;
};

}  // namespace prsls::multibody
