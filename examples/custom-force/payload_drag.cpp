// The payload_drag force type: how a model's <prsls:force type="payload_drag" …/> builds the
// element, registered when prsls loads this library (prsls --plugin libpayload_drag.so).
#include "payload_drag.hpp"

#include <prsls/multibody/force_registry.hpp>
#include <prsls/multibody/plugins.hpp>

namespace {

void buildPayloadDrag(prsls::multibody::ForceBuild& build) {
  const double area = build.quantity("area", prsls::units::Dimension::Area);  // m² when bare
  const double coefficient = build.number("drag_coefficient");
  if (!(area > 0 && area <= 1e4) || !(coefficient > 0 && coefficient <= 10))
    build.refuse("expected area above 0 and at most 1e4 m^2, drag_coefficient above 0 and at most 10");
  const double c = 0.5 * build.scenario.environment.airDensity * coefficient * area;
  auto* drag = new example::PayloadDrag(build.body(build.attribute("link")), c);
  SimTK::Force::Custom(build.forces, drag);  // the subsystem owns the element
  build.ledger["payload_drag"].add(drag);
}

void registerPayloadDrag() {
  prsls::multibody::ForceType drag;
  drag.name = "payload_drag";
  drag.build = buildPayloadDrag;
  drag.channels = {"payload_drag"};
  drag.describe = [](const auto&, const auto&, const auto&) { return std::string("aerodynamic drag on the payload"); };
  prsls::multibody::registerForceType(drag);
}

}  // namespace

PRSLS_PLUGIN(registerPayloadDrag)
