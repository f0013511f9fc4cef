#pragma once
/// @file
/// Choosing an engine for a scenario and running it: one dispatcher for every command and for
/// sweeps. The analytic engine solves the report's three-mass model (its station schemes or
/// the adaptive one); the multibody engine builds the scenario's model on Simbody.

#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/results/run_result.hpp"
#include "prsls/scenario/scenario.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

enum class Engine { Analytic, Simbody };
const char* toString(Engine engine);

/// What `--engine auto` picks: the analytic engine for the report's three-mass model (the
/// bundled prsls.urdf and no physics beyond it), the multibody engine for any other (a model of
/// its own, a valve opening time, an orifice, a canopy weight).
Engine automaticEngine(const Scenario& scenario);

/// The engine a word names ("analytic", "simbody", or "auto": automaticEngine's choice for the
/// scenario). Throws std::invalid_argument for another word.
Engine engineNamed(const std::string& word, const Scenario& scenario);

/// Runs `scenario` on `engine` (the Simbody engine with `settings`).
RunResult runEngine(Engine engine, const Scenario& scenario, const SimbodySettings& settings = {});

/// Keeps a multibody run to kMaxHistoryRows history rows: an interval the user asked for
/// (`intervalAsked`) that would give more is refused (InputError naming --output-interval, with
/// the least that would do); the default one widens for a long max_time. Nothing for the
/// analytic engine.
void boundHistoryRows(Engine engine, const Scenario& scenario, SimbodySettings& settings, bool intervalAsked);

/// The one "run past the ground" of every engine and scheme: the run past the ground and,
/// forked from it, the run to the scenario's activation height, from one integration (the
/// analytic station schemes and the adaptive one fork themselves; the multibody engine forks at
/// its ground on Runge–Kutta–Fehlberg, and runs the case again where it cannot, on BDF).
/// Without an activation height, toGround is the run to full stroke (the Simbody run is then
/// forked there), or empty for the analytic engines, whose run past the stroke is in closed form
/// (analytic/descent.hpp). Multibody rows: one per integrator step, as summaries and impact
/// curves need. Throws InputError for air that depends on the ground (a sheared wind,
/// turbulence: touchdown/detail/ground_dependence.hpp), where a run past any ground would fly
/// through another air than the run that stops at the ground.
GroundRuns runToGroundAndPast(Engine engine, const Scenario& scenario);

}  // namespace prsls

PRSLS_PUBLIC_END
