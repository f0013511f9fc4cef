#include "prsls/physics/valve_flow.hpp"

#include <algorithm>
#include <cmath>

namespace prsls {

ValveFlow::ValveFlow(const Scenario& s)
    : tankVolume_(s.retractor.tankVolume),
      deadVolume_(s.retractor.cylinderDeadVolume),
      pistonArea_(M_PI * s.retractor.pistonRadius * s.retractor.pistonRadius),
      ambientPressure_(s.environment.ambientPressure),
      initialTankPressure_(s.retractor.initialGaugePressure + s.environment.ambientPressure),
      initialTemperature_(s.gas.initialTemperature),
      gasConstant_(s.gas.gasConstant),
      exponent_(s.gas.processExponent()),
      specificHeatRatio_(s.gas.specificHeatRatio),
      fullArea_(s.retractor.valveDischargeCoefficient * M_PI * s.retractor.valveFlowDiameter *
                s.retractor.valveFlowDiameter / 4),
      opening_(s.retractor.valveOpeningTime) {
  initialTankMass_ = initialTankPressure_ * tankVolume_ / (gasConstant_ * initialTemperature_);
}

GasCharge ValveFlow::initialCharge() const {
  return {initialTankMass_, ambientPressure_ * deadVolume_ / (gasConstant_ * initialTemperature_), ambientPressure_};
}

double ValveFlow::tankPressure(const GasCharge& charge) const {
  return initialTankPressure_ * std::pow(charge.tankMass / initialTankMass_, exponent_);
}

double isentropicFlowFunction(double r, double k) {
  const double critical = std::pow(2 / (k + 1), k / (k - 1));
  if (r <= critical) return std::sqrt(k * std::pow(2 / (k + 1), (k + 1) / (k - 1)));
  const auto subsonic = [k](double ratio) {
    return std::sqrt(std::max(0.0, 2 * k / (k - 1) * (std::pow(ratio, 2 / k) - std::pow(ratio, (k + 1) / k))));
  };
  // The square-root law's slope is infinite at equal pressures, which no implicit integrator
  // can take (its Newton iteration needs the Jacobian); near equalization the flow is taken
  // linear in the pressure difference, continuous with the law at kLinearFrom.
  if (r > ValveFlow::kLinearFrom) return subsonic(ValveFlow::kLinearFrom) * (1 - r) / (1 - ValveFlow::kLinearFrom);
  return subsonic(r);
}

double ValveFlow::flowFunction(double r) const { return isentropicFlowFunction(r, specificHeatRatio_); }

double ValveFlow::massFlow(const GasCharge& charge, double time, double y) const {
  const double area = fullArea_ * opening_.fraction(time);
  if (!(area > 0)) return 0;
  const double tank = tankPressure(charge), cylinder = charge.cylinderPressure;
  const double tankDensity = charge.tankMass / tankVolume_;
  const double cylinderDensity = charge.cylinderMass / cylinderVolume(y);
  if (tank >= cylinder) return area * std::sqrt(tank * tankDensity) * flowFunction(cylinder / tank);
  return -area * std::sqrt(cylinder * cylinderDensity) * flowFunction(tank / cylinder);
}

GasCharge ValveFlow::rates(const GasCharge& charge, double time, double y, double yDot) const {
  const double flow = massFlow(charge, time, y);
  const double volume = cylinderVolume(y);
  // The gas enters at the upstream's stagnation temperature: the tank's, or the cylinder's own
  // when it flows back (which leaves its temperature alone).
  const double inflowTemperature =
      flow >= 0 ? initialTemperature_ * std::pow(charge.tankMass / initialTankMass_, exponent_ - 1)
                : charge.cylinderPressure * volume / (charge.cylinderMass * gasConstant_);
  GasCharge rate;
  rate.tankMass = -flow;
  rate.cylinderMass = flow;
  rate.cylinderPressure =
      exponent_ / volume * (gasConstant_ * inflowTemperature * flow - charge.cylinderPressure * pistonArea_ * yDot);
  return rate;
}

double ValveFlow::cylinderTemperatureRatio(const GasCharge& charge, double y) const {
  return charge.cylinderPressure * cylinderVolume(y) / (charge.cylinderMass * gasConstant_ * initialTemperature_);
}

}  // namespace prsls
