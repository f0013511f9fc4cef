#include "multibody/force_elements.hpp"

namespace prsls::multibody {

using SimTK::MobilizerQIndex;
using SimTK::MobilizerUIndex;

void GasPressureForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  piston_.applyOneMobilityForce(state, MobilizerUIndex(0), gas_.force(piston_.getOneQ(state, MobilizerQIndex(0))),
                                mobilityForces);
}

SimTK::Real GasPressureForce::calcPotentialEnergy(const SimTK::State& state) const {
  return -gas_.work(piston_.getOneQ(state, MobilizerQIndex(0)));
}

double GasPressureForce::calcPower(const SimTK::State& state) const {
  return gas_.force(piston_.getOneQ(state, MobilizerQIndex(0))) * piston_.getOneU(state, MobilizerUIndex(0));
}

double GasPressureForce::calcPowerRate(const SimTK::State& state) const {
  const double q = piston_.getOneQ(state, MobilizerQIndex(0));
  const double u = piston_.getOneU(state, MobilizerUIndex(0));
  return gas_.stiffness(q) * u * u + gas_.force(q) * piston_.getOneUDot(state, MobilizerUIndex(0));
}

SimTK::Vec3 QuadraticDragForce::calcDrag(const SimTK::State& state) const {
  const SimTK::Vec3 velocity = body_.getBodyOriginVelocity(state);
  return -dragConstant_ * velocity.norm() * velocity;
}

void QuadraticDragForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                   SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
  body_.applyForceToBodyPoint(state, SimTK::Vec3(0), calcDrag(state), bodyForces);
}

double QuadraticDragForce::calcPower(const SimTK::State& state) const {
  return SimTK::dot(calcDrag(state), body_.getBodyOriginVelocity(state));
}

double QuadraticDragForce::calcPowerRate(const SimTK::State& state) const {
  // P = −C1·|v|³, so dP/dt = −3·C1·|v|·(v·a).
  const SimTK::Vec3 velocity = body_.getBodyOriginVelocity(state);
  return -3 * dragConstant_ * velocity.norm() * SimTK::dot(velocity, body_.getBodyOriginAcceleration(state));
}

double GravityPower::calcPowerRate(const SimTK::State& state) const {
  const SimTK::Vec3 g = gravity_.getGravityVector(state);
  double rate = 0;
  for (const auto& body : bodies_) rate += body.getBodyMass(state) * SimTK::dot(g, body.getBodyOriginAcceleration(state));
  return rate;
}

double GravityPower::calcPower(const SimTK::State& state) const {
  const SimTK::Vec3 g = gravity_.getGravityVector(state);
  double power = 0;
  for (const auto& body : bodies_)
    // Each body's mass centre is its origin (MassProperties built so).
    power += body.getBodyMass(state) * SimTK::dot(g, body.getBodyOriginVelocity(state));
  return power;
}

void WorkMeter::realizeTopology(SimTK::State& state) const {
  firstZ_ = state.allocateZ(forces_, SimTK::Vector(static_cast<int>(sources_.size()), 0.0));
}

void WorkMeter::realizeAcceleration(const SimTK::State& state) const {
  SimTK::Vector& zdot = state.updZDot(forces_);
  for (std::size_t i = 0; i < sources_.size(); ++i) zdot[firstZ_ + static_cast<int>(i)] = sources_[i]->calcPower(state);
}

double WorkMeter::power(const SimTK::State& state, std::size_t source) const {
  return state.getZDot(forces_)[firstZ_ + static_cast<int>(source)];
}

void WorkMeter::setWork(SimTK::State& state, std::size_t source, double work) const {
  state.updZ(forces_)[firstZ_ + static_cast<int>(source)] = work;
}

double WorkMeter::work(const SimTK::State& state, std::size_t source) const {
  return state.getZ(forces_)[firstZ_ + static_cast<int>(source)];
}

using SimTK::ConstrainedMobilizerIndex;

LinearCoordinateCoupling::LinearCoordinateCoupling(SimTK::SimbodyMatterSubsystem& matter,
                                                   const std::vector<SimTK::MobilizedBody>& sliders,
                                                   std::vector<double> coefficients)
    : Implementation(matter, 1, 0, 0), coefficients_(std::move(coefficients)) {
  for (const auto& slider : sliders) addConstrainedMobilizer(slider);
}

void LinearCoordinateCoupling::calcPositionErrors(
    const SimTK::State& state, const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>&,
    const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& constrainedQ, SimTK::Array_<SimTK::Real>& perr) const {
  perr[0] = combine([&](ConstrainedMobilizerIndex m) { return getOneQ(state, constrainedQ, m, MobilizerQIndex(0)); });
}

void LinearCoordinateCoupling::calcPositionDotErrors(
    const SimTK::State& state, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
    const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& constrainedQDot, SimTK::Array_<SimTK::Real>& pverr) const {
  pverr[0] =
      combine([&](ConstrainedMobilizerIndex m) { return getOneQDot(state, constrainedQDot, m, MobilizerQIndex(0)); });
}

void LinearCoordinateCoupling::calcPositionDotDotErrors(
    const SimTK::State& state, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
    const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& constrainedQDotDot,
    SimTK::Array_<SimTK::Real>& paerr) const {
  paerr[0] = combine(
      [&](ConstrainedMobilizerIndex m) { return getOneQDotDot(state, constrainedQDotDot, m, MobilizerQIndex(0)); });
}

void LinearCoordinateCoupling::addInPositionConstraintForces(
    const SimTK::State& state, const SimTK::Array_<SimTK::Real>& multipliers,
    SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
    SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qForces) const {
  for (std::size_t i = 0; i < coefficients_.size(); ++i)
    addInOneQForce(state, ConstrainedMobilizerIndex(static_cast<int>(i)), MobilizerQIndex(0),
                   coefficients_[i] * multipliers[0], qForces);
}

}  // namespace prsls::multibody
