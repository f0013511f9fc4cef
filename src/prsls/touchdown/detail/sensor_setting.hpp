#pragma once
/// @file
/// The sensor's best setting near a valve-opening height (internal: the field chart and the
/// design search each pick one per row or value).

#include <algorithm>
#include <cmath>

#include "prsls/touchdown/impact_curve.hpp"
#include "prsls/touchdown/trigger.hpp"

namespace prsls {

/// Whether the scenario's valve opens at a sensor's word (a probe or an altimeter).
inline bool firesBySensor(const Scenario& scenario) {
  return scenario.trigger.sensor == TriggerSensor::Probe || scenario.trigger.sensor == TriggerSensor::Altimeter;
}

/// The sensor's setting on a grid of `step` within `window` either side of `height` (m) with
/// the most soft landings over `draws` draws (studyTrigger's best), each read off `curve`.
inline TriggerSetting bestSensorSettingNear(const ImpactCurve& curve, const Scenario& scenario, double terminalVelocity,
                                            double height, double window, double step, long draws, double targetSpeed) {
  const double from = std::max(step, std::round((height - window) / step) * step);
  const double to = std::round((height + window) / step) * step;
  const TriggerStudy study = studyTrigger(curve, scenario, terminalVelocity, from, to, step, draws, targetSpeed);
  return study.settings[study.best];
}

}  // namespace prsls
