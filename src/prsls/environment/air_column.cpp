#include "prsls/environment/detail/air_column.hpp"

#include "prsls/environment/standard_atmosphere.hpp"

namespace prsls::environment {

AirColumn::AirColumn(double dropZoneElevation, double temperatureOffset)
    : dropZoneElevation_(dropZoneElevation), temperatureOffset_(temperatureOffset) {
  const AirState ground = standardAtmosphere(dropZoneElevation, temperatureOffset);
  groundPressure_ = ground.pressure;
  groundDensity_ = ground.density;
}

double AirColumn::densityRatio(double height) const {
  return standardAtmosphere(dropZoneElevation_ + height, temperatureOffset_).density / groundDensity_;
}

namespace {
/// dH/dz at geometric altitude z: (r0/(r0 + z))².
double geopotentialPerGeometric(double z) {
  const double ratio = standard1976::kEarthRadius / (standard1976::kEarthRadius + z);
  return ratio * ratio;
}
/// g0·M0/(R*·T_std), 1/m', at the air `air` of a column `offset` K warmer than standard.
double hydrostaticRate(const AirState& air, double offset) {
  using namespace standard1976;
  return kGravity * kMolarMass / (kUniversalGasConstant * (air.temperature - offset));
}
}  // namespace

double AirColumn::densityRatioSlope(double height) const {
  const double z = dropZoneElevation_ + height;
  const AirState air = standardAtmosphere(z, temperatureOffset_);
  const double logSlope =
      -(hydrostaticRate(air, temperatureOffset_) + standardLapseRate(z) / air.temperature) * geopotentialPerGeometric(z);
  return air.density / groundDensity_ * logSlope;
}

double AirColumn::pressure(double height) const {
  return standardAtmosphere(dropZoneElevation_ + height, temperatureOffset_).pressure;
}

double AirColumn::pressureSlope(double height) const {
  const double z = dropZoneElevation_ + height;
  const AirState air = standardAtmosphere(z, temperatureOffset_);
  return -air.pressure * hydrostaticRate(air, temperatureOffset_) * geopotentialPerGeometric(z);
}

}  // namespace prsls::environment
