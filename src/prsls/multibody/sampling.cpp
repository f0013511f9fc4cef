#include "prsls/multibody/detail/sampling.hpp"

#include <cmath>

#include "prsls/environment/detail/air_column.hpp"
#include "prsls/results/detail/three_mass_rows.hpp"

namespace prsls::multibody {

using namespace SimTK;

template <typename Visit>
void Sampler::forEachGroundMotion(const Snapshot& snap, Visit visit) const {
  constexpr std::size_t kOnStack = 32;
  Vec3 localV[kOnStack], localA[kOnStack];
  std::vector<Vec3> heapV(system_.bodies().size() > kOnStack ? system_.bodies().size() : 0), heapA(heapV.size());
  Vec3* velocity = heapV.empty() ? localV : heapV.data();
  Vec3* acceleration = heapA.empty() ? localA : heapA.data();
  for (std::size_t i = 0; i < system_.bodies().size(); ++i) {
    const int parent = system_.bodies()[i].parent;
    velocity[i] = (parent < 0 ? Vec3(0) : velocity[parent]) + snap.coordinates[i].rate * system_.bodies()[i].axis;
    acceleration[i] = (parent < 0 ? Vec3(0) : acceleration[parent]) + snap.coordinates[i].secondRate * system_.bodies()[i].axis;
    visit(i, velocity[i], acceleration[i]);
  }
}

Sampler::Sampler(const AssembledSystem& system) : system_(system) {
  for (const ColumnSource& column : system.columns()) hasRatelessColumns_ = hasRatelessColumns_ || !column.rate;
}

double Sampler::tensionFromMultiplier(const State& state) const {
  if (system_.couplings().front().constraint.isDisabled(state)) return 0;  // the lines are cut: a landing
  const CouplingRecord& pulleys = system_.couplings().front();
  return pulleys.constraint.getConstrainedMobilityForcesAsVector(state)[pulleys.tensionTerm] / pulleys.tensionCoefficient;
}

Snapshot Sampler::capture(const State& state) const {
  system_.system().realize(state, Stage::Acceleration);
  Snapshot snap;
  snap.time = state.getTime();
  for (const BodyRecord& body : system_.bodies())
    snap.coordinates.push_back({body.mobilizedBody.getOneQ(state, MobilizerQIndex(0)),
                                body.mobilizedBody.getOneU(state, MobilizerUIndex(0)),
                                body.mobilizedBody.getOneUDot(state, MobilizerUIndex(0))});
  snap.work.resize(system_.workChannels());
  for (std::size_t c = 0; c < system_.workChannels(); ++c)
    snap.work[c] = {system_.workMeter().work(state, c), system_.workMeter().power(state, c), system_.workMeter().powerRate(state, c)};
  snap.lineTension = tensionFromMultiplier(state);
  snap.pistonLocked = system_.piston().isLocked(state);
  snap.onTopStop = snap.pistonLocked && system_.piston().getOneQ(state, MobilizerQIndex(0)) > 0.5 * system_.scenario().retractor.stroke;
  if (system_.stateCount() > 0) {
    std::vector<double> values(system_.stateCount()), rates(system_.stateCount());
    for (std::size_t k = 0; k < system_.stateOwners().size(); ++k) {
      system_.stateOwners()[k]->readStates(state, values.data() + system_.stateOffsets()[k]);
      system_.stateOwners()[k]->readStateRates(state, rates.data() + system_.stateOffsets()[k]);
    }
    snap.states.resize(system_.stateCount());
    for (std::size_t i = 0; i < system_.stateCount(); ++i) snap.states[i] = {values[i], rates[i], 0};
  }
  snap.columns.resize(system_.columns().size());
  for (std::size_t c = 0; c < system_.columns().size(); ++c) {
    const ColumnSource& source = system_.columns()[c];
    snap.columns[c] = {source.value(state), source.rate ? source.rate(state) : std::nan(""), 0};
  }
  return snap;
}

Snapshot Sampler::interpolate(const Snapshot& a, const Snapshot& b, double t, const State& pattern, bool exact) const {
  Snapshot snap;
  interpolateInto(a, b, t, pattern, snap, exact);
  return snap;
}

/// The tension, which no interpolant carries, comes from the payload side's equation of motion
/// along the payload's slider (the multiplier satisfies it at every captured state, tested):
///   −c_p·T = Σ m_i·(a_i·e_p) + g·Σ m_own,i·(ẑ·e_p)  over the payload side,
/// exact while that side carries only gravity, the gas and the stops (internal to it).
/// Otherwise the sample's state is realized and the multiplier read.
void Sampler::interpolateInto(const Snapshot& a, const Snapshot& b, double t, const State& pattern, Snapshot& snap,
                              bool exact) const {
  snap.time = t;
  const numerics::QuinticBasis quintic(a.time, b.time, t);
  snap.coordinates.resize(a.coordinates.size());
  for (std::size_t i = 0; i < a.coordinates.size(); ++i) snap.coordinates[i] = quintic(a.coordinates[i], b.coordinates[i]);
  snap.work.resize(a.work.size());
  for (std::size_t c = 0; c < a.work.size(); ++c) snap.work[c] = quintic(a.work[c], b.work[c]);
  snap.impactWork = b.impactWork;
  snap.pistonLocked = b.pistonLocked;
  snap.onTopStop = b.onTopStop;
  // The elements' states are known with their rates only: cubic, as the works were before they
  // had power rates; their rate there the cubic's own slope. Declared columns: cubic where their
  // rates are known, else read off the sample's realized state (below).
  const auto cubic = [&](const numerics::Kinematic& from, const numerics::Kinematic& to) {
    return numerics::Kinematic{numerics::interpolateCubic(a.time, from.value, from.rate, b.time, to.value, to.rate, t),
                               numerics::interpolateCubicSlope(a.time, from.value, from.rate, b.time, to.value, to.rate, t), 0};
  };
  snap.states.resize(a.states.size());
  for (std::size_t i = 0; i < a.states.size(); ++i) snap.states[i] = cubic(a.states[i], b.states[i]);
  snap.columns.resize(a.columns.size());
  for (std::size_t c = 0; c < a.columns.size(); ++c) {
    const numerics::Kinematic &from = a.columns[c], &to = b.columns[c];
    if (!std::isnan(from.rate) && !std::isnan(to.rate)) {
      snap.columns[c] = cubic(from, to);
    } else {  // linear until read off the realized state below (a rate that came out NaN: stays)
      const double w = b.time > a.time ? (t - a.time) / (b.time - a.time) : 1.0;
      snap.columns[c] = {from.value + w * (to.value - from.value), std::nan(""), 0};
    }
  }
  if (rowsNeedEquations()) {
    if (!exact) return;
    const State state = stateFrom(snap, pattern);
    system_.system().realize(state, Stage::Acceleration);
    for (std::size_t c = 0; c < snap.columns.size(); ++c)
      if (!system_.columns()[c].rate) snap.columns[c].value = system_.columns()[c].value(state);
    if (!system_.payloadSideClosed()) {
      snap.lineTension = tensionFromMultiplier(state);
      return;
    }
  }
  const Vec3& along = system_.bodies()[system_.payloadIndex()].axis;
  double force = 0;
  forEachGroundMotion(snap, [&](std::size_t i, const Vec3&, const Vec3& acceleration) {
    if (!system_.onPayloadSide()[i]) return;
    force += system_.bodies()[i].mass * dot(acceleration, along) +
             system_.bodies()[i].ownMass * system_.scenario().environment.gravity * along[2];
  });
  snap.lineTension = force / -system_.payloadCoefficient();
}

State Sampler::stateFrom(const Snapshot& snap, const State& model) const {
  State state = model;
  writeInto(snap, state);
  return state;
}

void Sampler::writeInto(const Snapshot& snap, State& state) const {
  state.setTime(snap.time);
  for (std::size_t i = 0; i < system_.bodies().size(); ++i) {
    const MobilizedBody& body = system_.bodies()[i].mobilizedBody;
    if (!body.isLocked(state)) body.setOneQ(state, MobilizerQIndex(0), snap.coordinates[i].value);
    body.setOneU(state, MobilizerUIndex(0), snap.coordinates[i].rate);
  }
  // The phantoms of air move at g(h) times their canopies' velocities (the constraint they keep).
  for (const AirBody& air : system_.airBodies()) {
    const double height = system_.originOf(snap.coordinates, air.canopy)[2] - system_.groundHeight();
    const Vec3 v = air.coupling->speedRatio(height) * system_.velocityOf(snap.coordinates, air.canopy);
    for (int k = 0; k < 3; ++k) air.phantom.setOneU(state, MobilizerUIndex(k), v[k]);
  }
  for (std::size_t c = 0; c < system_.workChannels(); ++c) system_.workMeter().setWork(state, c, snap.work[c].value);
  if (system_.stateCount() > 0) {
    std::vector<double> values(system_.stateCount());
    for (std::size_t i = 0; i < system_.stateCount(); ++i) values[i] = snap.states[i].value;
    for (std::size_t k = 0; k < system_.stateOwners().size(); ++k)
      system_.stateOwners()[k]->writeStates(state, values.data() + system_.stateOffsets()[k]);
  }
  system_.system().realize(state, Stage::Velocity);
}

double Sampler::kineticEnergy(const Snapshot& snap) const {
  double energy = 0;
  forEachGroundMotion(snap, [&](std::size_t i, const Vec3& velocity, const Vec3&) {
    energy += 0.5 * system_.bodies()[i].mass * velocity.normSqr();
  });
  for (const AirBody& air : system_.airBodies())
    energy += system_.airKineticEnergy(air, system_.originOf(snap.coordinates, air.canopy)[2] - system_.groundHeight(),
                                       system_.velocityOf(snap.coordinates, air.canopy).normSqr());
  return energy;
}

Station Sampler::toStation(const Snapshot& snap, int step, double previousTime, double initialKineticEnergy) const {
  const numerics::Kinematic& y = snap.coordinates[system_.pistonIndex()];
  const numerics::Kinematic& yp = snap.coordinates[system_.payloadIndex()];
  const numerics::Kinematic& yc = snap.coordinates[system_.confluenceIndex()];
  Station s;
  s.step = step;
  s.time = snap.time;
  s.timeStep = s.time - previousTime;
  s.motion = {y.value, y.rate, y.secondRate, yp.value, yp.rate, yp.secondRate, yc.value, yc.rate, yc.secondRate};
  fillMotionColumns(system_.physics(), y.value, s);
  if (system_.chargedCylinder()) {
    // The cylinder's own gas, fed through the orifice; the work is the integral.
    const ValveFlow& flow = system_.chargedCylinder()->valve();
    const double values[3] = {snap.states[system_.chargeOffset()].value, snap.states[system_.chargeOffset() + 1].value,
                              snap.states[system_.chargeOffset() + 2].value};
    const GasCharge charge = ChargedCylinderForce::chargeOf(values);
    s.gasForce = flow.force(charge);
    s.gasPressure = charge.cylinderPressure;
    s.gasTemperatureRatio = flow.cylinderTemperatureRatio(charge, y.value);
    s.pistonWork = snap.work[kGasWork].value;
  } else {
    if (const environment::AirColumn* air = system_.air()) {
      // The piston's back in the ambient at the cylinder's height; the work is the integral.
      const auto cylinder = static_cast<std::size_t>(system_.bodies()[system_.pistonIndex()].parent);
      const double height = system_.originOf(snap.coordinates, cylinder)[2] - system_.groundHeight();
      s.gasForce += system_.physics().gas().pistonArea() * air->pressureBelowGround(height);
      s.pistonWork = snap.work[kGasWork].value;
    }
    if (!system_.valve().instantaneous()) {
      // The cylinder's pressure and force while the valve opens; the work is the integral.
      const double fraction = system_.valve().fraction(s.time);
      s.gasForce *= fraction;
      s.gasPressure = system_.physics().gas().ambientPressure() + fraction * (s.gasPressure - system_.physics().gas().ambientPressure());
      s.pistonWork = snap.work[kGasWork].value;
    }
  }
  // The drag on the canopies, which move apart from the confluence point in elastic models.
  s.parachuteForce = 0;
  if (system_.planar() || system_.wind() || system_.air()) {
    // On the velocity relative to the air; its magnitude, signed as its vertical part (the
    // one-dimensional drag in still air without a swing); at the canopy's density.
    for (const CanopyRecord& canopy : system_.canopies()) {
      Vec3 relative = system_.velocityOf(snap.coordinates, canopy.body);
      const double height = system_.originOf(snap.coordinates, canopy.body)[2] - system_.groundHeight();
      if (const environment::WindField* wind = system_.wind()) {
        const environment::WindSample w = wind->at(snap.time, height);
        relative -= Vec3(w.horizontal, 0, w.vertical);
      }
      const double density = system_.air() ? system_.air()->densityRatio(height) : 1.0;
      const double drag = density * canopy.drag->dragConstant() * relative.normSqr();
      s.parachuteForce += relative[2] > 0 ? -drag : drag;
    }
  } else {
    for (const CanopyRecord& canopy : system_.canopies())
      s.parachuteForce += canopy.parachute.drag(-snap.coordinates[canopy.body].rate * system_.bodies()[canopy.body].axis[2]);
  }
  s.lineTension = snap.lineTension;
  if (system_.suspensionLine()) {
    // Heights change with each body's slide and its parents' (no body rotates).
    double lift[2] = {0, 0}, liftRate[2] = {0, 0};
    forEachGroundMotion(snap, [&](std::size_t i, const Vec3& velocity, const Vec3&) {
      for (int end = 0; end < 2; ++end)
        if (i == (end == 0 ? system_.suspensionLower() : system_.suspensionUpper())) liftRate[end] = velocity[2];
    });
    for (int end = 0; end < 2; ++end)
      for (int i = static_cast<int>(end == 0 ? system_.suspensionLower() : system_.suspensionUpper()); i >= 0; i = system_.bodies()[i].parent)
        lift[end] += snap.coordinates[i].value * system_.bodies()[i].axis[2];
    const double length = system_.bodies()[system_.suspensionUpper()].startHeight - system_.bodies()[system_.suspensionLower()].startHeight;
    s.suspensionTension = system_.suspensionLine()->tensionAt(length + lift[1] - lift[0], liftRate[1] - liftRate[0]);
  }
  s.kineticEnergy = kineticEnergy(snap);
  s.gasWork = snap.work[kGasWork].value;
  s.gravityWork = snap.work[kGravityWork].value;
  s.dragWork = snap.work[kDragWork].value;
  s.elasticWork = snap.work[kElasticWork].value;
  s.dampingWork = snap.work[kDampingWork].value;
  s.frictionWork = snap.work[kFrictionWork].value;
  s.extensionWork.resize(system_.extensionChannels().size());
  for (std::size_t k = 0; k < system_.extensionChannels().size(); ++k)
    s.extensionWork[k] = snap.work[kStandardWork + k].value;
  s.declaredValues.resize(snap.columns.size());
  for (std::size_t c = 0; c < snap.columns.size(); ++c) s.declaredValues[c] = snap.columns[c].value;
  s.impactWork = snap.impactWork;
  s.pistonLocked = snap.onTopStop;
  s.energyResidual = (s.kineticEnergy - initialKineticEnergy) - totalWork(s);
  return s;
}

}  // namespace prsls::multibody
