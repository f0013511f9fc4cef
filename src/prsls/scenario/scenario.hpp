#pragma once
/// @file
/// A validated scenario: the retractor, payload, parachute, gas and environment of one drop,
/// and how to simulate it. SI units throughout (m, kg, s, N, Pa); see units.hpp.
///
/// Sign conventions (the seed's, used by every engine and every output):
///   pistonDisplacement  y   relative to the cylinder, positive in retraction (upward);
///   payloadDisplacement yp  absolute, positive **up**;
///   confluenceDisplacement yc absolute, positive **down**;
///   retraction L = N·y = yc + yp (line shortening). All displacements are zero at valve opening.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "prsls/environment/wind.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

/// Adiabatic: p·V^k constant; isothermal: p·V constant; polytropic: p·V^n constant with
/// 1 < n ≤ k (heat flows into the expanding gas, between the other two).
enum class GasProcess { Adiabatic, Isothermal, Polytropic };
/// How the valve admits the gas: the cylinder's pressure ramped up over the opening time, or
/// the gas's flow through the valve's orifice into the cylinder (physics/valve_flow.hpp).
enum class ValveModel { PressureRamp, Orifice };
/// The canopy's apparent mass: the report's hemisphere of air, or that scaled by a porosity
/// factor (physics/parachute.hpp names its source).
enum class ApparentMassModel { Hemisphere, PorosityCorrected };
/// Report: the report's equations (7a), with the piston's relative acceleration as if absolute
/// (scenario files and the command line say `report`; `seed`, the old word, is still read).
/// Consistent: the piston's absolute acceleration ÿp + ÿ (docs/theory.md §5).
enum class Formulation { Report, Consistent };
/// The air the drop falls through: the report's constant air (14.7 psi, 0.07648 lb/ft³, or the
/// scenario's own ambient_pressure and air_density), or the U.S. Standard Atmosphere 1976 at
/// the drop zone's elevation (environment/standard_atmosphere.hpp), held over the descent.
enum class Atmosphere { Report, Standard };
/// Where the standard atmosphere's density and pressure are read: at the drop zone for the
/// whole descent (one run past the ground then serves every activation height), or at each
/// body's altitude (the canopy's drag and apparent mass, the cylinder's back pressure), which
/// the multibody engine integrates (environment/detail/air_column.hpp).
enum class DensityReference { DropZone, Altitude };
/// What decides to open the valve (touchdown/trigger.hpp).
enum class TriggerSensor { Ideal, Probe, Altimeter, None };
const char* toString(TriggerSensor sensor);
/// What the payload lands on (physics/landing_pad.hpp): nothing (the run ends at first contact,
/// as the report's does), a paper honeycomb that crushes at a plateau stress, or a vented airbag.
enum class LandingPad { None, Honeycomb, Airbag };
const char* toString(LandingPad pad);
/// What the ground is: rigid, or soil that gives (Hunt–Crossley: physics/landing_pad.hpp).
enum class LandingSurface { Rigid, Soil };
/// What becomes of the canopy when the payload touches down: its lines cut, or kept (they pull
/// while taut, go slack rather than push, and jerk taut again inelastically).
enum class CanopyRelease { AtTouchdown, None };
/// Listing: the report's linear-acceleration scheme exactly (its tolerances of 1e-5 in; order
/// about 1.5 in the piston step, because the first station starts from rest). Refined: the
/// same method with sub-stations wherever a station's time step would exceed the run's
/// nominal one and tolerances relative to the stroke, second order.
/// Adaptive: the same equations in time by Dormand–Prince with dense output (fast; for sweeps).
enum class Scheme { Listing, Refined, Adaptive };

const char* toString(GasProcess process);
const char* toString(ApparentMassModel model);
const char* toString(ValveModel model);
const char* toString(Formulation formulation);
/// The formulation a word names: "report", "consistent", or "seed" (the report's formulation by
/// its old name, deprecated); none for another word.
std::optional<Formulation> formulationNamed(const std::string& word);
/// The words formulationNamed() takes, the deprecated one last.
inline const std::vector<std::string>& formulationWords() {
  static const std::vector<std::string> words{"report", "consistent", "seed"};
  return words;
}
/// What to tell a user who said `word` for a formulation, "" unless it is a deprecated word.
std::string formulationWordNotice(const std::string& word);
const char* toString(Scheme scheme);

struct Scenario {
  std::string name;
  std::string sourceFile;  ///< where it was read from, "" if built in code
  std::string modelFile;   ///< URDF model of the multibody engine, resolved path
  /// The scenario names its model; otherwise modelFile is a bundled one, chosen by
  /// chooseBundledModel() (scenario/detail/bundled_model.hpp).
  /// The line of each dotted key in the file it was read from (for errors found after loading).
  std::map<std::string, int> keyLines;
  bool modelGiven = false;
  /// What the file says in words prsls still reads but no longer prefers, one line each
  /// ("FILE:LINE: key: ..."), for the program to pass on as warnings.
  std::vector<std::string> deprecations;
  int lineOf(const std::string& dottedKey) const {
    const auto found = keyLines.find(dottedKey);
    return found == keyLines.end() ? 0 : found->second;
  }

  struct Retractor {
    double initialGaugePressure = 0;  ///< tank pressure above ambient at valve opening
    double tankVolume = 0;
    double pistonRadius = 0;
    double stroke = 0;
    int mechanicalAdvantage = 0;  ///< N: line shortening per unit piston travel, even
    double pistonWeight = 0;      ///< piston, cross member and top pulleys
    /// Time for the valve to open fully; 0 is the report's instantaneous opening. The
    /// cylinder's pressure rises over it as physics/valve_opening.hpp says.
    double valveOpeningTime = 0;
    ValveModel valveModel = ValveModel::PressureRamp;
    double valveFlowDiameter = 0;          ///< orifice: equivalent diameter of the open valve's passage
    double valveDischargeCoefficient = 0;  ///< orifice: Cd
    double cylinderDeadVolume = 0;         ///< orifice: gas space behind the piston at y = 0
    /// Friction (physics/retractor_friction.hpp); 1 and 0 are the report's frictionless device.
    double sheaveEfficiency = 1;  ///< e: the share of a line's tension a turning sheave passes on
    double sealFriction = 0;      ///< the piston seal's running friction
    bool frictionless() const { return !(sheaveEfficiency < 1) && !(sealFriction > 0); }
  } retractor;

  struct Payload {
    double suspendedWeight = 0;  ///< payload and retractor, piston included
    /// Planar models: the payload's own drag area CD·S (m², 0: none), its pitch inertia about
    /// its centre of gravity (kg·m², for the tip-over margin), the half width of its base and
    /// the height of its centre of gravity above the base (m, for the tip-over margin), and the
    /// line's swing at valve opening from the vertical, positive downwind (rad, rad/s).
    double dragArea = 0;
    double pitchInertia = 0;
    double baseHalfWidth = 0;
    double cgHeight = 0;
    double initialSwingAngle = 0;
    double initialSwingRate = 0;
  } payload;

  struct Parachute {
    double diameter = 0;  ///< nominal
    double dragCoefficient = 0;
    ApparentMassModel apparentMass = ApparentMassModel::Hemisphere;
    double porosity = 0;      ///< effective porosity (fraction), for PorosityCorrected
    double canopyWeight = 0;  ///< the canopy's own weight (fabric); 0 in the report's model
    /// kg: the air carried along, stated explicitly (`apparent_mass: 12 lb`), which overrides
    /// the model (hemisphere or porosity-corrected); none when the model gives it.
    std::optional<double> apparentMassGiven;
    /// m, planar models: from the payload's attachment to the canopy's centre at valve opening
    /// (absent: the model's own distance).
    std::optional<double> distanceFromPayload;
  } parachute;
  /// A canopy of a cluster (`parachutes:`), on the model's link of that name.
  struct Canopy {
    std::string link;
    Parachute parachute;
  };
  /// The canopies of a cluster, each on its own link, from `parachutes:`; empty when the
  /// scenario has one canopy (`parachute:`). For a cluster, `parachute` is its equivalent single
  /// canopy as far as the scenario's words go: the same drag area (Σ CD·S, at the first canopy's
  /// CD) and the canopies' weight; its apparent mass is the canopies' sum (physics/parachute.hpp).
  std::vector<Canopy> cluster;

  /// An elastic line, for models that have a `tension_line` force element naming its section:
  /// one tension-only spring-damper, or M in series with the line's mass lumped at the nodes
  /// between them. The same keys describe the suspension lines and the riser.
  struct ElasticLine {
    double length = 0;                 ///< unstretched, end to end
    double ratedLoad = 0;              ///< of all its lines together
    double elongationAtRatedLoad = 0;  ///< strain at the rated load (fraction)
    double dampingRatio = 0;           ///< of the two sides bouncing against each other on it
    double weight = 0;                 ///< of all its lines together
    int segments = 1;                  ///< M
    /// Axial stiffness of the whole bundle, N/m.
    double stiffness() const { return ratedLoad / (elongationAtRatedLoad * length); }
  };
  /// The suspension lines: confluence point up to the canopy (section `suspension_lines`).
  std::optional<ElasticLine> suspensionLines;
  /// The riser: from the retractor's line up to the confluence point (section `risers`).
  std::optional<ElasticLine> risers;
  /// The section's line ("suspension_lines" or "risers"), nullptr when the scenario has none.
  const ElasticLine* elasticLine(const std::string& section) const {
    const auto& line = section == "risers" ? risers : suspensionLines;
    return line ? &*line : nullptr;
  }
  /// The sections a `tension_line` element may name.
  static bool isElasticLineSection(const std::string& section) {
    return section == "suspension_lines" || section == "risers";
  }

  struct Gas {
    GasProcess process = GasProcess::Adiabatic;
    double specificHeatRatio = 1.4;  ///< k = cp/cv, used by the adiabatic process only
    double polytropicExponent = 1.4; ///< n, used by the polytropic process only
    double initialTemperature = 288.15;  ///< K, of the charge at valve opening (orifice valve only)
    double gasConstant = 287.05;         ///< J/(kg·K), specific (air; nitrogen 296.8) (orifice only)
    /// The process's exponent n in p·V^n = const: k adiabatic, 1 isothermal, or the polytropic one.
    double processExponent() const {
      return process == GasProcess::Adiabatic ? specificHeatRatio : process == GasProcess::Polytropic ? polytropicExponent : 1.0;
    }
  } gas;

  /// The air at the drop zone. With the standard atmosphere, ambientPressure, airDensity and
  /// airTemperature are derived from the elevation and the offset (deriveAtmosphere); with the
  /// report's they are the report's or the scenario's own. Held over the descent unless
  /// `density` is Altitude: the run's last few dozen feet change the density by about 3e-5 a
  /// foot (docs/theory.md §2).
  struct Environment {
    Atmosphere atmosphere = Atmosphere::Report;
    DensityReference density = DensityReference::DropZone;  ///< Altitude: standard only
    double dropZoneElevation = 0;   ///< m above mean sea level, geometric (standard only)
    double temperatureOffset = 0;   ///< K, ISA deviation (standard only)
    double ambientPressure = 0;     ///< Pa, absolute, at the drop zone
    double airDensity = 0;          ///< kg/m³, at the drop zone
    double airTemperature = 288.15; ///< K, at the drop zone
    double gravity = 0;
  } environment;
  /// The wind over the drop zone (environment/wind.hpp); still air by default. A horizontal
  /// wind needs a model whose payload and canopies move sideways (models/prsls-planar.urdf).
  environment::WindSpec wind;
  /// True when the scenario gives gas.initial_temperature; otherwise the charge is at the drop
  /// zone's air temperature.
  bool chargeTemperatureGiven = false;

  /// What opens the valve (touchdown/trigger.hpp): at the activation height (ideal), a contact
  /// probe, or an altimeter with its sampling, noise and delays.
  struct Trigger {
    TriggerSensor sensor = TriggerSensor::Ideal;
    double threshold = 0;                ///< m, altimeter: decide at a reading at or below it
    double sampleRate = 20;              ///< Hz
    std::optional<double> samplePhase;   ///< s, first sample after the start; drawn when absent
    double latency = 0;                  ///< s, measurement to decision
    double noise = 0;                    ///< m, white, σ per sample
    double correlatedNoise = 0;          ///< m, Gauss–Markov σ
    double correlationTime = 1;          ///< s, its τ
    double bias = 0;                     ///< m
    double resolution = 0;               ///< m, 0: no quantisation
    double dropoutProbability = 0;       ///< a sample lost
    double confirm = 1;                  ///< consecutive readings at or below the threshold
    double terrainOffset = 0;            ///< m, added to the reading
    double probeLength = 0;              ///< m, probe: below the payload's base
    double firingDelay = 0;              ///< s, decision to valve opening
    double firingDelaySd = 0;            ///< s
    double seed = 1;                     ///< a whole number: the draws' generator
  } trigger;

  /// The landing after first contact (physics/landing_pad.hpp), followed when there is a pad;
  /// heights are then of the pad's bottom. Both pads bottom out on a stiff spring past their
  /// usable stroke.
  struct Landing {
    LandingSurface surface = LandingSurface::Rigid;
    double soilStiffness = 0;         ///< N/m, soil: the secant stiffness at 1 in of penetration
    double soilExponent = 1.5;        ///< soil: n of F ∝ d^n
    double soilRestitution = 0.5;     ///< soil: the coefficient of restitution at the contact speed
    LandingPad pad = LandingPad::None;
    double padArea = 0;               ///< m², honeycomb: its loaded area
    double padThickness = 0;          ///< m, honeycomb
    double crushStress = 0;           ///< Pa, honeycomb's plateau stress
    double usableStrokeFraction = 0.7;///< of the pad's thickness (or the bag's height) before it bottoms out
    double densifiedStiffness = 3.5e7;///< N/m (2e5 lbf/in): the bottomed-out pad's spring
    double bagArea = 0;               ///< m², airbag footprint (constant)
    double bagHeight = 0;             ///< m, airbag's height uncompressed
    double bagInitialPressure = 0;    ///< Pa, gauge, at contact
    double ventArea = 0;              ///< m², 0: unvented
    double ventDischargeCoefficient = 0.6;
    double ventBurstPressure = 0;     ///< Pa, gauge: the vent opens once the bag reaches it
    double bagSpecificHeatRatio = 1.4;
    CanopyRelease canopyRelease = CanopyRelease::AtTouchdown;
    double followFor = 2;             ///< s after contact, unless the payload comes to rest first
    bool followed() const { return pad != LandingPad::None || surface == LandingSurface::Soil; }
    /// m, the crush at which the pad bottoms out (soil without a pad never does).
    double usableStroke() const {
      if (pad == LandingPad::None) return 1e300;
      return usableStrokeFraction * (pad == LandingPad::Airbag ? bagHeight : padThickness);
    }
  } landing;

  struct Simulation {
    double pistonStep = 0;  ///< m, Δy between stations of the station schemes
    double maxTime = 0;     ///< s, from valve opening
    /// The defaults are the physics that conserves energy at the fastest accurate scheme; the
    /// report's own (seed, listing) is asked for by name.
    Formulation formulation = Formulation::Consistent;
    Scheme scheme = Scheme::Adaptive;
    /// Payload height above ground at valve opening. When set, the run follows the drop to
    /// the ground: through the rest of the retraction, or the piston's lock at full stroke
    /// and the locked descent after it.
    std::optional<double> activationHeight;
    /// m, the payload's height at the run's start in steady descent, for a sensor's trigger;
    /// absent: the trigger's reach plus 3 s of descent (touchdown/trigger.hpp).
    std::optional<double> startHeight;
    /// False when a sensor's trigger never fired: the valve stays shut, and a landing that
    /// follows has the piston where it is, locked (the run itself starts the valve opening a
    /// micrometre above the ground so that it touches down at once).
    bool valveOpens = true;
  } simulation;
};

/// Something a scenario asks for beyond the report's three-mass model: its key, in words.
struct ScenarioExtension {
  std::string key, description;
};
/// What of `scenario` only the multibody engine models (a valve opening time, an orifice
/// valve, a canopy weight); empty for the report's model.
std::vector<ScenarioExtension> beyondThreeMassModel(const Scenario& scenario);

/// The report's environment (docs/theory.md §2): 14.7 psi, 0.07648 lbf/ft³ of air
/// divided by 32.174 ft/s² (the listing's density, slug/ft³), 32.174 ft/s².
Scenario::Environment reportEnvironment();

/// With the standard atmosphere: the drop zone's ambient pressure, density and temperature
/// from its elevation and temperature offset, and the charge at that temperature unless the
/// scenario gives its own. Nothing with the report's. Throws std::invalid_argument when the
/// elevation or offset leave the standard's range.
void deriveAtmosphere(Scenario& scenario);

/// A scenario's input files (the scenario and its model), which its result folder may not hold.
std::vector<std::string> inputsOf(const Scenario& scenario);

}  // namespace prsls

PRSLS_PUBLIC_END
