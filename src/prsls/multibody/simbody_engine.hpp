#pragma once
/// @file
/// The multibody engine: the scenario's system built on Simbody from a URDF model
/// description — sliders for the bodies, a coordinate coupler for the pulleys, custom force
/// elements for gas and drag, the parachute's apparent mass as its inertia. It computes the
/// consistent formulation (the piston slides on the cylinder).
///
/// Build once, run many times: the constructor builds and realizes the Simbody system (and,
/// where the model allows, assembles its equations for the direct solver: SimbodySettings::
/// solver); run() integrates a fresh state and shares nothing mutable between calls.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "prsls/multibody/model_description.hpp"
#include "prsls/results/run_result.hpp"
#include "prsls/scenario/scenario.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

/// The most history rows a sampled run writes: max_time / outputInterval may be at most this (a
/// row is a few hundred bytes in memory and in history.csv).
constexpr double kMaxHistoryRows = 1e6;

struct SimbodySettings {
  double accuracy = 1e-6;             ///< relative accuracy of Runge–Kutta–Fehlberg
  /// s between history rows; 0: one row per integrator step. At least max_time / kMaxHistoryRows
  /// (the engine refuses a finer one).
  double outputInterval = 1e-3;
  double maxStepWhenSampling = 0.05;  ///< s; integrator step cap when rows are interpolated
  /// The pulleys' constraint: the same equation either way (tested); ours is faster.
  enum class Coupling { LinearCoupling, SimbodyCoordinateCoupler };
  Coupling coupling = Coupling::LinearCoupling;
  /// Runge–Kutta–Fehlberg (explicit, order 5): the fewest realizations on smooth, rigid
  /// models. CPodes BDF (implicit, variable order): for stiff ones, such as elastic lines,
  /// whose light nodes ring fast and would hold an explicit method to tiny steps (Tustin with
  /// 4-segment nylon lines: 0.83 s by RKF, 0.12 s by BDF). Automatic: BDF when the model has
  /// elastic elements, else RKF.
  enum class Integrator { Automatic, RungeKuttaFehlberg, CPodesBdf };
  Integrator integrator = Integrator::Automatic;
  /// BDF's relative accuracy. Its error control is looser than RKF's at the same setting:
  /// at 1e-6 the elastic Tustin ledger closes to 9e-6 of the gas work, at 1e-8 to 1e-7.
  double bdfAccuracy = 1e-8;
  /// Integrator steps a run may take before it gives up with a diagnosis (a few minutes'
  /// work; Tustin takes about 20 steps rigid, 400 with elastic lines).
  long maxSteps = 500000;  // Tustin takes about 20; an elastic 16-segment model some thousands
  /// How a run is integrated. Direct: the slider model's equations assembled once and solved
  /// directly (no body rotates and every joint's axis is fixed, so the mass matrix and the
  /// couplings are constant), Dormand–Prince at `directTolerance`, without a Simbody
  /// realization a step; for models whose every force element has a plain form
  /// (multibody/slider_form.hpp) and that are not stiff. Simbody: its integrators on its
  /// realizations, the reference, and what every other model runs on. Automatic: direct where
  /// the model allows it and the integrator and the coupling are left at their defaults.
  enum class Solver { Automatic, Simbody, Direct };
  Solver solver = Solver::Automatic;
  /// The direct solver's relative tolerance, that of the analytic engine's adaptive scheme, or
  /// `accuracy` where that is tighter; its absolute tolerance is a hundredth of it in each
  /// state's SI unit.
  double directTolerance = 1e-10;
  /// Called after every integrator step with the simulated time and max_time, s (a slow
  /// elastic model's progress on a terminal); none by default.
  std::function<void(double simulatedTime, double maxTime)> progress;
};

/// Runs forked from a run where they would end, so that one integration gives several. A run's
/// steps do not depend on an event witness that has not changed sign, so the run with an
/// activation height h is the run with a ground beyond reach up to the step where the payload
/// reaches h, and the run without one is it up to full stroke: both bit for bit (tested).
struct SimbodyForks {
  /// Receives the run as it would have ended at full stroke without an activation height
  /// (when the run, which must have one, reaches full stroke).
  RunResult* atFullStroke = nullptr;
  /// With groundHeight (m, below the activation point; it must be less than the run's own
  /// activation height): receives the run as it would have ended on that ground, if the run
  /// reaches it on Runge–Kutta–Fehlberg. Not on BDF: CPodes ends a step at any witness's root
  /// itself, so there the run with the ground takes a shorter last step; run it apart.
  RunResult* atGround = nullptr;
  std::optional<double> groundHeight;
};

class SimbodyEngine {
public:
  /// Binds `model` to `scenario` (masses, N, gas, parachute). Throws InputError naming the
  /// model element when the model lacks what the scenario needs or contradicts it.
  SimbodyEngine(const Scenario& scenario, const ModelDescription& model, SimbodySettings settings = {});
  ~SimbodyEngine();
  SimbodyEngine(const SimbodyEngine&) = delete;
  SimbodyEngine& operator=(const SimbodyEngine&) = delete;

  /// From valve opening to full stroke or max_time, sampled every outputInterval and at the end.
  /// With an activation height the piston locks at full stroke and the run goes on to the
  /// ground. `forks` asks for runs that end earlier, copied from this one where they end.
  RunResult run(const SimbodyForks& forks = {}) const;

  /// The model's terminal velocity, m/s: its whole suspended weight (every body's) on its
  /// canopies' drag, the steady descent every run starts from.
  double terminalVelocity() const;

private:
  struct System;
  std::unique_ptr<System> system_;
};

/// What `model` with `scenario` has beyond the report's three masses, in words (empty for the
/// shipped prsls.urdf and a three-mass scenario): extra bodies, force elements other than gas
/// and drag, a canopy weight, a valve opening time, an orifice valve.
std::vector<std::string> modelExtensions(const Scenario& scenario, const ModelDescription& model);

/// The integrator and the solver by the words the command line and Python take: "auto" (or
/// ""), "rkf", "bdf"; "auto" (or ""), "direct", "simbody". Nothing for another word.
std::optional<SimbodySettings::Integrator> integratorNamed(const std::string& word);
std::optional<SimbodySettings::Solver> solverNamed(const std::string& word);

/// Loads the scenario's model file and runs it once (forks: as for SimbodyEngine::run).
RunResult runSimbody(const Scenario& scenario, const SimbodySettings& settings = {}, const SimbodyForks& forks = {});

}  // namespace prsls

PRSLS_PUBLIC_END
