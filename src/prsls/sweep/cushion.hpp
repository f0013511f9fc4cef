#pragma once
/// @file
/// The trade the report was written for: how much honeycomb the retractor saves. For a load
/// factor limit n, the honeycomb's area sets its load, σ·A = n·m·g0 (the plateau's load factor
/// σ·A/(m·g0) with the piston locked); the least thickness that does not bottom out is then the
/// crush of a landing on a pad too thick to bottom, over the usable stroke fraction, verified by
/// a landing on that thickness. Once with the retractor fired at the scenario's best activation
/// height (the activation study's optimum), once without it (the valve never fired). SI units.

#include <optional>
#include <string>
#include <vector>

#include "prsls/engines/run_engine.hpp"
#include "prsls/scenario/scenario.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

/// One landing on the chosen pad.
struct CushionLanding {
  double contactSpeed = 0;       ///< m/s, positive down
  double thickness = 0;          ///< m, the least that does not bottom out
  double strokeUsed = 0;         ///< m
  double peakLoadFactor = 0, peakLoadFactorFiltered = 0;
  bool bottomedOut = false;      ///< at that thickness (false unless the verification failed)
  std::optional<double> activationHeight;  ///< m; none without retraction
  /// The verified landing's rows from contact: s after it, and the load factor (a + g)/g0.
  std::vector<double> timeAfterContact, loadFactor;
};

struct CushionStudy {
  double loadFactorLimit = 0;
  double crushStress = 0;  ///< Pa, the scenario's honeycomb's
  double area = 0;         ///< m², σ·A = n·m·g0
  CushionLanding withRetraction, withoutRetraction;
  /// m of honeycomb the retractor saves, and that as a share of the thickness without it.
  double thicknessSaved() const { return withoutRetraction.thickness - withRetraction.thickness; }
  double shareSaved() const { return thicknessSaved() / withoutRetraction.thickness; }
};

/// The study for `scenario`, whose landing is a honeycomb (its crush stress, usable fraction
/// and densified stiffness are kept; area and thickness are found). Throws InputError naming
/// `landing.pad` for another pad, and when the retractor finds no activation height.
CushionStudy studyCushion(const Scenario& scenario, double loadFactorLimit, Engine engine = Engine::Analytic);

}  // namespace prsls

PRSLS_PUBLIC_END
