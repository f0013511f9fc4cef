// A test plugin: a constant upward force on one body (`constant_lift`, attributes link and
// force), its power F·v to the ledger channel "lift" and the body's height as a declared column
// "lift_height". Its work has a closed form, F·Δz, that the tests check the engine against.
#include "prsls/multibody/force_registry.hpp"
#include "prsls/multibody/plugins.hpp"

namespace {

class ConstantLift : public SimTK::Force::Custom::Implementation, public prsls::multibody::PowerSource {
public:
  ConstantLift(SimTK::MobilizedBody body, double force) : body_(body), force_(force) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector&) const override {
    body_.applyForceToBodyPoint(state, SimTK::Vec3(0), SimTK::Vec3(0, 0, force_), bodyForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  double height(const SimTK::State& state) const { return body_.getBodyOriginLocation(state)[2]; }
  double velocity(const SimTK::State& state) const { return body_.getBodyOriginVelocity(state)[2]; }
  double calcPower(const SimTK::State& state) const override { return force_ * velocity(state); }
  double calcPowerRate(const SimTK::State& state) const override {
    return force_ * body_.getBodyOriginAcceleration(state)[2];
  }

private:
  SimTK::MobilizedBody body_;
  double force_;  ///< N, up
};

void buildConstantLift(prsls::multibody::ForceBuild& build) {
  auto* lift = new ConstantLift(build.body(build.attribute("link")),
                                build.quantity("force", prsls::units::Dimension::Force));
  SimTK::Force::Custom(build.forces, lift);
  build.ledger["lift"].add(lift);
  build.declareColumn({"lift_height", prsls::units::Dimension::Length},
                      [lift](const SimTK::State& s) { return lift->height(s); },
                      [lift](const SimTK::State& s) { return lift->velocity(s); });
}

void registerConstantLift() {
  prsls::multibody::ForceType lift;
  lift.name = "constant_lift";
  lift.build = buildConstantLift;
  prsls::multibody::registerForceType(lift);
}

}  // namespace

PRSLS_PLUGIN(registerConstantLift)
