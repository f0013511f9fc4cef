#include "prsls/multibody/detail/slider_equations.hpp"

#include <Eigen/Dense>

#include <algorithm>

namespace prsls::multibody {

using namespace SimTK;

namespace {

/// A custom force's implementation. Simbody's derived handles add no data to their base (its own
/// downcast() is this cast), so a handle reads as this one to reach the protected accessor.
class CustomForceImplementation : public Force::Custom {
public:
  static const Force::Custom::Implementation& of(const Force& force) {
    return static_cast<const CustomForceImplementation&>(Force::Custom::downcast(force)).getImplementation();
  }
};

}  // namespace

std::string SliderEquations::whyNotDirect(const AssembledSystem& system) {
  if (system.stiff()) return "its stiff elements (elastic lines, springs, an orifice's gas) want an implicit integrator";
  if (system.pad()) return "the landing pad's states and events are Simbody's";
  if (system.stateCount() > 0) return "an element has continuous states of its own";
  if (!system.columns().empty()) return "an element declares history columns read off Simbody states";
  if (!system.airBodies().empty()) return "the air's phantom bodies keep a nonholonomic constraint";
  for (const CouplingRecord& coupling : system.couplings())
    if (coupling.line) return "a line's length couples its ends nonlinearly";
  if (system.matter().getNumConstraints() != static_cast<int>(system.couplings().size()))
    return "the model has constraints besides its linear couplings";
  const GeneralForceSubsystem& forces = system.forceSubsystem();
  for (int i = 0; i < forces.getNumForces(); ++i) {
    const Force& force = forces.getForce(ForceIndex(i));
    if (!Force::Custom::isInstanceOf(force)) return "a Simbody force without a plain form";
    const Force::Custom::Implementation& element = CustomForceImplementation::of(force);
    if (&element == static_cast<const Force::Custom::Implementation*>(&system.workMeter())) continue;
    const auto* plain = dynamic_cast<const SliderForce*>(&element);
    if (!plain || !plain->hasPlainForm()) return "a force element without a plain form (slider_form.hpp)";
  }
  const WorkMeter& meter = system.workMeter();
  for (std::size_t c = 0; c < meter.sources().size(); ++c) {
    if (!meter.metered(c)) continue;
    const auto* plain = dynamic_cast<const SliderPower*>(meter.sources()[c]);
    if (!plain || !plain->hasPlainForm()) return "a ledger channel's power without a plain form";
  }
  return "";
}

SliderEquations::SliderEquations(const AssembledSystem& system)
    : system_(system), bodies_(system.bodies().size()), couplings_(system.couplings().size()),
      channels_(system.workChannels()) {
  const std::vector<BodyRecord>& bodies = system.bodies();
  recordOf_.assign(static_cast<std::size_t>(system.matter().getNumBodies()), -1);
  chains_.resize(bodies_);
  for (std::size_t i = 0; i < bodies_; ++i) {
    recordOf_[static_cast<std::size_t>(static_cast<int>(bodies[i].mobilizedBody.getMobilizedBodyIndex()))] = static_cast<int>(i);
    for (int k = static_cast<int>(i); k >= 0; k = bodies[static_cast<std::size_t>(k)].parent)
      chains_[i].push_back(static_cast<std::size_t>(k));
  }
  const GeneralForceSubsystem& forces = system.forceSubsystem();
  for (int i = 0; i < forces.getNumForces(); ++i) {
    const Force::Custom::Implementation& element = CustomForceImplementation::of(forces.getForce(ForceIndex(i)));
    if (const auto* plain = dynamic_cast<const SliderForce*>(&element)) forces_.push_back(plain);
  }
  const WorkMeter& meter = system.workMeter();
  for (std::size_t c = 0; c < channels_; ++c)
    channelPowers_.push_back(meter.metered(c) ? dynamic_cast<const SliderPower*>(meter.sources()[c]) : nullptr);

  // The constant mass matrix and coupling rows, then per lock the two solution matrices.
  const auto n = static_cast<Eigen::Index>(bodies_), m = static_cast<Eigen::Index>(couplings_);
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < bodies_; ++i)
    for (std::size_t k : chains_[i])
      for (std::size_t l : chains_[i])
        mass(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(l)) += bodies[i].mass * dot(bodies[k].axis, bodies[l].axis);
  Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(m, n);
  for (std::size_t r = 0; r < couplings_; ++r) {
    const CouplingRecord& coupling = system.couplings()[r];
    for (std::size_t j = 0; j < coupling.bodies.size(); ++j)
      rows(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(system.indexOfBody(coupling.bodies[j]))) += coupling.coefficients[j];
  }
  for (int locked = 0; locked < 2; ++locked) {
    // A locked piston's slider drops out: its acceleration is zero and no force moves it.
    Eigen::MatrixXd keep = Eigen::MatrixXd::Identity(n, n);
    if (locked) keep(static_cast<Eigen::Index>(system.pistonIndex()), static_cast<Eigen::Index>(system.pistonIndex())) = 0;
    const Eigen::MatrixXd reduced = keep * mass * keep + (Eigen::MatrixXd::Identity(n, n) - keep);
    const Eigen::MatrixXd inverse = keep * reduced.inverse() * keep;
    const Eigen::MatrixXd g = rows * keep;
    const Eigen::MatrixXd schur = g * inverse * g.transpose();
    const Eigen::MatrixXd multiplier = schur.ldlt().solve(g * inverse);  // λ = S⁻¹·G·M⁻¹·Q
    const Eigen::MatrixXd acceleration = inverse - inverse * g.transpose() * multiplier;
    for (Eigen::Index r = 0; r < n; ++r)
      for (Eigen::Index c = 0; c < n; ++c) accelerationOf_[locked].push_back(acceleration(r, c));
    for (Eigen::Index r = 0; r < m; ++r)
      for (Eigen::Index c = 0; c < n; ++c) multiplierOf_[locked].push_back(multiplier(r, c));
  }
}

SliderEquations::Workspace::Workspace(const SliderEquations& equations)
    : motion(equations.recordOf_, equations.bodies_), loads(equations.bodies_), forces(equations.bodies_),
      multipliers(equations.couplings_) {}

void SliderEquations::fillMotion(double t, const double* q, const double* u, SliderMotion& motion) const {
  const std::vector<BodyRecord>& bodies = system_.bodies();
  motion.time = t;
  for (std::size_t i = 0; i < bodies_; ++i) {
    motion.q[i] = q[i];
    motion.u[i] = u[i];
    const int parent = bodies[i].parent;
    const Vec3 slide = q[i] * bodies[i].axis, rate = u[i] * bodies[i].axis;
    // Parents come first: a body moves with its parent plus its own slide.
    motion.origin[i] = (parent < 0 ? bodies[i].startPosition : motion.origin[static_cast<std::size_t>(parent)] -
                                                                   bodies[static_cast<std::size_t>(parent)].startPosition +
                                                                   bodies[i].startPosition) +
                       slide;
    motion.velocity[i] = (parent < 0 ? Vec3(0) : motion.velocity[static_cast<std::size_t>(parent)]) + rate;
  }
}

void SliderEquations::accelerations(double t, const double* q, const double* u, bool pistonLocked, Workspace& w) const {
  fillMotion(t, q, u, w.motion);
  std::fill(w.loads.onBody.begin(), w.loads.onBody.end(), Vec3(0));
  std::fill(w.loads.alongSlider.begin(), w.loads.alongSlider.end(), 0.0);
  for (const SliderForce* force : forces_) force->addLoads(w.motion, w.loads);
  // Qₖ: the forces along slider k, and each force on a body whose chain holds k, along aₖ.
  const std::vector<BodyRecord>& bodies = system_.bodies();
  std::copy(w.loads.alongSlider.begin(), w.loads.alongSlider.end(), w.forces.begin());
  for (std::size_t i = 0; i < bodies_; ++i) {
    const Vec3& f = w.loads.onBody[i];
    if (f == Vec3(0)) continue;
    for (std::size_t k : chains_[i]) w.forces[k] += dot(bodies[k].axis, f);
  }
  const std::vector<double>& a = accelerationOf_[pistonLocked ? 1 : 0];
  const std::vector<double>& l = multiplierOf_[pistonLocked ? 1 : 0];
  for (std::size_t r = 0; r < bodies_; ++r) {
    double sum = 0;
    for (std::size_t c = 0; c < bodies_; ++c) sum += a[r * bodies_ + c] * w.forces[c];
    w.motion.udot[r] = sum;
  }
  for (std::size_t r = 0; r < couplings_; ++r) {
    double sum = 0;
    for (std::size_t c = 0; c < bodies_; ++c) sum += l[r * bodies_ + c] * w.forces[c];
    w.multipliers[r] = sum;
  }
  for (std::size_t i = 0; i < bodies_; ++i) {
    const int parent = bodies[i].parent;
    w.motion.acceleration[i] =
        (parent < 0 ? Vec3(0) : w.motion.acceleration[static_cast<std::size_t>(parent)]) + w.motion.udot[i] * bodies[i].axis;
  }
}

void SliderEquations::powers(const Workspace& w, double* power) const {
  for (std::size_t c = 0; c < channels_; ++c) power[c] = channelPowers_[c] ? channelPowers_[c]->power(w.motion) : 0.0;
}

void SliderEquations::snapshot(const Workspace& w, const double* works, bool pistonLocked, Snapshot& snap) const {
  const SliderMotion& motion = w.motion;
  snap.time = motion.time;
  snap.coordinates.resize(bodies_);
  for (std::size_t i = 0; i < bodies_; ++i) snap.coordinates[i] = {motion.q[i], motion.u[i], motion.udot[i]};
  snap.work.resize(channels_);
  for (std::size_t c = 0; c < channels_; ++c) {
    const SliderPower* source = channelPowers_[c];
    snap.work[c] = source ? numerics::Kinematic{works[c], source->power(motion), source->powerRate(motion)}
                          : numerics::Kinematic{0, 0, 0};
  }
  // The pulleys' multiplier acts on each coupled slider as c·λ; on the line end's, that over its
  // coefficient is the tension (Sampler::tensionFromMultiplier).
  const CouplingRecord& pulleys = system_.couplings().front();
  snap.lineTension =
      pulleys.coefficients[static_cast<std::size_t>(pulleys.tensionTerm)] * w.multipliers[0] / pulleys.tensionCoefficient;
  snap.pistonLocked = pistonLocked;
  snap.onTopStop = pistonLocked && motion.q[system_.pistonIndex()] > 0.5 * system_.scenario().retractor.stroke;
  snap.states.clear();
  snap.columns.clear();
}

}  // namespace prsls::multibody
