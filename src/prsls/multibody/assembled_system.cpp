#include "prsls/multibody/assembled_system.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "prsls/scenario/input_error.hpp"

namespace prsls::multibody {

using namespace SimTK;

namespace {

/// The links the history's columns speak of, by the names the model must use. The confluence
/// point is the pulleys' third body; the canopy is the body that carries the drag.
constexpr const char* kPayload = "payload";
constexpr const char* kPiston = "piston";

/// Masses agree when equal to this relative tolerance (the model may repeat the scenario).
constexpr double kAgreement = 1e-9;

}  // namespace

/// What the force builders see of the system being built.
class AssembledSystem::Build : public ForceBuild {
public:
  Build(AssembledSystem& system, const ModelDescription& description, const ForceDescription& force)
      : ForceBuild(force, description, system.scenario, system.physics, system.forces, system.ledger),
        system_(system) {}
  MobilizedBody body(const std::string& link) const override { return system_.bodies[find(link)].mobilizedBody; }
  double mass(const std::string& link) const override { return system_.bodies[find(link)].mass; }
  double heightAtStart(const std::string& link) const override { return system_.bodies[find(link)].startHeight; }
  double weightHangingBelow(const std::string& lower, const std::string& upper) const override {
    return system_.sideOf(model, element, find(lower), find(upper)).weight;
  }
  double massAcross(const std::string& lower, const std::string& upper) const override {
    const Side below = system_.sideOf(model, element, find(lower), find(upper));
    const Side above = system_.sideOf(model, element, find(upper), find(lower), false);
    return below.mass * above.mass / (below.mass + above.mass);
  }
  void useChargedCylinder(const ChargedCylinderForce* gas) override { system_.chargedCylinder = gas; }
  void declareStates(const ContinuousStates* states) override {
    if (states == static_cast<const ContinuousStates*>(system_.chargedCylinder)) system_.chargeOffset = system_.stateCount;
    system_.stateOwners.push_back(states);
    system_.stateOffsets.push_back(system_.stateCount);
    system_.stateCount += states->stateCount();
  }
  void declareColumn(DeclaredColumn column, std::function<double(const State&)> value,
                     std::function<double(const State&)> rate) override {
    if (column.name.empty() || column.name.size() > 48 ||
        column.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
      refuse("declares a column '" + column.name + "': expected a column name (lower case, digits, _)");
    for (const ColumnSource& known : system_.columns)
      if (known.column.name == column.name) refuse("declares the column '" + column.name + "', which another element has");
    if (!value) refuse("declares the column '" + column.name + "' without a way to read it");
    system_.columns.push_back({std::move(column), std::move(value), std::move(rate)});
  }
  void useGasForce(const GasForceSource* gas) override { system_.gasForce = gas; }
  const GasForceSource& gasForce() const override {
    if (!system_.gasForce) refuse("needs the model's gas_pressure force");
    return *system_.gasForce;
  }
  void reportSuspensionLine(const TensionLine* lowest) override {
    system_.suspensionLine = lowest;
    system_.suspensionLower = system_.indexOfBody(lowest->span().lower);
    system_.suspensionUpper = system_.indexOfBody(lowest->span().upper);
  }
  void reportConfluencePoint(const std::string& link) override { system_.confluenceIndex = find(link); }
  void markStiff() override { system_.stiff = true; }
  MobilizedBody addNode(const std::string& name, double height, double ownMass) override {
    MobilizedBody ground = system_.matter.Ground();
    return system_.addSlider(ground, -1, name, Vec3(0, 0, -1), Vec3(0, 0, height), ownMass, ownMass, height);
  }

private:
  std::size_t find(const std::string& link) const {
    const std::size_t index = system_.indexOfLink(link);
    if (index == system_.bodies.size()) refuse("unknown link '" + link + "'");
    return index;
  }
  AssembledSystem& system_;
};

AssembledSystem::AssembledSystem(const Scenario& s, const ModelDescription& model, const SimbodySettings& st)
    : scenario(s), settings(st), physics(s), valve(s.retractor.valveOpeningTime) {
  checkModel(model);
  addBodies(model);
  addPulleys(model);
  addForces(model);
  addWeightMeterAndEvents();
  system.realizeTopology();
}

void AssembledSystem::refuse(const ModelDescription& model, int line, const std::string& element,
                             const std::string& what) const {
  throw InputError(model.file, line, element, what);
}

std::size_t AssembledSystem::indexOfLink(const std::string& name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return i;
  return bodies.size();
}

std::size_t AssembledSystem::indexOfBody(const MobilizedBody& body) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].mobilizedBody.getMobilizedBodyIndex() == body.getMobilizedBodyIndex()) return i;
  return bodies.size();
}

double AssembledSystem::ownMassOf(const ModelDescription& model, const LinkDescription& link, bool apparent) const {
  // The scenario's where it says (payload, piston, the canopy), else the model's <inertial>;
  // the model may repeat the scenario's only if equal.
  std::optional<double> scenarioMass;
  std::string source;
  if (link.name == kPayload) {
    scenarioMass = physics.payloadMass();
    source = "payload.weight − retractor.piston_weight";
  } else if (link.name == kPiston) {
    scenarioMass = physics.pistonMass();
    source = "retractor.piston_weight";
  } else if (apparent) {
    scenarioMass = scenario.parachute.canopyWeight / scenario.environment.gravity;
    source = "parachute.canopy_weight";
  }
  if (scenarioMass) {
    if (link.mass && std::abs(*link.mass - *scenarioMass) > kAgreement * *scenarioMass)
      refuse(model, link.line, "link '" + link.name + "'",
             "mass " + std::to_string(*link.mass) + " kg contradicts the scenario's " + source + " (" +
                 std::to_string(*scenarioMass) + " kg); remove the <inertial> or make them agree");
    return *scenarioMass;
  }
  return link.mass.value_or(0.0);
}

MobilizedBody AssembledSystem::addSlider(MobilizedBody& parent, int parentIndex, const std::string& name,
                                         const Vec3& axis, const Vec3& origin, double ownMass, double mass,
                                         double startHeight) {
  // A slider moves along the common x axis of its F and M frames; turn x onto the joint axis.
  const Rotation toAxis(UnitVec3(axis), XAxis);
  const Body::Rigid body(MassProperties(mass, Vec3(0), UnitInertia(1)));
  MobilizedBody::Slider slider(parent, Transform(toAxis, origin), body, Transform(toAxis, Vec3(0)));
  bodies.push_back({name, slider, parentIndex, axis, mass, ownMass, startHeight});
  return slider;
}

/// The side of an element from `lower` to `upper` that holds `end` (one of the two): every
/// body still connected to `end` by joints, the pulleys and the other elements once the
/// element is cut, with the nodes of the other lumped lines among them. The side below is
/// the element's static load (the system descends steadily). When `isBelow`, the element must
/// be the only path from `end` up to the canopy.
AssembledSystem::Side AssembledSystem::sideOf(const ModelDescription& model, const ForceDescription& element,
                                              std::size_t end, std::size_t other, bool isBelow) const {
  const std::size_t n = bodies.size();
  std::vector<std::vector<std::size_t>> adjacent(n);
  const auto join = [&](std::size_t a, std::size_t b) {
    if (a < n && b < n) {
      adjacent[a].push_back(b);
      adjacent[b].push_back(a);
    }
  };
  for (std::size_t i = 0; i < n; ++i)
    if (bodies[i].parent >= 0) join(i, static_cast<std::size_t>(bodies[i].parent));
  for (std::size_t i = 1; i < coupledBodies.size(); ++i) join(indexOfBody(coupledBodies[0]), indexOfBody(coupledBodies[i]));
  std::vector<const ForceDescription*> joiningElements;
  for (const ForceDescription& joining : model.forces) {
    if (&joining == &element) continue;
    const auto links = linksActedOn(joining);
    if (links.size() == 2) {
      join(indexOfLink(links[0]), indexOfLink(links[1]));
      joiningElements.push_back(&joining);
    }
  }
  std::vector<bool> reached(n, false);
  std::vector<std::size_t> pending{end};
  reached[end] = true;
  Side side;
  while (!pending.empty()) {
    const std::size_t i = pending.back();
    pending.pop_back();
    side.weight += bodies[i].ownMass * scenario.environment.gravity;
    side.mass += bodies[i].mass;
    for (std::size_t j : adjacent[i])
      if (!reached[j]) reached[j] = reached[j] || (pending.push_back(j), true);
  }
  // The nodes of other lumped lines are bodies of their own, joined to nothing in the graph
  // above (and perhaps not yet added): count them with the element they belong to.
  for (const ForceDescription* joining : joiningElements)
    if (reached[indexOfLink(linksActedOn(*joining)[0])]) {
      const double nodes = interiorMassOf(scenario, model, *joining);
      side.weight += nodes * scenario.environment.gravity;
      side.mass += nodes;
    }
  if (reached[other] || (isBelow && reached[canopyIndex]))
    refuse(model, element.line, "prsls:force '" + element.type + "'",
           "must be the only path from link '" + bodies[end].name + "' up to the canopy (its static load is "
           "what hangs below it)");
  return side;
}

void AssembledSystem::checkModel(const ModelDescription& model) const {
  for (const char* required : {kPayload, kPiston})
    if (!model.findLink(required))
      refuse(model, 0, std::string("link '") + required + "'", "required link missing from the model");
  const JointDescription& pistonJoint = *model.jointCarrying(kPiston);
  if (pistonJoint.parent != kPayload)
    refuse(model, pistonJoint.line, "joint '" + pistonJoint.name + "'",
           "the piston must slide on the payload (parent link 'payload')");
  if (pistonJoint.lower > 0 || pistonJoint.upper < scenario.retractor.stroke)
    refuse(model, pistonJoint.line, "joint '" + pistonJoint.name + "'",
           "limit [" + std::to_string(pistonJoint.lower) + ", " + std::to_string(pistonJoint.upper) +
               "] m must contain the scenario's stroke [0, " + std::to_string(scenario.retractor.stroke) + "] m");
  if (model.couplings.empty())
    refuse(model, 0, "prsls:coupling", "the model has no coupling; the pulleys need one (N·y = yc + yp)");
  if (model.apparentMasses.size() > 1)
    refuse(model, model.apparentMasses[1].line, "prsls:apparent_mass", "only one link (the canopy) carries air");
  for (const auto& added : model.apparentMasses)
    if (!added.model.empty() && added.model != toString(scenario.parachute.apparentMass))
      refuse(model, added.line, "prsls:apparent_mass",
             "model '" + added.model + "' contradicts the scenario's parachute.apparent_mass (" +
                 toString(scenario.parachute.apparentMass) + "); remove it or make them agree");
  // Every element's type is registered, and each type has as many elements as it must.
  std::map<std::string, int> counts;
  for (const ForceDescription& force : model.forces) {
    if (!findForceType(force.type)) {
      std::string known;
      for (const auto& name : forceTypeNames()) known += (known.empty() ? "" : ", ") + name;
      refuse(model, force.line, "prsls:force '" + force.type + "'", "unknown force type; expected one of " + known +
                 " (a type built outside prsls comes from its library: prsls --plugin LIB, or PRSLS_PLUGIN_PATH)");
    }
    ++counts[force.type];
  }
  for (const std::string& name : forceTypeNames()) {
    const ForceType& type = *findForceType(name);
    const int count = counts[name];
    if (count < type.minimum || count > type.maximum)
      refuse(model, 0, "prsls:force '" + name + "'",
             "expected " +
                 (type.minimum == type.maximum ? "exactly " + std::to_string(type.minimum)
                  : count > type.maximum       ? "at most " + std::to_string(type.maximum)
                                               : "at least " + std::to_string(type.minimum)) +
                 " such element(s), found " + std::to_string(count));
    if (count == 0 && type.neededBy)
      if (const std::string why = type.neededBy(scenario); !why.empty()) refuse(model, 0, "prsls:force '" + name + "'", why);
  }
}

void AssembledSystem::addBodies(const ModelDescription& model) {
  // A lumped line puts half a segment's mass on each of its ends.
  std::map<std::string, double> lineEnds;
  for (const ForceDescription& force : model.forces)
    for (const auto& link : linksActedOn(force)) lineEnds[link] += endMassOf(scenario, model, force);

  // One walk of the tree: a slider per link, parents first.
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    const LinkDescription& link = model.links[i];
    const JointDescription& joint = model.joints[i];
    const bool apparent = !model.apparentMasses.empty() && model.apparentMasses.front().link == link.name;
    const double own = ownMassOf(model, link, apparent) + (lineEnds.count(link.name) ? lineEnds[link.name] : 0.0);
    const double mass = own + (apparent ? physics.parachute().apparentMass() : 0.0);
    if (!(mass > 0))
      refuse(model, link.line, "link '" + link.name + "'",
             "has no mass (give it an <inertial>, or the scenario's weight it stands for)");
    const int parentIndex = joint.parent == model.rootLink ? -1 : static_cast<int>(indexOfLink(joint.parent));
    MobilizedBody parent = parentIndex < 0 ? matter.Ground() : bodies[static_cast<std::size_t>(parentIndex)].mobilizedBody;
    const double parentHeight = parentIndex < 0 ? 0.0 : bodies[static_cast<std::size_t>(parentIndex)].startHeight;
    addSlider(parent, parentIndex, link.name, Vec3(joint.axis[0], joint.axis[1], joint.axis[2]),
              Vec3(joint.origin[0], joint.origin[1], joint.origin[2]), own, mass, parentHeight + joint.origin[2]);
  }
  payloadIndex = indexOfLink(kPayload);
  pistonIndex = indexOfLink(kPiston);
  payload = bodies[payloadIndex].mobilizedBody;
  piston = bodies[pistonIndex].mobilizedBody;
}

void AssembledSystem::addPulleys(const ModelDescription& model) {
  const CouplingDescription& coupling = model.couplings.front();
  if (model.couplings.size() > 1)
    refuse(model, model.couplings[1].line, "prsls:coupling '" + model.couplings[1].name + "'",
           "only one coupling is supported");
  std::vector<double> coefficients;
  std::vector<MobilizedBody> coupled;
  for (std::size_t i = 0; i < coupling.terms.size(); ++i) {
    const CouplingTerm& term = coupling.terms[i];
    coefficients.push_back(term.coefficient * (term.timesMechanicalAdvantage ? scenario.retractor.mechanicalAdvantage : 1));
    const std::string& child = model.findJoint(term.joint)->child;
    const std::size_t index = indexOfLink(child);
    coupled.push_back(bodies[index].mobilizedBody);
    if (child == kPayload) payloadCoefficient = coefficients.back();
    if (child != kPayload && child != kPiston) {
      if (confluenceTermInPulleys >= 0)
        refuse(model, coupling.line, "prsls:coupling '" + coupling.name + "'",
               "couples two bodies besides payload and piston; expected one (the confluence point)");
      confluenceTermInPulleys = static_cast<int>(i);
      confluenceCoefficient = coefficients.back();
      lineEndIndex = index;
    }
  }
  coupledBodies = coupled;
  couplingCoefficients = coefficients;
  if (confluenceTermInPulleys < 0 || !(confluenceCoefficient != 0) || !(payloadCoefficient != 0))
    refuse(model, coupling.line, "prsls:coupling '" + coupling.name + "'",
           "must couple the payload's and the confluence point's joints (the line tension is their force)");
  confluenceIndex = lineEndIndex;
  if (settings.coupling == SimbodySettings::Coupling::SimbodyCoordinateCoupler) {
    // Simbody's CoordinateCoupler keeps f(q) = 0; Function::Linear's last coefficient is
    // the constant term (zero: all coordinates start at zero).
    Vector linear(static_cast<int>(coefficients.size()) + 1, 0.0);
    Array_<MobilizedBodyIndex> coupledIndices;
    Array_<MobilizerQIndex> coordinates;
    for (std::size_t i = 0; i < coefficients.size(); ++i) {
      linear[static_cast<int>(i)] = coefficients[i];
      coupledIndices.push_back(coupled[i].getMobilizedBodyIndex());
      coordinates.push_back(MobilizerQIndex(0));
    }
    pulleys = Constraint::CoordinateCoupler(matter, new Function::Linear(linear), coupledIndices, coordinates);
  } else {
    pulleys = Constraint::Custom(new LinearCoordinateCoupling(matter, coupled, coefficients));
  }
}

void AssembledSystem::addForces(const ModelDescription& model) {
  // The canopy first: lines measure their static load against it.
  canopyIndex = lineEndIndex;
  for (const ForceDescription& force : model.forces)
    if (findForceType(force.type)->actsOnCanopy && !force.link.empty()) canopyIndex = indexOfLink(force.link);
  // By build order (the gas before what follows its force), ties in the model's order.
  std::vector<const ForceDescription*> order;
  for (const ForceDescription& force : model.forces) order.push_back(&force);
  std::stable_sort(order.begin(), order.end(), [](const ForceDescription* a, const ForceDescription* b) {
    return findForceType(a->type)->buildOrder < findForceType(b->type)->buildOrder;
  });
  for (const ForceDescription* force : order) {
    Build context(*this, model, *force);
    findForceType(force->type)->build(context);
  }
  extensionChannels = ledger.extensionNames();

  // Which bodies are the payload's side: the payload and what rides on it.
  onPayloadSide.assign(bodies.size(), false);
  for (std::size_t i = 0; i < bodies.size(); ++i)
    onPayloadSide[i] = i == payloadIndex || (bodies[i].parent >= 0 && onPayloadSide[static_cast<std::size_t>(bodies[i].parent)]);
  for (const ForceDescription& force : model.forces)
    for (const auto& link : linksActedOn(force))
      if (onPayloadSide[indexOfLink(link)]) payloadSideClosed = false;
}

void AssembledSystem::addWeightMeterAndEvents() {
  std::vector<WeightOfMatter::Weighed> weighed;
  double totalWeight = 0;
  for (const BodyRecord& body : bodies)
    if (body.ownMass > 0) {
      weighed.push_back({body.mobilizedBody, body.ownMass});
      totalWeight += body.ownMass * scenario.environment.gravity;
    }
  auto* weight = new WeightOfMatter(weighed, scenario.environment.gravity);
  Force::Custom(forces, weight);
  // Steady descent before valve opening: the canopy's drag carries everything that weighs.
  terminalVelocity = physics.parachute().terminalVelocity(totalWeight);

  // The meter's order is StandardWork's, then the extensions. The friction channel is metered
  // only when there is friction: a channel of zeros would still count in the integrator's RMS
  // error norm and so change a frictionless run's steps.
  const SumOfPowers& friction = *ledger.find(LedgerChannels::kRetractorFriction);
  std::vector<const PowerSource*> sources{ledger.find(LedgerChannels::kGas),         weight,
                                          ledger.find(LedgerChannels::kDrag),        ledger.find(LedgerChannels::kLineElastic),
                                          ledger.find(LedgerChannels::kLineDamping), &friction};
  std::vector<bool> metered{true, true, true, true, true, !friction.empty()};
  for (const std::string& name : extensionChannels) {
    sources.push_back(ledger.find(name));
    metered.push_back(true);
  }
  auto* meter = new WorkMeter(forces.getMySubsystemIndex(), sources, metered);
  Force::Custom(forces, meter);
  workMeter = meter;

  system.addEventHandler(new SliderCrossesEvent(piston, scenario.retractor.stroke, +1));
  // The piston's bottom stop: it cannot go back into the cylinder.
  system.addEventHandler(new SliderCrossesEvent(piston, 0.0, -1));
  // Ground: the payload's height above it is activation height + yp.
  if (scenario.simulation.activationHeight)
    system.addEventHandler(new SliderCrossesEvent(payload, -*scenario.simulation.activationHeight, -1));
}

State AssembledSystem::initialState() const {
  State state = system.getDefaultState();
  // Everything descends at terminal velocity: a body on the world moves at −VT·ẑ, so its
  // slider speed is −VT·(axis·ẑ); a body on a moving body has no relative speed.
  for (const BodyRecord& body : bodies)
    if (body.parent < 0) body.mobilizedBody.setOneU(state, MobilizerUIndex(0), -terminalVelocity * body.axis[2]);
  system.realize(state, Stage::Velocity);
  return state;
}

}  // namespace prsls::multibody
