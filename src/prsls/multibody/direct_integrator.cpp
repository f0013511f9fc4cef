#include "prsls/multibody/detail/direct_integrator.hpp"

#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>

namespace prsls::multibody {

namespace odeint = boost::numeric::odeint;
using SimTK::MobilizerQIndex;
using SimTK::MobilizerUIndex;

namespace {
using Vector = std::vector<double>;
using DenseStepper = decltype(odeint::make_dense_output(1.0, 1.0, 1.0, odeint::runge_kutta_dopri5<Vector>()));
}  // namespace

class DirectIntegrator::Stepper : public DenseStepper {
public:
  using DenseStepper::DenseStepper;
  explicit Stepper(DenseStepper&& stepper) : DenseStepper(std::move(stepper)) {}
};

DirectIntegrator::DirectIntegrator(const AssembledSystem& system, const SliderEquations& equations,
                                   double relativeTolerance, double absoluteTolerance, double maxStep, bool stiff)
    : system_(system), equations_(equations),
      stepper_(std::make_unique<Stepper>(odeint::make_dense_output(absoluteTolerance, relativeTolerance, maxStep,
                                                                   odeint::runge_kutta_dopri5<Vector>()))),
      workspace_(equations), bodies_(equations.bodies()), channels_(equations.channels()),
      initialStep_(maxStep > 0 ? std::min(1e-3, maxStep) : 1e-3), powers_(channels_) {
  if (stiff) {
    numerics::RadauIIA::Settings settings;
    settings.relativeTolerance = relativeTolerance;
    settings.absoluteTolerance = absoluteTolerance;
    settings.maxStep = maxStep;
    settings.secondOrder = true;  // the coordinates' rates are the state's rates
    settings.quadraturesTogether = true;  // the ledger's works, to its largest term
    // The works are quadratures: no rate depends on them.
    stiff_ = std::make_unique<numerics::RadauIIA>(
        2 * bodies_ + channels_, 2 * bodies_, [this](double t, const double* y, double* rate) { derivatives(y, rate, t); },
        settings);
    if (equations.switches() > 0)
      stiff_->setSwitches(equations.switches(), [this](double t, const double* y, double* g) {
        inWorkspace_.valid = false;  // the motion is overwritten
        workspace_.motion.held = nullptr;
        equations_.switchesAt(t, y, y + bodies_, workspace_, g);
      });
    if (equations.switches() > 0) stiff_->setSwitchColumns(equations.switchColumns());
  }
}

DirectIntegrator::~DirectIntegrator() = default;

const signed char* DirectIntegrator::heldBranches() const {
  return stiff_ && equations_.switches() > 0 ? stiff_->branches().data() : nullptr;
}

void DirectIntegrator::derivatives(const double* y, double* rate, double t) {
  const double* q = y;
  const double* u = y + bodies_;
  workspace_.motion.held = heldBranches();
  equations_.accelerations(t, q, u, locked_, workspace_);
  const SliderMotion& motion = workspace_.motion;
  for (std::size_t i = 0; i < bodies_; ++i) {
    rate[i] = u[i];
    rate[bodies_ + i] = motion.udot[i];
  }
  if (locked_) rate[system_.pistonIndex()] = rate[bodies_ + system_.pistonIndex()] = 0;
  equations_.powers(workspace_, rate + 2 * bodies_);
  noteWorkspace(y, t, workspace_.motion.held);
}

bool DirectIntegrator::WorkspaceInstant::matches(const double* y, double t, const signed char* held, bool pistonLocked,
                                                 std::size_t size) const {
  if (!valid || time != t || locked != pistonLocked || byHeldBranches != (held != nullptr)) return false;
  if (held && !std::equal(branches.begin(), branches.end(), held)) return false;
  return motion.size() == size && std::equal(motion.begin(), motion.end(), y);
}

void DirectIntegrator::noteWorkspace(const double* y, double t, const signed char* held) {
  inWorkspace_.valid = true;
  inWorkspace_.time = t;
  inWorkspace_.locked = locked_;
  inWorkspace_.byHeldBranches = held != nullptr;
  inWorkspace_.motion.assign(y, y + 2 * bodies_);
  if (held) inWorkspace_.branches.assign(held, held + equations_.switches());
}

void DirectIntegrator::snapshotAt(const Vector& y, double t, const signed char* held, Snapshot& snap) {
  if (!inWorkspace_.matches(y.data(), t, held, locked_, 2 * bodies_)) {
    workspace_.motion.held = held;
    equations_.accelerations(t, y.data(), y.data() + bodies_, locked_, workspace_);
    noteWorkspace(y.data(), t, held);
  }
  equations_.snapshot(workspace_, y.data() + 2 * bodies_, locked_, snap);
}

void DirectIntegrator::initialize(const SimTK::State& state) {
  inWorkspace_.valid = false;
  pattern_ = state;
  locked_ = system_.piston().isLocked(state);
  Vector y(2 * bodies_ + channels_);
  for (std::size_t i = 0; i < bodies_; ++i) {
    const SimTK::MobilizedBody& body = system_.bodies()[i].mobilizedBody;
    y[i] = body.getOneQ(state, MobilizerQIndex(0));
    y[bodies_ + i] = body.getOneU(state, MobilizerUIndex(0));
  }
  for (std::size_t c = 0; c < channels_; ++c) y[2 * bodies_ + c] = system_.workMeter().work(state, c);
  if (stiff_)
    stiff_->initialize(state.getTime(), y.data());
  else
    stepper_->initialize(y, state.getTime(), initialStep_);
  turned_ = false;
  snapshotAt(y, state.getTime(), heldBranches(), current_);
}

bool DirectIntegrator::step(double endTime) {
  if (stiff_) {
    const double reached = stiff_->step(endTime);
    // A step that turned a branch: its end from the left (the step's own law) for the rows
    // before it, and from the right (the next step's) for those after.
    turned_ = stiff_->turned();
    // The right first: the step's last evaluation, the rates there, is on its branches.
    if (turned_) snapshotAt(stiff_->state(), reached, heldBranches(), rightLimit_);
    snapshotAt(stiff_->state(), reached, turned_ ? stiff_->stepBranches().data() : heldBranches(), current_);
    return reached >= endTime;
  }
  const auto system = [this](const Vector& y, Vector& rate, double t) { derivatives(y, rate, t); };
  const auto [from, to] = stepper_->do_step(system);
  (void)from;
  if (to < endTime) {
    snapshotAt(stepper_->current_state(), to, nullptr, current_);
    return false;
  }
  // Past the end: the instant at the end, on the step's own interpolant.
  interpolated_.resize(stepper_->current_state().size());
  stepper_->calc_state(endTime, interpolated_);
  snapshotAt(interpolated_, endTime, nullptr, current_);
  return true;
}

void DirectIntegrator::continueFrom(Snapshot& snap) const {
  if (!turned_) return;
  const double impactWork = snap.impactWork;
  snap = rightLimit_;
  snap.impactWork = impactWork;
}

void DirectIntegrator::evaluateAt(const Snapshot& snap) {
  completeQ_.resize(bodies_), completeU_.resize(bodies_);
  for (std::size_t i = 0; i < bodies_; ++i) completeQ_[i] = snap.coordinates[i].value, completeU_[i] = snap.coordinates[i].rate;
  workspace_.motion.held = nullptr;  // rows between steps: the laws by their signs
  inWorkspace_.valid = false;
  equations_.accelerations(snap.time, completeQ_.data(), completeU_.data(), locked_, workspace_);
}

void DirectIntegrator::complete(Snapshot& snap) {
  evaluateAt(snap);
  equations_.completeRow(workspace_, snap);
}

double DirectIntegrator::stopReaction(const Snapshot& snap) {
  evaluateAt(snap);
  return equations_.stopReaction(workspace_);
}

}  // namespace prsls::multibody
