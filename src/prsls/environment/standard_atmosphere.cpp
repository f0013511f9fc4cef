#include "prsls/environment/standard_atmosphere.hpp"

#include "prsls/environment/detail/air_column.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace prsls::environment {
namespace {

using namespace standard1976;

/// A layer's base (geopotential altitude, m') and its lapse rate, K/m'; its base temperature
/// and pressure follow from the layers below.
struct LayerBase {
  double altitude;
  double lapseRate;
};
constexpr std::array<LayerBase, 7> kLayers{{{0, -0.0065},
                                            {11000, 0},
                                            {20000, 0.001},
                                            {32000, 0.0028},
                                            {47000, 0},
                                            {51000, -0.0028},
                                            {71000, -0.002}}};
/// g0·M0/R*, K/m'.
constexpr double kHydrostaticConstant = kGravity * kMolarMass / kUniversalGasConstant;

/// Temperature and pressure at H metres' above a base of `baseTemperature`, `basePressure`.
void climb(double baseTemperature, double basePressure, double lapseRate, double rise, double& temperature,
           double& pressure) {
  temperature = baseTemperature + lapseRate * rise;
  pressure = lapseRate == 0 ? basePressure * std::exp(-kHydrostaticConstant * rise / baseTemperature)
                            : basePressure * std::pow(baseTemperature / temperature, kHydrostaticConstant / lapseRate);
}

struct LayerState {
  double temperature, pressure;
};

/// Each layer's base temperature and pressure, carried up from sea level once.
const std::array<LayerState, kLayers.size()>& layerStates() {
  static const std::array<LayerState, kLayers.size()> states = [] {
    std::array<LayerState, kLayers.size()> s{};
    s[0] = {kSeaLevelTemperature, kSeaLevelPressure};
    for (std::size_t i = 1; i < kLayers.size(); ++i)
      climb(s[i - 1].temperature, s[i - 1].pressure, kLayers[i - 1].lapseRate,
            kLayers[i].altitude - kLayers[i - 1].altitude, s[i].temperature, s[i].pressure);
    return s;
  }();
  return states;
}

}  // namespace

double geopotentialAltitude(double geometricAltitude) {
  return kEarthRadius * geometricAltitude / (kEarthRadius + geometricAltitude);
}

namespace {
std::size_t layerAt(double geopotential) {
  std::size_t layer = 0;
  while (layer + 1 < kLayers.size() && geopotential >= kLayers[layer + 1].altitude) ++layer;
  return layer;
}
}  // namespace

double standardLapseRate(double geometricAltitude) {
  return kLayers[layerAt(geopotentialAltitude(geometricAltitude))].lapseRate;
}

AirState standardAtmosphere(double geometricAltitude, double temperatureOffset) {
  if (!(geometricAltitude >= kLowestAltitude && geometricAltitude <= kHighestAltitude))
    throw std::invalid_argument("standard atmosphere: altitude " + std::to_string(geometricAltitude) +
                                " m is outside -5 to 86 km");
  const double h = geopotentialAltitude(geometricAltitude);
  const std::size_t layer = layerAt(h);
  const LayerState& base = layerStates()[layer];
  AirState air;
  climb(base.temperature, base.pressure, kLayers[layer].lapseRate, h - kLayers[layer].altitude, air.temperature,
        air.pressure);
  air.temperature += temperatureOffset;
  if (!(air.temperature > 1))
    throw std::invalid_argument("standard atmosphere: a temperature offset of " + std::to_string(temperatureOffset) +
                                " K leaves no air above 1 K");
  air.density = air.pressure / (kAirGasConstant * air.temperature);
  return air;
}

}  // namespace prsls::environment
