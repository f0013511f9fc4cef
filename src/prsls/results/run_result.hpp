#pragma once
/// @file
/// What an engine produces: a time history of stations and how the run ended. Engine-neutral,
/// SI units, the seed's sign conventions (scenario.hpp).

#include <optional>
#include <string>
#include <vector>

#include "prsls/physics/three_mass_motion.hpp"
#include "prsls/scenario/scenario.hpp"
#include "prsls/scenario/units.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {


/// A column a model's force element adds to the history: its name without a unit
/// ("rest_length") and its dimension, or none for a plain number. Values are SI; the writer
/// (results/history_columns.hpp) converts them to the outputs' unit of the dimension and puts that
/// unit in the column's name ("rest_length_in").
struct DeclaredColumn {
  std::string name;
  std::optional<units::Dimension> dimension;
};

/// One output row: the state at an instant (a piston station for the analytic engine, a
/// sample for the multibody engine).
struct Station {
  int step = 0;
  double time = 0;
  double timeStep = 0;  ///< time since the previous row (0 on the first)
  double gasForce = 0;  ///< net gas force on the piston (the listing's "piston force")
  ThreeMassMotion motion;
  double pistonWork = 0;  ///< work of the net gas force (closed form)
  double lineTension = 0;
  /// The suspension lines' load at the confluence point, where a model has them apart from the
  /// retractor's line (elastic lines to a separate canopy); otherwise they carry lineTension.
  std::optional<double> suspensionTension;
  double suspensionLoad() const { return suspensionTension.value_or(lineTension); }
  double parachuteForce = 0;  ///< drag, positive upward on a descending canopy
  double retraction = 0, retractionRate = 0, retractionAcceleration = 0;  ///< L = yc + yp and derivatives
  double gasPressure = 0;          ///< absolute
  double gasTemperatureRatio = 1;  ///< T/T0
  // Energy ledger since valve opening: kinetic-energy change = the works below + residual.
  double kineticEnergy = 0;
  double gasWork = 0;
  double gravityWork = 0;
  double dragWork = 0;
  double elasticWork = 0;     ///< of elastic lines' springs: minus the change of their elastic energy
  double dampingWork = 0;     ///< of elastic lines' dampers (≤ 0)
  double frictionWork = 0;    ///< of the retractor's seal and sheave friction (≤ 0 while it retracts)
  double impactWork = 0;      ///< kinetic energy lost in the piston's lock at full stroke (≤ 0)
  /// Work of the model's extension elements, channel by channel (RunResult::extensionChannels).
  std::vector<double> extensionWork;
  /// The model's declared columns, in RunResult::declaredColumns' order, SI.
  std::vector<double> declaredValues;
  double energyResidual = 0;  ///< ΔKE − (every work above)
  bool pistonLocked = false;  ///< the piston is on its top stop, the line a fixed length
};

/// How a run ended, in one vocabulary for every engine:
///  - FullStroke: the piston reached its stroke (and, without a ground, the run ends there);
///  - MaxTime: simulation.max_time came first;
///  - Stalled: the physics keeps the piston short of the stroke (RunResult::Stall says how that
///    was established and gives the forces there);
///  - Touchdown: the payload reached the ground;
///  - IterationLimit: an iteration ran out of its budget before the physics decided
///    (RunResult::IterationLimit says which, its budget and where): a numerical verdict, never
///    a stall.
enum class EndReason { FullStroke, MaxTime, Stalled, Touchdown, IterationLimit };
enum class ImpactPhase { Retracting, AfterStroke };
const char* toString(ImpactPhase phase);
const char* toString(EndReason reason);

/// Where and when a sensor's trigger opened the valve (touchdown/trigger.hpp), in the steady
/// descent before it.
struct TriggerFiring {
  bool fired = false;        ///< the valve opened above the ground
  double openingHeight = 0;  ///< m, the payload base's height at valve opening (0 if it never fired)
  double decisionTime = 0;   ///< s, from the run's start in steady descent
  double openingTime = 0;    ///< s, from the run's start
  double reading = 0;        ///< m, the deciding reading (altimeter), the probe's length (probe)
  long samples = 0;          ///< altimeter samples taken
};

struct RunResult {
  std::string scenarioName;
  std::string engine;  ///< "analytic" or "simbody"
  Formulation formulation = Formulation::Report;
  GasProcess gasProcess = GasProcess::Adiabatic;
  double terminalVelocity = 0;
  double airDensity = 0;  ///< kg/m³, at the drop zone (the scenario's environment)
  /// The sensor's firing that set this run's activation height; absent for the ideal trigger.
  std::optional<TriggerFiring> trigger;
  double suspendedMass = 0;  ///< kg, payload and retractor (what lands)
  /// The names of the ledger channels the model's extension elements add (Station::extensionWork).
  std::vector<std::string> extensionChannels;
  /// The columns the model's force elements declare (Station::declaredValues).
  std::vector<DeclaredColumn> declaredColumns;
  /// The integrator steps a time-stepping engine took, where its rows are samples of its dense
  /// output rather than steps (the multibody engine); the summary's `steps` reports these.
  std::optional<long> integratorSteps;
  /// Which integrator took those steps, in words (the multibody engine's: its direct solver's
  /// or Simbody's); empty for the analytic engines, whose scheme the summary names.
  std::string integrator;
  std::vector<Station> history;
  EndReason endReason = EndReason::FullStroke;
  /// Set when the physics keeps the piston short of the stroke: the point where it stopped
  /// advancing (its displacement reached, the time, and the forces there) and how that was
  /// established, in words.
  struct Stall {
    double time = 0;                ///< s, when the piston stopped advancing
    double pistonDisplacement = 0;  ///< m, the farthest it got
    double targetDisplacement = 0;  ///< m, the station (or the stroke) it could not reach
    double pistonForce = 0;         ///< N, the gas's net force on the piston there
    double lineTension = 0;         ///< N, the line's load at the confluence point there
    /// N, what holds the piston back along its travel there: N times the line tension (the
    /// pulleys) and its own weight; the gas force must exceed it for the piston to advance.
    double holdingForce = 0;
    long iterations = 0;            ///< time-step trials (station schemes) or steps spent on it
    std::string establishedBy;      ///< how the engine knows, e.g. "the piston's velocity reaches zero"
  };
  std::optional<Stall> stall;

  /// Set when an iteration ran out of its budget (EndReason::IterationLimit): which, how many
  /// iterations it was allowed, and where the run stood.
  struct IterationLimit {
    std::string iteration;          ///< e.g. "the listing's time-step search at station 1"
    long budget = 0;
    double time = 0;                ///< s, of the last state reached
    double pistonDisplacement = 0;  ///< m, there
    std::string why;                ///< what the iteration was doing, in words
  };
  std::optional<IterationLimit> iterationLimit;

  /// The piston's inelastic lock at full stroke: payload speeds (positive down) just before
  /// and after, and the kinetic energy it took.
  struct Lock {
    double time = 0;
    double payloadSpeedBefore = 0, payloadSpeedAfter = 0;
    double energyLoss = 0;
  };
  std::optional<Lock> lock;

  /// The payload's least speed, located inside the step that holds it on the engine's own
  /// interpolant (rows alone miss it by up to a row's spacing); the summary takes it when it is
  /// below every row's.
  struct LeastSpeed {
    double time = 0;
    double speed = 0;  ///< m/s, positive
    double drop = 0;   ///< m the payload has dropped by then
  };
  std::optional<LeastSpeed> leastPayloadSpeed;
  /// Keeps `candidate` if it is the least so far.
  void noteLeastPayloadSpeed(const LeastSpeed& candidate) {
    if (!leastPayloadSpeed || candidate.speed < leastPayloadSpeed->speed) leastPayloadSpeed = candidate;
  }

  /// Ground contact, located within the step that crosses it: the first body's to reach the
  /// ground (the multibody engine watches every link; the analytic engines, the payload).
  struct Impact {
    double time = 0;
    double speed = 0;  ///< the ground reference's (the payload's) speed then, positive
    ImpactPhase phase = ImpactPhase::Retracting;
    std::string body = "payload";  ///< the body that touched first
    double bodySpeed = 0;          ///< its own speed, positive (the payload's: `speed`)
    std::string reference = "payload";  ///< the ground reference, whose speed `speed` is
    /// The body that touched first is a canopy: hung above the payload, it can reach the ground
    /// first only where the retraction (N × stroke) outruns its distance above the payload, a
    /// line shorter than nothing that no real system has.
    bool bodyIsCanopy = false;
  };
  std::optional<Impact> impact;

  /// A planar model's drift and swing at first contact (the payload's; the swing is the
  /// line's angle from the vertical, positive downwind).
  struct Drift {
    double horizontalSpeed = 0;  ///< m/s, downwind positive
    double verticalSpeed = 0;    ///< m/s, positive down
    double swingAngle = 0;       ///< rad
    double swingRate = 0;        ///< rad/s
    double distance = 0;         ///< m, horizontal travel from valve opening
    /// J, W·(√(b² + h²) − h) − ½·I_e·ω² (negative: it tips over); with the payload's base and
    /// centre of gravity given only.
    std::optional<double> tipOverMargin;
  };
  std::optional<Drift> drift;

  /// The landing after first contact, followed when the scenario has a pad
  /// (physics/landing_pad.hpp); its rows follow the contact's in `history`.
  struct Landing {
    double contactTime = 0;         ///< s from valve opening
    double contactSpeed = 0;        ///< m/s, the payload's, positive down
    double peakDeceleration = 0;    ///< m/s², the payload's greatest upward acceleration after contact
    double peakTime = 0;            ///< s from valve opening, when it was
    double peakLoadFactor = 0;      ///< (peak deceleration + g)/g0: what an accelerometer on the cargo reads
    /// The greatest of (acceleration + g)/g0 after SAE J211's CFC 60 filter: what a filtered
    /// accelerometer on the cargo reads.
    double peakLoadFactorFiltered = 0;
    double meanDeceleration = 0;    ///< m/s²: the contact speed over the time to the first stop
    std::optional<double> firstStopTime;  ///< s from valve opening: the payload's speed first zero
    double strokeUsed = 0;          ///< m, the pad's greatest crush
    bool bottomedOut = false;       ///< the crush went past the pad's usable stroke
    double reboundHeight = 0;       ///< m, the pad's bottom's highest above the ground after leaving it
    std::optional<double> timeToRest;  ///< s from contact: speed under 0.1 ft/s from then on for 0.1 s
    double energyAbsorbed = 0;      ///< J, taken by the pad (minus its work on the payload)
    std::string endedBy;            ///< "rest" or "follow_for"
  };
  std::optional<Landing> landing;
};

/// Two runs from one integration (the steps do not depend on where the ground is): the run that
/// stops at the scenario's activation height, and the one that goes on past the ground (to full
/// stroke, a stall or max_time). Each is the run the engine gives with and without the
/// activation height, to the last bit where the engine can fork it (toGround is empty where it
/// could not: the multibody engine on BDF, or a run that never reaches the ground).
struct GroundRuns {
  std::optional<RunResult> toGround;
  RunResult pastGround;
};

/// The rows of the flight: up to the row of first contact where a landing follows (its rows
/// after, the first at the same instant), else all.
std::size_t flightRowCount(const RunResult& run);

/// Sum of the ledger's works in `station`: gas, gravity, drag, elastic, damping, friction and impact.
double totalWork(const Station& station);

}  // namespace prsls

PRSLS_PUBLIC_END
