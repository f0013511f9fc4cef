#include "multibody/force_registry.hpp"

#include <cmath>
#include <cstdlib>

#include "multibody/spring_damper.hpp"
#include "scenario/input_error.hpp"

namespace prsls::multibody {
namespace {

void buildGasPressure(ForceBuild& build) {
  if (build.element.joint.empty()) build.refuse("needs joint=\"…\" (the piston's slider)");
  const JointDescription& joint = *build.model.findJoint(build.element.joint);
  if (build.scenario.retractor.valveModel == ValveModel::Orifice) {
    auto* gas = new ChargedCylinderForce(build.body(joint.child), ValveFlow(build.scenario),
                                         build.forces.getMySubsystemIndex());
    SimTK::Force::Custom(build.forces, gas);
    build.ledger.gas.add(gas);
    build.useChargedCylinder(gas);
    return;
  }
  auto* gas = new GasPressureForce(build.body(joint.child), build.physics.gas(),
                                   ValveOpening(build.scenario.retractor.valveOpeningTime));
  SimTK::Force::Custom(build.forces, gas);
  build.ledger.gas.add(gas);
}

void buildParachuteDrag(ForceBuild& build) {
  if (build.element.link.empty()) build.refuse("needs link=\"…\" (the body that carries the canopy's drag)");
  auto* drag = new QuadraticDragForce(build.body(build.element.link), build.physics.parachute().dragConstant());
  SimTK::Force::Custom(build.forces, drag);
  build.ledger.drag.add(drag);
}

/// The suspension lines from `link` (the confluence point, below) to `to` (the canopy), as
/// the scenario's `suspension_lines` say: M tension-only segments in series, the lines'
/// mass lumped at the M − 1 nodes between them and half a segment's at each end. Each
/// segment is M times as stiff and as damped as the whole bundle, so the bundle's static
/// stretch and its damping do not depend on M. Damping: c = 2ζ·√(k·m), m the canopy's mass
/// (own and apparent), the ratio ζ of the canopy bouncing on rigidly held lines.
void buildTensionLine(ForceBuild& build) {
  const std::string lower = build.attribute("link");
  const std::string upper = build.attribute("to");
  if (!build.scenario.suspensionLines)
    build.refuse("needs the scenario's suspension_lines (length, rated_load, elongation_at_rated_load, ...)");
  const Scenario::SuspensionLines& lines = *build.scenario.suspensionLines;
  const int segments = lines.segments;
  const double bundleStiffness = lines.stiffness();
  const double bundleDamping = 2 * lines.dampingRatio * std::sqrt(bundleStiffness * build.mass(upper));
  const double nodeMass = lines.weight / build.scenario.environment.gravity / segments;
  const double bottom = build.heightAtStart(lower), top = build.heightAtStart(upper);
  if (!(top > bottom)) build.refuse("link '" + upper + "' must start above link '" + lower + "'");

  std::vector<SimTK::MobilizedBody> chain{build.body(lower)};
  for (int node = 1; node < segments; ++node)
    chain.push_back(build.addNode(lower + "_line_node_" + std::to_string(node),
                                  bottom + (top - bottom) * node / segments, nodeMass));
  chain.push_back(build.body(upper));

  double staticTension = build.weightHangingBelow(lower, upper);
  for (int segment = 0; segment < segments; ++segment) {
    TensionLine::Properties properties;
    properties.stiffness = segments * bundleStiffness;
    properties.damping = segments * bundleDamping;
    properties.initialStretch = staticTension / properties.stiffness;
    auto* line = new TensionLine({chain[segment], chain[segment + 1]}, properties, (top - bottom) / segments);
    SimTK::Force::Custom(build.forces, line);
    if (segment == 0) build.reportSuspensionLine(line);
    build.ledger.elastic.add(&line->elasticPower());
    build.ledger.damping.add(&line->dampingPower());
    staticTension += nodeMass * build.scenario.environment.gravity;  // the node above this segment
  }
}

void buildSpringDamper(ForceBuild& build) {
  const std::string lower = build.attribute("link");
  const std::string upper = build.attribute("to");
  SpringDamper::Properties properties;
  properties.stiffness = build.number("stiffness");
  properties.damping = build.number("damping");
  if (!(properties.stiffness > 0) || !(properties.damping >= 0))
    build.refuse("expected stiffness > 0 (N/m) and damping ≥ 0 (N·s/m)");
  properties.initialStretch = build.weightHangingBelow(lower, upper) / properties.stiffness;
  auto* spring = new SpringDamper({build.body(lower), build.body(upper)}, properties,
                                  build.heightAtStart(upper) - build.heightAtStart(lower));
  SimTK::Force::Custom(build.forces, spring);
  build.ledger.elastic.add(&spring->elasticPower());
  build.ledger.damping.add(&spring->dampingPower());
}

}  // namespace

const std::map<std::string, ForceBuilder>& forceBuilders() {
  static const std::map<std::string, ForceBuilder> builders = {
      {"gas_pressure", buildGasPressure},
      {"parachute_drag", buildParachuteDrag},
      {"tension_line", buildTensionLine},
      {"spring_damper", buildSpringDamper},
  };
  return builders;
}

std::vector<std::string> linksActedOn(const ForceDescription& element) {
  std::vector<std::string> links;
  if (!element.link.empty()) links.push_back(element.link);
  const auto to = element.attributes.find("to");
  if (to != element.attributes.end() && !to->second.empty()) links.push_back(to->second);
  return links;
}

double lineEndMass(const Scenario& scenario) {
  if (!scenario.suspensionLines) return 0;
  const Scenario::SuspensionLines& lines = *scenario.suspensionLines;
  return lines.weight / scenario.environment.gravity / lines.segments / 2;
}

std::string ForceBuild::attribute(const std::string& name) const {
  const auto found = element.attributes.find(name);
  if (found == element.attributes.end() || found->second.empty()) refuse("needs " + name + "=\"…\"");
  return found->second;
}

double ForceBuild::number(const std::string& name) const {
  const std::string text = attribute(name);
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !std::isfinite(value)) refuse(name + "=\"" + text + "\": expected a number (SI units)");
  return value;
}

void ForceBuild::refuse(const std::string& what) const { throw InputError(model.file, element.line, where(), what); }

}  // namespace prsls::multibody
