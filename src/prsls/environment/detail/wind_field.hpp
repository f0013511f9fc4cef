#pragma once
/// @file
/// The wind field realized from a scenario's WindSpec (environment/wind.hpp explains the
/// physics and the conventions): internal to the library.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "prsls/environment/wind.hpp"

namespace prsls::environment {

/// Anything but still air.
inline bool windBlows(const WindSpec& w);
/// Air that can move sideways: a mean wind, a horizontal gust, turbulence.
inline bool windBlowsSideways(const WindSpec& w) {
  return w.speed != 0 || (w.gust.amplitude != 0 && w.gust.axis == GustAxis::Horizontal) ||
         (w.turbulence == Turbulence::Dryden && w.turbulenceWind20ft > 0);
}
inline bool windBlows(const WindSpec& w) {
  return windBlowsSideways(w) || w.vertical != 0 || (w.gust.amplitude != 0 && w.gust.axis == GustAxis::Vertical);
}
/// The field depends on height (a profile other than uniform).
inline bool windSheared(const WindSpec& w) { return w.speed != 0 && w.profile != WindProfile::Uniform; }
/// The air after valve opening depends on where the ground is: a sheared profile, or Dryden
/// turbulence (its scales follow the height, its draws their correlation times). One run past
/// any ground then stands for no activation height but its own.
inline bool windDependsOnGround(const WindSpec& w) {
  return windSheared(w) || (w.turbulence == Turbulence::Dryden && w.turbulenceWind20ft > 0);
}

const char* toString(WindProfile profile);
const char* toString(Turbulence turbulence);
const char* toString(GustAxis axis);


/// The wind's two components at one time and height, with the rates a force element needs
/// for its power's rate (the dense output's fifth order).
struct WindSample {
  double horizontal = 0;          ///< u, m/s along +x
  double vertical = 0;            ///< w, m/s up
  double horizontalByTime = 0;    ///< ∂u/∂t, m/s²
  double horizontalByHeight = 0;  ///< ∂u/∂h, 1/s
  double verticalByTime = 0;      ///< ∂w/∂t, m/s²
};

/// Dryden's low-altitude scales at height h (m, clamped to 10..1000 ft inside).
struct DrydenScales {
  double horizontalSigma = 0, verticalSigma = 0;    ///< σ_u, σ_w, m/s
  double horizontalLength = 0, verticalLength = 0;  ///< L_u, L_w, m
};
DrydenScales drydenScales(double height, double wind20ft);

/// A realized wind field over a time span. Immutable once built.
class WindField {
public:
  /// Points on the turbulence grid at most (the grid is coarsened to stay within).
  static constexpr std::size_t kMaxGridPoints = 1000000;
  /// m: below this height the power law runs linearly to zero.
  static constexpr double kProfileFloor = 0.05;

  /// `descentSpeed` (m/s, > 0) and `turbulenceHeight` (m) set the turbulence's time scales;
  /// the grid covers [startTime, endTime] s (beyond it the turbulence holds its end values).
  WindField(const WindSpec& spec, double descentSpeed, double turbulenceHeight, double startTime, double endTime);

  const WindSpec& spec() const { return spec_; }
  /// The field at `time` s and `height` m above ground.
  WindSample at(double time, double height) const;
  /// The mean profile u(h), m/s, and its slope du/dh, 1/s.
  double meanHorizontal(double height) const;
  double meanHorizontalSlope(double height) const;
  /// The gust on its axis at `time`, m/s, and its rate, m/s².
  double gust(double time) const;
  double gustRate(double time) const;
  /// The turbulence's scales and grid, for its tests.
  const DrydenScales& scales() const { return scales_; }
  double gridInterval() const { return interval_; }
  const std::vector<double>& horizontalTurbulence() const { return turbulenceU_; }
  const std::vector<double>& verticalTurbulence() const { return turbulenceW_; }

private:
  /// The field at `time` and `height`, computed (at() keeps its last answers).
  WindSample computeAt(double time, double height) const;
  /// du/dh at `height` from u(h) = `mean` there.
  double slopeOfMean(double height, double mean) const;
  /// The gust and its rate at `time`.
  void gustAt(double time, double& value, double& rate) const;
  /// Catmull–Rom on a grid series at `time`: value and slope.
  void interpolate(const std::vector<double>& series, double time, double& value, double& slope) const;

  WindSpec spec_;
  std::uint64_t identity_;  ///< at()'s key: unique in the process, copied with the field
  DrydenScales scales_;
  double start_ = 0, interval_ = 0;
  std::vector<double> turbulenceU_, turbulenceW_;
};

}  // namespace prsls::environment
