#pragma once
/// @file
/// Impact speed against activation height from a single run. Until the payload touches the
/// ground nothing depends on where the ground is, so one run that goes on past full stroke
/// (through the lock and the locked descent) answers every activation height: the impact at
/// height H is where that run's payload has dropped H. SI units.

#include <optional>
#include <vector>

#include "prsls/results/run_result.hpp"

namespace prsls {

struct ImpactPoint {
  double activationHeight = 0;
  double speed = 0;  ///< payload speed at ground contact, positive
  double time = 0;   ///< from valve opening
  ImpactPhase phase = ImpactPhase::Retracting;
};

class ImpactCurve {
public:
  /// `run` must not have stopped at the ground (its activation height, if any, is ignored).
  explicit ImpactCurve(const RunResult& run);

  /// The impact for activation height `height`, or nullopt if the run ended before the
  /// payload had dropped that far. The payload's path between rows is the quintic through
  /// their position, velocity and acceleration.
  std::optional<ImpactPoint> at(double height) const;

  /// The largest height the run covers.
  double reach() const { return reach_; }
  /// Payload drop at full stroke (the cliff), if the piston got there.
  std::optional<double> dropAtFullStroke() const { return dropAtLock_; }
  /// The run the curve comes from.
  const RunResult& run() const { return run_; }

private:
  const RunResult& run_;
  std::vector<double> highestDrop_;  ///< running maximum of the drop, row by row (for bisection)
  double reach_ = 0;
  std::optional<double> dropAtLock_;
};

}  // namespace prsls
