#pragma once
/// @file
/// The trigger: what opens the valve, and where. Before the valve opens the system is in its
/// steady descent (in still air, every body at the terminal velocity VT, the lines at their
/// static loads), so the payload's height above the ground is H(t) = H0 − VT·t exactly, t from
/// the run's start at H0 (simulation.start_height). A sensor turns that into a decision, and
/// the valve opens a latency and a firing delay later:
///  - ideal: the valve opens at the scenario's activation height (no sensor);
///  - probe: a contact probe hanging `length` below the payload's base decides when its tip
///    touches, H = length;
///  - altimeter: sample k at t_k = phase + k/rate reads
///      r_k = H(t_k) + terrain offset + bias + w_k + n_k,
///    w_k white normal noise (σ_w), n_k first-order Gauss–Markov (σ_c, correlation time τ:
///    n_k = ρ·n_{k−1} + √(1 − ρ²)·σ_c·ε_k, ρ = exp(−Δt/τ), n_0 drawn from its stationary law),
///    quantised to the resolution (rounded to the nearest multiple), lost with the dropout
///    probability (a lost sample neither counts nor breaks a run of confirmations); the
///    decision is the first sample that makes `confirm` consecutive received readings at or
///    below the threshold, at t_k + latency.
/// The firing delay is normal (mean, σ) truncated at zero, drawn by its inverse CDF. All draws
/// of one firing come from one generator seeded by (seed, draw), so a draw is the same bytes
/// wherever it is made. SI units.

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "prsls/results/run_result.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/scenario/scenario.hpp"
#include "prsls/touchdown/impact_curve.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

/// The start height a scenario's run begins its steady descent at: simulation.start_height, or
/// the trigger's reach (threshold plus terrain offset less bias, or the probe's length, or the
/// activation height) plus 3 s of steady descent at `terminalVelocity`.
double startHeight(const Scenario& scenario, double terminalVelocity);

/// Whether the air after valve opening depends on the height above the ground (a sheared wind,
/// Dryden turbulence, the density read at altitude), so that a run past any ground flies
/// through another air than the run that stops at the ground, and stands for no activation
/// height but its own: an activation study then runs each height (sweep/case_study.hpp).
bool airDependsOnGround(const Scenario& scenario);

/// The scenario an activation study runs: the valve opened at no sensor's word, and a ground
/// no descent reaches, so that one run past it serves every height and every draw. Refuses
/// (touchdown/detail/ground_dependence.hpp) a wind that depends on where the ground is.
Scenario pastAnyGround(const Scenario& scenario);


/// The drop without retraction: the valve never fires (trigger.sensor none), so the payload
/// lands at its terminal velocity with the piston locked (`prsls run --no-retraction`).
Scenario withoutRetraction(const Scenario& scenario);

/// One firing of the scenario's trigger in the steady descent at `airspeed` (m/s, the terminal
/// velocity through the air; over the ground less the scenario's steady updraft, wind.vertical),
/// draw number `draw` of its seed. The ideal trigger opens at the activation height. A probe's
/// reach is its length times the cosine of the line's swing (payload.initial_swing_angle).
/// Throws InputError when an updraft holds the payload up.
TriggerFiring fireTrigger(const Scenario& scenario, double airspeed, std::uint64_t draw = 0);

/// One setting of a trigger study: the threshold (altimeter) or the probe's length, and how its
/// draws landed.
struct TriggerSetting {
  double setting = 0;          ///< m
  long draws = 0, soft = 0;    ///< soft: landed at or under the target speed
  double probability = 0;      ///< soft / draws
  double ciLow = 0, ciHigh = 0;  ///< Wilson 95 %
  double meanImpact = 0, p95Impact = 0;  ///< m/s, over the draws
  /// The setting in feet as a person sets it: the grid's value to a nanofoot, so that 14 ft
  /// reads 14, not the 13.999999999999998 of its trip through metres.
  double feet() const { return std::round(report_units::feet(setting) * 1e9) / 1e9; }
};

struct TriggerStudy {
  std::vector<TriggerSetting> settings;  ///< increasing
  std::size_t best = 0;                  ///< the most soft landings; of tied ones, the middle of the longest run
  long draws = 0;
  TriggerSensor sensor = TriggerSensor::Altimeter;
};

/// The most firings a trigger study makes (settings × draws): about a minute.
inline constexpr double kMostTriggerFirings = 1e8;

/// The probability of a soft landing at each setting from `from` to `to` every `step` (m), over
/// `draws` firings of the scenario's trigger (draws 0 … draws − 1 of its seed), each landing at
/// the impact `curve` gives for its opening height (one run past the ground serves every draw:
/// in still air nothing before the valve opens depends on where it opens). A trigger that never
/// fires lands at the terminal velocity. Throws std::invalid_argument for an ideal trigger or
/// more than kMostTriggerFirings firings.
TriggerStudy studyTrigger(const ImpactCurve& curve, const Scenario& scenario, double terminalVelocity, double from,
                          double to, double step, long draws, double targetSpeed);

}  // namespace prsls

PRSLS_PUBLIC_END
