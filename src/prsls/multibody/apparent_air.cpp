#include "prsls/multibody/detail/apparent_air.hpp"

#include <algorithm>
#include <cmath>

namespace prsls::multibody {

using namespace SimTK;

ApparentAirCoupling::ApparentAirCoupling(SimbodyMatterSubsystem& matter, const MobilizedBody& phantom,
                                         const MobilizedBody& canopy, const environment::AirColumn& air,
                                         double groundHeight, double baseRatio)
    : Implementation(matter, 0, 3, 0), canopy_(canopy), air_(air), groundHeight_(groundHeight), baseRatio_(baseRatio) {
  addConstrainedBody(phantom);  // kPhantom
  addConstrainedBody(canopy);   // kCanopy
}

double ApparentAirCoupling::speedRatio(double height) const {
  return std::sqrt(std::max(0.0, air_.densityRatio(height) - baseRatio_) / (1 - baseRatio_));
}

double ApparentAirCoupling::speedRatioSlope(double height) const {
  const double g = speedRatio(height);
  return g > 0 ? air_.densityRatioSlope(height) / (2 * (1 - baseRatio_) * g) : 0.0;
}

double ApparentAirCoupling::canopyHeight(const State& state) const {
  return canopy_.getBodyOriginLocation(state)[2] - groundHeight_;
}

void ApparentAirCoupling::calcVelocityErrors(const State& state, const Array_<SpatialVec, ConstrainedBodyIndex>& V_AB,
                                             const Array_<Real, ConstrainedUIndex>&, Array_<Real>& verr) const {
  const double g = speedRatio(canopyHeight(state));
  const Vec3 error = getBodyOriginVelocity(V_AB, ConstrainedBodyIndex(kPhantom)) -
                     g * getBodyOriginVelocity(V_AB, ConstrainedBodyIndex(kCanopy));
  for (int i = 0; i < 3; ++i) verr[i] = error[i];
}

void ApparentAirCoupling::calcVelocityDotErrors(const State& state, const Array_<SpatialVec, ConstrainedBodyIndex>& A_AB,
                                                const Array_<Real, ConstrainedUIndex>&, Array_<Real>& vaerr) const {
  const double height = canopyHeight(state);
  const Vec3& velocity = getBodyOriginVelocityFromState(state, ConstrainedBodyIndex(kCanopy));
  const double g = speedRatio(height), gRate = speedRatioSlope(height) * velocity[2];
  const Vec3 error = getBodyOriginAcceleration(A_AB, ConstrainedBodyIndex(kPhantom)) -
                     g * getBodyOriginAcceleration(A_AB, ConstrainedBodyIndex(kCanopy)) - gRate * velocity;
  for (int i = 0; i < 3; ++i) vaerr[i] = error[i];
}

void ApparentAirCoupling::addInVelocityConstraintForces(const State& state, const Array_<Real>& multipliers,
                                                        Array_<SpatialVec, ConstrainedBodyIndex>& bodyForcesInA,
                                                        Array_<Real, ConstrainedUIndex>&) const {
  const Vec3 lambda(multipliers[0], multipliers[1], multipliers[2]);
  const double g = speedRatio(canopyHeight(state));
  bodyForcesInA[ConstrainedBodyIndex(kPhantom)][1] += lambda;
  bodyForcesInA[ConstrainedBodyIndex(kCanopy)][1] -= g * lambda;
}

}  // namespace prsls::multibody
