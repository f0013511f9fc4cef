#include "prsls/multibody/detail/piston_stops.hpp"

#include <Eigen/Dense>
#include <vector>

namespace prsls::multibody {

using namespace SimTK;

namespace {

/// The velocities after the inelastic impulse onto the couplings enabled in `state` and, with
/// `pistonRow`, a piston at rest on its cylinder: u⁺ = u⁻ − M⁻¹Gᵀ(GM⁻¹Gᵀ)⁻¹G·u⁻.
::Eigen::VectorXd projectedVelocities(const AssembledSystem& sys, const State& state, bool pistonRow) {
  sys.system().realize(state, Stage::Position);
  Matrix massMatrix;
  sys.matter().calcM(state, massMatrix);
  const int n = massMatrix.nrow();
  ::Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = massMatrix(i, j);
  // The constraints' velocity rows: each enabled coupling's ∂Φ̇/∂u (the pulleys, unless a landing
  // has cut the lines or they are slack; the ties), and the piston's own speed.
  std::vector<const CouplingRecord*> enabled;
  for (const CouplingRecord& coupling : sys.couplings())
    if (!coupling.constraint.isDisabled(state)) enabled.push_back(&coupling);
  const int couplings = static_cast<int>(enabled.size());
  // And the phantoms of air at altitude (apparent_air.hpp): v_air − g(h)·v_canopy = 0, three rows
  // each, the canopy's velocity the sum of its slider chain's.
  const int airRows = 3 * static_cast<int>(sys.airBodies().size());
  ::Eigen::MatrixXd g = ::Eigen::MatrixXd::Zero(couplings + airRows + (pistonRow ? 1 : 0), n);
  for (int k = 0; k < couplings; ++k) {
    const CouplingRecord& coupling = *enabled[static_cast<std::size_t>(k)];
    const std::vector<double> row = coupling.velocityRow(state);
    for (std::size_t i = 0; i < coupling.bodies.size(); ++i)
      g(k, static_cast<int>(coupling.bodies[i].getFirstUIndex(state))) = row[i];
  }
  int row = couplings;
  for (const AirBody& air : sys.airBodies()) {
    const double ratio = air.coupling->speedRatio(air.coupling->canopyHeight(state));
    for (int axis = 0; axis < 3; ++axis, ++row) {
      g(row, static_cast<int>(air.phantom.getFirstUIndex(state)) + axis) = 1;
      for (int i = static_cast<int>(air.canopy); i >= 0; i = sys.bodies()[static_cast<std::size_t>(i)].parent)
        g(row, static_cast<int>(sys.bodies()[static_cast<std::size_t>(i)].mobilizedBody.getFirstUIndex(state))) -=
            ratio * sys.bodies()[static_cast<std::size_t>(i)].axis[axis];
    }
  }
  if (pistonRow) g(row, static_cast<int>(sys.piston().getFirstUIndex(state))) = 1;
  ::Eigen::VectorXd u(n);
  for (int i = 0; i < n; ++i) u(i) = state.getU()[i];
  if (g.rows() == 0) return u;
  const ::Eigen::MatrixXd mInvGt = m.ldlt().solve(g.transpose());
  const ::Eigen::VectorXd impulse = (g * mInvGt).ldlt().solve(g * u);
  return u - mInvGt * impulse;
}

}  // namespace

State lockPiston(const AssembledSystem& sys, const State& atStop, double stop) {
  State state = atStop;
  const ::Eigen::VectorXd after = projectedVelocities(sys, state, true);
  sys.piston().lockAt(state, stop, Motion::Position);
  sys.system().realize(state, Stage::Instance);
  for (int i = 0; i < static_cast<int>(after.size()); ++i) state.updU()[i] = after(i);
  sys.piston().setOneU(state, MobilizerUIndex(0), 0);
  sys.system().realize(state, Stage::Velocity);
  return state;
}

State projectOntoConstraints(const AssembledSystem& sys, const State& state) {
  State projected = state;
  const bool locked = sys.piston().isLocked(state);
  const ::Eigen::VectorXd after = projectedVelocities(sys, projected, locked);
  sys.system().realize(projected, Stage::Instance);
  for (int i = 0; i < static_cast<int>(after.size()); ++i) projected.updU()[i] = after(i);
  if (locked) sys.piston().setOneU(projected, MobilizerUIndex(0), 0);
  sys.system().realize(projected, Stage::Velocity);
  return projected;
}

double stopReaction(const AssembledSystem& sys, const State& state) {
  sys.system().realize(state, Stage::Acceleration);
  Vector motionForces;
  sys.matter().findMotionForces(state, motionForces);
  // Simbody keeps motion forces on the left of its equations, hence the sign.
  return -motionForces[static_cast<int>(sys.piston().getFirstUIndex(state))];
}

}  // namespace prsls::multibody
