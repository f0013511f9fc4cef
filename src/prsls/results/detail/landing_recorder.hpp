#pragma once
/// @file
/// The landing's outputs (RunResult::Landing) from an engine's dense output, stretch by stretch
/// between its steps and events. Every engine feeds the same recorder, so a landing output
/// means the same on each: the peak deceleration refined on the engine's own accelerations,
/// the accelerometer's 10 kHz samples filtered as SAE J211's CFC 60, the first stop, the
/// pad's greatest crush, the rebound and the rest criterion. SI units; up positive for the
/// payload's velocity and acceleration; the crush as physics/landing_pad.hpp defines it.

#include <functional>
#include <optional>
#include <vector>

#include "prsls/results/run_result.hpp"

namespace prsls {

/// A channel-frequency-class filter of SAE J211-1 (its appendix's phaseless two-pass
/// Butterworth) over samples `interval` s apart; the ends are held at `before` and `after` for
/// 50 ms so that the filter starts and ends settled.
std::vector<double> cfcFilter(const std::vector<double>& samples, double interval, double channelFrequencyClass,
                              double before, double after);

class LandingRecorder {
public:
  static constexpr double kSampleInterval = 1e-4;     ///< s: an accelerometer's 10 kHz
  static constexpr double kRestSpeed = 0.1 * 0.3048;  ///< m/s: 0.1 ft/s
  static constexpr double kRestDuration = 0.1;        ///< s under kRestSpeed to be at rest
  static constexpr double kChannelFrequencyClass = 60;

  /// The payload at an instant of the landing: crush (m), velocity and acceleration (up).
  struct Kinematics {
    double crush = 0, velocity = 0, acceleration = 0;
  };
  using Dense = std::function<Kinematics(double)>;

  /// From first contact at `contactTime` (s) at `contactSpeed` (m/s, down), in gravity `gravity`
  /// (m/s²), on a pad that bottoms out past `usableStroke` (m); `accelerationBefore` is the
  /// payload's just before contact (the filter's lead-in).
  LandingRecorder(double contactTime, double contactSpeed, double gravity, double usableStroke,
                  double accelerationBefore);

  /// The stretch [t0, t1] of the landing, on `at` (the engine's state there). Returns the time
  /// (≤ t1) at which the payload has been at rest for kRestDuration, when it has.
  std::optional<double> addStretch(double t0, double t1, const Dense& at);
  /// The payload stopped at `time` on a pad that holds it (a honeycomb): at rest from then on.
  void holdFrom(double time);
  /// The outputs, with the pad's absorbed energy (J) and why the landing ended.
  RunResult::Landing finish(double energyAbsorbed, const char* endedBy) const;

private:
  void consider(double t, const Kinematics& k, const Dense& at);
  RunResult::Landing landing_;
  double gravity_, usableStroke_, accelerationBefore_;
  long nextSample_ = 0;
  std::vector<double> samples_;  ///< the payload's acceleration every kSampleInterval from contact
  bool started_ = false, leftGround_ = false;
  double previousTime_ = 0;
  Kinematics previous_;
  std::optional<double> belowSince_;
};

}  // namespace prsls
