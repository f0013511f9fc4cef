#include "prsls/multibody/detail/assembled_system.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "prsls/environment/detail/air_column.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/units.hpp"

namespace prsls::multibody {

using namespace SimTK;

namespace {

/// Masses agree when equal to this relative tolerance (the model may repeat the scenario).
constexpr double kAgreement = 1e-9;

}  // namespace

/// What the force builders see of the system being built.
class AssembledSystem::Build : public ForceBuild {
public:
  Build(AssembledSystem& system, const ModelDescription& description, const ForceDescription& force)
      : ForceBuild(force, description, system.scenario_, system.physics_, system.forces_, system.ledger_),
        system_(system) {}
  MobilizedBody body(const std::string& link) const override { return system_.bodies_[find(link)].mobilizedBody; }
  /// With the air's phantom's share (at the drop zone's density): for estimates of the
  /// elements' dynamics.
  double mass(const std::string& link) const override {
    const BodyRecord& body = system_.bodies_[find(link)];
    return body.mass + body.airMass;
  }
  double heightAtStart(const std::string& link) const override { return system_.bodies_[find(link)].startHeight; }
  double weightHangingBelow(const std::string& lower, const std::string& upper) const override {
    return system_.sideOf(model, element, find(lower), find(upper)).weight;
  }
  double massAcross(const std::string& lower, const std::string& upper) const override {
    const Side below = system_.sideOf(model, element, find(lower), find(upper));
    const Side above = system_.sideOf(model, element, find(upper), find(lower), false);
    return below.mass * above.mass / (below.mass + above.mass);
  }
  const Parachute& canopy(const std::string& link) const override {
    const std::size_t index = find(link);
    for (const CanopyRecord& canopy : system_.canopies_)
      if (canopy.body == index) return canopy.parachute;
    refuse("link '" + link + "' is no canopy (a canopy is the link of a parachute_drag element)");
  }
  void reportCanopyDrag(const std::string& link, const QuadraticDragForce* drag) override {
    const std::size_t index = find(link);
    for (CanopyRecord& canopy : system_.canopies_)
      if (canopy.body == index) canopy.drag = drag;
  }
  void useChargedCylinder(const ChargedCylinderForce* gas) override { system_.chargedCylinder_ = gas; }
  void declareStates(const ContinuousStates* states) override {
    if (states == static_cast<const ContinuousStates*>(system_.chargedCylinder_)) system_.chargeOffset_ = system_.stateCount_;
    system_.ownStates(states);
  }
  void declareColumn(DeclaredColumn column, std::function<double(const State&)> value,
                     std::function<double(const State&)> rate) override {
    if (const std::string problem = system_.columnProblem(column.name, static_cast<bool>(value)); !problem.empty())
      refuse(problem);
    system_.columns_.push_back({std::move(column), std::move(value), std::move(rate), {}, {}});
  }
  void useGasForce(const GasForceSource* gas) override { system_.gasForce_ = gas; }
  const GasForceSource& gasForce() const override {
    if (!system_.gasForce_) refuse("needs the model's gas_pressure force");
    return *system_.gasForce_;
  }
  void reportSuspensionLine(const TensionLine* lowest) override {
    system_.suspensionLine_ = lowest;
    system_.suspensionLower_ = system_.indexOfBody(lowest->span().lower);
    system_.suspensionUpper_ = system_.indexOfBody(lowest->span().upper);
  }
  void reportConfluencePoint(const std::string& link) override { system_.confluenceIndex_ = find(link); }
  void markStiff() override { system_.stiff_ = true; }
  const environment::WindField* wind() const override { return system_.wind_.get(); }
  double groundHeight() const override { return system_.groundHeight_; }
  const environment::AirColumn* air() const override { return system_.air_.get(); }
  MobilizedBody addNode(const std::string& name, double height, double ownMass) override {
    MobilizedBody ground = system_.matter_.Ground();
    return system_.addSlider(ground, -1, name, Vec3(0, 0, -1), Vec3(0, 0, height), ownMass, ownMass, height, false);
  }

private:
  std::size_t find(const std::string& link) const {
    const std::size_t index = system_.indexOfLink(link);
    if (index == system_.bodies_.size()) refuse("unknown link '" + link + "'");
    return index;
  }
  AssembledSystem& system_;
};

AssembledSystem::AssembledSystem(const Scenario& s, const ModelDescription& model, const SimbodySettings& st)
    : scenario_(s), settings_(st), physics_(s), valve_(s.retractor.valveOpeningTime) {
  payloadLink_ = model.roleLink(Role::Payload);
  pistonLink_ = model.roleLink(Role::Piston);
  groundReferenceLink_ = model.roleLink(Role::GroundReference);
  for (const ForceDescription& force : model.forces)
    if (const ForceType* type = findForceType(force.type); type && type->actsOnCanopy && !force.link.empty())
      canopyLinks_.push_back(force.link);
  checkModel(model);
  addBodies(model);
  groundReferenceIndex_ = indexOfLink(groundReferenceLink_);
  addCouplings(model);
  checkPlanar(model);
  makeWind();
  makeAir();
  addForces(model);
  addCanopyTensionColumns();
  addPlanarColumns();
  addLandingPad();
  addWeightAndMeter();
  addGroundContactAndEvents();
  system_.realizeTopology();
}

void AssembledSystem::refuse(const ModelDescription& model, int line, const std::string& element,
                             const std::string& what) const {
  throw InputError(model.file, line, element, what);
}

std::string AssembledSystem::columnProblem(const std::string& name, bool readable) const {
  if (name.empty() || name.size() > 48 || name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
    return "declares a column '" + name + "': expected a column name (lower case, digits, _)";
  for (const ColumnSource& known : columns_)
    if (known.column.name == name) return "declares the column '" + name + "', which another element has";
  if (!readable) return "declares the column '" + name + "' without a way to read it";
  return "";
}

std::size_t AssembledSystem::indexOfLink(const std::string& name) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i].name == name) return i;
  return bodies_.size();
}

std::size_t AssembledSystem::indexOfBody(const MobilizedBody& body) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i].mobilizedBody.getMobilizedBodyIndex() == body.getMobilizedBodyIndex()) return i;
  return bodies_.size();
}

bool AssembledSystem::isCanopy(std::size_t body) const {
  for (const CanopyRecord& canopy : canopies_)
    if (canopy.body == body) return true;
  return false;
}

const Scenario::Parachute& AssembledSystem::parachuteOf(const std::string& link) const {
  for (const Scenario::Canopy& canopy : scenario_.cluster)
    if (canopy.link == link) return canopy.parachute;
  return scenario_.parachute;
}

double AssembledSystem::ownMassOf(const ModelDescription& model, const LinkDescription& link, bool apparent) const {
  // The scenario's where it says (payload, piston, a canopy), else the model's <inertial>;
  // the model may repeat the scenario's only if equal.
  std::optional<double> scenarioMass;
  std::string source;
  if (link.name == payloadLink_) {
    scenarioMass = physics_.payloadMass();
    source = "payload.weight − retractor.piston_weight";
  } else if (link.name == pistonLink_) {
    scenarioMass = physics_.pistonMass();
    source = "retractor.piston_weight";
  } else if (apparent) {
    scenarioMass = parachuteOf(link.name).canopyWeight / scenario_.environment.gravity;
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
                                         double startHeight, bool isLink) {
  // A slider moves along the common x axis of its F and M frames; turn x onto the joint axis.
  const Rotation toAxis(UnitVec3(axis), XAxis);
  const Body::Rigid body(MassProperties(mass, Vec3(0), UnitInertia(1)));
  MobilizedBody::Slider slider(parent, Transform(toAxis, origin), body, Transform(toAxis, Vec3(0)));
  const Vec3 start = (parentIndex < 0 ? Vec3(0) : bodies_[static_cast<std::size_t>(parentIndex)].startPosition) + origin;
  bodies_.push_back({name, slider, parentIndex, axis, mass, ownMass, startHeight, isLink, start});
  return slider;
}

/// The side of an element from `lower` to `upper` that holds `end` (one of the two): every
/// body still connected to `end` by joints, the couplings and the other elements once the
/// element is cut, with the nodes of the other lumped lines among them. The side below is
/// the element's static load (the system descends steadily). When `isBelow`, the element must
/// be the only path from `end` up to the canopies.
AssembledSystem::Side AssembledSystem::sideOf(const ModelDescription& model, const ForceDescription& element,
                                              std::size_t end, std::size_t other, bool isBelow) const {
  const std::size_t n = bodies_.size();
  std::vector<std::vector<std::size_t>> adjacent(n);
  const auto join = [&](std::size_t a, std::size_t b) {
    if (a < n && b < n) {
      adjacent[a].push_back(b);
      adjacent[b].push_back(a);
    }
  };
  for (std::size_t i = 0; i < n; ++i)
    if (bodies_[i].parent >= 0) join(i, static_cast<std::size_t>(bodies_[i].parent));
  for (const CouplingRecord& coupling : couplings_)
    for (std::size_t i = 1; i < coupling.bodies.size(); ++i) join(indexOfBody(coupling.bodies[0]), indexOfBody(coupling.bodies[i]));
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
    side.weight += bodies_[i].ownMass * scenario_.environment.gravity;
    side.mass += bodies_[i].mass;
    for (std::size_t j : adjacent[i])
      if (!reached[j]) reached[j] = reached[j] || (pending.push_back(j), true);
  }
  // The nodes of other lumped lines are bodies of their own, joined to nothing in the graph
  // above (and perhaps not yet added): count them with the element they belong to.
  for (const ForceDescription* joining : joiningElements)
    if (reached[indexOfLink(linksActedOn(*joining)[0])]) {
      const double nodes = interiorMassOf(scenario_, model, *joining);
      side.weight += nodes * scenario_.environment.gravity;
      side.mass += nodes;
    }
  bool reachesCanopy = false;
  for (const std::string& link : canopyLinks_) reachesCanopy = reachesCanopy || reached[indexOfLink(link)];
  if (reached[other] || (isBelow && reachesCanopy))
    refuse(model, element.line, "prsls:force '" + element.type + "'",
           "must be the only path from link '" + bodies_[end].name + "' up to the canopy (its static load is "
           "what hangs below it)");
  return side;
}

void AssembledSystem::checkModel(const ModelDescription& model) const {
  for (const std::string& required : {payloadLink_, pistonLink_})
    if (!model.findLink(required))
      refuse(model, 0, "link '" + required + "'",
             "required link missing from the model (or name the link that plays its role: <prsls:role name=\"" +
                 std::string(required == payloadLink_ ? "payload" : "piston") + "\" link=\"…\"/>)");
  const JointDescription& pistonJoint = *model.jointCarrying(pistonLink_);
  if (pistonJoint.parent != payloadLink_)
    refuse(model, pistonJoint.line, "joint '" + pistonJoint.name + "'",
           "the piston must slide on the payload (parent link '" + payloadLink_ + "')");
  if (pistonJoint.lower > 0 || pistonJoint.upper < scenario_.retractor.stroke)
    refuse(model, pistonJoint.line, "joint '" + pistonJoint.name + "'",
           "limit [" + std::to_string(pistonJoint.lower) + ", " + std::to_string(pistonJoint.upper) +
               "] m must contain the scenario's stroke [0, " + std::to_string(scenario_.retractor.stroke) + "] m");
  if (model.couplings.empty())
    refuse(model, 0, "prsls:coupling", "the model has no coupling; the pulleys need one (N·y = yc + yp)");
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
      if (const std::string why = type.neededBy(scenario_); !why.empty()) refuse(model, 0, "prsls:force '" + name + "'", why);
  }
  checkCanopies(model);
}

/// One canopy and the scenario's `parachute:`, or a canopy per entry of its `parachutes:`, each
/// entry's link a canopy of the model; air carried only by canopies, each its own.
void AssembledSystem::checkCanopies(const ModelDescription& model) const {
  const std::string where = scenario_.sourceFile.empty() ? "the scenario" : scenario_.sourceFile;
  if (scenario_.cluster.empty() && canopyLinks_.size() > 1)
    refuse(model, 0, "prsls:force 'parachute_drag'",
           "the model has " + std::to_string(canopyLinks_.size()) +
               " canopies; the scenario describes them in a list parachutes: (one entry per link), not parachute:");
  for (const Scenario::Canopy& canopy : scenario_.cluster)
    if (std::find(canopyLinks_.begin(), canopyLinks_.end(), canopy.link) == canopyLinks_.end())
      throw InputError(where, 0, "parachutes: link '" + canopy.link + "'",
                       "the model (" + model.file + ") has no parachute_drag element on that link");
  for (const std::string& link : canopyLinks_) {
    if (std::count(canopyLinks_.begin(), canopyLinks_.end(), link) > 1)
      refuse(model, 0, "prsls:force 'parachute_drag'", "link '" + link + "' carries two canopies");
    if (!scenario_.cluster.empty() &&
        std::none_of(scenario_.cluster.begin(), scenario_.cluster.end(),
                     [&](const Scenario::Canopy& c) { return c.link == link; }))
      throw InputError(where, 0, "parachutes", "no entry for the model's canopy on link '" + link + "' (" + model.file + ")");
  }
  std::vector<std::string> carrying;
  for (const auto& added : model.apparentMasses) {
    if (std::find(canopyLinks_.begin(), canopyLinks_.end(), added.link) == canopyLinks_.end())
      refuse(model, added.line, "prsls:apparent_mass", "link '" + added.link + "' is no canopy; only canopies carry air");
    if (std::find(carrying.begin(), carrying.end(), added.link) != carrying.end())
      refuse(model, added.line, "prsls:apparent_mass", "link '" + added.link + "' carries air twice");
    carrying.push_back(added.link);
    const Scenario::Parachute& parachute = parachuteOf(added.link);
    if (!added.model.empty() && !parachute.apparentMassGiven && added.model != toString(parachute.apparentMass))
      refuse(model, added.line, "prsls:apparent_mass",
             "model '" + added.model + "' contradicts the scenario's parachute.apparent_mass (" +
                 toString(parachute.apparentMass) + "); remove it or make them agree");
  }
}

void AssembledSystem::addBodies(const ModelDescription& model) {
  // A lumped line puts half a segment's mass on each of its ends.
  std::map<std::string, double> lineEnds;
  for (const ForceDescription& force : model.forces)
    for (const auto& link : linksActedOn(force)) lineEnds[link] += endMassOf(scenario_, model, force);

  // Where each link's origin starts, from the joints' origins (parents come first).
  std::map<std::string, Vec3> start;
  const auto startOf = [&](const std::string& link) { return start.count(link) ? start[link] : Vec3(0); };
  for (const JointDescription& joint : model.joints)
    start[joint.child] = startOf(joint.parent) + Vec3(joint.origin[0], joint.origin[1], joint.origin[2]);
  // A line's upper end is moved to the scenario's distance and swing: its joint's origin shifts
  // by what it takes.
  std::map<std::string, Vec3> shift;
  for (const CouplingDescription& coupling : model.couplings) {
    if (coupling.kind != CouplingKind::Line) continue;
    const Vec3 separation = startOf(coupling.to) - startOf(coupling.from);
    const double distance = scenario_.parachute.distanceFromPayload.value_or(separation.norm());
    const double swing = scenario_.payload.initialSwingAngle;
    shift[coupling.to] = distance * Vec3(std::sin(swing), 0, std::cos(swing)) - separation;
  }
  const auto hasChild = [&](const std::string& link) {
    return std::any_of(model.joints.begin(), model.joints.end(), [&](const JointDescription& j) { return j.parent == link; });
  };

  // One walk of the tree: a slider per link, parents first.
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    const LinkDescription& link = model.links[i];
    const JointDescription& joint = model.joints[i];
    const bool apparent = std::any_of(model.apparentMasses.begin(), model.apparentMasses.end(),
                                      [&](const ApparentMassDescription& a) { return a.link == link.name; });
    const double own = ownMassOf(model, link, apparent) + (lineEnds.count(link.name) ? lineEnds[link.name] : 0.0);
    const double air = apparent ? Parachute(parachuteOf(link.name), scenario_.environment.airDensity).apparentMass() : 0.0;
    const double mass = own + air;
    // A massless link is a carriage: it only carries others (a planar model's horizontal slide).
    if (!(mass > 0) && !hasChild(link.name))
      refuse(model, link.line, "link '" + link.name + "'",
             "has no mass (give it an <inertial>, or the scenario's weight it stands for)");
    const int parentIndex = joint.parent == model.rootLink ? -1 : static_cast<int>(indexOfLink(joint.parent));
    MobilizedBody parent = parentIndex < 0 ? matter_.Ground() : bodies_[static_cast<std::size_t>(parentIndex)].mobilizedBody;
    const Vec3 parentStart = parentIndex < 0 ? Vec3(0) : bodies_[static_cast<std::size_t>(parentIndex)].startPosition;
    const Vec3 origin = Vec3(joint.origin[0], joint.origin[1], joint.origin[2]) + (shift.count(link.name) ? shift[link.name] : Vec3(0));
    addSlider(parent, parentIndex, link.name, Vec3(joint.axis[0], joint.axis[1], joint.axis[2]), origin, own, mass,
              parentStart[2] + origin[2], true);
    // Air whose density follows the altitude: makeAir splits it between the body and a phantom.
    if (scenario_.environment.density == DensityReference::Altitude) bodies_.back().airMass = air;
  }
  payloadIndex_ = indexOfLink(payloadLink_);
  pistonIndex_ = indexOfLink(pistonLink_);
  for (const std::string& link : canopyLinks_)
    canopies_.push_back({indexOfLink(link), Parachute(parachuteOf(link), scenario_.environment.airDensity), nullptr});
}

Constraint AssembledSystem::addCoupling(const std::vector<MobilizedBody>& coupled, const std::vector<double>& coefficients) {
  if (settings_.coupling == SimbodySettings::Coupling::SimbodyCoordinateCoupler) {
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
    return Constraint::CoordinateCoupler(matter_, new Function::Linear(linear), coupledIndices, coordinates);
  }
  return Constraint::Custom(new LinearCoordinateCoupling(matter_, coupled, coefficients));
}

/// The pulleys (the coupling with the piston's joint) first, then every other coupling as a
/// rigid tie (the canopies of a cluster tied to one another, say).
void AssembledSystem::addCouplings(const ModelDescription& model) {
  const std::string pistonJoint = model.jointCarrying(pistonLink_)->name;
  std::vector<const CouplingDescription*> order;
  for (const CouplingDescription& coupling : model.couplings)
    if (std::any_of(coupling.terms.begin(), coupling.terms.end(), [&](const CouplingTerm& t) { return t.joint == pistonJoint; }))
      order.push_back(&coupling);
  if (order.size() != 1)
    refuse(model, model.couplings.front().line, "prsls:coupling",
           order.empty() ? "no coupling has the piston's joint '" + pistonJoint + "' (the pulleys: N·y = yc + yp)"
                         : "two couplings have the piston's joint '" + pistonJoint + "'; the pulleys are one");
  for (const CouplingDescription& coupling : model.couplings)
    if (&coupling != order.front()) order.push_back(&coupling);

  for (const CouplingDescription* description : order) {
    CouplingRecord record;
    const bool pulleys = description == order.front();
    if (description->kind == CouplingKind::Line) {
      if (!pulleys)
        refuse(model, description->line, "prsls:coupling '" + description->name + "'",
               "a line must be the pulleys' (have the piston's joint); expected linear ties otherwise");
      addLine(model, *description, record);
      couplings_.push_back(std::move(record));
      continue;
    }
    for (std::size_t i = 0; i < description->terms.size(); ++i) {
      const CouplingTerm& term = description->terms[i];
      record.coefficients.push_back(term.coefficient *
                                    (term.timesMechanicalAdvantage ? scenario_.retractor.mechanicalAdvantage : 1));
      const std::string& child = model.findJoint(term.joint)->child;
      const std::size_t index = indexOfLink(child);
      record.bodies.push_back(bodies_[index].mobilizedBody);
      if (!pulleys) continue;
      if (child == payloadLink_) payloadCoefficient_ = record.coefficients.back();
      if (child != payloadLink_ && child != pistonLink_) {
        if (confluenceTermInPulleys_ >= 0)
          refuse(model, description->line, "prsls:coupling '" + description->name + "'",
                 "couples two bodies besides payload and piston; expected one (the confluence point)");
        confluenceTermInPulleys_ = static_cast<int>(i);
        confluenceCoefficient_ = record.coefficients.back();
        lineEndIndex_ = index;
      }
    }
    if (pulleys && (confluenceTermInPulleys_ < 0 || !(confluenceCoefficient_ != 0) || !(payloadCoefficient_ != 0)))
      refuse(model, description->line, "prsls:coupling '" + description->name + "'",
             "must couple the payload's and the confluence point's joints (the line tension is their force)");
    if (pulleys) {
      record.tensionTerm = confluenceTermInPulleys_;
      record.tensionCoefficient = confluenceCoefficient_;
    }
    record.constraint = addCoupling(record.bodies, record.coefficients);
    couplings_.push_back(std::move(record));
  }
  confluenceIndex_ = lineEndIndex_;
}

/// The pulleys as a line from the payload to the canopy (line_coupling.hpp): the sliders that
/// carry either end (those carrying both cancel) and the terms that shorten it.
void AssembledSystem::addLine(const ModelDescription& model, const CouplingDescription& description, CouplingRecord& record) {
  const std::string where = "prsls:coupling '" + description.name + "'";
  lineLower_ = indexOfLink(description.from);
  lineUpper_ = indexOfLink(description.to);
  std::map<std::size_t, double> ends;  // body index -> s
  for (int end = 0; end < 2; ++end)
    for (int i = static_cast<int>(end == 0 ? lineUpper_ : lineLower_); i >= 0; i = bodies_[static_cast<std::size_t>(i)].parent)
      ends[static_cast<std::size_t>(i)] += end == 0 ? 1.0 : -1.0;
  std::vector<LineLengthCoupling::Slider> sliders;
  for (const auto& [index, sign] : ends)
    if (sign != 0) sliders.push_back({bodies_[index].mobilizedBody, bodies_[index].axis, sign, false});
  for (const CouplingTerm& term : description.terms) {
    const std::size_t index = indexOfLink(model.findJoint(term.joint)->child);
    if (ends.count(index) && ends[index] != 0)
      throw InputError(scenario_.modelFile, description.line, where,
                       "term joint '" + term.joint + "' moves an end of the line; expected a joint that only shortens it");
    const double c = term.coefficient * (term.timesMechanicalAdvantage ? scenario_.retractor.mechanicalAdvantage : 1);
    if (index == pistonIndex_) {
      record.tensionTerm = static_cast<int>(sliders.size());
      record.tensionCoefficient = c;
    }
    sliders.push_back({bodies_[index].mobilizedBody, bodies_[index].axis, c, true});
  }
  const Vec3 separation = bodies_[lineUpper_].startPosition - bodies_[lineLower_].startPosition;
  if (!(separation.norm() > 0)) throw InputError(scenario_.modelFile, description.line, where, "the line's ends start at one point");
  for (const auto& slider : sliders) {
    record.bodies.push_back(slider.body);
    record.coefficients.push_back(slider.coefficient);
  }
  auto* law = new LineLengthCoupling(matter_, sliders, separation, separation.norm());
  record.constraint = Constraint::Custom(law);
  record.line = law;
  // The history's yc is the line's upper end's own slide; the tension is read off the multiplier.
  lineEndIndex_ = confluenceIndex_ = lineUpper_;
  confluenceTermInPulleys_ = record.tensionTerm;
  confluenceCoefficient_ = record.tensionCoefficient;
  payloadCoefficient_ = -1;
  payloadSideClosed_ = false;
}

void AssembledSystem::addForces(const ModelDescription& model) {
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
  extensionChannels_ = ledger_.extensionNames();

  // Which bodies are the payload's side: the payload and what rides on it.
  onPayloadSide_.assign(bodies_.size(), false);
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    onPayloadSide_[i] = i == payloadIndex_ || (bodies_[i].parent >= 0 && onPayloadSide_[static_cast<std::size_t>(bodies_[i].parent)]);
  for (const ForceDescription& force : model.forces)
    for (const auto& link : linksActedOn(force))
      if (onPayloadSide_[indexOfLink(link)]) payloadSideClosed_ = false;
}

/// A cluster's canopies each report the load on their own lines: what holds the canopy back
/// besides its drag and its weight, from its equation of motion along the vertical,
///   T = D − W − m·a   (N; m with the air it carries, a its acceleration, z up),
/// whatever holds it (a tie, the pulleys, an elastic line). One canopy reports none: the
/// history's line_tension is its load.
void AssembledSystem::addCanopyTensionColumns() {
  if (canopies_.size() < 2) return;
  const double gravity = scenario_.environment.gravity;
  for (const CanopyRecord& canopy : canopies_) {
    const BodyRecord& body = bodies_[canopy.body];
    const QuadraticDragForce* drag = canopy.drag;
    const std::string name = body.name + "_line_tension";
    if (const std::string problem = columnProblem(name, drag != nullptr); !problem.empty())
      throw InputError(scenario_.modelFile, 0, "link '" + body.name + "'", problem);
    const MobilizedBody mobilized = body.mobilizedBody;
    const double weight = body.ownMass * gravity, mass = body.mass;
    // Without a rate: rows read it off their own instant (its acceleration is the column's).
    ColumnSource source;
    source.column = DeclaredColumn{name, units::Dimension::Force};
    const auto tension = [drag, mobilized, weight, mass](const auto& m) {
      return drag->dragOn(m)[2] - weight - mass * m.originAcceleration(mobilized)[2];
    };
    source.value = [tension](const State& state) { return tension(StateMotion(state)); };
    source.plainValue = [tension](const SliderMotion& motion) { return tension(motion); };
    columns_.push_back(std::move(source));
  }
}

void AssembledSystem::addWeightAndMeter() {
  std::vector<WeightOfMatter::Weighed> weighed;
  double totalWeight = 0;
  for (const BodyRecord& body : bodies_)
    if (body.ownMass > 0) {
      weighed.push_back({body.mobilizedBody, body.ownMass});
      totalWeight += body.ownMass * scenario_.environment.gravity;
    }
  auto* weight = new WeightOfMatter(weighed, scenario_.environment.gravity);
  Force::Custom(forces_, weight);
  // Steady descent before valve opening: the canopies' drag carries everything that weighs,
  // in the air at the canopy's height where the density follows the altitude (one canopy).
  terminalVelocity_ = physics_.parachute().terminalVelocity(totalWeight);
  if (air_) terminalVelocity_ /= std::sqrt(air_->densityRatio(bodies_[canopies_.front().body].startPosition[2] - groundHeight_));

  // The meter's order is StandardWork's, then the extensions. The friction channel is metered
  // only when there is friction: a channel of zeros would still count in the integrator's RMS
  // error norm and so change a frictionless run's steps.
  const SumOfPowers& friction = *ledger_.find(LedgerChannels::kRetractorFriction);
  std::vector<const PowerSource*> sources{ledger_.find(LedgerChannels::kGas),         weight,
                                          ledger_.find(LedgerChannels::kDrag),        ledger_.find(LedgerChannels::kLineElastic),
                                          ledger_.find(LedgerChannels::kLineDamping), &friction};
  std::vector<bool> metered{true, true, true, true, true, !friction.empty()};
  for (const std::string& name : extensionChannels_) {
    sources.push_back(ledger_.find(name));
    metered.push_back(true);
  }
  auto* meter = new WorkMeter(forces_.getMySubsystemIndex(), sources, metered);
  Force::Custom(forces_, meter);
  workMeter_ = meter;
}

/// The piston's stops, and with an activation height the ground: a rigid contact for the
/// origin of every link, the ground reference's first (its event the one the ground's always
/// was: the payload's slider at its ground coordinate).
void AssembledSystem::addGroundContactAndEvents() {
  const double stroke = scenario_.retractor.stroke;
  system_.addEventHandler(new SliderCrossesEvent(piston(), stroke, +1));
  // The piston's bottom stop: it cannot go back into the cylinder.
  system_.addEventHandler(new SliderCrossesEvent(piston(), 0.0, -1));
  if (!scenario_.simulation.activationHeight) return;
  const double plane = planeBelowReference(*scenario_.simulation.activationHeight);
  const auto rigid = std::make_shared<RigidStop>();
  std::vector<std::size_t> order{groundReferenceIndex_};
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i].isLink && bodies_[i].mass > 0 && i != groundReferenceIndex_) order.push_back(i);
  for (std::size_t i : order) {
    auto* contact = new GroundContactForce(bodies_[i].name, bodies_[i].mobilizedBody, 0.0, plane, rigid);
    Force::Custom(forces_, contact);
    contacts_.push_back(contact);
    system_.addEventHandler(new ContactEvent(*contact));
  }
}

void AssembledSystem::ownStates(const ContinuousStates* states) {
  stateOwners_.push_back(states);
  stateOffsets_.push_back(stateCount_);
  stateCount_ += states->stateCount();
}

/// The pad under the ground reference, its ledger channel (the extensions' last, as the
/// analytic engine's) and its columns, zero before the landing begins.
void AssembledSystem::addLandingPad() {
  if (!scenario_.landing.followed() || !scenario_.simulation.activationHeight) return;
  const BodyRecord& reference = bodies_[indexOfLink(groundReferenceLink_)];
  const double plane = reference.startHeight - *scenario_.simulation.activationHeight;
  auto* pad = new PadContactForce(forces_.getMySubsystemIndex(), reference.mobilizedBody, plane,
                                  LandingPadLaw(scenario_.landing, scenario_.environment.ambientPressure,
                                                scenario_.environment.airTemperature));
  Force::Custom(forces_, pad);
  pad_ = pad;
  ledger_["pad"].add(pad);
  extensionChannels_ = ledger_.extensionNames();
  ownStates(pad);
  // With their rates, so that rows between steps need no realization.
  columns_.push_back({DeclaredColumn{"pad_crush", units::Dimension::Length},
                      [pad](const State& s) { return pad->begun(s) ? pad->crush(s) : 0.0; },
                      [pad](const State& s) { return pad->begun(s) ? -pad->body().getBodyOriginVelocity(s)[2] : 0.0; },
                      {},
                      {}});
  columns_.push_back({DeclaredColumn{"pad_force", units::Dimension::Force}, [pad](const State& s) { return pad->push(s); },
                      [pad](const State& s) { return pad->pushRate(s); },
                      {},
                      {}});
  columns_.push_back({DeclaredColumn{"bag_gauge_pressure", units::Dimension::Pressure},
                      [pad](const State& s) { return pad->bagGauge(s); }, [pad](const State& s) { return pad->bagGaugeRate(s); },
                      {},
                      {}});
}

State AssembledSystem::initialState() const {
  State state = system_.getDefaultState();
  // Everything descends at terminal velocity through the air, and drifts with it: every body
  // moves at v0 = W − VT·ẑ (W the wind at the canopy, zero in still air).
  Vec3 drift(0);
  if (wind_) {
    const double canopyHeight = bodies_[canopies_.front().body].startPosition[2] - groundHeight_;
    const environment::WindSample w = wind_->at(0.0, canopyHeight);
    drift = Vec3(w.horizontal, 0, w.vertical);
  }
  const Vec3 v0 = drift - Vec3(0, 0, terminalVelocity_);
  // Each slider takes what its parent's motion leaves of v0 along its axis (parents first).
  std::vector<Vec3> velocity(bodies_.size());
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const BodyRecord& body = bodies_[i];
    const Vec3 carried = body.parent < 0 ? Vec3(0) : velocity[static_cast<std::size_t>(body.parent)];
    const double rate = dot(v0 - carried, body.axis);
    if (rate != 0) body.mobilizedBody.setOneU(state, MobilizerUIndex(0), rate);
    velocity[i] = carried + rate * body.axis;
  }
  // A swinging line: its upper end moves about the lower at ℓ·θ̇ across the line, on the sliders
  // that carry it alone (orthogonal, checkPlanar).
  if (planar() && scenario_.payload.initialSwingRate != 0) {
    const double theta = scenario_.payload.initialSwingAngle, rate = scenario_.payload.initialSwingRate;
    const double length = (bodies_[lineUpper_].startPosition - bodies_[lineLower_].startPosition).norm();
    const Vec3 across = length * rate * Vec3(std::cos(theta), 0, -std::sin(theta));
    for (const LineLengthCoupling::Slider& slider : couplings_.front().line->sliders())
      if (!slider.term && slider.coefficient > 0)
        slider.body.setOneU(state, MobilizerUIndex(0), slider.body.getOneU(state, MobilizerUIndex(0)) + dot(across, slider.axis));
  }
  // The air a phantom carries moves at g(h) times its canopy's velocity.
  for (const AirBody& air : airBodies_) {
    Vec3 canopyVelocity(0);  // with a swing's share
    for (int i = static_cast<int>(air.canopy); i >= 0; i = bodies_[static_cast<std::size_t>(i)].parent)
      canopyVelocity += bodies_[static_cast<std::size_t>(i)].mobilizedBody.getOneU(state, MobilizerUIndex(0)) *
                        bodies_[static_cast<std::size_t>(i)].axis;
    const Vec3 v = air.coupling->speedRatio(bodies_[air.canopy].startPosition[2] - groundHeight_) * canopyVelocity;
    for (int i = 0; i < 3; ++i) air.phantom.setOneU(state, MobilizerUIndex(i), v[i]);
  }
  system_.realize(state, Stage::Velocity);
  return state;
}

Vec3 AssembledSystem::originOf(const std::vector<numerics::Kinematic>& coordinates, std::size_t body) const {
  Vec3 r = bodies_[body].startPosition;
  for (int i = static_cast<int>(body); i >= 0; i = bodies_[static_cast<std::size_t>(i)].parent)
    r += coordinates[static_cast<std::size_t>(i)].value * bodies_[static_cast<std::size_t>(i)].axis;
  return r;
}

Vec3 AssembledSystem::velocityOf(const std::vector<numerics::Kinematic>& coordinates, std::size_t body) const {
  Vec3 v(0);
  for (int i = static_cast<int>(body); i >= 0; i = bodies_[static_cast<std::size_t>(i)].parent)
    v += coordinates[static_cast<std::size_t>(i)].rate * bodies_[static_cast<std::size_t>(i)].axis;
  return v;
}

std::vector<double> CouplingRecord::velocityRow(const State& state) const {
  if (!line) return coefficients;
  return line->velocityRow(line->coordinates(state));
}

double CouplingRecord::violation(const State& state) const {
  if (line) return line->violation(line->coordinates(state));
  double gap = 0;
  for (std::size_t i = 0; i < bodies.size(); ++i) gap += coefficients[i] * bodies[i].getOneQ(state, MobilizerQIndex(0));
  return gap;
}

double CouplingRecord::violationAcceleration(const State& state) const {
  if (line) return line->violationAcceleration(line->coordinates(state), line->rates(state), line->accelerations(state));
  double acceleration = 0;
  for (std::size_t i = 0; i < bodies.size(); ++i) acceleration += coefficients[i] * bodies[i].getOneUDot(state, MobilizerUIndex(0));
  return acceleration;
}

/// What only a planar model can do (a horizontal wind, a swing, a distance to the canopy), and
/// what it needs (the ends' sliders orthogonal, so that a swing rate has one way onto them).
void AssembledSystem::checkPlanar(const ModelDescription& model) const {
  const std::string where = scenario_.sourceFile.empty() ? "the scenario" : scenario_.sourceFile;
  const auto need = [&](bool asked, const std::string& key, const std::string& what) {
    if (asked && !planar())
      throw InputError(where, scenario_.lineOf(key), key,
                       what + " needs a planar model (models/prsls-planar.urdf: the payload and the canopy slide along x and "
                              "z, joined by a line); the model " + model.file + " moves its bodies vertically only");
  };
  need(environment::windBlowsSideways(scenario_.wind), "wind", "a horizontal wind");
  need(scenario_.payload.initialSwingAngle != 0, "payload.initial_swing_angle", "a swing");
  need(scenario_.payload.initialSwingRate != 0, "payload.initial_swing_rate", "a swing");
  need(scenario_.parachute.distanceFromPayload.has_value(), "parachute.distance_from_payload", "a distance to the canopy");
  if (!planar()) return;
  if (!scenario_.cluster.empty())
    throw InputError(where, scenario_.lineOf("parachutes"), "parachutes", "a cluster on a planar model is not modelled yet; expected one parachute");
  const auto& sliders = couplings_.front().line->sliders();
  for (std::size_t a = 0; a < sliders.size(); ++a)
    for (std::size_t b = a + 1; b < sliders.size(); ++b)
      if (!sliders[a].term && !sliders[b].term && sliders[a].coefficient == sliders[b].coefficient &&
          std::abs(dot(sliders[a].axis, sliders[b].axis)) > 1e-12)
        refuse(model, 0, "prsls:coupling", "the sliders that carry one end of the line must be orthogonal (x and z)");
}

/// A planar model's columns: the payload's drift and horizontal velocity, the line's swing angle
/// from the vertical (positive downwind, atan2(Δx, Δz)) and its rate, and the wind at the canopy
/// (with wind). Each with its rate, so that rows between steps need no realization.
void AssembledSystem::addPlanarColumns() {
  if (!planar()) return;
  const MobilizedBody payload = bodies_[lineLower_].mobilizedBody, canopy = bodies_[lineUpper_].mobilizedBody;
  const double startX = bodies_[lineLower_].startPosition[0];
  const auto add = [&](const char* name, units::Dimension dimension, auto value, auto rate) {
    if (const std::string problem = columnProblem(name, true); !problem.empty())
      throw InputError(scenario_.modelFile, 0, "prsls:coupling", problem);
    columns_.push_back(columnOf(DeclaredColumn{name, dimension}, value, rate));
  };
  add("payload_drift", units::Dimension::Length, [payload, startX](const auto& m) { return m.originLocation(payload)[0] - startX; },
      [payload](const auto& m) { return m.originVelocity(payload)[0]; });
  add("payload_horizontal_velocity", units::Dimension::Velocity, [payload](const auto& m) { return m.originVelocity(payload)[0]; },
      [payload](const auto& m) { return m.originAcceleration(payload)[0]; });
  // θ = atan2(Δx, Δz); θ̇ = (Δz·Δẋ − Δx·Δż)/|Δr|²; θ̈ from the quotient's derivative.
  const auto swingRate = [payload, canopy](const auto& m) {
    const Vec3 r = m.originLocation(canopy) - m.originLocation(payload);
    const Vec3 v = m.originVelocity(canopy) - m.originVelocity(payload);
    return (r[2] * v[0] - r[0] * v[2]) / (r[0] * r[0] + r[2] * r[2]);
  };
  add("swing_angle", units::Dimension::Angle,
      [payload, canopy](const auto& m) {
        const Vec3 r = m.originLocation(canopy) - m.originLocation(payload);
        return std::atan2(r[0], r[2]);
      },
      swingRate);
  add("swing_rate", units::Dimension::AngularVelocity, swingRate, [payload, canopy](const auto& m) {
    const Vec3 r = m.originLocation(canopy) - m.originLocation(payload);
    const Vec3 v = m.originVelocity(canopy) - m.originVelocity(payload);
    const Vec3 a = m.originAcceleration(canopy) - m.originAcceleration(payload);
    const double n = r[2] * v[0] - r[0] * v[2], d = r[0] * r[0] + r[2] * r[2];
    const double nRate = r[2] * a[0] - r[0] * a[2], dRate = 2 * (r[0] * v[0] + r[2] * v[2]);
    return (nRate * d - n * dRate) / (d * d);
  });
  if (!wind_) return;
  const environment::WindField* wind = wind_.get();
  const double ground = groundHeight_;
  add("wind_at_canopy", units::Dimension::Velocity,
      [wind, canopy, ground](const auto& m) { return wind->at(m.getTime(), m.originLocation(canopy)[2] - ground).horizontal; },
      [wind, canopy, ground](const auto& m) {
        const environment::WindSample w = wind->at(m.getTime(), m.originLocation(canopy)[2] - ground);
        return w.horizontalByTime + w.horizontalByHeight * m.originVelocity(canopy)[2];
      });
}

/// Where the density follows the altitude: the air column over the drop zone, and each canopy's
/// apparent mass split between its body (the air at r_b, the density ratio 1 km above the
/// canopy's start) and a phantom body that carries the rest (AirBody, apparent_air.hpp).
void AssembledSystem::makeAir() {
  if (scenario_.environment.density != DensityReference::Altitude) return;
  const std::string where = scenario_.sourceFile.empty() ? "the scenario" : scenario_.sourceFile;
  const auto refuse = [&](const std::string& expected) {
    throw InputError(where, scenario_.lineOf("environment.density"), "environment.density",
                     "altitude reads the air at each body's height above the ground; expected " + expected);
  };
  if (!scenario_.simulation.activationHeight) refuse("simulation.activation_height (the ground the heights count from)");
  if (!scenario_.cluster.empty()) refuse("one parachute (a cluster's canopies at altitude are not modelled yet)");
  air_ = std::make_unique<environment::AirColumn>(scenario_.environment.dropZoneElevation,
                                                  scenario_.environment.temperatureOffset);
  constexpr double kBaseRise = 1000.0;  // m above the canopy's start: where its body's share of the air is read
  for (const CanopyRecord& canopy : canopies_) {
    BodyRecord& body = bodies_[canopy.body];
    if (!(body.airMass > 0)) continue;
    const double air = body.airMass;
    const double baseRatio = air_->densityRatio(body.startPosition[2] - groundHeight_ + kBaseRise);
    body.mass = body.mass - air + air * baseRatio;
    body.airMass = air * (1 - baseRatio);
    body.mobilizedBody.setDefaultMassProperties(MassProperties(body.mass, Vec3(0), UnitInertia(1)));
    MobilizedBody::Translation phantom(matter_.Ground(), Transform(body.startPosition),
                                       Body::Rigid(MassProperties(body.airMass, Vec3(0), UnitInertia(1))), Transform());
    auto* coupling = new ApparentAirCoupling(matter_, phantom, body.mobilizedBody, *air_, groundHeight_, baseRatio);
    airBodies_.push_back({canopy.body, phantom, coupling, Constraint::Custom(coupling)});
  }
}

double AssembledSystem::airKineticEnergy(const AirBody& air, double height, double speedSquared) const {
  const double g = air.coupling->speedRatio(height);
  return 0.5 * bodies_[air.canopy].airMass * g * g * speedSquared;
}

/// The wind field, built once for the run's span, and the ground its heights count from.
void AssembledSystem::makeWind() {
  const environment::WindSpec& spec = scenario_.wind;
  const std::optional<double> activation = scenario_.simulation.activationHeight;
  groundHeight_ = activation ? planeBelowReference(*activation) : 0.0;
  if (!environment::windBlows(spec)) return;
  const std::string where = scenario_.sourceFile.empty() ? "the scenario" : scenario_.sourceFile;
  if (environment::windSheared(spec) && !activation)
    throw InputError(where, scenario_.lineOf("wind.profile"), "wind.profile",
                     std::string(environment::toString(spec.profile)) +
                         " varies with height above the ground; expected simulation.activation_height (or a trigger) to place it");
  // The turbulence's scales at the payload's height at valve opening (100 ft without a ground).
  const double height = activation ? *activation : 30.48;
  const double span = scenario_.simulation.maxTime + (scenario_.landing.followed() ? scenario_.landing.followFor : 0.0) + 1.0;
  double weight = 0;
  for (const BodyRecord& body : bodies_) weight += body.ownMass * scenario_.environment.gravity;
  const double airSpeed = std::max(physics_.parachute().terminalVelocity(weight), 0.1);
  wind_ = std::make_unique<environment::WindField>(spec, airSpeed, height, -1.0, span);
}

}  // namespace prsls::multibody
