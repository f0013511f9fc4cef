#pragma once
/// @file
/// Which bundled model a scenario without a `model:` of its own runs on (internal).

#include "prsls/scenario/scenario.hpp"

namespace prsls {

/// The keys besides a sideways wind that only a planar model moves (a swing, the payload's own
/// drag, a distance to the canopy): needsPlanarModel reads their values, a sweep plan their
/// presence.
inline constexpr const char* kPlanarKeys[] = {"payload.initial_swing_angle", "payload.initial_swing_rate",
                                              "payload.drag_area", "parachute.distance_from_payload"};

/// m: the canopy's origin above the payload's at valve opening in the bundled one-dimensional
/// model (models/prsls.urdf; a test reads it there): where the analytic engines place the canopy
/// when its air follows its altitude.
inline constexpr double kBundledCanopyDistance = 8.0;

/// Does the scenario ask for what only a planar model moves: a horizontal wind, or any of
/// kPlanarKeys away from its default?
bool needsPlanarModel(const Scenario& scenario);
/// Without a model of its own, the bundled one it needs: models/prsls-planar.urdf where
/// needsPlanarModel(), else models/prsls.urdf (the report's three masses), both in the folder
/// of its current model file.
void chooseBundledModel(Scenario& scenario);

}  // namespace prsls
