#pragma once
/// @file
/// Whether one run past the ground can stand for every activation height (internal: the
/// studies that read heights off one run refuse air that depends on where the ground is).

#include <string>

#include "prsls/scenario/scenario.hpp"
#include "prsls/touchdown/trigger.hpp"  // airDependsOnGround

namespace prsls {

/// Throws InputError naming wind.profile or wind.turbulence when the air after valve opening
/// depends on the height above the ground, so that no single run stands for every activation
/// height (`what` names the study refused, e.g. "an activation study").
void requireAirIndependentOfGround(const Scenario& scenario, const std::string& what);

}  // namespace prsls
