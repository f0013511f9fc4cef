#include "prsls/physics/parachute.hpp"

#include <cmath>

namespace prsls {

Parachute::Parachute(const Scenario::Parachute& parachute, double airDensity) {
  const double radius = parachute.diameter / 2.0;
  dragConstant_ = airDensity * M_PI * radius * radius * parachute.dragCoefficient / 2.0;
  apparentMass_ = 2.0 / 3.0 * M_PI * airDensity * radius * radius * radius;
  if (parachute.apparentMass == ApparentMassModel::PorosityCorrected) apparentMass_ *= porosityFactor(parachute.porosity);
  if (parachute.apparentMassGiven) apparentMass_ = *parachute.apparentMassGiven;
}

Parachute::Parachute(const std::vector<Scenario::Canopy>& cluster, double airDensity) : dragConstant_(0), apparentMass_(0) {
  for (const Scenario::Canopy& canopy : cluster) {
    const Parachute one(canopy.parachute, airDensity);
    dragConstant_ += one.dragConstant_;
    apparentMass_ += one.apparentMass_;
  }
}

double Parachute::porosityFactor(double p) {
  return 1.0 - 1.465 * p - 0.25975 * p * p + 1.2626 * p * p * p;
}

double Parachute::terminalVelocity(double suspendedWeight) const {
  return std::sqrt(suspendedWeight / dragConstant_);
}

}  // namespace prsls
