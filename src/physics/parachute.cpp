#include "physics/parachute.hpp"

#include <cmath>

namespace prsls {

Parachute::Parachute(const Scenario::Parachute& parachute, double airDensity) {
  const double radius = parachute.diameter / 2.0;
  dragConstant_ = airDensity * M_PI * radius * radius * parachute.dragCoefficient / 2.0;
  apparentMass_ = 2.0 / 3.0 * M_PI * airDensity * radius * radius * radius;
}

double Parachute::terminalVelocity(double suspendedWeight) const {
  return std::sqrt(suspendedWeight / dragConstant_);
}

}  // namespace prsls
