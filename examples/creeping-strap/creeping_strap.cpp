// The creeping_strap force type: how a model's <prsls:force type="creeping_strap" …/> builds the
// element, registered when prsls loads this library (prsls --plugin libcreeping_strap.so).
#include "creeping_strap.hpp"

#include <prsls/multibody/force_registry.hpp>
#include <prsls/multibody/plugins.hpp>

namespace {

using prsls::units::Dimension;

void buildCreepingStrap(prsls::multibody::ForceBuild& build) {
  const std::string lower = build.attribute("link"), upper = build.attribute("to");
  example::CreepingStrap::Properties properties;
  properties.stiffness = build.quantity("stiffness", Dimension::Stiffness);         // N/m when bare
  properties.creepDamping = build.quantity("creep_damping", Dimension::Damping);    // N·s/m when bare
  if (!(properties.stiffness > 0 && properties.stiffness <= 1e8) ||
      !(properties.creepDamping > 0 && properties.creepDamping <= 1e9))
    build.refuse("expected stiffness above 0 and at most 1e8 N/m, creep_damping above 0 and at most 1e9 N·s/m");
  // The strap hangs in equilibrium at valve opening: stretched by the weight below it.
  const double span = build.heightAtStart(upper) - build.heightAtStart(lower);
  properties.initialRestLength = span - build.weightHangingBelow(lower, upper) / properties.stiffness;
  if (!(properties.initialRestLength > 0)) build.refuse("the weight below would stretch it past its length");

  auto* strap = new example::CreepingStrap({build.body(lower), build.body(upper)}, properties,
                                           build.forces.getMySubsystemIndex());
  SimTK::Force::Custom(build.forces, strap);  // the subsystem owns the element
  build.declareStates(strap);
  // Its columns, named after the element (attribute `name`, "strap" by default), SI with their dimension.
  std::string name = "strap";
  if (build.element.attributes.count("name")) name = build.attribute("name");
  const auto reading = [strap](double (example::CreepingStrap::*of)(const SimTK::State&) const) {
    return [strap, of](const SimTK::State& state) { return (strap->*of)(state); };
  };
  using Strap = example::CreepingStrap;
  build.declareColumn({name + "_rest_length", Dimension::Length}, reading(&Strap::restLength),
                      reading(&Strap::restLengthRate));
  build.declareColumn({name + "_stretch", Dimension::Length}, reading(&Strap::stretch), reading(&Strap::stretchRate));
  build.declareColumn({name + "_tension", Dimension::Force}, reading(&Strap::tension), reading(&Strap::tensionRate));
  build.ledger[name + "_elastic"].add(&strap->elasticPower());
  build.ledger[name + "_creep"].add(&strap->creepingPower());
  build.markStiff();
}

void registerCreepingStrap() {
  prsls::multibody::ForceType strap;
  strap.name = "creeping_strap";
  strap.build = buildCreepingStrap;
  strap.describe = [](const auto&, const auto&, const auto&) { return std::string("a strap whose rest length creeps"); };
  prsls::multibody::registerForceType(strap);
}

}  // namespace

PRSLS_PLUGIN(registerCreepingStrap)
