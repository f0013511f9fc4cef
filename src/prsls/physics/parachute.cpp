#include "prsls/physics/parachute.hpp"

#include <cmath>

namespace prsls {

Parachute::Parachute(const Scenario::Parachute& parachute, double airDensity) {
  const double radius = parachute.diameter / 2.0;
  dragConstant_ = airDensity * M_PI * radius * radius * parachute.dragCoefficient / 2.0;
  apparentMass_ = 2.0 / 3.0 * M_PI * airDensity * radius * radius * radius;
  if (parachute.apparentMass == ApparentMassModel::PorosityCorrected) apparentMass_ *= porosityFactor(parachute.porosity);
}

double Parachute::porosityFactor(double p) {
  return 1.0 - 1.465 * p - 0.25975 * p * p + 1.2626 * p * p * p;
}

double Parachute::terminalVelocity(double suspendedWeight) const {
  return std::sqrt(suspendedWeight / dragConstant_);
}

}  // namespace prsls
