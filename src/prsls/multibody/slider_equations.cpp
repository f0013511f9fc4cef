#include "prsls/multibody/detail/slider_equations.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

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
  if (system.pad()) return "the landing pad's states and events are Simbody's";
  if (system.stateCount() > 0) return "an element has continuous states of its own";
  for (const ColumnSource& column : system.columns())
    if (!column.plainValue || (column.rate && !column.plainRate))
      return "an element declares a history column read off Simbody states only";
  if (!system.airBodies().empty()) return "the air's phantom bodies keep a nonholonomic constraint";
  if (system.matter().getNumConstraints() != static_cast<int>(system.couplings().size()))
    return "the model has constraints besides its couplings";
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
  std::vector<const void*> implementations;
  for (std::size_t i = 0; i < bodies_; ++i) {
    recordOf_[static_cast<std::size_t>(static_cast<int>(bodies[i].mobilizedBody.getMobilizedBodyIndex()))] = static_cast<int>(i);
    implementations.push_back(&bodies[i].mobilizedBody.getImpl());
    for (int k = static_cast<int>(i); k >= 0; k = bodies[static_cast<std::size_t>(k)].parent)
      chains_[i].push_back(static_cast<std::size_t>(k));
  }
  lookup_ = SliderBodyLookup(implementations);
  SliderMotion placing(recordOf_, bodies_);
  placing.findBodiesBy(lookup_);
  const GeneralForceSubsystem& forces = system.forceSubsystem();
  for (int i = 0; i < forces.getNumForces(); ++i) {
    const Force::Custom::Implementation& element = CustomForceImplementation::of(forces.getForce(ForceIndex(i)));
    if (const auto* plain = dynamic_cast<const SliderForce*>(&element)) {
      forces_.push_back(plain);
      plain->placeBodies(placing);
    }
    if (const auto* switching = dynamic_cast<const SliderSwitches*>(&element)) {
      switching_.push_back(switching);
      switching->placeSwitches(switchCount_);
      switchCount_ += switching->switchCount();
    }
  }
  const WorkMeter& meter = system.workMeter();
  for (std::size_t c = 0; c < channels_; ++c)
    channelPowers_.push_back(meter.metered(c) ? dynamic_cast<const SliderPower*>(meter.sources()[c]) : nullptr);

  // The constant mass matrix and coupling rows, then per lock the two solution matrices.
  const auto n = static_cast<::Eigen::Index>(bodies_), m = static_cast<::Eigen::Index>(couplings_);
  ::Eigen::MatrixXd mass = ::Eigen::MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < bodies_; ++i)
    for (std::size_t k : chains_[i])
      for (std::size_t l : chains_[i])
        mass(static_cast<::Eigen::Index>(k), static_cast<::Eigen::Index>(l)) += bodies[i].mass * dot(bodies[k].axis, bodies[l].axis);
  for (::Eigen::Index r = 0; r < n; ++r)
    for (::Eigen::Index c = 0; c < n; ++c) mass_.push_back(mass(r, c));
  ::Eigen::MatrixXd rows = ::Eigen::MatrixXd::Zero(m, n);
  for (std::size_t r = 0; r < couplings_; ++r) {
    const CouplingRecord& coupling = system.couplings()[r];
    std::vector<std::size_t> records;
    for (const SimTK::MobilizedBody& body : coupling.bodies) records.push_back(system.indexOfBody(body));
    if (coupling.line) {  // its row follows the positions: formed at each evaluation
      lines_.push_back({r, coupling.line, records});
      continue;
    }
    for (std::size_t j = 0; j < coupling.bodies.size(); ++j)
      rows(static_cast<::Eigen::Index>(r), static_cast<::Eigen::Index>(records[j])) += coupling.coefficients[j];
  }
  linearRows_.assign(static_cast<std::size_t>(m * n), 0.0);
  for (::Eigen::Index r = 0; r < m; ++r)
    for (::Eigen::Index c = 0; c < n; ++c) linearRows_[static_cast<std::size_t>(r * n + c)] = rows(r, c);
  for (int locked = 0; locked < 2; ++locked) {
    // A locked piston's slider drops out: its acceleration is zero and no force moves it.
    ::Eigen::MatrixXd keep = ::Eigen::MatrixXd::Identity(n, n);
    if (locked) keep(static_cast<::Eigen::Index>(system.pistonIndex()), static_cast<::Eigen::Index>(system.pistonIndex())) = 0;
    const ::Eigen::MatrixXd reduced = keep * mass * keep + (::Eigen::MatrixXd::Identity(n, n) - keep);
    const ::Eigen::MatrixXd inverse = keep * reduced.inverse() * keep;
    for (::Eigen::Index r = 0; r < n; ++r)
      for (::Eigen::Index c = 0; c < n; ++c) inverseMassOf_[locked].push_back(inverse(r, c));
    if (!lines_.empty()) continue;
    const ::Eigen::MatrixXd g = rows * keep;
    const ::Eigen::MatrixXd schur = g * inverse * g.transpose();
    const ::Eigen::MatrixXd multiplier = schur.ldlt().solve(g * inverse);  // λ = S⁻¹·G·M⁻¹·Q
    const ::Eigen::MatrixXd acceleration = inverse - inverse * g.transpose() * multiplier;
    for (::Eigen::Index r = 0; r < n; ++r)
      for (::Eigen::Index c = 0; c < n; ++c) accelerationOf_[locked].push_back(acceleration(r, c));
    for (::Eigen::Index r = 0; r < m; ++r)
      for (::Eigen::Index c = 0; c < n; ++c) multiplierOf_[locked].push_back(multiplier(r, c));
  }
}

SliderEquations::Workspace::Workspace(const SliderEquations& equations)
    : motion(equations.recordOf_, equations.bodies_), loads(equations.bodies_), forces(equations.bodies_),
      multipliers(equations.couplings_), rows(equations.linearRows_), free(equations.bodies_),
      weighted(equations.bodies_ * equations.couplings_), schur(equations.couplings_ * equations.couplings_),
      bias(equations.couplings_), pistonColumn(equations.couplings_) {
  motion.findBodiesBy(equations.lookup_);
}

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

std::vector<std::vector<std::size_t>> SliderEquations::switchColumns() const {
  std::vector<std::vector<std::size_t>> columns;
  for (const SliderSwitches* element : switching_) {
    std::vector<SimTK::MobilizedBody> read;
    std::vector<std::size_t> list;
    if (element->bodiesRead(read)) {
      std::vector<char> moves(bodies_, 0);
      for (const SimTK::MobilizedBody& body : read)
        for (std::size_t k : chains_[system_.indexOfBody(body)]) moves[k] = 1;
      for (std::size_t k = 0; k < bodies_; ++k)
        if (moves[k]) list.push_back(k);
      for (std::size_t k = 0; k < bodies_; ++k)
        if (moves[k]) list.push_back(bodies_ + k);
    }
    columns.insert(columns.end(), element->switchCount(), list);
  }
  return columns;
}

void SliderEquations::switchesAt(double t, const double* q, const double* u, Workspace& w, double* out) const {
  fillMotion(t, q, u, w.motion);
  for (const SliderSwitches* element : switching_) {
    element->switches(w.motion, out);
    out += element->switchCount();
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
  if (!lines_.empty()) {
    solveWithLines(pistonLocked, w);
  } else {
    const std::vector<double>& a = accelerationOf_[pistonLocked ? 1 : 0];
    const std::vector<double>& l = multiplierOf_[pistonLocked ? 1 : 0];
    multiply(a, w.forces, w.motion.udot);
    multiply(l, w.forces, w.multipliers);
  }
  for (std::size_t i = 0; i < bodies_; ++i) {
    const int parent = bodies[i].parent;
    w.motion.acceleration[i] =
        (parent < 0 ? Vec3(0) : w.motion.acceleration[static_cast<std::size_t>(parent)]) + w.motion.udot[i] * bodies[i].axis;
  }
}

void SliderEquations::multiply(const std::vector<double>& matrix, const std::vector<double>& x, std::vector<double>& y) const {
  for (std::size_t r = 0; r < y.size(); ++r) {
    double sum = 0;
    for (std::size_t c = 0; c < bodies_; ++c) sum += matrix[r * bodies_ + c] * x[c];
    y[r] = sum;
  }
}

/// With a line among the couplings, G(q) and the rows' bias Ġ·u change with the motion: per
/// evaluation, with the constant M⁻¹, λ = S⁻¹·(G·M⁻¹·Q + Ġ·u) and u̇ = M⁻¹·Q − M⁻¹·Gᵀ·λ
/// (S = G·M⁻¹·Gᵀ, a few rows: Gaussian elimination with partial pivoting).
void SliderEquations::solveWithLines(bool pistonLocked, Workspace& w) const {
  const std::size_t n = bodies_, m = couplings_;
  std::copy(linearRows_.begin(), linearRows_.end(), w.rows.begin());
  std::fill(w.bias.begin(), w.bias.end(), 0.0);
  for (const LineRow& line : lines_) {
    const std::size_t k = line.records.size();
    w.lineQ.resize(k), w.lineU.resize(k), w.lineZero.assign(k, 0.0);
    for (std::size_t j = 0; j < k; ++j) w.lineQ[j] = w.motion.q[line.records[j]], w.lineU[j] = w.motion.u[line.records[j]];
    const std::vector<double> row = line.coupling->velocityRow(w.lineQ);
    for (std::size_t j = 0; j < k; ++j) w.rows[line.row * n + line.records[j]] += row[j];
    w.bias[line.row] = line.coupling->violationAcceleration(w.lineQ, w.lineU, w.lineZero);
  }
  for (std::size_t r = 0; r < m; ++r) w.pistonColumn[r] = w.rows[r * n + system_.pistonIndex()];
  if (pistonLocked)
    for (std::size_t r = 0; r < m; ++r) w.rows[r * n + system_.pistonIndex()] = 0;
  const std::vector<double>& inverse = inverseMassOf_[pistonLocked ? 1 : 0];
  multiply(inverse, w.forces, w.free);  // M⁻¹·Q
  for (std::size_t r = 0; r < n; ++r)     // M⁻¹·Gᵀ
    for (std::size_t c = 0; c < m; ++c) {
      double sum = 0;
      for (std::size_t k = 0; k < n; ++k) sum += inverse[r * n + k] * w.rows[c * n + k];
      w.weighted[r * m + c] = sum;
    }
  for (std::size_t r = 0; r < m; ++r) {
    double rhs = w.bias[r];
    for (std::size_t k = 0; k < n; ++k) rhs += w.rows[r * n + k] * w.free[k];
    w.multipliers[r] = rhs;
    for (std::size_t c = 0; c < m; ++c) {
      double sum = 0;
      for (std::size_t k = 0; k < n; ++k) sum += w.rows[r * n + k] * w.weighted[k * m + c];
      w.schur[r * m + c] = sum;
    }
  }
  for (std::size_t col = 0; col < m; ++col) {  // S·λ = rhs in place
    std::size_t pivot = col;
    for (std::size_t r = col + 1; r < m; ++r)
      if (std::abs(w.schur[r * m + col]) > std::abs(w.schur[pivot * m + col])) pivot = r;
    if (pivot != col) {
      for (std::size_t c = 0; c < m; ++c) std::swap(w.schur[col * m + c], w.schur[pivot * m + c]);
      std::swap(w.multipliers[col], w.multipliers[pivot]);
    }
    for (std::size_t r = col + 1; r < m; ++r) {
      const double factor = w.schur[r * m + col] / w.schur[col * m + col];
      for (std::size_t c = col; c < m; ++c) w.schur[r * m + c] -= factor * w.schur[col * m + c];
      w.multipliers[r] -= factor * w.multipliers[col];
    }
  }
  for (std::size_t r = m; r-- > 0;) {
    double sum = w.multipliers[r];
    for (std::size_t c = r + 1; c < m; ++c) sum -= w.schur[r * m + c] * w.multipliers[c];
    w.multipliers[r] = sum / w.schur[r * m + r];
  }
  for (std::size_t r = 0; r < n; ++r) {
    double sum = w.free[r];
    for (std::size_t c = 0; c < m; ++c) sum -= w.weighted[r * m + c] * w.multipliers[c];
    w.motion.udot[r] = sum;
  }
}

double SliderEquations::lineTension(const Workspace& w) const {
  // The pulleys' multiplier acts on each coupled slider as c·λ; on the line end's, that over its
  // coefficient is the tension (Sampler::tensionFromMultiplier).
  const CouplingRecord& pulleys = system_.couplings().front();
  return pulleys.coefficients[static_cast<std::size_t>(pulleys.tensionTerm)] * w.multipliers[0] / pulleys.tensionCoefficient;
}

void SliderEquations::completeRow(const Workspace& w, Snapshot& snap) const {
  snap.lineTension = lineTension(w);
  const std::vector<ColumnSource>& columns = system_.columns();
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (!columns[c].rate) snap.columns[c].value = columns[c].plainValue(w.motion);
}

double SliderEquations::stopReaction(const Workspace& w) const {
  const std::size_t p = system_.pistonIndex();
  double reaction = -w.forces[p];
  for (std::size_t c = 0; c < bodies_; ++c) reaction += mass_[p * bodies_ + c] * w.motion.udot[c];
  for (std::size_t r = 0; r < couplings_; ++r) {
    // G's piston column: the linear rows' own, or a line's at this instant (formed by the solve).
    const double g = lines_.empty() ? linearRows_[r * bodies_ + p] : w.pistonColumn[r];
    reaction += g * w.multipliers[r];
  }
  return reaction;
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
  snap.lineTension = lineTension(w);
  snap.pistonLocked = pistonLocked;
  snap.onTopStop = pistonLocked && motion.q[system_.pistonIndex()] > 0.5 * system_.scenario().retractor.stroke;
  snap.states.clear();
  const std::vector<ColumnSource>& columns = system_.columns();
  snap.columns.resize(columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c)
    snap.columns[c] = {columns[c].plainValue(motion), columns[c].plainRate ? columns[c].plainRate(motion) : std::nan(""), 0};
}

}  // namespace prsls::multibody
