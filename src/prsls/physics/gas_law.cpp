#include "prsls/physics/gas_law.hpp"

#include <cmath>

namespace prsls {

GasLaw::GasLaw(const Scenario::Retractor& retractor, const Scenario::Gas& gas, double ambientPressure)
    : process_(gas.process),
      exponent_(gas.processExponent()),
      pistonArea_(M_PI * retractor.pistonRadius * retractor.pistonRadius),
      tankVolume_(retractor.tankVolume),
      initialPressure_(retractor.initialGaugePressure + ambientPressure),
      ambientPressure_(ambientPressure) {}

GasState GasLaw::stateAt(double pistonDisplacement, double pressureRatio) const {
  const double v = volume(pistonDisplacement);
  const double volumeRatio = tankVolume_ / v;
  GasState state;
  if (process_ != GasProcess::Isothermal) {
    state.absolutePressure = initialPressure_ * pressureRatio;
    // T/T0 = (P/Pi)·(V/Vi), and the work Pi·Vi·(T/T0 − 1)/(1 − n): no further powers.
    state.temperatureRatio = pressureRatio / volumeRatio;
    state.work = initialPressure_ * tankVolume_ * (state.temperatureRatio - 1) / (1 - exponent_);
  } else {
    state.absolutePressure = initialPressure_ * pressureRatio;  // the volume ratio
    state.temperatureRatio = 1;
    state.work = initialPressure_ * tankVolume_ * std::log(v / tankVolume_);
  }
  state.work -= ambientPressure_ * pistonArea_ * pistonDisplacement;
  state.force = pistonArea_ * (state.absolutePressure - ambientPressure_);
  return state;
}

double GasLaw::stiffness(double pistonDisplacement) const {
  return -exponent_ * pistonArea_ * pistonArea_ * absolutePressure(pistonDisplacement) / volume(pistonDisplacement);
}

double GasLaw::work(double pistonDisplacement) const {
  const double v = volume(pistonDisplacement);
  const double gasWork =
      process_ != GasProcess::Isothermal
          ? initialPressure_ * std::pow(tankVolume_, exponent_) *
                (std::pow(v, 1.0 - exponent_) - std::pow(tankVolume_, 1.0 - exponent_)) / (1.0 - exponent_)
          : initialPressure_ * tankVolume_ * std::log(v / tankVolume_);
  return gasWork - ambientPressure_ * pistonArea_ * pistonDisplacement;
}

double GasLaw::temperatureRatio(double pistonDisplacement) const {
  if (process_ == GasProcess::Isothermal) return 1.0;
  return std::pow(tankVolume_ / volume(pistonDisplacement), exponent_ - 1.0);
}

}  // namespace prsls
