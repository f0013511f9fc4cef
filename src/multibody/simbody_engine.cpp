#include "multibody/simbody_engine.hpp"

#include <Simbody.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "numerics/dense_output.hpp"
#include "multibody/force_elements.hpp"
#include "multibody/force_registry.hpp"
#include "physics/three_mass_system.hpp"
#include "scenario/input_error.hpp"

namespace prsls {

using namespace SimTK;
using multibody::ForceBuild;
using multibody::LedgerChannels;
using multibody::PowerSource;
using multibody::SliderCrossesEvent;
using multibody::WeightOfMatter;
using multibody::WorkMeter;

namespace {

/// The links the history's columns speak of, by the names the model must use. The confluence
/// point is the pulleys' third body; the canopy is the body that carries the drag.
constexpr const char* kPayload = "payload";
constexpr const char* kPiston = "piston";

/// Masses agree when equal to this relative tolerance (the model may repeat the scenario).
constexpr double kAgreement = 1e-9;

enum WorkChannel : std::size_t {
  kGasWork, kGravityWork, kDragWork, kElasticWork, kDampingWork, kFrictionWork, kChannels
};

/// What the history needs of one instant, read off a realized state (or interpolated between
/// two): per body, its slider coordinate with rate and acceleration; per ledger channel, the
/// work done and its power; the line tension.
struct Snapshot {
  double time = 0;
  std::vector<numerics::Kinematic> coordinates;  // System::bodies order
  numerics::Kinematic work[kChannels];  // work done, its power and the power's rate
  double lineTension = 0;
  double impactWork = 0;  // kinetic energy taken by the piston's lock (≤ 0)
  bool pistonLocked = false;
  GasCharge charge, chargeRate;  // an orifice-fed cylinder's gas, when the model has one
};

/// One body of the system: a link of the model, or a node the engine added (a lumped line).
struct BodyRecord {
  std::string name;
  MobilizedBody mobilizedBody;
  int parent = -1;        // index in System::bodies; −1 for the world
  Vec3 axis;              // the slider's axis in Ground (no body rotates)
  double mass = 0;        // kg, own and apparent
  double ownMass = 0;     // kg, what weighs
  double startHeight = 0; // m, of its origin at valve opening
};

}  // namespace

struct SimbodyEngine::System {
  Scenario scenario;
  SimbodySettings settings;
  ThreeMassSystem physics;
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  GeneralForceSubsystem forces{system};
  std::vector<BodyRecord> bodies;
  MobilizedBody payload, piston;
  Constraint pulleys;
  int confluenceTermInPulleys = -1;
  double confluenceCoefficient = -1;
  double payloadCoefficient = -1;
  std::size_t payloadIndex = 0, pistonIndex = 0, canopyIndex = 0;
  /// The pulleys' third body, whose coupling force is the line tension: the retractor line's
  /// end. It is the confluence point itself unless an elastic riser joins the two, and then
  /// the confluence point (the motion columns' yc) is the riser's upper end.
  std::size_t lineEndIndex = 0, confluenceIndex = 0;
  std::vector<MobilizedBody> coupledBodies;
  std::vector<double> couplingCoefficients;
  LedgerChannels ledger;
  std::unique_ptr<PowerSource> gravityPower;
  const WorkMeter* workMeter = nullptr;
  const multibody::ChargedCylinderForce* chargedCylinder = nullptr;
  const multibody::GasForceSource* gasForce = nullptr;
  const multibody::TensionLine* suspensionLine = nullptr;
  std::size_t suspensionLower = 0, suspensionUpper = 0;  // its bodies, in `bodies`
  ValveOpening valve{0};
  double terminalVelocity = 0;
  /// The payload's side (payload, piston and their children) carries no force but gravity,
  /// the gas and the stops: the line tension then follows from the payload's equation of
  /// motion at interpolated instants, without realizing a state.
  bool payloadSideClosed = true;
  bool stiff = false;  // springs, lines or an orifice: stiff, for an explicit integrator
  std::vector<bool> onPayloadSide;  // per body

  System(const Scenario& s, const ModelDescription& model, SimbodySettings st)
      : scenario(s), settings(st), physics(s), valve(s.retractor.valveOpeningTime) {
    build(model);
  }

  [[noreturn]] void refuse(const ModelDescription& model, int line, const std::string& element,
                           const std::string& what) const {
    throw InputError(model.file, line, element, what);
  }

  /// A link's own mass: the scenario's where it says (payload, piston, the canopy), else the
  /// model's <inertial>; the model may repeat the scenario's only if equal.
  double ownMassOf(const ModelDescription& model, const LinkDescription& link, bool apparent) const {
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

  std::size_t indexOfLink(const std::string& name) const {
    for (std::size_t i = 0; i < bodies.size(); ++i)
      if (bodies[i].name == name) return i;
    return bodies.size();
  }

  MobilizedBody addSlider(MobilizedBody& parent, int parentIndex, const std::string& name, const Vec3& axis,
                          const Vec3& origin, double ownMass, double mass, double startHeight) {
    // A slider moves along the common x axis of its F and M frames; turn x onto the joint axis.
    const Rotation toAxis(UnitVec3(axis), XAxis);
    const Body::Rigid body(MassProperties(mass, Vec3(0), UnitInertia(1)));
    MobilizedBody::Slider slider(parent, Transform(toAxis, origin), body, Transform(toAxis, Vec3(0)));
    bodies.push_back({name, slider, parentIndex, axis, mass, ownMass, startHeight});
    return slider;
  }

  /// What the force builders see of the system being built.
  class Build : public ForceBuild {
  public:
    Build(System& system, const ModelDescription& description, const ForceDescription& force)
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
    void useChargedCylinder(const multibody::ChargedCylinderForce* gas) override { system_.chargedCylinder = gas; }
    void useGasForce(const multibody::GasForceSource* gas) override { system_.gasForce = gas; }
    const multibody::GasForceSource& gasForce() const override {
      if (!system_.gasForce) refuse("needs the model's gas_pressure force");
      return *system_.gasForce;
    }
    void reportSuspensionLine(const multibody::TensionLine* lowest) override {
      system_.suspensionLine = lowest;
      system_.suspensionLower = system_.indexOfBody(lowest->span().lower);
      system_.suspensionUpper = system_.indexOfBody(lowest->span().upper);
    }
    MobilizedBody addNode(const std::string& name, double height, double ownMass) override {
      MobilizedBody ground = system_.matter.Ground();
      return system_.addSlider(ground, -1, name, Vec3(0, 0, -1), Vec3(0, 0, height), ownMass, ownMass,
                               height);
    }

  private:
    std::size_t find(const std::string& link) const {
      const std::size_t index = system_.indexOfLink(link);
      if (index == system_.bodies.size()) refuse("unknown link '" + link + "'");
      return index;
    }
    System& system_;
  };

  /// One side of an element, once it is cut: the weight of what it holds and its mass, kg
  /// (apparent mass included).
  struct Side {
    double weight = 0, mass = 0;
  };

  /// The side of an element from `lower` to `upper` that holds `end` (one of the two): every
  /// body still connected to `end` by joints, the pulleys and the other elements once the
  /// element is cut, with the nodes of the other lumped lines among them. The side below is
  /// the element's static load (the system descends steadily). When `isBelow`, the element must
  /// be the only path from `end` up to the canopy.
  Side sideOf(const ModelDescription& model, const ForceDescription& element, std::size_t end, std::size_t other,
              bool isBelow = true) const {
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
    for (std::size_t i = 1; i < coupledBodies.size(); ++i)
      join(indexOfBody(coupledBodies[0]), indexOfBody(coupledBodies[i]));
    std::vector<const ForceDescription*> joiningElements;
    for (const ForceDescription& joining : model.forces) {
      if (&joining == &element) continue;
      const auto links = multibody::linksActedOn(joining);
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
      if (reached[indexOfLink(multibody::linksActedOn(*joining)[0])]) {
        const double nodes = multibody::interiorMass(scenario, model, *joining);
        side.weight += nodes * scenario.environment.gravity;
        side.mass += nodes;
      }
    if (reached[other] || (isBelow && reached[canopyIndex]))
      refuse(model, element.line, "prsls:force '" + element.type + "'",
             "must be the only path from link '" + bodies[end].name + "' up to the canopy (its static load is "
             "what hangs below it)");
    return side;
  }

  std::size_t indexOfBody(const MobilizedBody& body) const {
    for (std::size_t i = 0; i < bodies.size(); ++i)
      if (bodies[i].mobilizedBody.getMobilizedBodyIndex() == body.getMobilizedBodyIndex()) return i;
    return bodies.size();
  }

  void build(const ModelDescription& model) {
    for (const char* required : {kPayload, kPiston})
      if (!model.findLink(required))
        refuse(model, 0, std::string("link '") + required + "'", "required link missing from the model");
    if (model.jointCarrying(kPiston)->parent != kPayload)
      refuse(model, model.jointCarrying(kPiston)->line, "joint '" + model.jointCarrying(kPiston)->name + "'",
             "the piston must slide on the payload (parent link 'payload')");
    const JointDescription& pistonJoint = *model.jointCarrying(kPiston);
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

    // A lumped line puts half a segment's mass on each of its ends.
    std::map<std::string, double> lineEnds;
    for (const ForceDescription& force : model.forces)
      for (const auto& link : multibody::linksActedOn(force))
        lineEnds[link] += multibody::lineEndMass(scenario, model, force);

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
      MobilizedBody parent =
          parentIndex < 0 ? matter.Ground() : bodies[static_cast<std::size_t>(parentIndex)].mobilizedBody;
      const double parentHeight = parentIndex < 0 ? 0.0 : bodies[static_cast<std::size_t>(parentIndex)].startHeight;
      addSlider(parent, parentIndex, link.name, Vec3(joint.axis[0], joint.axis[1], joint.axis[2]),
                Vec3(joint.origin[0], joint.origin[1], joint.origin[2]), own, mass, parentHeight + joint.origin[2]);
    }
    payloadIndex = indexOfLink(kPayload);
    pistonIndex = indexOfLink(kPiston);
    payload = bodies[payloadIndex].mobilizedBody;
    piston = bodies[pistonIndex].mobilizedBody;

    buildPulleys(model);
    canopyIndex = lineEndIndex;
    for (const ForceDescription& force : model.forces)
      if (force.type == "parachute_drag" && !force.link.empty()) canopyIndex = indexOfLink(force.link);

    // Force elements by registered type; the gas first, since the friction follows its force.
    std::vector<const ForceDescription*> buildOrder;
    for (const ForceDescription& force : model.forces)
      if (force.type == "gas_pressure") buildOrder.push_back(&force);
    for (const ForceDescription& force : model.forces)
      if (force.type != "gas_pressure") buildOrder.push_back(&force);
    for (const ForceDescription* element : buildOrder) {
      const ForceDescription& force = *element;
      const auto builder = multibody::forceBuilders().find(force.type);
      if (builder == multibody::forceBuilders().end()) {
        std::string known;
        for (const auto& entry : multibody::forceBuilders()) known += (known.empty() ? "" : ", ") + entry.first;
        refuse(model, force.line, "prsls:force '" + force.type + "'", "unknown force type; expected one of " + known);
      }
      Build context(*this, model, force);
      builder->second(context);
    }
    confluenceIndex = lineEndIndex;
    for (const ForceDescription& force : model.forces)
      if (force.type == "tension_line" && multibody::tensionLineSpec(scenario, model, force).section == "risers")
        confluenceIndex = indexOfLink(force.attributes.at("to"));
    stiff = !ledger.elastic.empty() || chargedCylinder != nullptr;
    const auto count = [&](const char* type) {
      return std::count_if(model.forces.begin(), model.forces.end(), [&](const ForceDescription& f) { return f.type == type; });
    };
    if (count("gas_pressure") != 1)
      refuse(model, 0, "prsls:force 'gas_pressure'", "expected exactly one gas_pressure force on the piston");
    if (count("parachute_drag") != 1) refuse(model, 0, "prsls:force 'parachute_drag'", "expected exactly one parachute_drag force");
    if (count("retractor_friction") > 1)
      refuse(model, 0, "prsls:force 'retractor_friction'", "expected at most one retractor_friction force");
    if (!scenario.retractor.frictionless() && count("retractor_friction") == 0)
      refuse(model, 0, "prsls:force 'retractor_friction'",
             "the scenario's retractor friction (sheave_efficiency, seal_friction) needs "
             "<prsls:force type=\"retractor_friction\" joint=\"…\"/> on the piston's slider in the model");

    // Which bodies are the payload's side: the payload and what rides on it.
    onPayloadSide.assign(bodies.size(), false);
    for (std::size_t i = 0; i < bodies.size(); ++i)
      onPayloadSide[i] = i == payloadIndex || (bodies[i].parent >= 0 && onPayloadSide[static_cast<std::size_t>(bodies[i].parent)]);
    for (const ForceDescription& force : model.forces)
      for (const auto& link : multibody::linksActedOn(force))
        if (onPayloadSide[indexOfLink(link)]) payloadSideClosed = false;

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

    const std::vector<const PowerSource*> sources{&ledger.gas,     weight,           &ledger.drag,
                                                  &ledger.elastic, &ledger.damping, &ledger.friction};
    // The friction channel is metered only when there is friction: a channel of zeros would
    // still count in the integrator's RMS error norm and so change a frictionless run's steps.
    const std::vector<bool> metered{true, true, true, true, true, !ledger.friction.empty()};
    auto* meter = new WorkMeter(forces.getMySubsystemIndex(), sources, metered);
    Force::Custom(forces, meter);
    workMeter = meter;

    system.addEventHandler(new SliderCrossesEvent(piston, scenario.retractor.stroke, +1));
    // The piston's bottom stop: it cannot go back into the cylinder.
    system.addEventHandler(new SliderCrossesEvent(piston, 0.0, -1));
    // Ground: the payload's height above it is activation height + yp.
    if (scenario.simulation.activationHeight)
      system.addEventHandler(new SliderCrossesEvent(payload, -*scenario.simulation.activationHeight, -1));
    system.realizeTopology();
  }

  void buildPulleys(const ModelDescription& model) {
    const CouplingDescription& coupling = model.couplings.front();
    if (model.couplings.size() > 1)
      refuse(model, model.couplings[1].line, "prsls:coupling '" + model.couplings[1].name + "'",
             "only one coupling is supported");
    std::vector<double> coefficients;
    std::vector<MobilizedBody> coupled;
    for (std::size_t i = 0; i < coupling.terms.size(); ++i) {
      const CouplingTerm& term = coupling.terms[i];
      coefficients.push_back(term.coefficient *
                             (term.timesMechanicalAdvantage ? scenario.retractor.mechanicalAdvantage : 1));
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
      pulleys = Constraint::Custom(new multibody::LinearCoordinateCoupling(matter, coupled, coefficients));
    }
  }

  State initialState() const {
    State state = system.getDefaultState();
    // Everything descends at terminal velocity: a body on the world moves at −VT·ẑ, so its
    // slider speed is −VT·(axis·ẑ); a body on a moving body has no relative speed.
    for (const BodyRecord& body : bodies)
      if (body.parent < 0) body.mobilizedBody.setOneU(state, MobilizerUIndex(0), -terminalVelocity * body.axis[2]);
    system.realize(state, Stage::Velocity);
    return state;
  }
  /// The piston hits its top stop and stays: lock its slider at the stroke and apply the
  /// inelastic impulse that stops it relative to the cylinder. The impulse is internal, so
  /// the new speeds are the mass-matrix projection of the old onto the constraints (pulleys
  /// and lock): u⁺ = u⁻ − M⁻¹Gᵀ(GM⁻¹Gᵀ)⁻¹G·u⁻, which keeps the momentum and loses the
  /// least kinetic energy any inelastic lock can.
  State lockPiston(const State& atStop, double stop) const {
    State state = atStop;
    system.realize(state, Stage::Position);
    Matrix massMatrix;
    matter.calcM(state, massMatrix);
    const int n = massMatrix.nrow();
    ::Eigen::MatrixXd m(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) m(i, j) = massMatrix(i, j);
    ::Eigen::MatrixXd g = ::Eigen::MatrixXd::Zero(2, n);
    for (std::size_t i = 0; i < coupledBodies.size(); ++i)
      g(0, static_cast<int>(coupledBodies[i].getFirstUIndex(state))) = couplingCoefficients[i];
    g(1, static_cast<int>(piston.getFirstUIndex(state))) = 1;
    ::Eigen::VectorXd u(n);
    for (int i = 0; i < n; ++i) u(i) = state.getU()[i];
    const ::Eigen::MatrixXd mInvGt = m.ldlt().solve(g.transpose());
    const ::Eigen::VectorXd impulse = (g * mInvGt).ldlt().solve(g * u);
    const ::Eigen::VectorXd after = u - mInvGt * impulse;
    piston.lockAt(state, stop, Motion::Position);
    system.realize(state, Stage::Instance);
    for (int i = 0; i < n; ++i) state.updU()[i] = after(i);
    piston.setOneU(state, MobilizerUIndex(0), 0);
    system.realize(state, Stage::Velocity);
    return state;
  }

  /// A state at the instant of `snap` (interpolated between steps), on the pattern of
  /// `model`: the event rows and the lock start from the dense output's fifth-order state,
  /// not from the integrator's third-order one.
  State stateFrom(const Snapshot& snap, const State& model) const {
    State state = model;
    state.setTime(snap.time);
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const MobilizedBody& body = bodies[i].mobilizedBody;
      if (!body.isLocked(state)) body.setOneQ(state, MobilizerQIndex(0), snap.coordinates[i].value);
      body.setOneU(state, MobilizerUIndex(0), snap.coordinates[i].rate);
    }
    for (std::size_t c = 0; c < kChannels; ++c) workMeter->setWork(state, c, snap.work[c].value);
    if (chargedCylinder) chargedCylinder->setCharge(state, snap.charge);
    system.realize(state, Stage::Velocity);
    return state;
  }

  /// The force the piston's stop exerts on it along its travel (positive: pushing it toward
  /// retraction), from the lock's prescribed-motion multiplier; the state realized through
  /// Acceleration. Simbody keeps motion forces on the left of its equations, hence the sign.
  double stopReaction(const State& state) const {
    system.realize(state, Stage::Acceleration);
    Vector motionForces;
    matter.findMotionForces(state, motionForces);
    return -motionForces[static_cast<int>(piston.getFirstUIndex(state))];
  }


  /// The line tension from the pulleys' multiplier: their generalized force on the confluence
  /// point's coordinate is −c·T (applied sense), c its coefficient; Simbody reports constraint
  /// forces with the opposite sign.
  double tensionFromMultiplier(const State& state) const {
    return pulleys.getConstrainedMobilityForcesAsVector(state)[confluenceTermInPulleys] / confluenceCoefficient;
  }

  /// Reads a snapshot off a state, realizing it through Acceleration if needed.
  Snapshot capture(const State& state) const {
    system.realize(state, Stage::Acceleration);
    Snapshot snap;
    snap.time = state.getTime();
    for (const BodyRecord& body : bodies)
      snap.coordinates.push_back({body.mobilizedBody.getOneQ(state, MobilizerQIndex(0)),
                                  body.mobilizedBody.getOneU(state, MobilizerUIndex(0)),
                                  body.mobilizedBody.getOneUDot(state, MobilizerUIndex(0))});
    for (std::size_t c = 0; c < kChannels; ++c)
      snap.work[c] = {workMeter->work(state, c), workMeter->power(state, c), workMeter->powerRate(state, c)};
    snap.lineTension = tensionFromMultiplier(state);
    snap.pistonLocked = piston.isLocked(state);
    if (chargedCylinder) {
      snap.charge = chargedCylinder->charge(state);
      snap.chargeRate = chargedCylinder->chargeRate(state);
    }
    return snap;
  }

  /// The snapshot at t between two captured ones.
  Snapshot interpolate(const Snapshot& a, const Snapshot& b, double t, const State& pattern) const {
    Snapshot snap;
    interpolateInto(a, b, t, pattern, snap);
    return snap;
  }

  /// The same into `snap`, reusing its storage (samples are the engine's hot loop). The
  /// tension, which no interpolant carries, comes from the payload side's equation of motion
  /// along the payload's slider (the multiplier satisfies it at every captured state, tested):
  ///   −c_p·T = Σ m_i·(a_i·e_p) + g·Σ m_own,i·(ẑ·e_p)  over the payload side,
  /// exact while that side carries only gravity, the gas and the stops (internal to it).
  /// Otherwise the sample's state is realized and the multiplier read.
  void interpolateInto(const Snapshot& a, const Snapshot& b, double t, const State& pattern, Snapshot& snap) const {
    snap.time = t;
    snap.coordinates.resize(a.coordinates.size());
    for (std::size_t i = 0; i < a.coordinates.size(); ++i)
      snap.coordinates[i] = numerics::interpolateQuintic(a.time, a.coordinates[i], b.time, b.coordinates[i], t);
    for (std::size_t c = 0; c < kChannels; ++c)
      snap.work[c] = numerics::interpolateQuintic(a.time, a.work[c], b.time, b.work[c], t);
    snap.impactWork = b.impactWork;
    snap.pistonLocked = b.pistonLocked;
    if (chargedCylinder) {
      // Known with their rates only: cubic, like the works were before they had power rates.
      const auto cubic = [&](double GasCharge::*member) {
        return numerics::interpolateCubic(a.time, a.charge.*member, a.chargeRate.*member, b.time, b.charge.*member,
                                          b.chargeRate.*member, t);
      };
      for (double GasCharge::*member : {&GasCharge::tankMass, &GasCharge::cylinderMass, &GasCharge::cylinderPressure})
        snap.charge.*member = cubic(member);
      snap.chargeRate = chargedCylinder->valve().rates(snap.charge, t, snap.coordinates[pistonIndex].value,
                                                       snap.coordinates[pistonIndex].rate);
    }
    if (!payloadSideClosed) {
      const State state = stateFrom(snap, pattern);
      system.realize(state, Stage::Acceleration);
      snap.lineTension = tensionFromMultiplier(state);
      return;
    }
    const Vec3& along = bodies[payloadIndex].axis;
    double force = 0;
    forEachGroundMotion(snap, [&](std::size_t i, const Vec3&, const Vec3& acceleration) {
      if (!onPayloadSide[i]) return;
      force += bodies[i].mass * dot(acceleration, along) +
               bodies[i].ownMass * scenario.environment.gravity * along[2];
    });
    snap.lineTension = force / -payloadCoefficient;
  }

  /// Calls visit(i, velocity, acceleration) with each body's motion in Ground, composed from
  /// the sliders' rates (a body moves with its parent plus its own slide; none rotates).
  template <typename Visit>
  void forEachGroundMotion(const Snapshot& snap, Visit visit) const {
    constexpr std::size_t kOnStack = 32;
    Vec3 localV[kOnStack], localA[kOnStack];
    std::vector<Vec3> heapV(bodies.size() > kOnStack ? bodies.size() : 0), heapA(heapV.size());
    Vec3* velocity = heapV.empty() ? localV : heapV.data();
    Vec3* acceleration = heapA.empty() ? localA : heapA.data();
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const int parent = bodies[i].parent;
      velocity[i] = (parent < 0 ? Vec3(0) : velocity[parent]) + snap.coordinates[i].rate * bodies[i].axis;
      acceleration[i] = (parent < 0 ? Vec3(0) : acceleration[parent]) + snap.coordinates[i].secondRate * bodies[i].axis;
      visit(i, velocity[i], acceleration[i]);
    }
  }

  double kineticEnergy(const Snapshot& snap) const {
    double energy = 0;
    forEachGroundMotion(snap, [&](std::size_t i, const Vec3& velocity, const Vec3&) {
      energy += 0.5 * bodies[i].mass * velocity.normSqr();
    });
    return energy;
  }

  Station toStation(const Snapshot& snap, int step, double previousTime, double initialKineticEnergy) const {
    const numerics::Kinematic& y = snap.coordinates[pistonIndex];
    const numerics::Kinematic& yp = snap.coordinates[payloadIndex];
    const numerics::Kinematic& yc = snap.coordinates[confluenceIndex];
    Station s;
    s.step = step;
    s.time = snap.time;
    s.timeStep = s.time - previousTime;
    s.motion = {y.value, y.rate, y.secondRate, yp.value, yp.rate, yp.secondRate, yc.value, yc.rate, yc.secondRate};
    fillMotionColumns(physics, y.value, s);
    if (chargedCylinder) {
      // The cylinder's own gas, fed through the orifice; the work is the integral.
      const ValveFlow& flow = chargedCylinder->valve();
      s.gasForce = flow.force(snap.charge);
      s.gasPressure = snap.charge.cylinderPressure;
      s.gasTemperatureRatio = flow.cylinderTemperatureRatio(snap.charge, y.value);
      s.pistonWork = snap.work[kGasWork].value;
    } else if (!valve.instantaneous()) {
      // The cylinder's pressure and force while the valve opens; the work is the integral.
      const double fraction = valve.fraction(s.time);
      s.gasForce *= fraction;
      s.gasPressure = physics.gas().ambientPressure() + fraction * (s.gasPressure - physics.gas().ambientPressure());
      s.pistonWork = snap.work[kGasWork].value;
    }
    // The drag on the canopy, which moves apart from the confluence point in elastic models.
    const numerics::Kinematic& canopy = snap.coordinates[canopyIndex];
    s.parachuteForce = physics.parachute().drag(-canopy.rate * bodies[canopyIndex].axis[2]);
    s.lineTension = snap.lineTension;
    if (suspensionLine) {
      // Heights change with each body's slide and its parents' (no body rotates).
      double lift[2] = {0, 0}, liftRate[2] = {0, 0};
      forEachGroundMotion(snap, [&](std::size_t i, const Vec3& velocity, const Vec3&) {
        for (int end = 0; end < 2; ++end)
          if (i == (end == 0 ? suspensionLower : suspensionUpper)) liftRate[end] = velocity[2];
      });
      for (int end = 0; end < 2; ++end)
        for (int i = static_cast<int>(end == 0 ? suspensionLower : suspensionUpper); i >= 0; i = bodies[i].parent)
          lift[end] += snap.coordinates[i].value * bodies[i].axis[2];
      const double length = bodies[suspensionUpper].startHeight - bodies[suspensionLower].startHeight;
      s.suspensionTension = suspensionLine->tensionAt(length + lift[1] - lift[0], liftRate[1] - liftRate[0]);
    }
    s.kineticEnergy = kineticEnergy(snap);
    s.gasWork = snap.work[kGasWork].value;
    s.gravityWork = snap.work[kGravityWork].value;
    s.dragWork = snap.work[kDragWork].value;
    s.elasticWork = snap.work[kElasticWork].value;
    s.dampingWork = snap.work[kDampingWork].value;
    s.frictionWork = snap.work[kFrictionWork].value;
    s.impactWork = snap.impactWork;
    s.pistonLocked = snap.pistonLocked;
    s.energyResidual = (s.kineticEnergy - initialKineticEnergy) - totalWork(s);
    return s;
  }
};

SimbodyEngine::SimbodyEngine(const Scenario& scenario, const ModelDescription& model, SimbodySettings settings)
    : system_(std::make_unique<System>(scenario, model, settings)) {}

SimbodyEngine::~SimbodyEngine() = default;

RunResult SimbodyEngine::run() const {
  const System& sys = *system_;
  RunResult run = beginRun(sys.scenario, sys.physics, "simbody", Formulation::Consistent);
  run.terminalVelocity = sys.terminalVelocity;

  const double maxTime = sys.scenario.simulation.maxTime;
  // Runge–Kutta–Fehlberg (order 5) takes the fewest realizations on this smooth problem, and
  // realizations are what a run costs.
  using Choice = SimbodySettings::Integrator;
  const bool implicit = sys.settings.integrator == Choice::CPodesBdf ||
                        (sys.settings.integrator == Choice::Automatic && sys.stiff);
  std::unique_ptr<Integrator> chosen;
  if (implicit)
    chosen = std::make_unique<CPodesIntegrator>(sys.system, CPodes::BDF, CPodes::Newton);
  else
    chosen = std::make_unique<RungeKuttaFeldbergIntegrator>(sys.system);
  Integrator& integrator = *chosen;
  const double accuracy = implicit ? sys.settings.bdfAccuracy : sys.settings.accuracy;
  integrator.setAccuracy(accuracy);
  integrator.setConstraintTolerance(accuracy);
  integrator.setFinalTime(maxTime);
  // Sampled rows are interpolated within steps (numerics/dense_output.hpp); the velocities' quintic
  // error grows as the fifth power of the step, so capping it keeps the rows' energy ledger
  // within 4e-7 of the gas work at Tustin (uncapped: 2e-6). Unsampled runs need no cap.
  if (sys.settings.outputInterval > 0 && sys.settings.maxStepWhenSampling > 0)
    integrator.setMaximumStepSize(sys.settings.maxStepWhenSampling);
  // Control comes back after every internal step; output samples in between come from the
  // dense output (a TimeStepper would cut every step at every sample time, and the
  // integrator's own interpolation copies a whole State per sample).
  integrator.setReturnEveryInternalStep(true);
  State start = sys.initialState();
  sys.system.realize(start, Stage::Acceleration);
  // A gas too weak to lift the piston leaves it on its bottom stop from the start.
  const bool startsOnStop = sys.piston.getOneUDot(start, MobilizerUIndex(0)) < 0;
  if (startsOnStop) {
    sys.piston.lockAt(start, 0.0, Motion::Position);
    sys.system.realize(start, Stage::Velocity);
  }
  integrator.initialize(start);

  const double stroke = sys.scenario.retractor.stroke;
  const std::optional<double>& activationHeight = sys.scenario.simulation.activationHeight;
  double impactWork = 0;
  bool onBottomStop = startsOnStop;
  Snapshot previous = sys.capture(integrator.getState());
  const double initialKineticEnergy = sys.kineticEnergy(previous);
  const double interval = sys.settings.outputInterval;
  // The sampled rows up to max_time, bounded (a row is a few hundred bytes), so that the
  // history is not copied as it grows: reallocation was an eighth of a 1 ms-row run.
  if (interval > 0) run.history.reserve(static_cast<std::size_t>(std::min(maxTime / interval, 2.0e4)) + 64);
  run.history.push_back(sys.toStation(previous, 0, 0.0, initialKineticEnergy));
  long nextSample = 1;
  int step = 0;
  const auto add = [&](const Snapshot& snap) {
    run.history.push_back(sys.toStation(snap, ++step, run.history.back().time, initialKineticEnergy));
  };
  Snapshot sample;
  const auto sampleUpTo = [&](const Snapshot& next, double until) {
    if (interval <= 0) return;
    for (double t = static_cast<double>(nextSample) * interval; t < until - 1e-12 && t <= maxTime;
         t = static_cast<double>(++nextSample) * interval) {
      sys.interpolateInto(previous, next, t, integrator.getAdvancedState(), sample);
      add(sample);
    }
  };

  run.endReason = EndReason::MaxTime;
  // The piston stalls when it stops advancing short of the stroke: the first time its velocity
  // relative to the cylinder turns from retraction back into the cylinder, located on the dense
  // output. The run goes on (the piston falls back); if it never reaches the stroke after that,
  // that is the verdict, with this instant's evidence.
  const std::size_t pistonCoordinate = sys.indexOfBody(sys.piston);
  std::optional<RunResult::Stall> turnedBack;
  const auto noteTurnBack = [&](const Snapshot& from, const Snapshot& to) {
    const numerics::Kinematic& a = from.coordinates[pistonCoordinate];
    const numerics::Kinematic& b = to.coordinates[pistonCoordinate];
    if (turnedBack || from.pistonLocked || to.pistonLocked || !(a.rate > 0 && b.rate <= 0) || b.value >= stroke) return;
    double lo = from.time, hi = to.time;
    for (int i = 0; i < 80 && hi - lo > 1e-15 * (1 + hi); ++i) {
      const double mid = (lo + hi) / 2;
      (numerics::interpolateQuintic(from.time, a, to.time, b, mid).rate > 0 ? lo : hi) = mid;
    }
    const Station at = sys.toStation(sys.interpolate(from, to, hi, integrator.getAdvancedState()), 0, 0.0, 0.0);
    RunResult::Stall stall;
    stall.time = at.time;
    stall.pistonDisplacement = at.motion.pistonDisplacement;
    stall.targetDisplacement = stroke;
    stall.pistonForce = at.gasForce;
    stall.lineTension = at.lineTension;
    stall.establishedBy = "the piston's velocity relative to the cylinder turned back into the cylinder short of "
                          "the stroke, and the piston did not reach the stroke afterwards";
    turnedBack = stall;
  };
  // The payload's least speed inside each step, on the dense output.
  const std::size_t payloadCoordinate = sys.indexOfBody(sys.payload);
  const auto noteLeastSpeed = [&](const Snapshot& from, const Snapshot& to) {
    const numerics::Kinematic& a = from.coordinates[payloadCoordinate];
    const numerics::Kinematic& b = to.coordinates[payloadCoordinate];
    const auto at = [&](double t) { return numerics::interpolateQuintic(from.time, a, to.time, b, t); };
    if (const auto least = numerics::timeOfLeastSpeed(from.time, a, to.time, b, at))
      run.noteLeastPayloadSpeed({*least, std::abs(at(*least).rate), -at(*least).value});
  };
  // Each pass is one internal step; the budget guards against an integrator held to tiny
  // steps (a model too stiff for it), which would otherwise run for hours.
  bool finished = false;
  long pass = 0;
  for (; pass < sys.settings.maxSteps && !finished; ++pass) {
    const Integrator::SuccessfulStepStatus status = integrator.stepTo(maxTime, Infinity);
    if (status == Integrator::StartOfContinuousInterval) continue;
    Snapshot advanced = sys.capture(integrator.getAdvancedState());
    advanced.impactWork = impactWork;
    noteTurnBack(previous, advanced);
    noteLeastSpeed(previous, advanced);
    if (status == Integrator::ReachedEventTrigger) {
      // The step from `previous` to `advanced` holds a crossing; find which, and locate it on
      // the dense output to double precision in time.
      enum class Crossing { FullStroke, BottomStop, Ground };
      struct Candidate {
        Crossing kind;
        std::size_t coordinate;
        double level, sign;
      };
      std::vector<Candidate> candidates;
      const bool pistonFree = !sys.piston.isLocked(integrator.getAdvancedState());
      const double pistonAtEnd = advanced.coordinates[sys.indexOfBody(sys.piston)].value;
      if (pistonFree && pistonAtEnd >= stroke) candidates.push_back({Crossing::FullStroke, sys.indexOfBody(sys.piston), stroke, 1});
      if (pistonFree && pistonAtEnd < 0) candidates.push_back({Crossing::BottomStop, sys.indexOfBody(sys.piston), 0, -1});
      if (activationHeight && advanced.coordinates[sys.indexOfBody(sys.payload)].value <= -*activationHeight)
        candidates.push_back({Crossing::Ground, sys.indexOfBody(sys.payload), -*activationHeight, -1});
      if (candidates.empty()) {  // a witness changed sign and back within the step: nothing to do
        sampleUpTo(advanced, advanced.time);
        previous = advanced;
        continue;
      }
      Crossing first = candidates.front().kind;
      double firstTime = advanced.time;
      for (const Candidate& c : candidates) {
        double lo = previous.time, hi = advanced.time;
        for (int i = 0; i < 80 && hi - lo > 1e-15 * (1 + hi); ++i) {
          const double mid = (lo + hi) / 2;
          const double q = numerics::interpolateQuintic(previous.time, previous.coordinates[c.coordinate],
                                                         advanced.time, advanced.coordinates[c.coordinate], mid)
                               .value;
          (c.sign * (q - c.level) < 0 ? lo : hi) = mid;
        }
        if (hi <= firstTime) {
          firstTime = hi;
          first = c.kind;
        }
      }
      // The event's state from the dense output, realized: its accelerations and line tension
      // are then the equations' own at that state, not the interpolant's, whose accelerations
      // are the least accurate thing it carries.
      const State atEvent =
          sys.stateFrom(sys.interpolate(previous, advanced, firstTime, integrator.getAdvancedState()),
                        integrator.getAdvancedState());
      Snapshot event = sys.capture(atEvent);
      event.impactWork = impactWork;
      sampleUpTo(advanced, event.time);
      add(event);
      const bool lockAtStroke = first == Crossing::FullStroke && activationHeight;
      if (lockAtStroke || first == Crossing::BottomStop) {
        const double speedBefore = -sys.payload.getOneU(atEvent, MobilizerUIndex(0));
        const double energyBefore = sys.system.calcKineticEnergy(atEvent);
        const State locked = sys.lockPiston(atEvent, lockAtStroke ? stroke : 0.0);
        const double energyLoss = energyBefore - sys.system.calcKineticEnergy(locked);
        impactWork -= energyLoss;
        if (lockAtStroke)
          run.lock = RunResult::Lock{event.time, speedBefore, -sys.payload.getOneU(locked, MobilizerUIndex(0)), energyLoss};
        else
          onBottomStop = true;
        integrator.initialize(locked);
        previous = sys.capture(locked);
        previous.impactWork = impactWork;
        add(previous);
        continue;
      }
      if (first == Crossing::FullStroke) {
        run.endReason = EndReason::FullStroke;
      } else {
        run.impact = RunResult::Impact{event.time, std::abs(event.coordinates[sys.indexOfBody(sys.payload)].rate),
                                       run.lock ? ImpactPhase::AfterStroke : ImpactPhase::Retracting};
        run.endReason = EndReason::Touchdown;
      }
      finished = true;
      break;
    }
    if (onBottomStop) {
      // On its bottom stop the piston stays while the stop pushes; once the gas would lift it
      // (the stop would have to pull), it is released, at the reaction's zero between steps,
      // found by bisection on states from the dense output (the reaction is not linear in
      // time: a valve still opening makes it fall as a cubic).
      const double reaction = sys.stopReaction(integrator.getAdvancedState());
      if (reaction < 0) {
        double lo = previous.time, hi = advanced.time;
        for (int i = 0; i < 60 && hi - lo > 1e-14 * (1 + hi); ++i) {
          const double mid = (lo + hi) / 2;
          const State at = sys.stateFrom(sys.interpolate(previous, advanced, mid, integrator.getAdvancedState()),
                                         integrator.getAdvancedState());
          (sys.stopReaction(at) > 0 ? lo : hi) = mid;
        }
        const double release = hi;
        const Snapshot atRelease = sys.interpolate(previous, advanced, release, integrator.getAdvancedState());
        sampleUpTo(advanced, release);
        State freed = sys.stateFrom(atRelease, integrator.getAdvancedState());
        sys.piston.unlock(freed);
        sys.system.realize(freed, Stage::Velocity);
        integrator.initialize(freed);
        onBottomStop = false;
        previous = sys.capture(freed);
        previous.impactWork = impactWork;
        continue;
      }
    }
    sampleUpTo(advanced, advanced.time);
    const bool last = status == Integrator::EndOfSimulation || advanced.time >= maxTime;
    if ((interval <= 0 || last) && advanced.time > run.history.back().time) add(advanced);
    if (last) finished = true;
    previous = advanced;
  }
  if (!finished) {
    const Station& last = run.history.back();
    std::ostringstream why;
    why << "the " << (implicit ? "BDF" : "Runge-Kutta-Fehlberg") << " integrator reached only t = " << last.time
        << " s of max_time " << maxTime << " s: the model is too stiff or too fast for it"
        << (implicit ? "" : " (try --integrator bdf)");
    run.endReason = EndReason::IterationLimit;
    run.iterationLimit = RunResult::IterationLimit{"the Simbody engine's integrator steps", sys.settings.maxSteps,
                                                   last.time, last.motion.pistonDisplacement, why.str()};
    return run;
  }
  if (run.endReason == EndReason::FullStroke || run.lock) return run;
  // Short of the stroke at the end: stalled if the piston stopped advancing (it turned back, or
  // never left its bottom stop once the valve was open), else still on its way at max_time.
  if (!turnedBack && onBottomStop) {
    // The evidence from when the valve was fully open (valve opening, if instantaneous): from
    // then on the piston had the whole gas force and still did not move.
    const double open = sys.scenario.retractor.valveOpeningTime;
    const auto row = std::find_if(run.history.begin(), run.history.end(), [&](const Station& s) { return s.time >= open; });
    const Station& at = row == run.history.end() ? run.history.back() : *row;
    RunResult::Stall stall;
    stall.time = at.time;
    stall.pistonDisplacement = 0;
    stall.targetDisplacement = stroke;
    stall.pistonForce = at.gasForce;
    stall.lineTension = at.lineTension;
    stall.establishedBy = "the piston stayed on its bottom stop to the end of the run: the gas never outweighed "
                          "the line's pull and its own weight";
    turnedBack = stall;
  }
  if (turnedBack) {
    turnedBack->iterations = pass;
    run.stall = turnedBack;
    if (run.endReason == EndReason::MaxTime) run.endReason = EndReason::Stalled;
  }
  return run;
}

std::vector<std::string> modelExtensions(const Scenario& scenario, const ModelDescription& model) {
  std::vector<std::string> extensions;
  if (model.links.size() > 3) {
    std::string names;
    for (const auto& link : model.links)
      if (link.name != kPayload && link.name != kPiston) names += (names.empty() ? "" : ", ") + link.name;
    extensions.push_back(std::to_string(model.links.size()) + " bodies instead of three (" + names + ")");
  }
  // The three-mass model's own elements add nothing, and the retractor's friction is part of it
  // (the analytic engines have it too).
  for (const auto& force : model.forces)
    if (force.type == "tension_line") {
      const multibody::TensionLineSpec spec = multibody::tensionLineSpec(scenario, model, force);
      extensions.push_back(std::string(spec.section == "risers" ? "an elastic riser, " : "elastic suspension lines, ") +
                           std::to_string(spec.segments) + " segment(s)");
    } else if (force.type != "gas_pressure" && force.type != "parachute_drag" && force.type != "retractor_friction") {
      extensions.push_back("a " + force.type + " force element");
    }
  for (const ScenarioExtension& extension : beyondThreeMassModel(scenario)) extensions.push_back(extension.description);
  return extensions;
}

RunResult runSimbody(const Scenario& scenario, const SimbodySettings& settings) {
  return SimbodyEngine(scenario, loadModelDescription(scenario.modelFile), settings).run();
}

}  // namespace prsls
