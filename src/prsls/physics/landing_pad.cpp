#include "prsls/physics/landing_pad.hpp"

#include <algorithm>
#include <cmath>

#include "prsls/physics/valve_flow.hpp"

namespace prsls {
namespace {
/// J/(kg·K): the bag holds air.
constexpr double kAirGasConstant = 287.05;
/// The least bag volume the law divides by, as a share of the bag's: a bag crushed flat is
/// the bottoming spring's business long before.
constexpr double kLeastVolumeShare = 1e-6;
/// m: the soil's stiffness is given as a secant at this penetration.
constexpr double kSoilReferenceDepth = 0.0254;
}  // namespace

LandingPadLaw::LandingPadLaw(const Scenario::Landing& l, double ambientPressure, double airTemperature)
    : kind_(l.pad), ambientPressure_(ambientPressure), airTemperature_(airTemperature) {
  usableStroke_ = l.usableStroke();
  densifiedStiffness_ = l.densifiedStiffness;
  if (kind_ == LandingPad::Honeycomb) plateauForce_ = l.crushStress * l.padArea;
  soil_ = l.surface == LandingSurface::Soil;
  soilForceAtReference_ = l.soilStiffness * kSoilReferenceDepth;
  soilExponent_ = l.soilExponent;
  soilRestitution_ = l.soilRestitution;
  if (kind_ == LandingPad::Airbag) {
    bagArea_ = l.bagArea;
    bagHeight_ = l.bagHeight;
    ventArea_ = l.ventDischargeCoefficient * l.ventArea;
    burstPressure_ = l.ventBurstPressure;
    gamma_ = l.bagSpecificHeatRatio;
    initialPressure_ = ambientPressure + l.bagInitialPressure;
    initialDensity_ = initialPressure_ / (kAirGasConstant * airTemperature);
  }
}

PadState LandingPadLaw::initialState(double contactSpeed) const {
  PadState state;
  if (soil_ && contactSpeed > 0) state.soilDamping = (1 - soilRestitution_) / contactSpeed;
  if (kind_ == LandingPad::Airbag) {
    state.bagGasMass = initialDensity_ * bagVolume(0);
    state.ventOpen = ventArea_ > 0 && !(burstPressure_ > initialPressure_ - ambientPressure_);
  }
  return state;
}

double LandingPadLaw::bagVolume(double crush) const {
  return bagArea_ * std::max(bagHeight_ - std::max(crush, 0.0), kLeastVolumeShare * bagHeight_);
}

double LandingPadLaw::bagPressure(double crush, const PadState& state) const {
  return initialPressure_ * std::pow(state.bagGasMass / (initialDensity_ * bagVolume(crush)), gamma_);
}

double LandingPadLaw::bagGaugePressure(double crush, const PadState& state) const {
  return kind_ == LandingPad::Airbag ? bagPressure(crush, state) - ambientPressure_ : 0.0;
}

double LandingPadLaw::bagTemperature(double crush, const PadState& state) const {
  if (kind_ != LandingPad::Airbag) return airTemperature_;
  return airTemperature_ * std::pow(bagPressure(crush, state) / initialPressure_, (gamma_ - 1) / gamma_);
}

double LandingPadLaw::force(double crush, double crushRate, const PadState& state) const {
  if (!(crush >= 0)) return 0;  // in contact from the instant of contact on
  if (soil_)
    return std::max(0.0, soilForceAtReference_ * std::pow(crush / kSoilReferenceDepth, soilExponent_) *
                             (1 + 1.5 * state.soilDamping * crushRate));
  const double bottoming = densifiedStiffness_ * std::max(0.0, crush - usableStroke_);
  switch (kind_) {
    case LandingPad::None: return 0;
    case LandingPad::Honeycomb: return (state.plateauSpent ? 0.0 : plateauForce_) + bottoming;
    case LandingPad::Airbag: return bagArea_ * std::max(0.0, bagPressure(crush, state) - ambientPressure_) + bottoming;
  }
  return 0;
}

double LandingPadLaw::bagMassRate(double crush, const PadState& state) const {
  if (kind_ != LandingPad::Airbag || !state.ventOpen || !(ventArea_ > 0)) return 0;
  const double pressure = bagPressure(crush, state);
  if (!(pressure > ambientPressure_)) return 0;
  const double density = state.bagGasMass / bagVolume(crush);
  return -ventArea_ * std::sqrt(pressure * density) * isentropicFlowFunction(ambientPressure_ / pressure, gamma_);
}

}  // namespace prsls
