#include "prsls/multibody/force_registry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "prsls/multibody/spring_damper.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/scenario_loader.hpp"

namespace prsls::multibody {
namespace {

bool isColumnName(const std::string& name) {
  return !name.empty() && name.size() <= 48 && name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
}

void buildGasPressure(ForceBuild& build) {
  if (build.element.joint.empty()) build.refuse("needs joint=\"…\" (the piston's slider)");
  const JointDescription& joint = *build.model.findJoint(build.element.joint);
  if (build.scenario.retractor.valveModel == ValveModel::Orifice) {
    auto* gas = new ChargedCylinderForce(build.body(joint.child), ValveFlow(build.scenario),
                                         build.forces.getMySubsystemIndex());
    SimTK::Force::Custom(build.forces, gas);
    build.ledger[LedgerChannels::kGas].add(gas);
    build.useChargedCylinder(gas);
    build.declareStates(gas);
    build.useGasForce(gas);
    build.markStiff();
    return;
  }
  // With the air read at altitude the piston's back feels the ambient at the cylinder's height
  // (the slider's parent: the payload that carries it).
  AltitudeAmbient ambient;
  if (build.air()) ambient = {build.air(), build.body(joint.parent), build.groundHeight()};
  auto* gas = new GasPressureForce(build.body(joint.child), build.physics.gas(),
                                   ValveOpening(build.scenario.retractor.valveOpeningTime), ambient);
  SimTK::Force::Custom(build.forces, gas);
  build.ledger[LedgerChannels::kGas].add(gas);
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
  build.ledger[LedgerChannels::kRetractorFriction].add(element);
}

/// Quadratic drag on the element's link, on its velocity relative to the air: its own power to
/// the drag channel, the wind's to the wind channel (only when there is wind).
QuadraticDragForce* addDrag(ForceBuild& build, double dragConstant) {
  auto* drag = new QuadraticDragForce(build.body(build.element.link), dragConstant, build.wind(), build.groundHeight(), build.air());
  SimTK::Force::Custom(build.forces, drag);
  build.ledger[LedgerChannels::kDrag].add(drag);
  if (build.wind()) build.ledger[LedgerChannels::kWind].add(&drag->windPower());
  return drag;
}

void buildParachuteDrag(ForceBuild& build) {
  if (build.element.link.empty()) build.refuse("needs link=\"…\" (the body that carries the canopy's drag)");
  auto* drag = addDrag(build, build.canopy(build.element.link).dragConstant());
  build.reportCanopyDrag(build.element.link, drag);
}

/// A payload's own drag (planar models): ½ρ·(CD·S) of scenario's payload.drag_area; none when
/// it is zero.
void buildPayloadDrag(ForceBuild& build) {
  if (build.element.link.empty()) build.refuse("needs link=\"…\" (the payload)");
  const double dragArea = build.scenario.payload.dragArea;
  if (dragArea > 0) addDrag(build, 0.5 * build.scenario.environment.airDensity * dragArea);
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
    build.ledger[LedgerChannels::kLineElastic].add(&line->elasticPower());
    build.ledger[LedgerChannels::kLineDamping].add(&line->dampingPower());
    staticTension += nodeMass * build.scenario.environment.gravity;  // the node above this segment
  }
  // A riser joins the retractor's line to the confluence point: its upper end is that point.
  if (spec.section == "risers") build.reportConfluencePoint(upper);
  build.markStiff();
}

void buildSpringDamper(ForceBuild& build) {
  const std::string lower = build.attribute("link");
  const std::string upper = build.attribute("to");
  SpringDamper::Properties properties;
  properties.stiffness = build.quantity("stiffness", units::Dimension::Stiffness);  // N/m when bare
  properties.damping = build.quantity("damping", units::Dimension::Damping);        // N·s/m when bare
  // A stiffer mount rings too fast to follow in minutes (1e8 N/m on 2 kg: 7 kHz).
  if (!(properties.stiffness > 0 && properties.stiffness <= 1e8) || !(properties.damping >= 0 && properties.damping <= 1e6))
    build.refuse("expected stiffness above 0 and at most 1e8 N/m, damping from 0 to 1e6 N·s/m");
  properties.initialStretch = build.weightHangingBelow(lower, upper) / properties.stiffness;
  auto* spring = new SpringDamper({build.body(lower), build.body(upper)}, properties,
                                  build.heightAtStart(upper) - build.heightAtStart(lower));
  SimTK::Force::Custom(build.forces, spring);
  build.ledger[LedgerChannels::kLineElastic].add(&spring->elasticPower());
  build.ledger[LedgerChannels::kLineDamping].add(&spring->dampingPower());
  build.markStiff();
}

std::vector<ForceType> builtInTypes() {
  ForceType gas;
  gas.name = "gas_pressure";
  gas.build = buildGasPressure;
  gas.buildOrder = 0;
  gas.minimum = gas.maximum = 1;
  gas.threeMassModel = true;
  gas.channels = {LedgerChannels::kGas};

  ForceType drag;
  drag.name = "parachute_drag";
  drag.build = buildParachuteDrag;
  drag.minimum = 1;  // one per canopy
  drag.threeMassModel = true;
  drag.actsOnCanopy = true;
  drag.channels = {LedgerChannels::kDrag};

  ForceType payloadDrag;
  payloadDrag.name = "payload_air_drag";
  payloadDrag.build = buildPayloadDrag;
  payloadDrag.maximum = 1;
  payloadDrag.channels = {LedgerChannels::kDrag};
  payloadDrag.neededBy = [](const Scenario& s) {
    return s.payload.dragArea > 0 ? std::string("the scenario's payload.drag_area needs <prsls:force type=\"payload_air_drag\" "
                                                "link=\"…\"/> on the payload in the model (models/prsls-planar.urdf has one)")
                                  : std::string();
  };

  ForceType friction;
  friction.name = "retractor_friction";
  friction.build = buildRetractorFriction;
  friction.maximum = 1;
  friction.threeMassModel = true;  // it acts within the three masses: the analytic engines have it too
  friction.channels = {LedgerChannels::kRetractorFriction};
  friction.neededBy = [](const Scenario& s) {
    return s.retractor.frictionless() ? std::string()
                                      : std::string("the scenario's retractor friction (sheave_efficiency, "
                                                    "seal_friction) needs <prsls:force type=\"retractor_friction\" "
                                                    "joint=\"…\"/> on the piston's slider in the model");
  };

  ForceType line;
  line.name = "tension_line";
  line.build = buildTensionLine;
  line.channels = {LedgerChannels::kLineElastic, LedgerChannels::kLineDamping};
  line.endMass = [](const Scenario& s, const ModelDescription& m, const ForceDescription& e) {
    return tensionLineSpec(s, m, e).segmentMass(s.environment.gravity) / 2;
  };
  line.interiorMass = [](const Scenario& s, const ModelDescription& m, const ForceDescription& e) {
    const TensionLineSpec spec = tensionLineSpec(s, m, e);
    return spec.segmentMass(s.environment.gravity) * (spec.segments - 1);
  };
  line.describe = [](const Scenario& s, const ModelDescription& m, const ForceDescription& e) {
    const TensionLineSpec spec = tensionLineSpec(s, m, e);
    return std::string(spec.section == "risers" ? "an elastic riser, " : "elastic suspension lines, ") +
           std::to_string(spec.segments) + " segment(s)";
  };

  ForceType spring;
  spring.name = "spring_damper";
  spring.build = buildSpringDamper;
  spring.channels = {LedgerChannels::kLineElastic, LedgerChannels::kLineDamping};
  return {gas, drag, payloadDrag, friction, line, spring};
}

/// The registry: the built-in types, then those registered.
struct Registry {
  std::mutex mutex;
  std::deque<ForceType> types{};  // a deque: a type found stays where it is as others are added
  Registry() {
    for (ForceType& type : builtInTypes()) types.push_back(std::move(type));
  }
};

Registry& registry() {
  static Registry instance;
  return instance;
}

const std::vector<std::string>& standardChannels() {
  static const std::vector<std::string> names{LedgerChannels::kGas, LedgerChannels::kDrag, LedgerChannels::kLineElastic,
                                              LedgerChannels::kLineDamping, LedgerChannels::kRetractorFriction};
  return names;
}

}  // namespace

LedgerChannels::LedgerChannels() {
  for (const std::string& name : standardChannels()) {
    names_.push_back(name);
    sums_.emplace_back();
  }
}

SumOfPowers& LedgerChannels::operator[](const std::string& name) {
  const auto found = std::find(names_.begin(), names_.end(), name);
  if (found != names_.end()) return sums_[static_cast<std::size_t>(found - names_.begin())];
  if (!isColumnName(name))
    throw std::invalid_argument("ledger channel '" + name + "': expected a column name (lower case, digits, _)");
  names_.push_back(name);
  sums_.emplace_back();
  return sums_.back();
}

std::vector<std::string> LedgerChannels::extensionNames() const {
  return {names_.begin() + static_cast<long>(standardChannels().size()), names_.end()};
}

const SumOfPowers* LedgerChannels::find(const std::string& name) const {
  const auto found = std::find(names_.begin(), names_.end(), name);
  return found == names_.end() ? nullptr : &sums_[static_cast<std::size_t>(found - names_.begin())];
}

void registerForceType(ForceType type) {
  if (type.name.empty() || !type.build) throw std::invalid_argument("a force type needs a name and a builder");
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const ForceType& known : r.types)
    if (known.name == type.name) throw std::invalid_argument("force type '" + type.name + "' is registered already");
  r.types.push_back(std::move(type));
}

const ForceType* findForceType(const std::string& name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const ForceType& type : r.types)
    if (type.name == name) return &type;
  return nullptr;
}

std::vector<std::string> forceTypeNames() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const ForceType& type : r.types) names.push_back(type.name);
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> linksActedOn(const ForceDescription& element) {
  std::vector<std::string> links;
  if (!element.link.empty()) links.push_back(element.link);
  const auto to = element.attributes.find("to");
  if (to != element.attributes.end() && !to->second.empty()) links.push_back(to->second);
  return links;
}

double endMassOf(const Scenario& scenario, const ModelDescription& model, const ForceDescription& element) {
  const ForceType* type = findForceType(element.type);
  return type && type->endMass ? type->endMass(scenario, model, element) : 0.0;
}

double interiorMassOf(const Scenario& scenario, const ModelDescription& model, const ForceDescription& element) {
  const ForceType* type = findForceType(element.type);
  return type && type->interiorMass ? type->interiorMass(scenario, model, element) : 0.0;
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

double ForceBuild::quantity(const std::string& name, units::Dimension dimension) const {
  const std::string text = attribute(name);
  const auto parts = splitNumberAndUnit(text);
  if (!parts || !std::isfinite(parts->first))
    refuse(name + "=\"" + text + "\": expected a " + units::dimensionName(dimension) + ", a number in " +
           units::siUnit(dimension) + " or with a unit such as \"1 " + units::siUnit(dimension) + "\"");
  if (parts->second.empty()) return parts->first;
  try {
    const double value = parts->first * units::siPerUnit(parts->second, dimension);
    if (!std::isfinite(value)) refuse(name + "=\"" + text + "\": expected a finite value");
    return value;
  } catch (const units::UnitError& error) {
    refuse(name + "=\"" + text + "\": " + error.what());
  }
}

void ForceBuild::refuse(const std::string& what) const { throw InputError(model.file, element.line, where(), what); }

}  // namespace prsls::multibody
