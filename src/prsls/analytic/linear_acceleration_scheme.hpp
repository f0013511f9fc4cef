#pragma once
/// @file
/// The report's integration scheme (docs/theory.md §6), ported from its
/// FORTRAN listing: the linear-acceleration method stepped in piston displacement. Station i
/// sits at a prescribed piston displacement; the time step that brings the piston there is
/// found by iteration, and within each trial the canopy's implicit equation of motion is
/// solved.
///
/// Two variants:
///  - listing: the listing's own iterations, trial for trial (its first guess Δt = 0.1 s, its
///    halving and rescaling, its fixed point for the canopy, its 1e-5 in tolerances), so that
///    wherever the listing ends, this ends with the same stations. Its iterations are bounded
///    far beyond what the listing needs, and a repeating iterate (a cycle: the listing would
///    loop forever) ends them at once.
///  - refined: the canopy's equation solved in closed form, the time step bracketed and found
///    by regula falsi to 1e-10 of the stroke, stations split where their time step is long.
///
/// When no time step is found, the physics decides the verdict, not the trial count: the
/// scheme's piston displacement over a step from the last station, y(Δt), is searched for its
/// maximum over every Δt up to max_time. If that maximum lies below the station, the piston
/// cannot get there (it stalls); if the piston is still rising at max_time, the run ends at
/// max_time; only if the station is within reach and the iteration failed anyway is the
/// verdict an iteration limit.

#include <optional>
#include <string>

#include "prsls/physics/three_mass_system.hpp"
#include "prsls/results/run_result.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

struct SchemeSettings {
  double initialTimeStep = 0.1;            ///< s; the listing's first guess at every station
  double displacementTolerance = 2.54e-7;  ///< m (1e-5 in), for both iterations, as the listing
  /// Time-step trials per station. The listing needs 217 at Tustin's first station, at most
  /// about 4e4 on plausible retractors (20 000 drawn from 20 to 5000 lbf), and about 2.5e7 on
  /// the most marginal input tried (a 1000 ft canopy on the Tustin retractor).
  long maxTimeStepTrials = 50000000;
  /// Fixed-point iterations of the canopy per trial (the listing's inner loop; a few hundred
  /// at most where it converges).
  long maxFixedPointIterations = 1000000;
  /// s; a station whose time step exceeds this is split into two half-stations (not written
  /// out), recursively. Zero (the listing) never splits.
  double maxTimeStep = 0;
  int maxSplitDepth = 24;
  /// The refined scheme's search: the canopy's equation in closed form and the time step
  /// bracketed and found by regula falsi, instead of the listing's iterations.
  bool refined = false;

  /// The settings of a scenario's `simulation.scheme` for `system`.
  static SchemeSettings forScenario(const Scenario& scenario, const ThreeMassSystem& system);
};

class LinearAccelerationScheme {
public:
  LinearAccelerationScheme(const ThreeMassSystem& system, Formulation formulation, SchemeSettings settings = {});

  /// The state at valve opening: at rest relative to each other, descending at terminal velocity.
  Station initialStation() const;

  /// Why no station was reached, and what the run's verdict is.
  struct Failure {
    EndReason verdict = EndReason::Stalled;  ///< Stalled, MaxTime or IterationLimit
    RunResult::Stall stall;                  ///< when Stalled
    RunResult::IterationLimit limit;         ///< when IterationLimit
  };
  /// The station at piston displacement `target`, or why there is none. `increment` is the
  /// station spacing Δy that the step search scales by; `horizon` (s) is the longest time step
  /// worth taking (the time left to max_time). `*trials` counts the time-step trials spent.
  struct Advance {
    std::optional<Station> station;
    std::optional<Failure> failure;
  };
  Advance advance(const Station& previous, double target, double increment, double horizon, long* trials) const;

private:
  struct Trial;
  Advance advanceSplitting(const Station& previous, double target, double increment, double horizon, int depth,
                           long* trials) const;
  Advance advanceListing(const Station& previous, double target, double increment, double horizon,
                         long* trials) const;
  Advance advanceRefined(const Station& previous, double target, double increment, double horizon,
                         long* trials) const;
  /// The listing's fixed point for the canopy; nullopt where the listing would loop forever
  /// (a non-finite or repeating iterate) or past the iteration budget (`*why` says which).
  std::optional<Trial> listingTrial(const Station& previous, double gasForce, double timeStep, std::string* why) const;
  /// The same step with the canopy's implicit equation solved exactly.
  Trial exactTrial(const Station& previous, double gasForce, double timeStep) const;
  /// The largest piston displacement y(Δt) a step from `previous` reaches for Δt in (0, upTo],
  /// and the step that reaches it; the gas force is the station's.
  struct Peak {
    double step = 0, displacement = 0;
  };
  Peak peakWithin(const Station& previous, double gasForce, double upTo) const;
  /// The verdict when the iteration found no station: from the maximum of y(Δt).
  Failure diagnose(const Station& previous, double target, double horizon, const std::string& iteration, long budget,
                   const std::string& why) const;
  Station completeStation(const Station& previous, double target, double gasForce, double timeStep,
                          const Trial& trial) const;

  const ThreeMassSystem& system_;
  ThreeMassDynamics dynamics_;
  SchemeSettings settings_;
  double initialKineticEnergy_;
};

/// Throws InputError naming the scenario key when the scenario asks for physics beyond the
/// report's three-mass model (a valve opening time, an orifice valve, a canopy weight): only the
/// multibody engine has those. Retractor friction acts within the three masses: both engines have
/// it. Elastic suspension lines belong to the multibody model and are ignored here.
void requireThreeMassScenario(const Scenario& scenario);
/// The scenario as the report's three-mass model sees it: an instantaneous valve, no canopy
/// weight, the density held at the drop zone where the scheme or a pad cannot read it at altitude
/// (what requireThreeMassScenario would refuse, removed).
Scenario threeMassReduction(Scenario scenario);
/// Runs the scenario's scheme (listing, refined or adaptive) from valve opening to full
/// stroke, max_time, a stall or an iteration limit; refuses what requireThreeMassScenario
/// refuses. `settings` default to SchemeSettings::forScenario.
RunResult runAnalytic(const Scenario& scenario);
RunResult runAnalytic(const Scenario& scenario, const SchemeSettings& settings);

/// A station scheme's two runs for a trade study's case (GroundRuns), from one pass over the
/// stations: each the run runAnalytic gives with and without the activation height, to the
/// last bit. Throws std::invalid_argument without an activation height, InputError for what
/// requireThreeMassScenario refuses.
GroundRuns runStationsToGroundAndPast(const Scenario& scenario);

}  // namespace prsls

PRSLS_PUBLIC_END
