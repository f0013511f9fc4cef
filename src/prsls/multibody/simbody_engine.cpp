#include "prsls/multibody/simbody_engine.hpp"

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "prsls/results/detail/three_mass_rows.hpp"
#include "prsls/multibody/detail/assembled_system.hpp"
#include "prsls/multibody/detail/direct_integrator.hpp"
#include "prsls/multibody/detail/slider_equations.hpp"
#include "prsls/multibody/force_registry.hpp"
#include "prsls/multibody/detail/piston_stops.hpp"
#include "prsls/multibody/detail/sampling.hpp"
#include "prsls/numerics/dense_output.hpp"
#include "prsls/util/bracket.hpp"
#include "prsls/results/detail/landing_recorder.hpp"
#include "prsls/scenario/input_error.hpp"

namespace prsls {

using namespace SimTK;
using multibody::AssembledSystem;
using multibody::Sampler;
using multibody::GroundContactForce;
using multibody::Snapshot;

namespace {

/// A stall's evidence from the row `at` where it was established: the piston `reached` (m) of
/// the scenario's stroke, the forces there, and how the engine knows.
RunResult::Stall stallAt(const Station& at, double reached, const Scenario& scenario, const char* establishedBy) {
  RunResult::Stall stall;
  stall.time = at.time;
  stall.pistonDisplacement = reached;
  stall.targetDisplacement = scenario.retractor.stroke;
  stall.pistonForce = at.gasForce;
  stall.lineTension = at.lineTension;
  stall.holdingForce = scenario.retractor.mechanicalAdvantage * at.lineTension + scenario.retractor.pistonWeight;
  stall.establishedBy = establishedBy;
  return stall;
}

}  // namespace

struct SimbodyEngine::System {
  System(const Scenario& scenario, const ModelDescription& model, const SimbodySettings& settings)
      : assembled(scenario, model, settings), sampler(assembled) {
    using Solver = SimbodySettings::Solver;
    if (settings.solver == Solver::Simbody) return;
    const std::string why = multibody::SliderEquations::whyNotDirect(assembled);
    if (settings.solver == Solver::Direct && !why.empty())
      throw InputError("", 0, "--solver", "direct cannot run this model (" + why + "); use simbody or auto");
    const bool defaults = settings.integrator == SimbodySettings::Integrator::Automatic &&
                          settings.coupling == SimbodySettings::Coupling::LinearCoupling;
    if (why.empty() && (settings.solver == Solver::Direct || defaults)) direct.emplace(assembled);
  }
  AssembledSystem assembled;
  Sampler sampler;
  std::optional<multibody::SliderEquations> direct;  ///< the equations solved directly, where they can be
};

SimbodyEngine::SimbodyEngine(const Scenario& scenario, const ModelDescription& model, SimbodySettings settings)
    : system_(std::make_unique<System>(scenario, model, settings)) {}

SimbodyEngine::~SimbodyEngine() = default;

namespace {

/// One run of the assembled system: the integrator's steps, the rows sampled between them,
/// and the events located on the dense output (full stroke, the piston's stops, the first
/// ground contact, a stall), with the runs forked where they would end (SimbodyForks).
class Integration {
public:
  Integration(const AssembledSystem& system, const Sampler& sampler, const multibody::SliderEquations* direct,
              const SimbodyForks& forks);
  RunResult run();

private:
  /// A run being recorded: its rows, their numbering and the next sample time. The run and the
  /// runs forked from it each have one.
  struct Recording {
    RunResult* run;
    int step = 0;
    long nextSample = 1;
  };
  /// The first crossing in a step: the stroke or the bottom stop of a free piston, a body's
  /// contact with the ground (kind None: a witness changed sign and back within the step).
  struct Crossing {
    enum Kind { None, FullStroke, BottomStop, Ground } kind = None;
    double time = 0;
    std::size_t contact = 0;  ///< which, for Ground (AssembledSystem::contacts)
  };

  void chooseIntegrator();
  /// The integrator's operations the flight needs, on Simbody's integrator or the direct one.
  void initializeAt(const State& state);
  Snapshot currentSnapshot() const;
  /// The locked piston's stop reaction at an instant (piston_stops.hpp), N.
  double reactionAt(const Snapshot& instant);
  const State& pattern() const;
  bool pistonLocked() const;
  /// A row between the steps' snapshots, its tension and rateless columns the equations' own at
  /// its instant (Simbody's realization, or the direct solver's equations).
  void interpolateInto(const Snapshot& from, const Snapshot& to, double t, Snapshot& row);
  void start();
  void add(Recording& r, const Snapshot& snap) const;
  void sampleUpTo(Recording& r, const Snapshot& next, double until);
  void noteTurnBack(const Snapshot& from, const Snapshot& to);
  void noteLeastSpeed(const Snapshot& from, const Snapshot& to);
  /// A body's origin height in Ground, m, and its vertical velocity, m/s: its slide and its parents'.
  double originHeight(const Snapshot& snap, std::size_t body) const;
  double originHeightBetween(const Snapshot& from, const Snapshot& to, std::size_t body, double t) const;
  double verticalVelocity(const Snapshot& snap, std::size_t body) const;
  /// A contact point's height above the plane at z = plane, m.
  double clearance(const Snapshot& snap, std::size_t contact, double plane) const;
  Crossing firstCrossing(const Snapshot& advanced, std::optional<double> plane) const;
  /// Whether the step to `advanced` carries a crossing firstCrossing() looks for (a witness
  /// that changed sign): what a Simbody integrator reports as an event trigger.
  bool carriesCrossing(const Snapshot& advanced) const;
  State stateAt(const Snapshot& advanced, double time) const;
  Snapshot eventAt(const Snapshot& advanced, double time) const;
  void forkAtGround(const Snapshot& advanced, long pass);
  /// Handles the step's event; true when the run ends there.
  bool handleEvent(const Snapshot& advanced, long pass);
  void lockAt(const Snapshot& event, const State& atEvent, bool atStroke);
  /// Frees a piston on its bottom stop once the gas would lift it; true when it did.
  bool releaseFromBottomStop(const Snapshot& advanced);
  void recordImpact(RunResult& r, const Snapshot& event, const Crossing& crossing) const;
  RunResult::Drift driftAt(const Snapshot& event) const;
  void conclude(RunResult& r, std::optional<RunResult::Stall> turned, bool bottomStop, long passes) const;
  void reportIterationLimit();
  /// The landing (analytic/detail/landing.hpp states its physics, which this follows on the
  /// model): at first contact of the ground reference with a pad, the lines are cut (the
  /// pulleys' coupling disabled) and the pad begins to push.
  void beginLanding(const State& atContact);
  /// One step of the landing: its events located on the dense output (the piston's stops, the
  /// payload's first stop on a honeycomb, bottoming, leaving and meeting the ground, the vent's
  /// burst), its rows and the recorder's stretch; true when the landing ends.
  bool landingStep(const Snapshot& advanced);
  /// A crushing payload on a fresh honeycomb that an impulse left moving up (or stopped).
  bool thrownUp(const State& state) const;
  bool heldAtRest(State& state, double at);
  /// After a lock in the landing: spends the plateau of a honeycomb the lock threw the payload
  /// up from, re-initializing the integrator; true when that leaves it at rest (the landing ends).
  bool spendPlateauIfThrownUp(const State& locked, double at);
  /// The payload on the dense output at t for the recorder, from a realized state.
  LandingRecorder::Kinematics landingAt(const Snapshot& advanced, double t) const;
  /// The realized state at t in the step to `advanced`, in the scratch state (valid until the
  /// next call): the landing's many evaluations copy no State.
  const State& landingStateAt(const Snapshot& advanced, double t) const;
  void endLanding(const char* endedBy);

  const AssembledSystem& sys_;
  const Sampler& sampler_;
  const SimbodyForks& forks_;
  const multibody::SliderEquations* equations_;
  RunResult run_;
  std::unique_ptr<Integrator> integrator_;
  std::unique_ptr<multibody::DirectIntegrator> direct_;  ///< instead of integrator_, where the model allows
  bool implicit_ = false;
  const double maxTime_, stroke_, interval_;
  const std::optional<double> plane_;  ///< z of the ground in Ground, m, with an activation height
  std::optional<double> forkedPlane_;  ///< the forked run's ground
  bool forkPending_ = false;
  Recording recording_{&run_};
  Snapshot previous_, sample_;
  double initialKineticEnergy_ = 0, impactWork_ = 0;
  bool onBottomStop_ = false;
  std::optional<RunResult::Stall> turnedBack_;
  std::size_t pistonCoordinate_, payloadCoordinate_;
  long pass_ = 0;
  const multibody::PadContactForce* pad_;
  bool landing_ = false, pistonHeldShut_ = false;
  bool linesTaut_ = false;             ///< in the landing: a kept canopy's lines pulling
  double gapAtSlack_ = 0, gapSign_ = 1;  ///< the pulleys' Σ c·q where they went slack, and its sense
  /// m, a spent honeycomb's crushed cells' end (PadState::crushedTo): the engine's, not the
  /// state's (an auxiliary state more would change the integrator's error norm).
  double crushedTo_ = 0;
  void spendPlateau(State& state) {
    crushedTo_ = pad_->crush(state);
    pad_->spendPlateau(state);
  }
  /// The pulleys' Σ c·q (constant while the line is taut) and its second derivative (state at
  /// Acceleration).
  double pulleyGap(const State& state) const;
  double pulleyGapAcceleration(const State& state) const;
  /// The kept canopy's lines go slack at `state`: the pulleys' coupling disabled.
  void slackenAt(State& state);
  double endTime_;  ///< max_time, or the landing's end once it begins
  std::optional<LandingRecorder> recorder_;
  mutable State scratch_;
  mutable Snapshot scratchSnapshot_;
};

Integration::Integration(const AssembledSystem& system, const Sampler& sampler, const multibody::SliderEquations* direct,
                         const SimbodyForks& forks)
    : sys_(system), sampler_(sampler), forks_(forks), equations_(direct),
      run_(beginRun(system.scenario(), system.physics(), "simbody", Formulation::Consistent)),
      maxTime_(system.scenario().simulation.maxTime), stroke_(system.scenario().retractor.stroke),
      interval_(system.settings().outputInterval),
      plane_(system.scenario().simulation.activationHeight
                 ? std::optional<double>(system.planeBelowReference(*system.scenario().simulation.activationHeight))
                 : std::nullopt),
      pistonCoordinate_(system.pistonIndex()), payloadCoordinate_(system.payloadIndex()), pad_(system.pad()),
      endTime_(maxTime_) {
  run_.terminalVelocity = sys_.terminalVelocity();
  run_.extensionChannels = sys_.extensionChannels();
  for (const multibody::ColumnSource& column : sys_.columns()) run_.declaredColumns.push_back(column.column);
  if (interval_ > 0 && maxTime_ / interval_ > kMaxHistoryRows)
    throw std::invalid_argument("an output interval of " + std::to_string(interval_) +
                                " s over max_time would write more than a million history rows");
  const std::optional<double>& activationHeight = sys_.scenario().simulation.activationHeight;
  if (forks_.atGround && forks_.groundHeight && !(activationHeight && *activationHeight > *forks_.groundHeight))
    throw std::invalid_argument("a run forked at a ground needs an activation height beyond that ground");
  if (forks_.groundHeight) forkedPlane_ = sys_.planeBelowReference(*forks_.groundHeight);
}

void Integration::chooseIntegrator() {
  // Runge–Kutta–Fehlberg (order 5) takes the fewest realizations on this smooth problem, and
  // realizations are what a run costs.
  using Choice = SimbodySettings::Integrator;
  const SimbodySettings& settings = sys_.settings();
  if (equations_) {
    // Steps capped as Simbody's are when rows are sampled (the quintic rows' accuracy).
    const double cap = interval_ > 0 ? settings.maxStepWhenSampling : 0.0;
    // An accuracy asked for beyond the direct solver's own tolerance tightens it too. Stiff
    // models (elastic lines, springs) on Radau IIA.
    const bool stiff = sys_.stiff();
    const double tolerance = std::min(settings.directTolerance, stiff ? settings.bdfAccuracy : settings.accuracy);
    direct_ =
        std::make_unique<multibody::DirectIntegrator>(sys_, *equations_, tolerance, 1e-2 * tolerance, cap, stiff);
    forkPending_ = forks_.atGround && forks_.groundHeight;
    run_.integrator = stiff ? "direct solver, Radau IIA" : "direct solver, Dormand-Prince";
    return;
  }
  implicit_ = settings.integrator == Choice::CPodesBdf || (settings.integrator == Choice::Automatic && sys_.stiff());
  run_.integrator = implicit_ ? "Simbody's CPodes BDF" : "Simbody's Runge-Kutta-Fehlberg";
  if (implicit_)
    integrator_ = std::make_unique<CPodesIntegrator>(sys_.system(), CPodes::BDF, CPodes::Newton);
  else
    integrator_ = std::make_unique<RungeKuttaFeldbergIntegrator>(sys_.system());
  const double accuracy = implicit_ ? settings.bdfAccuracy : settings.accuracy;
  integrator_->setAccuracy(accuracy);
  integrator_->setConstraintTolerance(accuracy);
  integrator_->setFinalTime(maxTime_);
  // Sampled rows are interpolated within steps (numerics/dense_output.hpp); the velocities' quintic
  // error grows as the fifth power of the step, so capping it keeps the rows' energy ledger
  // within 4e-7 of the gas work at Tustin (uncapped: 2e-6). Unsampled runs need no cap.
  if (interval_ > 0 && settings.maxStepWhenSampling > 0) integrator_->setMaximumStepSize(settings.maxStepWhenSampling);
  // Control comes back after every internal step; output samples in between come from the
  // dense output (a TimeStepper would cut every step at every sample time, and the
  // integrator's own interpolation copies a whole State per sample).
  integrator_->setReturnEveryInternalStep(true);
  // CPodes (BDF) finds a witness's root itself and ends the step there, so on it the run with
  // the ground takes a shorter last step than the run past it: no fork to the last bit.
  forkPending_ = forks_.atGround && forks_.groundHeight && !implicit_;
}

void Integration::initializeAt(const State& state) {
  if (direct_)
    direct_->initialize(state);
  else
    integrator_->initialize(state);
}

Snapshot Integration::currentSnapshot() const {
  return direct_ ? direct_->snapshot() : sampler_.capture(integrator_->getState());
}

double Integration::reactionAt(const Snapshot& instant) {
  if (direct_) return direct_->stopReaction(instant);
  // The integrator's own state at its step's end; a state made from the dense output elsewhere.
  if (instant.time == integrator_->getAdvancedState().getTime()) return stopReaction(sys_, integrator_->getAdvancedState());
  return stopReaction(sys_, sampler_.stateFrom(instant, pattern()));
}

const State& Integration::pattern() const { return direct_ ? direct_->pattern() : integrator_->getAdvancedState(); }

bool Integration::pistonLocked() const {
  return direct_ ? direct_->pistonLocked() : sys_.piston().isLocked(integrator_->getAdvancedState());
}

void Integration::interpolateInto(const Snapshot& from, const Snapshot& to, double t, Snapshot& row) {
  sampler_.interpolateInto(from, to, t, pattern(), row, !direct_);
  if (direct_ && sampler_.rowsNeedEquations()) direct_->complete(row);
}

void Integration::start() {
  State start = sys_.initialState();
  sys_.system().realize(start, Stage::Acceleration);
  // A gas too weak to lift the piston leaves it on its bottom stop from the start.
  onBottomStop_ = sys_.piston().getOneUDot(start, MobilizerUIndex(0)) < 0;
  if (onBottomStop_) {
    sys_.piston().lockAt(start, 0.0, Motion::Position);
    sys_.system().realize(start, Stage::Velocity);
  }
  initializeAt(start);
  previous_ = currentSnapshot();
  initialKineticEnergy_ = sampler_.kineticEnergy(previous_);
  // The sampled rows up to max_time, bounded (a row is a few hundred bytes), so that the
  // history is not copied as it grows: reallocation was an eighth of a 1 ms-row run.
  if (interval_ > 0) run_.history.reserve(static_cast<std::size_t>(std::min(maxTime_ / interval_, 2.0e4)) + 64);
  run_.history.push_back(sampler_.toStation(previous_, 0, 0.0, initialKineticEnergy_));
  run_.endReason = EndReason::MaxTime;
}

void Integration::add(Recording& r, const Snapshot& snap) const {
  r.run->history.push_back(sampler_.toStation(snap, ++r.step, r.run->history.back().time, initialKineticEnergy_));
  // In the landing the lines are cut or slack, or a kept canopy's pull, from its state.
  if (landing_) {
    double tension = 0;
    if (linesTaut_) {
      const State state = sampler_.stateFrom(snap, integrator_->getAdvancedState());
      sys_.system().realize(state, Stage::Acceleration);
      tension = sampler_.tensionFromMultiplier(state);
    }
    r.run->history.back().lineTension = tension;
  }
}

void Integration::sampleUpTo(Recording& r, const Snapshot& next, double until) {
  if (interval_ <= 0) return;
  for (double t = static_cast<double>(r.nextSample) * interval_; t < until - 1e-12 && t <= endTime_;
       t = static_cast<double>(++r.nextSample) * interval_) {
    interpolateInto(previous_, next, t, sample_);
    add(r, sample_);
  }
}

/// The piston stalls when it stops advancing short of the stroke: the first time its velocity
/// relative to the cylinder turns from retraction back into the cylinder, located on the dense
/// output. The run goes on (the piston falls back); if it never reaches the stroke after that,
/// that is the verdict, with this instant's evidence.
void Integration::noteTurnBack(const Snapshot& from, const Snapshot& to) {
  const numerics::Kinematic& a = from.coordinates[pistonCoordinate_];
  const numerics::Kinematic& b = to.coordinates[pistonCoordinate_];
  if (turnedBack_ || from.pistonLocked || to.pistonLocked || !(a.rate > 0 && b.rate <= 0) || b.value >= stroke_) return;
  const double at = util::bisectTime(from.time, to.time, [&](double t) {
    return numerics::interpolateQuintic(from.time, a, to.time, b, t).rate > 0;
  });
  Snapshot instant;
  interpolateInto(from, to, at, instant);
  const Station row = sampler_.toStation(instant, 0, 0.0, 0.0);
  turnedBack_ = stallAt(row, row.motion.pistonDisplacement, sys_.scenario(),
                        "the piston's velocity relative to the cylinder turned back into the cylinder short of "
                        "the stroke, and the piston did not reach the stroke afterwards");
}

/// The payload's least speed inside each step, on the dense output.
void Integration::noteLeastSpeed(const Snapshot& from, const Snapshot& to) {
  const numerics::Kinematic& a = from.coordinates[payloadCoordinate_];
  const numerics::Kinematic& b = to.coordinates[payloadCoordinate_];
  const auto at = [&](double t) { return numerics::interpolateQuintic(from.time, a, to.time, b, t); };
  if (const auto least = numerics::timeOfLeastSpeed(from.time, a, to.time, b, at))
    run_.noteLeastPayloadSpeed({*least, std::abs(at(*least).rate), -at(*least).value});
}

double Integration::originHeight(const Snapshot& snap, std::size_t body) const {
  const auto& bodies = sys_.bodies();
  double height = bodies[body].startHeight;
  for (int i = static_cast<int>(body); i >= 0; i = bodies[static_cast<std::size_t>(i)].parent)
    height += snap.coordinates[static_cast<std::size_t>(i)].value * bodies[static_cast<std::size_t>(i)].axis[2];
  return height;
}

double Integration::originHeightBetween(const Snapshot& from, const Snapshot& to, std::size_t body, double t) const {
  const auto& bodies = sys_.bodies();
  double height = bodies[body].startHeight;
  for (int i = static_cast<int>(body); i >= 0; i = bodies[static_cast<std::size_t>(i)].parent) {
    const auto k = static_cast<std::size_t>(i);
    height += numerics::interpolateQuintic(from.time, from.coordinates[k], to.time, to.coordinates[k], t).value *
              bodies[k].axis[2];
  }
  return height;
}

double Integration::verticalVelocity(const Snapshot& snap, std::size_t body) const {
  const auto& bodies = sys_.bodies();
  double velocity = 0;
  for (int i = static_cast<int>(body); i >= 0; i = bodies[static_cast<std::size_t>(i)].parent)
    velocity += snap.coordinates[static_cast<std::size_t>(i)].rate * bodies[static_cast<std::size_t>(i)].axis[2];
  return velocity;
}

double Integration::clearance(const Snapshot& snap, std::size_t contact, double plane) const {
  const GroundContactForce& c = *sys_.contacts()[contact];
  return c.pointHeight(originHeight(snap, sys_.indexOfBody(c.body()))) - plane;
}

/// The first crossing in the step from previous_ to `advanced`, located on the dense output to
/// double precision in time: the stroke and the bottom stop of a free piston, and a contact
/// point's reaching the plane at z = *plane if there is one.
Integration::Crossing Integration::firstCrossing(const Snapshot& advanced, std::optional<double> plane) const {
  std::vector<std::pair<Crossing, std::function<bool(double)>>> candidates;  // with "not yet" at t
  const bool pistonFree = !pistonLocked();
  const double pistonAtEnd = advanced.coordinates[pistonCoordinate_].value;
  const auto piston = [&](double t) {
    return numerics::interpolateQuintic(previous_.time, previous_.coordinates[pistonCoordinate_], advanced.time,
                                        advanced.coordinates[pistonCoordinate_], t)
        .value;
  };
  if (pistonFree && pistonAtEnd >= stroke_)
    candidates.push_back({{Crossing::FullStroke, 0, 0}, [&](double t) { return piston(t) - stroke_ < 0; }});
  if (pistonFree && pistonAtEnd < 0)
    candidates.push_back({{Crossing::BottomStop, 0, 0}, [&](double t) { return -(piston(t) - 0) < 0; }});
  for (std::size_t c = 0; plane && c < sys_.contacts().size(); ++c) {
    if (clearance(advanced, c, *plane) > 0) continue;
    const GroundContactForce* contact = sys_.contacts()[c];
    const std::size_t body = sys_.indexOfBody(contact->body());
    candidates.push_back({{Crossing::Ground, 0, c}, [this, &advanced, contact, body, p = *plane](double t) {
                            return contact->pointHeight(originHeightBetween(previous_, advanced, body, t)) - p > 0;
                          }});
  }
  Crossing first;
  if (candidates.empty()) return first;
  first = {candidates.front().first.kind, advanced.time, candidates.front().first.contact};
  for (const auto& [crossing, notYet] : candidates) {
    const double at = util::bisectTime(previous_.time, advanced.time, notYet);
    if (at <= first.time) first = {crossing.kind, at, crossing.contact};
  }
  return first;
}

bool Integration::carriesCrossing(const Snapshot& advanced) const {
  const double piston = advanced.coordinates[pistonCoordinate_].value;
  if (!pistonLocked() && (piston >= stroke_ || piston < 0)) return true;
  for (std::size_t c = 0; plane_ && c < sys_.contacts().size(); ++c)
    if (clearance(advanced, c, *plane_) <= 0) return true;
  return false;
}

/// The event's state from the dense output, realized: its accelerations and line tension are
/// then the equations' own at that state, not the interpolant's, whose accelerations are the
/// least accurate thing it carries.
State Integration::stateAt(const Snapshot& advanced, double time) const {
  return sampler_.stateFrom(sampler_.interpolate(previous_, advanced, time, pattern(), false), pattern());
}

Snapshot Integration::eventAt(const Snapshot& advanced, double time) const {
  Snapshot event = sampler_.capture(stateAt(advanced, time));
  event.impactWork = impactWork_;
  return event;
}

/// The impact: the ground reference's speed at the first contact, and which body made it.
void Integration::recordImpact(RunResult& r, const Snapshot& event, const Crossing& crossing) const {
  const GroundContactForce& contact = *sys_.contacts()[crossing.contact];
  const std::size_t body = sys_.indexOfBody(contact.body());
  r.impact = RunResult::Impact{event.time, std::abs(verticalVelocity(event, sys_.groundReferenceIndex())),
                               r.lock ? ImpactPhase::AfterStroke : ImpactPhase::Retracting, contact.bodyName(),
                               std::abs(verticalVelocity(event, body)), sys_.bodies()[sys_.groundReferenceIndex()].name,
                               sys_.isCanopy(body)};
  r.endReason = EndReason::Touchdown;
  if (sys_.planar()) r.drift = driftAt(event);
}

/// The payload's drift and the line's swing at a snapshot, and the tip-over margin there: the
/// work to tip the payload over its downwind base edge, W·(√(b² + h²) − h), less the kinetic
/// energy of its rotation about that edge once the edge stops, ½·I_e·ω², with
/// ω = (m·u·h + I_cg·θ̇)/I_e and I_e = I_cg + m·(b² + h²) (angular momentum about the edge kept
/// through the impact; θ̇ = 0: the point-mass payload has no attitude of its own; the canopy's
/// pull after contact ignored).
RunResult::Drift Integration::driftAt(const Snapshot& event) const {
  RunResult::Drift drift;
  const std::size_t lower = sys_.lineLower(), upper = sys_.lineUpper();
  const Vec3 velocity = sys_.velocityOf(event.coordinates, lower);
  const Vec3 r = sys_.originOf(event.coordinates, upper) - sys_.originOf(event.coordinates, lower);
  const Vec3 v = sys_.velocityOf(event.coordinates, upper) - velocity;
  drift.horizontalSpeed = velocity[0];
  drift.verticalSpeed = -velocity[2];
  drift.swingAngle = std::atan2(r[0], r[2]);
  drift.swingRate = (r[2] * v[0] - r[0] * v[2]) / (r[0] * r[0] + r[2] * r[2]);
  drift.distance = sys_.originOf(event.coordinates, lower)[0] - sys_.bodies()[lower].startPosition[0];
  const Scenario::Payload& payload = sys_.scenario().payload;
  if (payload.baseHalfWidth > 0 && payload.cgHeight > 0) {
    const double b = payload.baseHalfWidth, h = payload.cgHeight, inertia = payload.pitchInertia;
    const double mass = sys_.physics().payloadMass() + sys_.physics().pistonMass();
    const double weight = payload.suspendedWeight;
    const double edgeInertia = inertia + mass * (b * b + h * h);
    const double omega = mass * std::abs(drift.horizontalSpeed) * h / edgeInertia;
    drift.tipOverMargin = weight * (std::sqrt(b * b + h * h) - h) - 0.5 * edgeInertia * omega * omega;
  }
  return drift;
}

/// A forked run to its ground ends in this step if a body reaches that ground first: as the
/// run with that ground would, whose witness would have stopped the integrator here.
void Integration::forkAtGround(const Snapshot& advanced, long pass) {
  bool reaches = false;
  for (std::size_t c = 0; c < sys_.contacts().size(); ++c)
    reaches = reaches || (clearance(previous_, c, *forkedPlane_) > 0 && clearance(advanced, c, *forkedPlane_) <= 0);
  if (!reaches) return;
  const Crossing first = firstCrossing(advanced, forkedPlane_);
  if (first.kind != Crossing::Ground) return;
  RunResult own = run_;
  Recording forked = recording_;
  forked.run = &own;
  const Snapshot event = eventAt(advanced, first.time);
  sampleUpTo(forked, advanced, event.time);
  add(forked, event);
  recordImpact(own, event, first);
  own.integratorSteps = pass;
  conclude(own, turnedBack_, onBottomStop_, pass);
  *forks_.atGround = std::move(own);
  forkPending_ = false;
}

/// The piston hits a stop: locked there by an inelastic impulse (piston_stops.hpp), the run
/// goes on from the locked state.
void Integration::lockAt(const Snapshot& event, const State& atEvent, bool atStroke) {
  const double speedBefore = -sys_.payload().getOneU(atEvent, MobilizerUIndex(0));
  const double energyBefore = sys_.system().calcKineticEnergy(atEvent);
  const State locked = lockPiston(sys_, atEvent, atStroke ? stroke_ : 0.0);
  const double energyLoss = energyBefore - sys_.system().calcKineticEnergy(locked);
  impactWork_ -= energyLoss;
  if (atStroke && !landing_)  // a lock in the landing is the landing's: the flight's lock is the run's
    run_.lock = RunResult::Lock{event.time, speedBefore, -sys_.payload().getOneU(locked, MobilizerUIndex(0)), energyLoss};
  else if (!atStroke)
    onBottomStop_ = true;
  initializeAt(locked);
  previous_ = sampler_.capture(locked);
  previous_.impactWork = impactWork_;
  add(recording_, previous_);
}

bool Integration::handleEvent(const Snapshot& advanced, long pass) {
  const Crossing crossing = firstCrossing(advanced, plane_);
  if (crossing.kind == Crossing::None) {  // a witness changed sign and back within the step: nothing to do
    sampleUpTo(recording_, advanced, advanced.time);
    previous_ = advanced;
    return false;
  }
  const State atEvent = stateAt(advanced, crossing.time);
  Snapshot event = sampler_.capture(atEvent);
  event.impactWork = impactWork_;
  sampleUpTo(recording_, advanced, event.time);
  add(recording_, event);
  const bool lockAtStroke = crossing.kind == Crossing::FullStroke && plane_;
  if (lockAtStroke && forks_.atFullStroke) {  // where the run without a ground ends
    *forks_.atFullStroke = run_;
    forks_.atFullStroke->endReason = EndReason::FullStroke;
    forks_.atFullStroke->integratorSteps = pass;
  }
  if (lockAtStroke || crossing.kind == Crossing::BottomStop) {
    lockAt(event, atEvent, lockAtStroke);
    return false;
  }
  if (crossing.kind == Crossing::FullStroke) {
    run_.endReason = EndReason::FullStroke;
    return true;
  }
  recordImpact(run_, event, crossing);
  if (!pad_ || sys_.contacts()[crossing.contact]->body().getMobilizedBodyIndex() != pad_->body().getMobilizedBodyIndex())
    return true;
  beginLanding(atEvent);
  return false;
}

/// On its bottom stop the piston stays while the stop pushes; once the gas would lift it (the
/// stop would have to pull), it is released, at the reaction's zero between steps, found by
/// bisection on states from the dense output (the reaction is not linear in time: a valve
/// still opening makes it fall as a cubic).
bool Integration::releaseFromBottomStop(const Snapshot& advanced) {
  if (!onBottomStop_ || pistonHeldShut_ || !(reactionAt(advanced) < 0)) return false;
  const State& pattern = this->pattern();
  const double release = util::bisectBracket(
      previous_.time, advanced.time,
      [&](double t) { return reactionAt(sampler_.interpolate(previous_, advanced, t, pattern, false)) > 0; }, 60,
      [](double t) { return 1e-14 * (1 + t); });
  const Snapshot atRelease = sampler_.interpolate(previous_, advanced, release, pattern, false);
  sampleUpTo(recording_, advanced, release);
  State freed = sampler_.stateFrom(atRelease, pattern);
  sys_.piston().unlock(freed);
  sys_.system().realize(freed, Stage::Velocity);
  initializeAt(freed);
  onBottomStop_ = false;
  previous_ = sampler_.capture(freed);
  previous_.impactWork = impactWork_;
  return true;
}

/// Short of the stroke at the end: stalled if the piston stopped advancing (it turned back, or
/// never left its bottom stop once the valve was open), else still on its way at max_time.
void Integration::conclude(RunResult& r, std::optional<RunResult::Stall> turned, bool bottomStop, long passes) const {
  if (r.endReason == EndReason::FullStroke || r.lock) return;
  if (!turned && bottomStop) {
    // The evidence from when the valve was fully open (valve opening, if instantaneous): from
    // then on the piston had the whole gas force and still did not move.
    const double open = sys_.scenario().retractor.valveOpeningTime;
    const auto row = std::find_if(r.history.begin(), r.history.end(), [&](const Station& s) { return s.time >= open; });
    turned = stallAt(row == r.history.end() ? r.history.back() : *row, 0, sys_.scenario(),
                     "the piston stayed on its bottom stop to the end of the run: the gas never outweighed "
                     "the line's pull and its own weight");
  }
  if (turned) {
    turned->iterations = passes;
    r.stall = turned;
    if (r.endReason == EndReason::MaxTime) r.endReason = EndReason::Stalled;
  }
}

void Integration::reportIterationLimit() {
  const Station& last = run_.history.back();
  std::ostringstream why;
  why << "the " << (direct_ ? "direct solver's" : implicit_ ? "BDF" : "Runge-Kutta-Fehlberg")
      << " integrator reached only t = " << last.time
      << " s of max_time " << maxTime_ << " s: the model is too stiff or too fast for it"
      << (implicit_ ? "" : " (try --integrator bdf)");
  run_.endReason = EndReason::IterationLimit;
  run_.iterationLimit = RunResult::IterationLimit{"the Simbody engine's integrator steps", sys_.settings().maxSteps,
                                                  last.time, last.motion.pistonDisplacement, why.str()};
}

void Integration::beginLanding(const State& atContact) {
  State landed = atContact;
  linesTaut_ = sys_.scenario().landing.canopyRelease == CanopyRelease::None;
  if (!linesTaut_) sys_.couplings().front().constraint.disable(landed);
  pad_->begin(landed, -pad_->body().getBodyOriginVelocity(atContact)[2]);
  sys_.system().realize(landed, Stage::Acceleration);
  const MobilizedBody& reference = pad_->body();
  const double accelerationBefore = reference.getBodyOriginAcceleration(atContact)[2];
  // A valve that never opened: the piston stays where it is, locked (with the payload's momentum).
  if (!sys_.scenario().simulation.valveOpens) {
    pistonHeldShut_ = true;
    if (!sys_.piston().isLocked(landed)) {
      const double before = sys_.system().calcKineticEnergy(landed);
      landed = lockPiston(sys_, landed, sys_.piston().getOneQ(landed, MobilizerQIndex(0)));
      impactWork_ -= before - sys_.system().calcKineticEnergy(landed);
    }
  }
  landing_ = true;
  endTime_ = atContact.getTime() + sys_.scenario().landing.followFor;
  integrator_->setFinalTime(endTime_);
  integrator_->initialize(landed);
  previous_ = sampler_.capture(integrator_->getState());
  previous_.impactWork = impactWork_;
  add(recording_, previous_);
  recorder_.emplace(atContact.getTime(), -reference.getBodyOriginVelocity(landed)[2], sys_.scenario().environment.gravity,
                    pad_->law().usableStroke(), accelerationBefore);
}

const State& Integration::landingStateAt(const Snapshot& advanced, double t) const {
  sampler_.interpolateInto(previous_, advanced, t, integrator_->getAdvancedState(), scratchSnapshot_);
  sampler_.writeInto(scratchSnapshot_, scratch_);
  sys_.system().realize(scratch_, Stage::Acceleration);
  return scratch_;
}

double Integration::pulleyGap(const State& state) const { return sys_.couplings().front().violation(state); }

double Integration::pulleyGapAcceleration(const State& state) const {
  return sys_.couplings().front().violationAcceleration(state);
}

void Integration::slackenAt(State& state) {
  sys_.couplings().front().constraint.disable(state);
  sys_.system().realize(state, Stage::Acceleration);
  linesTaut_ = false;
  gapAtSlack_ = pulleyGap(state);
  gapSign_ = pulleyGapAcceleration(state) < 0 ? -1 : 1;
}

LandingRecorder::Kinematics Integration::landingAt(const Snapshot& advanced, double t) const {
  const State& state = landingStateAt(advanced, t);
  const MobilizedBody& body = pad_->body();
  return {pad_->crush(state), body.getBodyOriginVelocity(state)[2], body.getBodyOriginAcceleration(state)[2]};
}

void Integration::endLanding(const char* endedBy) {
  run_.landing = recorder_->finish(-run_.history.back().extensionWork.back(), endedBy);
}

bool Integration::thrownUp(const State& state) const {
  return pad_->law().kind() == LandingPad::Honeycomb && !pad_->padState(state).plateauSpent && pad_->crush(state) >= 0 &&
         pad_->body().getBodyOriginVelocity(state)[2] >= 0;
}

/// At a stop on a spent honeycomb: held there (the landing ends at rest) unless it accelerates up.
bool Integration::heldAtRest(State& state, double at) {
  sys_.system().realize(state, Stage::Acceleration);
  if (pad_->body().getBodyOriginAcceleration(state)[2] > 0) return false;
  recorder_->holdFrom(at);  // back down into a honeycomb that holds it
  endLanding("rest");
  return true;
}

bool Integration::spendPlateauIfThrownUp(const State& locked, double at) {
  State thrown = locked;
  sys_.system().realize(thrown, Stage::Velocity);
  if (!thrownUp(thrown)) return false;
  const bool stopped = pad_->body().getBodyOriginVelocity(thrown)[2] == 0;
  spendPlateau(thrown);
  if (stopped && heldAtRest(thrown, at)) return true;
  integrator_->initialize(thrown);
  previous_ = sampler_.capture(integrator_->getState());
  previous_.impactWork = impactWork_;
  return false;
}

bool Integration::landingStep(const Snapshot& advanced) {
  // The events, each a witness of the realized state positive before it; the first wins.
  enum Event { None, Piston, Release, Turn, Recontact, Kink, Contact, Vent, Slacken, Tighten } first = None;
  const double t0 = previous_.time, t1 = std::min(advanced.time, endTime_);
  double at = t1;
  scratch_ = integrator_->getAdvancedState();  // the pattern of every evaluation in this step
  PadState startPad = pad_->padState(landingStateAt(advanced, t0));
  startPad.crushedTo = crushedTo_;
  const auto watch = [&](Event e, const std::function<double(const State&)>& witness) {
    if (!(witness(landingStateAt(advanced, t0)) > 0) || witness(landingStateAt(advanced, t1)) > 0) return;
    const double when = util::bisectTime(t0, t1, [&](double t) { return witness(landingStateAt(advanced, t)) > 0; });
    if (when < at || (first == None && when <= at)) first = e, at = when;
  };
  const Crossing piston = firstCrossing(advanced, std::nullopt);
  if (piston.kind == Crossing::FullStroke || piston.kind == Crossing::BottomStop) first = Piston, at = std::min(piston.time, t1);
  const double usable = pad_->law().usableStroke();
  const MobilizedBody& body = pad_->body();
  // On its bottom stop (not a valve that never opened), the piston leaves it where the gas would
  // lift it: the stop would have to pull.
  if (onBottomStop_ && !pistonHeldShut_) watch(Release, [&](const State& s) { return stopReaction(sys_, s); });
  const bool honeycomb = pad_->law().kind() == LandingPad::Honeycomb;
  if (honeycomb && !startPad.plateauSpent) watch(Turn, [&](const State& s) { return -body.getBodyOriginVelocity(s)[2]; });
  if (pad_->law().mayMeetFreshCells(startPad))
    watch(Recontact, [&](const State& s) { return LandingPadLaw::freshCellsWitness(pad_->crush(s), startPad); });
  watch(Kink, [&](const State& s) { return usable - pad_->crush(s); });
  watch(Kink, [&](const State& s) { return pad_->crush(s) - usable; });
  watch(Contact, [&](const State& s) { return pad_->crush(s); });
  watch(Contact, [&](const State& s) { return -pad_->crush(s); });
  const bool kept = sys_.scenario().landing.canopyRelease == CanopyRelease::None;
  if (linesTaut_) watch(Slacken, [&](const State& s) { return sampler_.tensionFromMultiplier(s); });
  if (kept && !linesTaut_) watch(Tighten, [&](const State& s) { return gapSign_ * (pulleyGap(s) - gapAtSlack_); });
  if (pad_->law().ventMayBurst(startPad))
    watch(Vent, [&](const State& s) { return -pad_->law().ventBurstWitness(pad_->crush(s), pad_->padState(s)); });

  const auto dense = [&](double t) { return landingAt(advanced, t); };
  if (const std::optional<double> rest = recorder_->addStretch(t0, at, dense)) {
    sampleUpTo(recording_, advanced, *rest);
    add(recording_, eventAt(advanced, *rest));
    endLanding("rest");
    return true;
  }
  sampleUpTo(recording_, advanced, at);
  if (first == None) {
    if (t1 >= endTime_) {
      if (run_.history.back().time < t1) add(recording_, eventAt(advanced, t1));
      endLanding("follow_for");
      return true;
    }
    if (interval_ <= 0) add(recording_, advanced);
    previous_ = advanced;
    return false;
  }
  State next = stateAt(advanced, at);
  const Snapshot event = eventAt(advanced, at);
  add(recording_, event);
  switch (first) {
    case Piston: {
      lockAt(event, next, piston.kind == Crossing::FullStroke);  // re-initializes the integrator
      return spendPlateauIfThrownUp(integrator_->getState(), at);
    }
    case Recontact: pad_->resumePlateau(next); break;
    case Turn: {
      spendPlateau(next);
      if (heldAtRest(next, at)) return true;
      break;
    }
    case Vent: pad_->openVent(next); break;
    case Release: {
      sys_.piston().unlock(next);
      onBottomStop_ = false;
      break;
    }
    case Slacken: slackenAt(next); break;
    case Tighten: {  // the line jerks taut: an inelastic impulse along it
      sys_.couplings().front().constraint.enable(next);
      sys_.system().realize(next, Stage::Velocity);
      const double before = sys_.system().calcKineticEnergy(next);
      next = projectOntoConstraints(sys_, next);
      impactWork_ -= before - sys_.system().calcKineticEnergy(next);
      linesTaut_ = true;
      sys_.system().realize(next, Stage::Acceleration);
      if (sampler_.tensionFromMultiplier(next) < 0) slackenAt(next);  // and pulls apart at once
      Snapshot jumped = sampler_.capture(next);
      jumped.impactWork = impactWork_;
      add(recording_, jumped);  // the jump in speed shows
      if (thrownUp(next)) {
        const bool stopped = pad_->body().getBodyOriginVelocity(next)[2] == 0;
        spendPlateau(next);
        if (stopped && heldAtRest(next, at)) return true;
      }
      break;
    }
    default: break;
  }
  if (at >= endTime_) {
    endLanding("follow_for");
    return true;
  }
  sys_.system().realize(next, Stage::Acceleration);
  integrator_->initialize(next);
  previous_ = sampler_.capture(integrator_->getState());
  previous_.impactWork = impactWork_;
  return false;
}

/// Each pass is one internal step; the budget guards against an integrator held to tiny steps
/// (a model too stiff for it), which would otherwise run for hours.
RunResult Integration::run() {
  chooseIntegrator();
  start();
  bool finished = false;
  for (; pass_ < sys_.settings().maxSteps && !finished; ++pass_) {
    Integrator::SuccessfulStepStatus status = Integrator::TimeHasAdvanced;
    Snapshot advanced;
    if (direct_) {
      // The direct solver does not stop at witnesses: a step that carries a crossing is the event's.
      if (direct_->step(endTime_)) status = Integrator::EndOfSimulation;
      advanced = direct_->snapshot();
      if (carriesCrossing(advanced)) status = Integrator::ReachedEventTrigger;
    } else {
      status = integrator_->stepTo(endTime_, Infinity);
      if (status == Integrator::StartOfContinuousInterval) continue;
      advanced = sampler_.capture(integrator_->getAdvancedState());
    }
    if (sys_.settings().progress) sys_.settings().progress(advanced.time, endTime_);
    advanced.impactWork = impactWork_;
    if (landing_) {
      if (landingStep(advanced)) {
        finished = true;
        break;
      }
      continue;
    }
    noteTurnBack(previous_, advanced);
    noteLeastSpeed(previous_, advanced);
    if (forkPending_) forkAtGround(advanced, pass_);
    if (status == Integrator::ReachedEventTrigger) {
      if (handleEvent(advanced, pass_)) {
        finished = true;
        break;
      }
      continue;
    }
    if (releaseFromBottomStop(advanced)) continue;
    sampleUpTo(recording_, advanced, advanced.time);
    const bool last = status == Integrator::EndOfSimulation || advanced.time >= maxTime_;
    if ((interval_ <= 0 || last) && advanced.time > run_.history.back().time) add(recording_, advanced);
    if (last) finished = true;
    previous_ = advanced;
    if (direct_) direct_->continueFrom(previous_);
  }
  run_.integratorSteps = pass_;
  if (!finished) {
    reportIterationLimit();
    return std::move(run_);
  }
  conclude(run_, turnedBack_, onBottomStop_, pass_);
  return std::move(run_);
}

}  // namespace

RunResult SimbodyEngine::run(const SimbodyForks& forks) const {
  return Integration(system_->assembled, system_->sampler, system_->direct ? &*system_->direct : nullptr, forks).run();
}

double SimbodyEngine::terminalVelocity() const { return system_->assembled.terminalVelocity(); }

std::vector<std::string> modelExtensions(const Scenario& scenario, const ModelDescription& model) {
  std::vector<std::string> extensions;
  // By role: the payload, the piston and one canopy are the three masses; more canopies are a
  // cluster, any other link a body of its own.
  std::vector<std::string> canopies, others;
  for (const auto& force : model.forces)
    if (const multibody::ForceType* type = multibody::findForceType(force.type); type && type->actsOnCanopy)
      canopies.push_back(force.link);
  for (const auto& link : model.links)
    if (link.name != model.roleLink(Role::Payload) && link.name != model.roleLink(Role::Piston) &&
        std::find(canopies.begin(), canopies.end(), link.name) == canopies.end())
      others.push_back(link.name);
  const auto listed = [](const std::vector<std::string>& names) {
    std::string text;
    for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
    return text;
  };
  if (canopies.size() > 1)
    extensions.push_back("a cluster of " + std::to_string(canopies.size()) + " canopies (" + listed(canopies) + ")");
  if (!others.empty())
    extensions.push_back(std::to_string(others.size()) + (others.size() == 1 ? " body" : " bodies") +
                         " besides the three masses (" + listed(others) + ")");
  // Each type says whether it belongs to the three-mass model (the analytic engines have those
  // too) and, if not, what it adds.
  for (const auto& force : model.forces) {
    const multibody::ForceType* type = multibody::findForceType(force.type);
    if (!type || type->threeMassModel) continue;
    extensions.push_back(type->describe ? type->describe(scenario, model, force) : "a " + force.type + " force element");
  }
  for (const ScenarioExtension& extension : beyondThreeMassModel(scenario)) extensions.push_back(extension.description);
  return extensions;
}

std::optional<SimbodySettings::Integrator> integratorNamed(const std::string& word) {
  using Choice = SimbodySettings::Integrator;
  if (word.empty() || word == "auto") return Choice::Automatic;
  if (word == "rkf") return Choice::RungeKuttaFehlberg;
  if (word == "bdf") return Choice::CPodesBdf;
  return std::nullopt;
}

std::optional<SimbodySettings::Solver> solverNamed(const std::string& word) {
  using Solver = SimbodySettings::Solver;
  if (word.empty() || word == "auto") return Solver::Automatic;
  if (word == "direct") return Solver::Direct;
  if (word == "simbody") return Solver::Simbody;
  return std::nullopt;
}

RunResult runSimbody(const Scenario& scenario, const SimbodySettings& settings, const SimbodyForks& forks) {
  return SimbodyEngine(scenario, loadModelDescription(scenario.modelFile), settings).run(forks);
}

}  // namespace prsls
