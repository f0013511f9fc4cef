#include "prsls/physics/three_mass_system.hpp"

namespace prsls {

ThreeMassSystem::ThreeMassSystem(const Scenario& scenario)
    : gas_(scenario.retractor, scenario.gas, scenario.environment.ambientPressure),
      parachute_(scenario.cluster.empty() ? Parachute(scenario.parachute, scenario.environment.airDensity)
                                          : Parachute(scenario.cluster, scenario.environment.airDensity)),
      friction_(scenario.retractor.sealFriction, scenario.retractor.sheaveEfficiency,
                scenario.retractor.mechanicalAdvantage),
      mechanicalAdvantage_(scenario.retractor.mechanicalAdvantage),
      gravity_(scenario.environment.gravity),
      stroke_(scenario.retractor.stroke),
      pistonMass_(scenario.retractor.pistonWeight / scenario.environment.gravity),
      pistonWeight_(scenario.retractor.pistonWeight),
      payloadMass_((scenario.payload.suspendedWeight - scenario.retractor.pistonWeight) / scenario.environment.gravity),
      payloadWeight_(scenario.payload.suspendedWeight - scenario.retractor.pistonWeight),
      verticalWind_(scenario.wind.vertical) {}

double ThreeMassSystem::kineticEnergy(const ThreeMassMotion& m) const {
  const double pistonAbsoluteVelocity = m.payloadVelocity + m.pistonVelocity;
  return 0.5 * (pistonMass_ * pistonAbsoluteVelocity * pistonAbsoluteVelocity +
                payloadMass_ * m.payloadVelocity * m.payloadVelocity +
                parachute_.apparentMass() * m.confluenceVelocity * m.confluenceVelocity);
}

double ThreeMassSystem::gravityWork(const ThreeMassMotion& m) const {
  return -payloadWeight_ * m.payloadDisplacement - pistonWeight_ * (m.payloadDisplacement + m.pistonDisplacement);
}

ThreeMassDynamics::ThreeMassDynamics(const ThreeMassSystem& system, Formulation formulation)
    : system_(system), formulation_(formulation) {
  const double n = system.mechanicalAdvantage();
  const double c1 = system.parachute().dragConstant();
  const double mc = system.parachute().apparentMass();
  const double mp = system.payloadMass();
  const double mpist = system.pistonMass();
  const double g = system.gravity();
  if (formulation == Formulation::Report) {
    c2_ = n * n * c1 * mp + (n + 1) * c1 * mpist;
    c3_ = (n + 1) * mc * mpist + mp * mpist + n * n * mc * mp;
    c4_ = -(n - 1) * g * mpist * mp;
    c5_ = n * mp + mpist;
  } else {
    c2_ = c1 * (n * n * mp + (n + 1) * (n + 1) * mpist);
    c3_ = (n + 1) * (n + 1) * mc * mpist + mp * mpist + n * n * mc * mp;
    c4_ = mp * mpist * g;
    c5_ = n * mp + (n + 1) * mpist;
  }
  dragMassFactor_ = formulation == Formulation::Report ? n * n * mp + (n + 1) * mpist : n * n * mp + (n + 1) * (n + 1) * mpist;
  massProduct_ = mp * mpist;
}

}  // namespace prsls
