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
    build.useGasForce(gas);
    return;
  }
  auto* gas = new GasPressureForce(build.body(joint.child), build.physics.gas(),
                                   ValveOpening(build.scenario.retractor.valveOpeningTime));
  SimTK::Force::Custom(build.forces, gas);
  build.ledger.gas.add(gas);
  build.useGasForce(gas);
}

/// The retractor's friction on the piston's slider, as the scenario's retractor.sheave_efficiency
/// and retractor.seal_friction say; nothing at all for the report's frictionless device.
void buildRetractorFriction(ForceBuild& build) {
  if (build.element.joint.empty()) build.refuse("needs joint=\"…\" (the piston's slider)");
  const Scenario::Retractor& retractor = build.scenario.retractor;
  if (retractor.frictionless()) return;
  const RetractorFriction friction(retractor.sealFriction, retractor.sheaveEfficiency, retractor.mechanicalAdvantage);
  auto* element = new RetractorFrictionForce(build.body(build.model.findJoint(build.element.joint)->child),
                                             build.gasForce(), friction);
  SimTK::Force::Custom(build.forces, element);
  build.ledger.friction.add(element);
}

void buildParachuteDrag(ForceBuild& build) {
  if (build.element.link.empty()) build.refuse("needs link=\"…\" (the body that carries the canopy's drag)");
  auto* drag = new QuadraticDragForce(build.body(build.element.link), build.physics.parachute().dragConstant());
  SimTK::Force::Custom(build.forces, drag);
  build.ledger.drag.add(drag);
}

/// A line from `link` (below) to `to` (above) as the scenario's section says: M tension-only
/// segments in series, the line's mass lumped at the M − 1 nodes between them and half a
/// segment's at each end. Each segment is M times as stiff and as damped as the whole bundle,
/// so the bundle's static stretch and its damping do not depend on M. Damping: c = 2ζ·√(k·m),
/// m the reduced mass of the two sides the line joins (massAcross), so that ζ is the damping
/// ratio of those two bouncing against each other on the line.
void buildTensionLine(ForceBuild& build) {
  const std::string lower = build.attribute("link");
  const std::string upper = build.attribute("to");
  const TensionLineSpec spec = tensionLineSpec(build.scenario, build.model, build.element);
  const int segments = spec.segments;
  const double bundleStiffness = spec.line->stiffness();
  const double bundleDamping = 2 * spec.line->dampingRatio * std::sqrt(bundleStiffness * build.massAcross(lower, upper));
  const double nodeMass = spec.segmentMass(build.scenario.environment.gravity);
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
    if (segment == 0 && spec.section == "suspension_lines") build.reportSuspensionLine(line);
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
      {"retractor_friction", buildRetractorFriction},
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

TensionLineSpec tensionLineSpec(const Scenario& scenario, const ModelDescription& model,
                                const ForceDescription& element) {
  const auto refuse = [&](const std::string& what) {
    throw InputError(model.file, element.line, "prsls:force '" + element.type + "'", what);
  };
  TensionLineSpec spec;
  const auto section = element.attributes.find("section");
  spec.section = section == element.attributes.end() ? "suspension_lines" : section->second;
  if (!Scenario::isElasticLineSection(spec.section))
    refuse("section=\"" + spec.section + "\": expected suspension_lines or risers");
  spec.line = scenario.elasticLine(spec.section);
  if (!spec.line)
    refuse("needs the scenario's " + spec.section + " (length, rated_load, elongation_at_rated_load, ...)");
  spec.segments = spec.line->segments;
  const auto segments = element.attributes.find("segments");
  if (segments != element.attributes.end()) {
    char* end = nullptr;
    const long count = std::strtol(segments->second.c_str(), &end, 10);
    if (segments->second.empty() || *end != '\0' || count < 1 || count > 200)
      refuse("segments=\"" + segments->second + "\": expected a whole number from 1 to 200");
    spec.segments = static_cast<int>(count);
  }
  if (spec.segments > 1 && !(spec.line->weight > 0))
    refuse("more than one segment needs the scenario's " + spec.section + ".weight (the nodes between segments carry it)");
  return spec;
}

double lineEndMass(const Scenario& scenario, const ModelDescription& model, const ForceDescription& element) {
  if (element.type != "tension_line") return 0;
  return tensionLineSpec(scenario, model, element).segmentMass(scenario.environment.gravity) / 2;
}

double interiorMass(const Scenario& scenario, const ModelDescription& model, const ForceDescription& element) {
  if (element.type != "tension_line") return 0;
  const TensionLineSpec spec = tensionLineSpec(scenario, model, element);
  return spec.segmentMass(scenario.environment.gravity) * (spec.segments - 1);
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
