#pragma once
/// @file
/// Which bundled model a scenario without a `model:` of its own runs on (internal).

#include "prsls/scenario/scenario.hpp"

namespace prsls {

/// Does the scenario ask for what only a planar model moves: a horizontal wind, a swing, the
/// payload's own drag, a distance to the canopy?
bool needsPlanarModel(const Scenario& scenario);
/// Without a model of its own, the bundled one it needs: models/prsls-planar.urdf where
/// needsPlanarModel(), else models/prsls.urdf (the report's three masses), both in the folder
/// of its current model file.
void chooseBundledModel(Scenario& scenario);

}  // namespace prsls
