#pragma once
/// @file
/// The report's integration scheme (shared/docs/model.md §6), ported from its FORTRAN
/// listing: the linear-acceleration method stepped in piston displacement. Station i sits at
/// a prescribed piston displacement; the time step that brings the piston there is found by
/// iteration, and within each trial the canopy's implicit equation of motion is solved by
/// fixed-point iteration. Both iterations are bounded here (the listing's are not).

#include <optional>

#include "physics/three_mass_system.hpp"
#include "results/run_result.hpp"

namespace prsls {

struct SchemeSettings {
  double initialTimeStep = 0.1;             ///< s; the listing's first guess at every station
  double displacementTolerance = 2.54e-7;   ///< m (1e-5 in), for both iterations, as the listing
  int maxTimeStepTrials = 1000;             ///< per station; beyond it the piston has stalled
  int maxFixedPointIterations = 1000;       ///< per trial; beyond it the trial step is halved
  double minTimeStep = 1e-12;               ///< s; a smaller trial means the station is out of reach
  /// s; a station whose time step exceeds this is split into two half-stations (not written
  /// out), recursively. Zero (the listing) never splits.
  double maxTimeStep = 0;
  int maxSplitDepth = 24;
  /// Find each station's time step by regula falsi once bracketed (refined), not by the
  /// listing's rescaling alone.
  bool bracketTimeStep = false;

  /// The settings of a scenario's `simulation.scheme` for `system`.
  static SchemeSettings forScenario(const Scenario& scenario, const ThreeMassSystem& system);
};

class LinearAccelerationScheme {
public:
  LinearAccelerationScheme(const ThreeMassSystem& system, Formulation formulation, SchemeSettings settings = {});

  /// The state at valve opening: at rest relative to each other, descending at terminal velocity.
  Station initialStation() const;

  /// Either the station at piston displacement `target`, or nullopt when no time step brings
  /// the piston there within the trial budget (`*trials` says how many were spent).
  /// `increment` is the station spacing Δy that the step search scales by.
  std::optional<Station> advance(const Station& previous, double target, double increment, int* trials) const;

private:
  struct Trial;
  std::optional<Station> advanceSplitting(const Station& previous, double target, double increment, int depth,
                                          int* trials) const;
  std::optional<Station> advanceOnce(const Station& previous, double target, double increment, int* trials) const;
  std::optional<Trial> solveCanopy(const Station& previous, double gasForce, double timeStep) const;
  Station completeStation(const Station& previous, double target, double gasForce, double timeStep,
                          const Trial& trial) const;

  const ThreeMassSystem& system_;
  ThreeMassDynamics dynamics_;
  SchemeSettings settings_;
  double initialKineticEnergy_;
};

/// Runs the analytic engine on a scenario with its own formulation and piston step:
/// stations from valve opening to full stroke, max_time or a stall.
/// `settings` default to SchemeSettings::forScenario.
/// Throws InputError naming the scenario key when the scenario asks for physics beyond the
/// report's three-mass model (a valve opening time, an orifice valve, a canopy weight): only the
/// multibody engine has those. Retractor friction acts within the three masses: both engines have
/// it. Elastic suspension lines belong to the multibody model and are ignored here.
void requireThreeMassScenario(const Scenario& scenario);
/// The scenario as the report's three-mass model sees it: an instantaneous valve, no canopy
/// weight (what requireThreeMassScenario would refuse, removed).
Scenario threeMassReduction(Scenario scenario);
/// Runs the scenario's scheme; refuses what requireThreeMassScenario refuses.
RunResult runAnalytic(const Scenario& scenario);
RunResult runAnalytic(const Scenario& scenario, const SchemeSettings& settings);

}  // namespace prsls
