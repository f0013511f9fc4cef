#include "prsls/multibody/force_elements.hpp"
#include "prsls/multibody/detail/state_motion.hpp"

#include "prsls/environment/detail/air_column.hpp"
#include "prsls/environment/detail/wind_field.hpp"
#include "prsls/util/detail/kept_results.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace prsls::multibody {

using SimTK::MobilizerQIndex;
using SimTK::MobilizerUIndex;

double GasForceSource::gasPower(const SimTK::MobilizedBody& piston, const SimTK::State& state) const {
  return calcGasForce(state) * piston.getOneU(state, MobilizerUIndex(0));
}

double GasForceSource::gasPowerRate(const SimTK::MobilizedBody& piston, const SimTK::State& state) const {
  return calcGasForceRate(state) * piston.getOneU(state, MobilizerUIndex(0)) +
         calcGasForce(state) * piston.getOneUDot(state, MobilizerUIndex(0));
}

namespace {

/// The force's change when the ambient is read at the cylinder's altitude, A·(p0 − p(h)), N,
/// and its rate −A·p'(h)·ḣ, N/s (zero in the drop zone's ambient).
template <typename Motion>
double ambientCorrection(const AltitudeAmbient& ambient, const GasLaw& gas, const Motion& motion) {
  if (!ambient.air) return 0;
  const double height = motion.originLocation(ambient.cylinder)[2] - ambient.groundHeight;
  return gas.pistonArea() * ambient.air->pressureBelowGround(height);
}
template <typename Motion>
double ambientCorrectionRate(const AltitudeAmbient& ambient, const GasLaw& gas, const Motion& motion) {
  if (!ambient.air) return 0;
  const double height = motion.originLocation(ambient.cylinder)[2] - ambient.groundHeight;
  return -gas.pistonArea() * ambient.air->pressureSlope(height) * motion.originVelocity(ambient.cylinder)[2];
}

}  // namespace

GasPressureForce::GasPressureForce(SimTK::MobilizedBody piston, GasLaw gas, ValveOpening valve, AltitudeAmbient ambient)
    : piston_(piston), gas_(std::move(gas)), valve_(valve), ambient_(std::move(ambient)), identity_(newIdentity()) {}

double GasPressureForce::netForceAt(double pistonDisplacement) const {
  thread_local KeptResults<double, 1> kept;
  return kept.get(identity_, pistonDisplacement, 0.0, [&] { return gas_.force(pistonDisplacement); });
}

template <typename Motion>
double GasPressureForce::forceOn(const Motion& motion) const {
  const double force = netForceAt(motion.sliderCoordinate(piston_));
  return valve_.fraction(motion.getTime()) * (ambient_.air ? force + ambientCorrection(ambient_, gas_, motion) : force);
}

template <typename Motion>
double GasPressureForce::forceRateOn(const Motion& motion) const {
  // r(t)·F(y) changes as ṙ·F + r·F'·ẏ (F with its ambient correction, and that's rate).
  const double t = motion.getTime();
  const double q = motion.sliderCoordinate(piston_);
  const double rate =
      valve_.fractionRate(t) * netForceAt(q) + valve_.fraction(t) * gas_.stiffness(q) * motion.sliderRate(piston_);
  if (!ambient_.air) return rate;
  return rate + valve_.fractionRate(t) * ambientCorrection(ambient_, gas_, motion) +
         valve_.fraction(t) * ambientCorrectionRate(ambient_, gas_, motion);
}

double GasPressureForce::calcGasForce(const SimTK::State& state) const { return forceOn(StateMotion(state)); }

void GasPressureForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  piston_.applyOneMobilityForce(state, MobilizerUIndex(0), calcGasForce(state), mobilityForces);
}

SimTK::Real GasPressureForce::calcPotentialEnergy(const SimTK::State& state) const {
  // With a finite opening the force depends on time, and with the ambient at altitude on the
  // cylinder's height too: no potential of the piston's travel.
  return valve_.instantaneous() && !ambient_.air ? -gas_.work(piston_.getOneQ(state, MobilizerQIndex(0))) : 0.0;
}

double GasPressureForce::calcPower(const SimTK::State& state) const { return gasPower(piston_, state); }

double GasPressureForce::calcGasForceRate(const SimTK::State& state) const { return forceRateOn(StateMotion(state)); }

double GasPressureForce::calcPowerRate(const SimTK::State& state) const { return gasPowerRate(piston_, state); }

double GasPressureForce::gasForce(const SliderMotion& motion) const { return forceOn(motion); }

double GasPressureForce::gasForceRate(const SliderMotion& motion) const { return forceRateOn(motion); }

void GasPressureForce::addLoads(const SliderMotion& motion, SliderLoads& loads) const {
  loads.alongSlider[motion.record(piston_)] += forceOn(motion);
}

double GasPressureForce::power(const SliderMotion& motion) const {
  // A piston at rest (locked at full stroke, most of a run past it) takes no power: no power of
  // the gas law taken for it.
  const double rate = motion.sliderRate(piston_);
  return rate == 0 ? 0.0 : forceOn(motion) * rate;
}

double GasPressureForce::powerRate(const SliderMotion& motion) const {
  return forceRateOn(motion) * motion.sliderRate(piston_) + forceOn(motion) * motion.sliderAcceleration(piston_);
}

void ChargedCylinderForce::realizeTopology(SimTK::State& state) const {
  const GasCharge initial = valve_.initialCharge();
  SimTK::Vector z(3);
  z[0] = initial.tankMass;
  z[1] = initial.cylinderMass;
  z[2] = initial.cylinderPressure;
  firstZ_ = state.allocateZ(forces_, z);
}

GasCharge ChargedCylinderForce::charge(const SimTK::State& state) const {
  const SimTK::Vector& z = state.getZ(forces_);
  return {z[firstZ_], z[firstZ_ + 1], z[firstZ_ + 2]};
}

void ChargedCylinderForce::setCharge(SimTK::State& state, const GasCharge& charge) const {
  SimTK::Vector& z = state.updZ(forces_);
  z[firstZ_] = charge.tankMass;
  z[firstZ_ + 1] = charge.cylinderMass;
  z[firstZ_ + 2] = charge.cylinderPressure;
}

GasCharge ChargedCylinderForce::chargeRate(const SimTK::State& state) const {
  return valve_.rates(charge(state), state.getTime(), piston_.getOneQ(state, MobilizerQIndex(0)),
                      piston_.getOneU(state, MobilizerUIndex(0)));
}

void ChargedCylinderForce::readStates(const SimTK::State& state, double* values) const {
  const GasCharge c = charge(state);
  values[0] = c.tankMass, values[1] = c.cylinderMass, values[2] = c.cylinderPressure;
}

void ChargedCylinderForce::readStateRates(const SimTK::State& state, double* rates) const {
  const GasCharge r = chargeRate(state);
  rates[0] = r.tankMass, rates[1] = r.cylinderMass, rates[2] = r.cylinderPressure;
}

void ChargedCylinderForce::writeStates(SimTK::State& state, const double* values) const { setCharge(state, chargeOf(values)); }

void ChargedCylinderForce::realizeAcceleration(const SimTK::State& state) const {
  const GasCharge rate = chargeRate(state);
  SimTK::Vector& zdot = state.updZDot(forces_);
  zdot[firstZ_] = rate.tankMass;
  zdot[firstZ_ + 1] = rate.cylinderMass;
  zdot[firstZ_ + 2] = rate.cylinderPressure;
}

double ChargedCylinderForce::calcGasForce(const SimTK::State& state) const { return valve_.force(charge(state)); }

double ChargedCylinderForce::calcGasForceRate(const SimTK::State& state) const {
  // F = A·(p_c − p_a), so Ḟ = A·ṗ_c.
  return valve_.pistonArea() * chargeRate(state).cylinderPressure;
}

void ChargedCylinderForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                                     SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  piston_.applyOneMobilityForce(state, MobilizerUIndex(0), calcGasForce(state), mobilityForces);
}

double ChargedCylinderForce::calcPower(const SimTK::State& state) const { return gasPower(piston_, state); }

double ChargedCylinderForce::calcPowerRate(const SimTK::State& state) const { return gasPowerRate(piston_, state); }

double RetractorFrictionForce::frictionAt(double pistonRate, double gasForce) const {
  return -friction_.magnitude(gasForce) * friction_.opposedDirection(pistonRate);
}

double RetractorFrictionForce::powerRateAt(double u, double udot, double gas, double gasRate) const {
  // P = −f·σ(ẏ)·ẏ, so dP/dt = −(ḟ·σ·ẏ + f·σ'·ÿ·ẏ + f·σ·ÿ).
  const double f = friction_.magnitude(gas);
  const double fRate = friction_.magnitudeRate(gas, gasRate);
  const double sigma = friction_.opposedDirection(u);
  return -(fRate * sigma * u + f * friction_.opposedDirectionSlope(u) * udot * u + f * sigma * udot);
}

double RetractorFrictionForce::calcFriction(const SimTK::State& state) const {
  return frictionAt(piston_.getOneU(state, MobilizerUIndex(0)), gas_.calcGasForce(state));
}

void RetractorFrictionForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                                       SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
  piston_.applyOneMobilityForce(state, MobilizerUIndex(0), calcFriction(state), mobilityForces);
}

double RetractorFrictionForce::calcPower(const SimTK::State& state) const {
  return calcFriction(state) * piston_.getOneU(state, MobilizerUIndex(0));
}

double RetractorFrictionForce::calcPowerRate(const SimTK::State& state) const {
  return powerRateAt(piston_.getOneU(state, MobilizerUIndex(0)), piston_.getOneUDot(state, MobilizerUIndex(0)),
                     gas_.calcGasForce(state), gas_.calcGasForceRate(state));
}

void RetractorFrictionForce::addLoads(const SliderMotion& motion, SliderLoads& loads) const {
  loads.alongSlider[motion.record(piston_)] += frictionAt(motion.sliderRate(piston_), plainGas_->gasForce(motion));
}

double RetractorFrictionForce::power(const SliderMotion& motion) const {
  const double u = motion.sliderRate(piston_);
  return frictionAt(u, plainGas_->gasForce(motion)) * u;
}

double RetractorFrictionForce::powerRate(const SliderMotion& motion) const {
  return powerRateAt(motion.sliderRate(piston_), motion.sliderAcceleration(piston_), plainGas_->gasForce(motion),
                     plainGas_->gasForceRate(motion));
}

/// The wind at the drag's body, m/s in Ground (zero without wind), and its rate along the
/// body's path, ∂W/∂t + ∂W/∂h·ż.
template <typename Motion>
SimTK::Vec3 QuadraticDragForce::windOn(const Motion& motion) const {
  if (!wind_) return SimTK::Vec3(0);
  const environment::WindSample w = wind_->at(motion.getTime(), motion.originLocation(body_)[2] - groundHeight_);
  return SimTK::Vec3(w.horizontal, 0, w.vertical);
}

template <typename Motion>
SimTK::Vec3 QuadraticDragForce::windRateOn(const Motion& motion) const {
  if (!wind_) return SimTK::Vec3(0);
  const environment::WindSample w = wind_->at(motion.getTime(), motion.originLocation(body_)[2] - groundHeight_);
  const double climb = motion.originVelocity(body_)[2];
  return SimTK::Vec3(w.horizontalByTime + w.horizontalByHeight * climb, 0, w.verticalByTime);
}

namespace {

/// The density at a drag element's body relative to the drop zone's, r(h), and its rate
/// r'(h)·ḣ, 1/s (1 and 0 where the density is held at the drop zone).
template <typename Motion>
double densityRatioAt(const QuadraticDragForce& drag, const Motion& motion) {
  if (!drag.air()) return 1;
  return drag.air()->densityRatio(motion.originLocation(drag.body())[2] - drag.groundHeight());
}
template <typename Motion>
double densityRatioRateAt(const QuadraticDragForce& drag, const Motion& motion) {
  if (!drag.air()) return 0;
  return drag.air()->densityRatioSlope(motion.originLocation(drag.body())[2] - drag.groundHeight()) *
         motion.originVelocity(drag.body())[2];
}

/// The wind's power D·W on a drag element's body, and its rate d(D·W)/dt = Ḋ·W + D·Ẇ.
class WindPower : public PowerSource, public SliderPower {
public:
  explicit WindPower(const QuadraticDragForce& drag) : drag_(drag) {}
  double calcPower(const SimTK::State& state) const override { return powerOn(StateMotion(state)); }
  double calcPowerRate(const SimTK::State& state) const override { return powerRateOn(StateMotion(state)); }
  double power(const SliderMotion& motion) const override { return powerOn(motion); }
  double powerRate(const SliderMotion& motion) const override { return powerRateOn(motion); }

private:
  template <typename Motion>
  double powerOn(const Motion& motion) const {
    return SimTK::dot(drag_.dragOn(motion), drag_.windOn(motion));
  }
  template <typename Motion>
  double powerRateOn(const Motion& motion) const {
    return SimTK::dot(drag_.dragRateOn(motion), drag_.windOn(motion)) +
           SimTK::dot(drag_.dragOn(motion), drag_.windRateOn(motion));
  }
  const QuadraticDragForce& drag_;
};

}  // namespace

QuadraticDragForce::QuadraticDragForce(SimTK::MobilizedBody body, double dragConstant, const environment::WindField* wind,
                                       double groundHeight, const environment::AirColumn* air)
    : body_(body), dragConstant_(dragConstant), wind_(wind), groundHeight_(groundHeight), air_(air),
      windPower_(std::make_shared<WindPower>(*this)) {}

template <typename Motion>
SimTK::Vec3 QuadraticDragForce::dragOn(const Motion& motion) const {
  const SimTK::Vec3 relative = motion.originVelocity(body_) - windOn(motion);
  const SimTK::Vec3 drag = -dragConstant_ * relative.norm() * relative;
  return air_ ? densityRatioAt(*this, motion) * drag : drag;
}

/// Ḋ = −C1·r·(|v_rel|·a_rel + (v_rel·a_rel)/|v_rel|·v_rel) − C1·ṙ·|v_rel|·v_rel.
template <typename Motion>
SimTK::Vec3 QuadraticDragForce::dragRateOn(const Motion& motion) const {
  const SimTK::Vec3 relative = motion.originVelocity(body_) - windOn(motion);
  const SimTK::Vec3 relativeAcceleration = motion.originAcceleration(body_) - windRateOn(motion);
  const double speed = relative.norm(), c = dragConstant_;
  SimTK::Vec3 rate =
      speed > 0 ? SimTK::Vec3(-c * (speed * relativeAcceleration + SimTK::dot(relative, relativeAcceleration) / speed * relative))
                : SimTK::Vec3(0);
  if (air_) rate = densityRatioAt(*this, motion) * rate - c * densityRatioRateAt(*this, motion) * speed * relative;
  return rate;
}

template <typename Motion>
double QuadraticDragForce::powerOn(const Motion& motion) const {
  return SimTK::dot(dragOn(motion), motion.originVelocity(body_) - windOn(motion));
}

template <typename Motion>
double QuadraticDragForce::powerRateOn(const Motion& motion) const {
  // P = −C1·r·|v_rel|³, so dP/dt = −3·C1·r·|v_rel|·(v_rel·a_rel) − C1·ṙ·|v_rel|³.
  const SimTK::Vec3 relative = motion.originVelocity(body_) - windOn(motion);
  const SimTK::Vec3 relativeAcceleration = motion.originAcceleration(body_) - windRateOn(motion);
  const double rate = -3 * dragConstant_ * relative.norm() * SimTK::dot(relative, relativeAcceleration);
  if (!air_) return rate;
  const double speed = relative.norm();
  return densityRatioAt(*this, motion) * rate - dragConstant_ * densityRatioRateAt(*this, motion) * speed * speed * speed;
}

SimTK::Vec3 QuadraticDragForce::calcDrag(const SimTK::State& state) const { return dragOn(StateMotion(state)); }

void QuadraticDragForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                   SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
  body_.applyForceToBodyPoint(state, SimTK::Vec3(0), calcDrag(state), bodyForces);
}

double QuadraticDragForce::calcPower(const SimTK::State& state) const { return powerOn(StateMotion(state)); }

double QuadraticDragForce::calcPowerRate(const SimTK::State& state) const { return powerRateOn(StateMotion(state)); }

void QuadraticDragForce::addLoads(const SliderMotion& motion, SliderLoads& loads) const {
  loads.onBody[motion.record(body_)] += dragOn(motion);
}

double QuadraticDragForce::power(const SliderMotion& motion) const { return powerOn(motion); }

double QuadraticDragForce::powerRate(const SliderMotion& motion) const { return powerRateOn(motion); }

void WeightOfMatter::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                               SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
  for (const Weighed& w : bodies_)
    w.body.applyForceToBodyPoint(state, SimTK::Vec3(0), SimTK::Vec3(0, 0, -w.ownMass * gravity_), bodyForces);
}

SimTK::Real WeightOfMatter::calcPotentialEnergy(const SimTK::State& state) const {
  double energy = 0;
  for (const Weighed& w : bodies_) energy += w.ownMass * gravity_ * w.body.getBodyOriginLocation(state)[2];
  return energy;
}

// Each body's mass centre is its origin (the engine builds them so).
template <typename Motion>
double WeightOfMatter::powerOn(const Motion& motion) const {
  double power = 0;
  for (const Weighed& w : bodies_) power -= w.ownMass * gravity_ * motion.originVelocity(w.body)[2];
  return power;
}

template <typename Motion>
double WeightOfMatter::powerRateOn(const Motion& motion) const {
  double rate = 0;
  for (const Weighed& w : bodies_) rate -= w.ownMass * gravity_ * motion.originAcceleration(w.body)[2];
  return rate;
}

double WeightOfMatter::calcPower(const SimTK::State& state) const { return powerOn(StateMotion(state)); }

double WeightOfMatter::calcPowerRate(const SimTK::State& state) const { return powerRateOn(StateMotion(state)); }

void WeightOfMatter::addLoads(const SliderMotion& motion, SliderLoads& loads) const {
  for (const Weighed& w : bodies_) loads.onBody[motion.record(w.body)][2] -= w.ownMass * gravity_;
}

double WeightOfMatter::power(const SliderMotion& motion) const { return powerOn(motion); }

double WeightOfMatter::powerRate(const SliderMotion& motion) const { return powerRateOn(motion); }

double SumOfPowers::calcPower(const SimTK::State& state) const {
  double power = 0;
  for (const PowerSource* source : sources_) power += source->calcPower(state);
  return power;
}

double SumOfPowers::calcPowerRate(const SimTK::State& state) const {
  double rate = 0;
  for (const PowerSource* source : sources_) rate += source->calcPowerRate(state);
  return rate;
}

bool SumOfPowers::hasPlainForm() const {
  return std::all_of(plain_.begin(), plain_.end(), [](const SliderPower* p) { return p != nullptr; });
}

double SumOfPowers::power(const SliderMotion& motion) const {
  double power = 0;
  for (const SliderPower* source : plain_) power += source->power(motion);
  return power;
}

double SumOfPowers::powerRate(const SliderMotion& motion) const {
  double rate = 0;
  for (const SliderPower* source : plain_) rate += source->powerRate(motion);
  return rate;
}

double VerticalSpan::length(const SimTK::State& state) const {
  return upper.getBodyOriginLocation(state)[2] - lower.getBodyOriginLocation(state)[2];
}

double VerticalSpan::rate(const SimTK::State& state) const {
  return upper.getBodyOriginVelocity(state)[2] - lower.getBodyOriginVelocity(state)[2];
}

double VerticalSpan::acceleration(const SimTK::State& state) const {
  return upper.getBodyOriginAcceleration(state)[2] - lower.getBodyOriginAcceleration(state)[2];
}

TensionLine::TensionLine(VerticalSpan span, Properties properties, double initialLength)
    : span_(span), properties_(properties), initialLength_(initialLength) {
  if (!(properties.stiffness > 0) || !(properties.damping >= 0) || !std::isfinite(properties.initialStretch))
    throw std::invalid_argument("TensionLine: stiffness must be positive, damping not negative");
}

double TensionLine::stretch(const SimTK::State& state) const { return stretchAt(span_.length(state)); }

double TensionLine::tension(const SimTK::State& state) const { return tensionAt(span_.length(state), span_.rate(state)); }

double TensionLine::tensionAt(double length, double lengthRate) const {
  const double s = stretchAt(length);
  if (!(s > 0)) return 0;
  return std::max(0.0, properties_.stiffness * s + properties_.damping * lengthRate);
}

void TensionLine::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                            SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
  const double t = tension(state);
  if (t == 0) return;
  span_.lower.applyForceToBodyPoint(state, SimTK::Vec3(0), SimTK::Vec3(0, 0, t), bodyForces);
  span_.upper.applyForceToBodyPoint(state, SimTK::Vec3(0), SimTK::Vec3(0, 0, -t), bodyForces);
}

SimTK::Real TensionLine::calcPotentialEnergy(const SimTK::State& state) const {
  const double s = std::max(0.0, stretch(state));
  return 0.5 * properties_.stiffness * s * s;
}

double TensionLine::springPowerAt(double length, double rate) const {
  const double s = std::max(0.0, stretchAt(length));
  return -properties_.stiffness * s * rate;
}

double TensionLine::springPowerRateAt(double length, double rate, double acceleration) const {
  const double s = stretchAt(length);
  if (!(s > 0)) return 0;
  return -properties_.stiffness * (rate * rate + s * acceleration);
}

double TensionLine::damperPowerAt(double length, double rate) const {
  const double s = std::max(0.0, stretchAt(length));
  return -(tensionAt(length, rate) - properties_.stiffness * s) * rate;
}

double TensionLine::damperPowerRateAt(double length, double rate, double acceleration) const {
  const double s = stretchAt(length);
  if (!(s > 0)) return 0;
  const Properties& p = properties_;
  if (tensionAt(length, rate) > 0) return -2 * p.damping * rate * acceleration;  // −c·ṡ²
  return p.stiffness * (rate * rate + s * acceleration);                            // +k·s·ṡ while it recoils slack
}

double TensionLine::springPower(const SimTK::State& state) const { return springPowerAt(span_.length(state), span_.rate(state)); }

double TensionLine::springPowerRate(const SimTK::State& state) const {
  return springPowerRateAt(span_.length(state), span_.rate(state), span_.acceleration(state));
}

double TensionLine::damperPower(const SimTK::State& state) const { return damperPowerAt(span_.length(state), span_.rate(state)); }

double TensionLine::damperPowerRate(const SimTK::State& state) const {
  return damperPowerRateAt(span_.length(state), span_.rate(state), span_.acceleration(state));
}

void TensionLine::switches(const SliderMotion& motion, double* out) const {
  const double s = stretchAt(span_.length(motion));
  out[0] = s;
  out[1] = properties_.stiffness * s + properties_.damping * span_.rate(motion);
}

bool TensionLine::bodiesRead(std::vector<SimTK::MobilizedBody>& bodies) const {
  bodies.push_back(span_.lower);
  bodies.push_back(span_.upper);
  return true;
}

std::optional<TensionLine::Branches> TensionLine::heldBranches(const SliderMotion& motion) const {
  const signed char* held = motion.heldBranches(*this);
  if (!held) return std::nullopt;
  return Branches{held[0] == 1, held[1] == 1};
}

// The plain forms on held branches are the laws above with the branch given, not read off the
// signs: the same numbers wherever the signs agree with the branches, and each branch's law
// carried smoothly on where they do not (the instants of a step past a switch's root).
void TensionLine::addLoads(const SliderMotion& motion, SliderLoads& loads) const {
  const double length = span_.length(motion), rate = span_.rate(motion);
  const std::optional<Branches> held = heldBranches(motion);
  const double s = stretchAt(length);
  const double t = !held ? tensionAt(length, rate)
                         : held->stretched && held->pulling ? properties_.stiffness * s + properties_.damping * rate : 0.0;
  if (t == 0) return;
  loads.onBody[span_.lowerRecord(motion)][2] += t;
  loads.onBody[span_.upperRecord(motion)][2] -= t;
}

double TensionLine::plainSpringPower(const SliderMotion& motion) const {
  const double length = span_.length(motion), rate = span_.rate(motion);
  const std::optional<Branches> held = heldBranches(motion);
  if (!held) return springPowerAt(length, rate);
  return held->stretched ? -properties_.stiffness * (stretchAt(length)) * rate : 0.0;
}

double TensionLine::plainSpringPowerRate(const SliderMotion& motion) const {
  const double length = span_.length(motion), rate = span_.rate(motion), acceleration = span_.acceleration(motion);
  const std::optional<Branches> held = heldBranches(motion);
  if (!held) return springPowerRateAt(length, rate, acceleration);
  const double s = stretchAt(length);
  return held->stretched ? -properties_.stiffness * (rate * rate + s * acceleration) : 0.0;
}

double TensionLine::plainDamperPower(const SliderMotion& motion) const {
  const double length = span_.length(motion), rate = span_.rate(motion);
  const std::optional<Branches> held = heldBranches(motion);
  if (!held) return damperPowerAt(length, rate);
  if (!held->stretched) return 0.0;
  const double s = stretchAt(length);
  return held->pulling ? -properties_.damping * rate * rate : properties_.stiffness * s * rate;
}

double TensionLine::plainDamperPowerRate(const SliderMotion& motion) const {
  const double length = span_.length(motion), rate = span_.rate(motion), acceleration = span_.acceleration(motion);
  const std::optional<Branches> held = heldBranches(motion);
  if (!held) return damperPowerRateAt(length, rate, acceleration);
  if (!held->stretched) return 0.0;
  const double s = stretchAt(length);
  return held->pulling ? -2 * properties_.damping * rate * acceleration
                       : properties_.stiffness * (rate * rate + s * acceleration);
}

WorkMeter::WorkMeter(SimTK::SubsystemIndex forces, std::vector<const PowerSource*> sources,
                     std::vector<bool> metered)
    : forces_(forces), sources_(std::move(sources)), offsets_(sources_.size(), -1) {
  int next = 0;
  for (std::size_t i = 0; i < sources_.size(); ++i)
    if (metered.empty() || metered[i]) offsets_[i] = next++;
}

void WorkMeter::realizeTopology(SimTK::State& state) const {
  const auto count = std::count_if(offsets_.begin(), offsets_.end(), [](int offset) { return offset >= 0; });
  firstZ_ = state.allocateZ(forces_, SimTK::Vector(static_cast<int>(count), 0.0));
}

void WorkMeter::realizeAcceleration(const SimTK::State& state) const {
  SimTK::Vector& zdot = state.updZDot(forces_);
  for (std::size_t i = 0; i < sources_.size(); ++i)
    if (offsets_[i] >= 0) zdot[firstZ_ + offsets_[i]] = sources_[i]->calcPower(state);
}

double WorkMeter::power(const SimTK::State& state, std::size_t source) const {
  return offsets_[source] >= 0 ? state.getZDot(forces_)[firstZ_ + offsets_[source]] : 0.0;
}

double WorkMeter::powerRate(const SimTK::State& state, std::size_t source) const {
  return offsets_[source] >= 0 ? sources_[source]->calcPowerRate(state) : 0.0;
}

void WorkMeter::setWork(SimTK::State& state, std::size_t source, double work) const {
  if (offsets_[source] >= 0) state.updZ(forces_)[firstZ_ + offsets_[source]] = work;
}

double WorkMeter::work(const SimTK::State& state, std::size_t source) const {
  return offsets_[source] >= 0 ? state.getZ(forces_)[firstZ_ + offsets_[source]] : 0.0;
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
