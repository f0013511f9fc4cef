#include "multibody/simbody_engine.hpp"

#include <Simbody.h>

#include <Eigen/Dense>
#include <cmath>

#include "numerics/dense_output.hpp"
#include "multibody/force_elements.hpp"
#include "physics/three_mass_system.hpp"
#include "scenario/input_error.hpp"

namespace prsls {

using namespace SimTK;
using multibody::GasPressureForce;
using multibody::GravityPower;
using multibody::PowerSource;
using multibody::QuadraticDragForce;
using multibody::SliderCrossesEvent;
using multibody::WorkMeter;

namespace {

/// The links the history's columns speak of, by the names the model must use.
constexpr const char* kPayload = "payload";
constexpr const char* kPiston = "piston";
constexpr const char* kParachute = "parachute";

/// Masses agree when equal to this relative tolerance (the model may repeat the scenario).
constexpr double kAgreement = 1e-9;

enum WorkChannel : std::size_t { kGasWork, kGravityWork, kDragWork, kChannels };

/// What the history needs of one instant, read off a realized state (or interpolated between
/// two): per body, its slider coordinate with rate and acceleration; per ledger channel, the
/// work done and its power; the line tension.
struct Snapshot {
  double time = 0;
  std::vector<numerics::Kinematic> coordinates;  // model.links order
  numerics::Kinematic work[kChannels];  // work done, its power and the power's rate
  double lineTension = 0;
  double impactWork = 0;  // kinetic energy taken by the piston's lock (≤ 0)
  bool pistonLocked = false;
};

}  // namespace

struct SimbodyEngine::System {
  Scenario scenario;
  SimbodySettings settings;
  ThreeMassSystem physics;
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  GeneralForceSubsystem forces{system};
  Force::Gravity gravity;
  std::vector<MobilizedBody> bodies;  // model.links order
  MobilizedBody payload, piston, parachute;
  Constraint pulleys;
  int parachuteTermInPulleys = -1;
  const WorkMeter* workMeter = nullptr;
  std::vector<std::unique_ptr<PowerSource>> ownedSources;
  // Per body (model.links order): parent's index (−1 for the world), axis in Ground, mass.
  std::vector<int> parentOf;
  std::vector<Vec3> axisOf;
  std::vector<double> massOf_;
  double parachuteMass = 0;
  std::size_t payloadIndex = 0, pistonIndex = 0, parachuteIndex = 0;  // in `bodies`
  std::vector<MobilizedBody> coupledBodies;
  std::vector<double> couplingCoefficients;

  System(const Scenario& s, const ModelDescription& model, SimbodySettings st)
      : scenario(s), settings(st), physics(s) {
    build(model);
  }

  [[noreturn]] void refuse(const ModelDescription& model, int line, const std::string& element,
                           const std::string& what) const {
    throw InputError(model.file, line, element, what);
  }

  double massOf(const ModelDescription& model, const LinkDescription& link, bool apparent) const {
    std::optional<double> scenarioMass;
    std::string source;
    if (link.name == kPayload) {
      scenarioMass = physics.payloadMass();
      source = "payload.weight − retractor.piston_weight";
    } else if (link.name == kPiston) {
      scenarioMass = physics.pistonMass();
      source = "retractor.piston_weight";
    }
    double own = 0;
    if (scenarioMass) {
      if (link.mass && std::abs(*link.mass - *scenarioMass) > kAgreement * *scenarioMass)
        refuse(model, link.line, "link '" + link.name + "'",
               "mass " + std::to_string(*link.mass) + " kg contradicts the scenario's " + source + " (" +
                   std::to_string(*scenarioMass) + " kg); remove the <inertial> or make them agree");
      own = *scenarioMass;
    } else if (link.mass) {
      own = *link.mass;
    } else if (!apparent) {
      refuse(model, link.line, "link '" + link.name + "'", "needs an <inertial> mass (the scenario gives none)");
    }
    return own;
  }

  void build(const ModelDescription& model) {
    for (const char* required : {kPayload, kPiston, kParachute})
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

    // One walk of the tree: a slider per link, parents first.
    std::map<std::string, MobilizedBody> byLink;
    byLink.emplace(model.rootLink, matter.Ground());
    std::vector<MobilizedBody> weighed;
    for (std::size_t i = 0; i < model.links.size(); ++i) {
      const LinkDescription& link = model.links[i];
      const JointDescription& joint = model.joints[i];
      bool apparent = false;
      for (const auto& added : model.apparentMasses) apparent = apparent || added.link == link.name;
      const double own = massOf(model, link, apparent);
      const double mass = own + (apparent ? physics.parachute().apparentMass() : 0.0);
      if (!(mass > 0)) refuse(model, link.line, "link '" + link.name + "'", "has no mass");
      // A slider moves along the common x axis of its F and M frames; turn x onto the joint axis.
      const Rotation toAxis(UnitVec3(Vec3(joint.axis[0], joint.axis[1], joint.axis[2])), XAxis);
      const Vec3 origin(joint.origin[0], joint.origin[1], joint.origin[2]);
      const Body::Rigid body(MassProperties(mass, Vec3(0), UnitInertia(1)));
      MobilizedBody::Slider slider(byLink.at(joint.parent), Transform(toAxis, origin), body, Transform(toAxis, Vec3(0)));
      byLink.emplace(link.name, slider);
      bodies.push_back(slider);
      int parentIndex = -1;
      for (std::size_t j = 0; j < i; ++j)
        if (model.links[j].name == joint.parent) parentIndex = static_cast<int>(j);
      parentOf.push_back(parentIndex);
      axisOf.push_back(Vec3(joint.axis[0], joint.axis[1], joint.axis[2]));
      massOf_.push_back(mass);
      if (link.name == kParachute) parachuteMass = mass;
      if (own > 0) weighed.push_back(slider);
      if (own > 0 && apparent)
        refuse(model, link.line, "link '" + link.name + "'",
               "a link with both its own mass and apparent mass is not supported yet");
    }
    payload = byLink.at(kPayload);
    piston = byLink.at(kPiston);
    parachute = byLink.at(kParachute);
    payloadIndex = indexOf(payload);
    pistonIndex = indexOf(piston);
    parachuteIndex = indexOf(parachute);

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
      const JointDescription* joint = model.findJoint(term.joint);
      coupled.push_back(byLink.at(joint->child));
      if (joint->child == kParachute) parachuteTermInPulleys = static_cast<int>(i);
    }
    coupledBodies = coupled;
    couplingCoefficients = coefficients;
    if (parachuteTermInPulleys < 0)
      refuse(model, coupling.line, "prsls:coupling '" + coupling.name + "'",
             "must include the parachute's joint (the line tension is its force)");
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

    gravity = Force::Gravity(forces, matter, -ZAxis, scenario.environment.gravity);
    for (const auto& body : bodies)
      if (std::find_if(weighed.begin(), weighed.end(), [&](const MobilizedBody& w) {
            return w.getMobilizedBodyIndex() == body.getMobilizedBodyIndex();
          }) == weighed.end())
        gravity.setDefaultBodyIsExcluded(body, true);

    // Force elements by registered type.
    std::vector<const PowerSource*> sources(kChannels, nullptr);
    std::vector<const PowerSource*> gasSources, dragSources;
    for (const ForceDescription& force : model.forces) {
      if (force.type == "gas_pressure") {
        if (force.joint.empty())
          refuse(model, force.line, "prsls:force 'gas_pressure'", "needs joint=\"…\" (the piston's slider)");
        auto* impl = new GasPressureForce(byLink.at(model.findJoint(force.joint)->child), physics.gas());
        Force::Custom(forces, impl);
        gasSources.push_back(impl);
      } else if (force.type == "parachute_drag") {
        if (force.link.empty()) refuse(model, force.line, "prsls:force 'parachute_drag'", "needs link=\"…\"");
        auto* impl = new QuadraticDragForce(byLink.at(force.link), physics.parachute().dragConstant());
        Force::Custom(forces, impl);
        dragSources.push_back(impl);
      } else {
        refuse(model, force.line, "prsls:force '" + force.type + "'",
               "unknown force type; expected gas_pressure or parachute_drag");
      }
    }
    if (gasSources.size() != 1)
      refuse(model, 0, "prsls:force 'gas_pressure'", "expected exactly one gas_pressure force on the piston");
    if (dragSources.empty()) refuse(model, 0, "prsls:force 'parachute_drag'", "expected a parachute_drag force");
    ownedSources.push_back(std::make_unique<GravityPower>(gravity, weighed));
    sources[kGasWork] = gasSources.front();
    sources[kGravityWork] = ownedSources.back().get();
    sources[kDragWork] = dragSources.front();
    if (dragSources.size() > 1) refuse(model, 0, "prsls:force 'parachute_drag'", "only one drag force is supported");
    auto* meter = new WorkMeter(forces.getMySubsystemIndex(), sources);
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

  State initialState() const {
    State state = system.getDefaultState();
    // Everything descends at terminal velocity: a body on the world moves at −VT·ẑ, so its
    // slider speed is −VT·(axis·ẑ); a body on a moving body has no relative speed.
    const double vt = physics.terminalVelocity();
    for (const auto& body : bodies) {
      if (body.getParentMobilizedBody().getMobilizedBodyIndex() != GroundIndex) continue;
      const Vec3 axis = body.getDefaultInboardFrame().x();
      body.setOneU(state, MobilizerUIndex(0), -vt * axis[2]);
    }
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
      if (!bodies[i].isLocked(state)) bodies[i].setOneQ(state, MobilizerQIndex(0), snap.coordinates[i].value);
      bodies[i].setOneU(state, MobilizerUIndex(0), snap.coordinates[i].rate);
    }
    for (std::size_t c = 0; c < kChannels; ++c) workMeter->setWork(state, c, snap.work[c].value);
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

  std::size_t indexOf(const MobilizedBody& body) const {
    for (std::size_t i = 0; i < bodies.size(); ++i)
      if (bodies[i].getMobilizedBodyIndex() == body.getMobilizedBodyIndex()) return i;
    return 0;
  }

  /// Reads a snapshot off a state, realizing it through Acceleration if needed.
  Snapshot capture(const State& state) const {
    system.realize(state, Stage::Acceleration);
    Snapshot snap;
    snap.time = state.getTime();
    for (const auto& body : bodies)
      snap.coordinates.push_back({body.getOneQ(state, MobilizerQIndex(0)), body.getOneU(state, MobilizerUIndex(0)),
                                  body.getOneUDot(state, MobilizerUIndex(0))});
    for (std::size_t c = 0; c < kChannels; ++c)
      snap.work[c] = {workMeter->work(state, c), workMeter->power(state, c), workMeter->powerRate(state, c)};
    // The pulleys' generalized force on the parachute's coordinate (applied sense) is the
    // line tension pulling the confluence point down.
    snap.lineTension = -pulleys.getConstrainedMobilityForcesAsVector(state)[parachuteTermInPulleys];
    snap.pistonLocked = piston.isLocked(state);
    return snap;
  }

  /// The snapshot at t between two captured ones; the tension, which no interpolant carries,
  /// comes from the parachute's own equation of motion (tension − drag = mass · ÿc, positive
  /// down), which the multiplier satisfies at every captured state (tested).
  Snapshot interpolate(const Snapshot& a, const Snapshot& b, double t) const {
    Snapshot snap;
    interpolateInto(a, b, t, snap);
    return snap;
  }

  /// The same into `snap`, reusing its storage (samples are the engine's hot loop).
  void interpolateInto(const Snapshot& a, const Snapshot& b, double t, Snapshot& snap) const {
    snap.time = t;
    snap.coordinates.resize(a.coordinates.size());
    for (std::size_t i = 0; i < a.coordinates.size(); ++i)
      snap.coordinates[i] = numerics::interpolateQuintic(a.time, a.coordinates[i], b.time, b.coordinates[i], t);
    for (std::size_t c = 0; c < kChannels; ++c)
      snap.work[c] = numerics::interpolateQuintic(a.time, a.work[c], b.time, b.work[c], t);
    const numerics::Kinematic& canopy = snap.coordinates[parachuteIndex];
    snap.lineTension = parachuteMass * canopy.secondRate + physics.parachute().drag(canopy.rate);
    snap.impactWork = b.impactWork;
    snap.pistonLocked = b.pistonLocked;
  }

  /// Kinetic energy from the sliders' speeds: each body moves at its parent's velocity plus
  /// its own slider speed along the joint axis (no body rotates).
  double kineticEnergy(const Snapshot& snap) const {
    constexpr std::size_t kOnStack = 32;
    Vec3 local[kOnStack];
    std::vector<Vec3> heap(bodies.size() > kOnStack ? bodies.size() : 0);
    Vec3* velocity = bodies.size() > kOnStack ? heap.data() : local;
    double energy = 0;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      velocity[i] = (parentOf[i] < 0 ? Vec3(0) : velocity[static_cast<std::size_t>(parentOf[i])]) +
                    snap.coordinates[i].rate * axisOf[i];
      energy += 0.5 * massOf_[i] * velocity[i].normSqr();
    }
    return energy;
  }

  Station toStation(const Snapshot& snap, int step, double previousTime, double initialKineticEnergy) const {
    const numerics::Kinematic& y = snap.coordinates[pistonIndex];
    const numerics::Kinematic& yp = snap.coordinates[payloadIndex];
    const numerics::Kinematic& yc = snap.coordinates[parachuteIndex];
    Station s;
    s.step = step;
    s.time = snap.time;
    s.timeStep = s.time - previousTime;
    s.motion = {y.value, y.rate, y.secondRate, yp.value, yp.rate, yp.secondRate, yc.value, yc.rate, yc.secondRate};
    fillMotionColumns(physics, y.value, s);
    s.lineTension = snap.lineTension;
    s.kineticEnergy = kineticEnergy(snap);
    s.gasWork = snap.work[kGasWork].value;
    s.gravityWork = snap.work[kGravityWork].value;
    s.dragWork = snap.work[kDragWork].value;
    s.impactWork = snap.impactWork;
    s.pistonLocked = snap.pistonLocked;
    s.energyResidual =
        (s.kineticEnergy - initialKineticEnergy) - (s.gasWork + s.gravityWork + s.dragWork + s.impactWork);
    return s;
  }
};

SimbodyEngine::SimbodyEngine(const Scenario& scenario, const ModelDescription& model, SimbodySettings settings)
    : system_(std::make_unique<System>(scenario, model, settings)) {}

SimbodyEngine::~SimbodyEngine() = default;

RunResult SimbodyEngine::run() const {
  const System& sys = *system_;
  RunResult run = beginRun(sys.scenario, sys.physics, "simbody", Formulation::Consistent);

  const double maxTime = sys.scenario.simulation.maxTime;
  // Runge–Kutta–Fehlberg (order 5) takes the fewest realizations on this smooth problem, and
  // realizations are what a run costs.
  RungeKuttaFeldbergIntegrator integrator(sys.system);
  integrator.setAccuracy(sys.settings.accuracy);
  integrator.setConstraintTolerance(sys.settings.accuracy);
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
  double previousReaction = startsOnStop ? sys.stopReaction(integrator.getState()) : 0;
  Snapshot previous = sys.capture(integrator.getState());
  const double initialKineticEnergy = sys.kineticEnergy(previous);
  run.history.push_back(sys.toStation(previous, 0, 0.0, initialKineticEnergy));
  const double interval = sys.settings.outputInterval;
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
      sys.interpolateInto(previous, next, t, sample);
      add(sample);
    }
  };

  run.endReason = EndReason::MaxTime;
  // Each pass is one internal step; the bound guards against an integrator that stalls.
  for (int pass = 0; pass < 10000000; ++pass) {
    const Integrator::SuccessfulStepStatus status = integrator.stepTo(maxTime, Infinity);
    if (status == Integrator::StartOfContinuousInterval) continue;
    Snapshot advanced = sys.capture(integrator.getAdvancedState());
    advanced.impactWork = impactWork;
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
      const double pistonAtEnd = advanced.coordinates[sys.indexOf(sys.piston)].value;
      if (pistonFree && pistonAtEnd >= stroke) candidates.push_back({Crossing::FullStroke, sys.indexOf(sys.piston), stroke, 1});
      if (pistonFree && pistonAtEnd < 0) candidates.push_back({Crossing::BottomStop, sys.indexOf(sys.piston), 0, -1});
      if (activationHeight && advanced.coordinates[sys.indexOf(sys.payload)].value <= -*activationHeight)
        candidates.push_back({Crossing::Ground, sys.indexOf(sys.payload), -*activationHeight, -1});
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
      const Snapshot event = sys.interpolate(previous, advanced, firstTime);
      const State atEvent = sys.stateFrom(event, integrator.getAdvancedState());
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
        previousReaction = onBottomStop ? sys.stopReaction(locked) : 0;
        add(previous);
        continue;
      }
      if (first == Crossing::FullStroke) {
        run.endReason = EndReason::FullStroke;
      } else {
        run.impact = RunResult::Impact{event.time, std::abs(event.coordinates[sys.indexOf(sys.payload)].rate),
                                       run.lock ? ImpactPhase::AfterStroke : ImpactPhase::Retracting};
        run.endReason = EndReason::Touchdown;
      }
      break;
    }
    if (onBottomStop) {
      // On its bottom stop the piston stays while the stop pushes; once the gas would lift it
      // (the stop would have to pull), it is released, at the reaction's zero between steps.
      const double reaction = sys.stopReaction(integrator.getAdvancedState());
      if (reaction < 0) {
        const double release = previous.time + (advanced.time - previous.time) * previousReaction / (previousReaction - reaction);
        const Snapshot atRelease = sys.interpolate(previous, advanced, release);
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
      previousReaction = reaction;
    }
    sampleUpTo(advanced, advanced.time);
    const bool last = status == Integrator::EndOfSimulation || advanced.time >= maxTime;
    if ((interval <= 0 || last) && advanced.time > run.history.back().time) add(advanced);
    if (last) break;
    previous = advanced;
  }
  return run;
}

RunResult runSimbody(const Scenario& scenario, const SimbodySettings& settings) {
  return SimbodyEngine(scenario, loadModelDescription(scenario.modelFile), settings).run();
}

}  // namespace prsls
