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

/// CPodes on the direct equations: one step at a time, to a stop time, restarted at events.
class DirectIntegrator::Bdf : public SimTK::CPodesSystem {
public:
  Bdf(DirectIntegrator& owner, std::size_t size, double relativeTolerance, double absoluteTolerance, double maxStep)
      : owner_(owner), cpodes_(SimTK::CPodes::ExplicitODE, SimTK::CPodes::BDF, SimTK::CPodes::Newton),
        size_(static_cast<int>(size)), relative_(relativeTolerance), absolute_(absoluteTolerance), maxStep_(maxStep),
        y_(size_), yp_(size_), in_(size), out_(size) {}

  int explicitODE(SimTK::Real t, const SimTK::Vector& y, SimTK::Vector& fout) const override {
    // CPodes' vectors are contiguous: read and write them whole (an element at a time goes
    // through SimTK's generic matrix helper).
    if (y.getContiguousScalarDataLength() == size_ && fout.getContiguousScalarDataLength() == size_) {
      owner_.derivatives(y.getContiguousScalarData(), fout.updContiguousScalarData(), t);
      return 0;
    }
    for (int i = 0; i < size_; ++i) in_[static_cast<std::size_t>(i)] = y[i];
    owner_.derivatives(in_.data(), out_.data(), t);
    for (int i = 0; i < size_; ++i) fout[i] = out_[static_cast<std::size_t>(i)];
    return 0;
  }

  void initialize(const Vector& y, double t) {
    for (int i = 0; i < size_; ++i) y_[i] = y[static_cast<std::size_t>(i)];
    explicitODE(t, y_, yp_);
    int flag = started_ ? cpodes_.reInit(*this, t, y_, yp_, SimTK::CPodes::ScalarScalar, relative_, &absolute_)
                        : cpodes_.init(*this, t, y_, yp_, SimTK::CPodes::ScalarScalar, relative_, &absolute_);
    if (!started_ && flag == 0) flag = cpodes_.lapackDense(size_);
    if (!started_ && flag == 0 && maxStep_ > 0) flag = cpodes_.setMaxStep(maxStep_);
    if (!started_ && flag == 0) flag = cpodes_.setMaxNumSteps(1000000);
    check(flag, "start");
    started_ = true;
  }

  /// One step, not past `endTime`; the state reached into `y`, its time returned.
  double step(double endTime, Vector& y) {
    check(cpodes_.setStopTime(endTime), "stop time");
    SimTK::Real reached = 0;
    check(cpodes_.step(endTime, &reached, y_, yp_, SimTK::CPodes::OneStepTstop), "step");
    y.resize(static_cast<std::size_t>(size_));
    for (int i = 0; i < size_; ++i) y[static_cast<std::size_t>(i)] = y_[i];
    return reached;
  }

private:
  void check(int flag, const char* what) {
    if (flag < 0)
      throw std::runtime_error(std::string("the direct solver's BDF failed to ") + what + " (" +
                               cpodes_.getReturnFlagName(flag) + "): the model is too stiff or too fast for it");
  }
  DirectIntegrator& owner_;
  SimTK::CPodes cpodes_;
  int size_;
  double relative_, absolute_, maxStep_;
  bool started_ = false;
  SimTK::Vector y_, yp_;
  mutable Vector in_, out_;
};

DirectIntegrator::DirectIntegrator(const AssembledSystem& system, const SliderEquations& equations,
                                   double relativeTolerance, double absoluteTolerance, double maxStep, bool stiff)
    : system_(system), equations_(equations),
      stepper_(std::make_unique<Stepper>(odeint::make_dense_output(absoluteTolerance, relativeTolerance, maxStep,
                                                                   odeint::runge_kutta_dopri5<Vector>()))),
      workspace_(equations), bodies_(equations.bodies()), channels_(equations.channels()),
      initialStep_(maxStep > 0 ? std::min(1e-3, maxStep) : 1e-3), powers_(channels_) {
  if (stiff)
    bdf_ = std::make_unique<Bdf>(*this, 2 * bodies_ + channels_, relativeTolerance, absoluteTolerance, maxStep);
}

DirectIntegrator::~DirectIntegrator() = default;

void DirectIntegrator::derivatives(const double* y, double* rate, double t) {
  const double* q = y;
  const double* u = y + bodies_;
  equations_.accelerations(t, q, u, locked_, workspace_);
  const SliderMotion& motion = workspace_.motion;
  for (std::size_t i = 0; i < bodies_; ++i) {
    rate[i] = u[i];
    rate[bodies_ + i] = motion.udot[i];
  }
  if (locked_) rate[system_.pistonIndex()] = rate[bodies_ + system_.pistonIndex()] = 0;
  equations_.powers(workspace_, rate + 2 * bodies_);
}

void DirectIntegrator::snapshotAt(const Vector& y, double t) {
  equations_.accelerations(t, y.data(), y.data() + bodies_, locked_, workspace_);
  equations_.snapshot(workspace_, y.data() + 2 * bodies_, locked_, current_);
}

void DirectIntegrator::initialize(const SimTK::State& state) {
  pattern_ = state;
  locked_ = system_.piston().isLocked(state);
  Vector y(2 * bodies_ + channels_);
  for (std::size_t i = 0; i < bodies_; ++i) {
    const SimTK::MobilizedBody& body = system_.bodies()[i].mobilizedBody;
    y[i] = body.getOneQ(state, MobilizerQIndex(0));
    y[bodies_ + i] = body.getOneU(state, MobilizerUIndex(0));
  }
  for (std::size_t c = 0; c < channels_; ++c) y[2 * bodies_ + c] = system_.workMeter().work(state, c);
  if (bdf_)
    bdf_->initialize(y, state.getTime());
  else
    stepper_->initialize(y, state.getTime(), initialStep_);
  snapshotAt(y, state.getTime());
}

bool DirectIntegrator::step(double endTime) {
  if (bdf_) {
    const double reached = bdf_->step(endTime, interpolated_);
    snapshotAt(interpolated_, reached);
    return reached >= endTime;
  }
  const auto system = [this](const Vector& y, Vector& rate, double t) { derivatives(y, rate, t); };
  const auto [from, to] = stepper_->do_step(system);
  (void)from;
  if (to < endTime) {
    snapshotAt(stepper_->current_state(), to);
    return false;
  }
  // Past the end: the instant at the end, on the step's own interpolant.
  interpolated_.resize(stepper_->current_state().size());
  stepper_->calc_state(endTime, interpolated_);
  snapshotAt(interpolated_, endTime);
  return true;
}

void DirectIntegrator::evaluateAt(const Snapshot& snap) {
  completeQ_.resize(bodies_), completeU_.resize(bodies_);
  for (std::size_t i = 0; i < bodies_; ++i) completeQ_[i] = snap.coordinates[i].value, completeU_[i] = snap.coordinates[i].rate;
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
