#pragma once
/// @file
/// Choosing an engine for a scenario and running it: one dispatcher for every command and for
/// sweeps. The analytic engine solves the report's three-mass model (its station schemes or
/// the adaptive one); the multibody engine builds the scenario's model on Simbody.

#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/results/run_result.hpp"
#include "prsls/scenario/scenario.hpp"

namespace prsls {

enum class Engine { Analytic, Simbody };
const char* toString(Engine engine);

/// What `--engine auto` picks: the analytic engine for the report's three-mass model (the
/// bundled prsls.urdf and no physics beyond it), the multibody engine for any other (a model of
/// its own, a valve opening time, an orifice, a canopy weight).
Engine automaticEngine(const Scenario& scenario);

/// Runs `scenario` on `engine` (the Simbody engine with `settings`).
RunResult runEngine(Engine engine, const Scenario& scenario, const SimbodySettings& settings = {});

}  // namespace prsls
