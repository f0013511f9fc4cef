#include "prsls/multibody/detail/piston_stops.hpp"

#include <Eigen/Dense>
#include <vector>

namespace prsls::multibody {

using namespace SimTK;

State lockPiston(const AssembledSystem& sys, const State& atStop, double stop) {
  State state = atStop;
  sys.system().realize(state, Stage::Position);
  Matrix massMatrix;
  sys.matter().calcM(state, massMatrix);
  const int n = massMatrix.nrow();
  ::Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = massMatrix(i, j);
  // The constraints' velocity rows: each enabled coupling's Σ c·u (the pulleys, unless a landing
  // has cut the lines; the ties), and the piston's own speed.
  std::vector<const CouplingRecord*> enabled;
  for (const CouplingRecord& coupling : sys.couplings())
    if (!coupling.constraint.isDisabled(state)) enabled.push_back(&coupling);
  const int couplings = static_cast<int>(enabled.size());
  ::Eigen::MatrixXd g = ::Eigen::MatrixXd::Zero(couplings + 1, n);
  for (int k = 0; k < couplings; ++k) {
    const CouplingRecord& coupling = *enabled[static_cast<std::size_t>(k)];
    for (std::size_t i = 0; i < coupling.bodies.size(); ++i)
      g(k, static_cast<int>(coupling.bodies[i].getFirstUIndex(state))) = coupling.coefficients[i];
  }
  g(couplings, static_cast<int>(sys.piston().getFirstUIndex(state))) = 1;
  ::Eigen::VectorXd u(n);
  for (int i = 0; i < n; ++i) u(i) = state.getU()[i];
  const ::Eigen::MatrixXd mInvGt = m.ldlt().solve(g.transpose());
  const ::Eigen::VectorXd impulse = (g * mInvGt).ldlt().solve(g * u);
  const ::Eigen::VectorXd after = u - mInvGt * impulse;
  sys.piston().lockAt(state, stop, Motion::Position);
  sys.system().realize(state, Stage::Instance);
  for (int i = 0; i < n; ++i) state.updU()[i] = after(i);
  sys.piston().setOneU(state, MobilizerUIndex(0), 0);
  sys.system().realize(state, Stage::Velocity);
  return state;
}

double stopReaction(const AssembledSystem& sys, const State& state) {
  sys.system().realize(state, Stage::Acceleration);
  Vector motionForces;
  sys.matter().findMotionForces(state, motionForces);
  // Simbody keeps motion forces on the left of its equations, hence the sign.
  return -motionForces[static_cast<int>(sys.piston().getFirstUIndex(state))];
}

}  // namespace prsls::multibody
