#include "prsls/physics/three_mass_rows.hpp"
#include "prsls/multibody/sampling.hpp"

#include <cmath>

namespace prsls::multibody {

using namespace SimTK;

template <typename Visit>
void Sampler::forEachGroundMotion(const Snapshot& snap, Visit visit) const {
  constexpr std::size_t kOnStack = 32;
  Vec3 localV[kOnStack], localA[kOnStack];
  std::vector<Vec3> heapV(system_.bodies.size() > kOnStack ? system_.bodies.size() : 0), heapA(heapV.size());
  Vec3* velocity = heapV.empty() ? localV : heapV.data();
  Vec3* acceleration = heapA.empty() ? localA : heapA.data();
  for (std::size_t i = 0; i < system_.bodies.size(); ++i) {
    const int parent = system_.bodies[i].parent;
    velocity[i] = (parent < 0 ? Vec3(0) : velocity[parent]) + snap.coordinates[i].rate * system_.bodies[i].axis;
    acceleration[i] = (parent < 0 ? Vec3(0) : acceleration[parent]) + snap.coordinates[i].secondRate * system_.bodies[i].axis;
    visit(i, velocity[i], acceleration[i]);
  }
}

double Sampler::tensionFromMultiplier(const State& state) const {
  return system_.pulleys.getConstrainedMobilityForcesAsVector(state)[system_.confluenceTermInPulleys] / system_.confluenceCoefficient;
}

Snapshot Sampler::capture(const State& state) const {
  system_.system.realize(state, Stage::Acceleration);
  Snapshot snap;
  snap.time = state.getTime();
  for (const BodyRecord& body : system_.bodies)
    snap.coordinates.push_back({body.mobilizedBody.getOneQ(state, MobilizerQIndex(0)),
                                body.mobilizedBody.getOneU(state, MobilizerUIndex(0)),
                                body.mobilizedBody.getOneUDot(state, MobilizerUIndex(0))});
  for (std::size_t c = 0; c < system_.workChannels(); ++c)
    snap.work[c] = {system_.workMeter->work(state, c), system_.workMeter->power(state, c), system_.workMeter->powerRate(state, c)};
  snap.lineTension = tensionFromMultiplier(state);
  snap.pistonLocked = system_.piston.isLocked(state);
  snap.onTopStop = snap.pistonLocked && system_.piston.getOneQ(state, MobilizerQIndex(0)) > 0.5 * system_.scenario.retractor.stroke;
  if (system_.chargedCylinder) {
    snap.charge = system_.chargedCylinder->charge(state);
    snap.chargeRate = system_.chargedCylinder->chargeRate(state);
  }
  return snap;
}

Snapshot Sampler::interpolate(const Snapshot& a, const Snapshot& b, double t, const State& pattern) const {
  Snapshot snap;
  interpolateInto(a, b, t, pattern, snap);
  return snap;
}

/// The tension, which no interpolant carries, comes from the payload side's equation of motion
/// along the payload's slider (the multiplier satisfies it at every captured state, tested):
///   −c_p·T = Σ m_i·(a_i·e_p) + g·Σ m_own,i·(ẑ·e_p)  over the payload side,
/// exact while that side carries only gravity, the gas and the stops (internal to it).
/// Otherwise the sample's state is realized and the multiplier read.
void Sampler::interpolateInto(const Snapshot& a, const Snapshot& b, double t, const State& pattern,
                              Snapshot& snap) const {
  snap.time = t;
  snap.coordinates.resize(a.coordinates.size());
  for (std::size_t i = 0; i < a.coordinates.size(); ++i)
    snap.coordinates[i] = numerics::interpolateQuintic(a.time, a.coordinates[i], b.time, b.coordinates[i], t);
  for (std::size_t c = 0; c < system_.workChannels(); ++c)
    snap.work[c] = numerics::interpolateQuintic(a.time, a.work[c], b.time, b.work[c], t);
  snap.impactWork = b.impactWork;
  snap.pistonLocked = b.pistonLocked;
  snap.onTopStop = b.onTopStop;
  if (system_.chargedCylinder) {
    // Known with their rates only: cubic, like the works were before they had power rates.
    const auto cubic = [&](double GasCharge::*member) {
      return numerics::interpolateCubic(a.time, a.charge.*member, a.chargeRate.*member, b.time, b.charge.*member,
                                        b.chargeRate.*member, t);
    };
    for (double GasCharge::*member : {&GasCharge::tankMass, &GasCharge::cylinderMass, &GasCharge::cylinderPressure})
      snap.charge.*member = cubic(member);
    snap.chargeRate = system_.chargedCylinder->valve().rates(snap.charge, t, snap.coordinates[system_.pistonIndex].value,
                                                     snap.coordinates[system_.pistonIndex].rate);
  }
  if (!system_.payloadSideClosed) {
    const State state = stateFrom(snap, pattern);
    system_.system.realize(state, Stage::Acceleration);
    snap.lineTension = tensionFromMultiplier(state);
    return;
  }
  const Vec3& along = system_.bodies[system_.payloadIndex].axis;
  double force = 0;
  forEachGroundMotion(snap, [&](std::size_t i, const Vec3&, const Vec3& acceleration) {
    if (!system_.onPayloadSide[i]) return;
    force += system_.bodies[i].mass * dot(acceleration, along) +
             system_.bodies[i].ownMass * system_.scenario.environment.gravity * along[2];
  });
  snap.lineTension = force / -system_.payloadCoefficient;
}

State Sampler::stateFrom(const Snapshot& snap, const State& model) const {
  State state = model;
  state.setTime(snap.time);
  for (std::size_t i = 0; i < system_.bodies.size(); ++i) {
    const MobilizedBody& body = system_.bodies[i].mobilizedBody;
    if (!body.isLocked(state)) body.setOneQ(state, MobilizerQIndex(0), snap.coordinates[i].value);
    body.setOneU(state, MobilizerUIndex(0), snap.coordinates[i].rate);
  }
  for (std::size_t c = 0; c < system_.workChannels(); ++c) system_.workMeter->setWork(state, c, snap.work[c].value);
  if (system_.chargedCylinder) system_.chargedCylinder->setCharge(state, snap.charge);
  system_.system.realize(state, Stage::Velocity);
  return state;
}

double Sampler::kineticEnergy(const Snapshot& snap) const {
  double energy = 0;
  forEachGroundMotion(snap, [&](std::size_t i, const Vec3& velocity, const Vec3&) {
    energy += 0.5 * system_.bodies[i].mass * velocity.normSqr();
  });
  return energy;
}

Station Sampler::toStation(const Snapshot& snap, int step, double previousTime, double initialKineticEnergy) const {
  const numerics::Kinematic& y = snap.coordinates[system_.pistonIndex];
  const numerics::Kinematic& yp = snap.coordinates[system_.payloadIndex];
  const numerics::Kinematic& yc = snap.coordinates[system_.confluenceIndex];
  Station s;
  s.step = step;
  s.time = snap.time;
  s.timeStep = s.time - previousTime;
  s.motion = {y.value, y.rate, y.secondRate, yp.value, yp.rate, yp.secondRate, yc.value, yc.rate, yc.secondRate};
  fillMotionColumns(system_.physics, y.value, s);
  if (system_.chargedCylinder) {
    // The cylinder's own gas, fed through the orifice; the work is the integral.
    const ValveFlow& flow = system_.chargedCylinder->valve();
    s.gasForce = flow.force(snap.charge);
    s.gasPressure = snap.charge.cylinderPressure;
    s.gasTemperatureRatio = flow.cylinderTemperatureRatio(snap.charge, y.value);
    s.pistonWork = snap.work[kGasWork].value;
  } else if (!system_.valve.instantaneous()) {
    // The cylinder's pressure and force while the valve opens; the work is the integral.
    const double fraction = system_.valve.fraction(s.time);
    s.gasForce *= fraction;
    s.gasPressure = system_.physics.gas().ambientPressure() + fraction * (s.gasPressure - system_.physics.gas().ambientPressure());
    s.pistonWork = snap.work[kGasWork].value;
  }
  // The drag on the canopy, which moves apart from the confluence point in elastic models.
  const numerics::Kinematic& canopy = snap.coordinates[system_.canopyIndex];
  s.parachuteForce = system_.physics.parachute().drag(-canopy.rate * system_.bodies[system_.canopyIndex].axis[2]);
  s.lineTension = snap.lineTension;
  if (system_.suspensionLine) {
    // Heights change with each body's slide and its parents' (no body rotates).
    double lift[2] = {0, 0}, liftRate[2] = {0, 0};
    forEachGroundMotion(snap, [&](std::size_t i, const Vec3& velocity, const Vec3&) {
      for (int end = 0; end < 2; ++end)
        if (i == (end == 0 ? system_.suspensionLower : system_.suspensionUpper)) liftRate[end] = velocity[2];
    });
    for (int end = 0; end < 2; ++end)
      for (int i = static_cast<int>(end == 0 ? system_.suspensionLower : system_.suspensionUpper); i >= 0; i = system_.bodies[i].parent)
        lift[end] += snap.coordinates[i].value * system_.bodies[i].axis[2];
    const double length = system_.bodies[system_.suspensionUpper].startHeight - system_.bodies[system_.suspensionLower].startHeight;
    s.suspensionTension = system_.suspensionLine->tensionAt(length + lift[1] - lift[0], liftRate[1] - liftRate[0]);
  }
  s.kineticEnergy = kineticEnergy(snap);
  s.gasWork = snap.work[kGasWork].value;
  s.gravityWork = snap.work[kGravityWork].value;
  s.dragWork = snap.work[kDragWork].value;
  s.elasticWork = snap.work[kElasticWork].value;
  s.dampingWork = snap.work[kDampingWork].value;
  s.frictionWork = snap.work[kFrictionWork].value;
  for (std::size_t k = 0; k < system_.extensionChannels.size(); ++k)
    s.extensionWork[k] = snap.work[kStandardWork + k].value;
  s.impactWork = snap.impactWork;
  s.pistonLocked = snap.onTopStop;
  s.energyResidual = (s.kineticEnergy - initialKineticEnergy) - totalWork(s);
  return s;
}

}  // namespace prsls::multibody
