#pragma once
/// @file
/// The standard atmosphere over a drop zone as the falling bodies meet it (internal): at a
/// height h (m) above the ground, geometric altitude z = z_dz + h, with the scenario's
/// temperature offset (environment/standard_atmosphere.hpp). What `environment.density:
/// altitude` reads: the density relative to the drop zone's, its slope, and the pressure.
///
/// The slope in closed form: the pressure is the standard's, dp/dH = −p·g0·M0/(R*·T_std), the
/// temperature T = T_std + ΔT with dT/dH = L (the layer's lapse rate), so
///   d ln ρ/dz = −(g0·M0/(R*·T_std) + L/T)·(r0/(r0 + z))²,
/// the last factor dH/dz. About −9.6e-5 per metre at sea level.

namespace prsls::environment {

/// The standard's lapse rate L at geometric altitude `geometricAltitude` (m), K per metre of
/// geopotential altitude (the layer's; the upper layer's at a base).
double standardLapseRate(double geometricAltitude);

class AirColumn {
public:
  /// `dropZoneElevation` m above mean sea level, `temperatureOffset` K (ISA + ΔT).
  AirColumn(double dropZoneElevation, double temperatureOffset);

  /// ρ(h)/ρ(0) at `height` m above the ground.
  double densityRatio(double height) const;
  /// d(ρ/ρ0)/dh, 1/m (negative: the air thins upward).
  double densityRatioSlope(double height) const;
  /// The ambient pressure at `height`, Pa, absolute, and dp/dh, Pa/m: the standard's
  /// hydrostatic profile, −p·g0·M0/(R*·T_std)·(r0/(r0 + z))² (whatever the offset).
  double pressure(double height) const;
  double pressureSlope(double height) const;
  /// p0 − p(h), Pa: how much less the ambient pushes at `height` than at the ground (what a
  /// piston's back gains there against a gas law netted at the drop zone's ambient).
  double pressureBelowGround(double height) const { return groundPressure_ - pressure(height); }

private:
  double dropZoneElevation_, temperatureOffset_;
  double groundPressure_, groundDensity_;
};

}  // namespace prsls::environment
