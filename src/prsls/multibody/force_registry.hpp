#pragma once
/// @file
/// Force types by the name a model gives them: `<prsls:force type="NAME" …/>` in a URDF builds
/// the element with the type registered under NAME. A type describes itself (ForceType): how it
/// builds, in what order, how many a model may have, the masses it adds, whether it belongs to
/// the report's three-mass model, and the ledger channels its power goes to. The engine loops
/// over these descriptions and never tests a type's name, so adding a force element, in this
/// repository or in a project of one's own, is one class (see force_elements.hpp) and one
/// registerForceType() call (examples/custom-force shows it outside the tree).

#include <Simbody.h>

#include <deque>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "prsls/multibody/force_elements.hpp"
#include "prsls/multibody/model_description.hpp"
#include "prsls/physics/parachute.hpp"
#include "prsls/physics/three_mass_system.hpp"
#include "prsls/results/run_result.hpp"
#include "prsls/scenario/scenario.hpp"
#include "prsls/scenario/units.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls::multibody {

/// The energy ledger's channels, by name. Every element adds its power to one or more; the
/// WorkMeter integrates each into the work the history reports. The standard channels have
/// columns of their own in every history (gravity's is the engine's: the weight of each body's
/// matter); a channel any other name gives (an extension element's) is added on first use and
/// gets a column `<name>_work_inlbf` of its own, after the standard ones: as many as a model's
/// elements name.
class LedgerChannels {
public:
  static constexpr const char* kGas = "gas";
  static constexpr const char* kDrag = "drag";
  static constexpr const char* kLineElastic = "line_elastic";
  static constexpr const char* kLineDamping = "line_damping";
  static constexpr const char* kRetractorFriction = "retractor_friction";
  /// An extension channel: the wind's work on the bodies through their drag (with wind only).
  static constexpr const char* kWind = "wind";

  LedgerChannels();
  /// The channel called `name`, added if new. Throws std::invalid_argument for a name that is
  /// not a column name (lower case, digits, _; at most 48 characters).
  SumOfPowers& operator[](const std::string& name);
  /// The extension channels' names, in the order they were added.
  std::vector<std::string> extensionNames() const;
  /// The sum of the channel's sources, or nullptr when there is no such channel.
  const SumOfPowers* find(const std::string& name) const;

private:
  std::vector<std::string> names_;
  std::deque<SumOfPowers> sums_;  // a deque keeps each channel where it is as others are added
};

/// What a builder may use while it adds its element. SI units, URDF frames (z up).
class ForceBuild {
public:
  virtual ~ForceBuild() = default;
  const ForceDescription& element;
  const ModelDescription& model;
  const Scenario& scenario;
  const ThreeMassSystem& physics;
  SimTK::GeneralForceSubsystem& forces;
  LedgerChannels& ledger;

  ForceBuild(const ForceDescription& forceElement, const ModelDescription& modelDescription, const Scenario& bound,
             const ThreeMassSystem& derived, SimTK::GeneralForceSubsystem& subsystem, LedgerChannels& channels)
      : element(forceElement), model(modelDescription), scenario(bound), physics(derived), forces(subsystem),
        ledger(channels) {}

  /// The body of a link; refuses (naming the element) when the model lacks it.
  virtual SimTK::MobilizedBody body(const std::string& link) const = 0;
  /// A link's mass (its own plus any apparent mass), kg.
  virtual double mass(const std::string& link) const = 0;
  /// Height of a link's origin above the world origin at valve opening, m.
  virtual double heightAtStart(const std::string& link) const = 0;
  /// The weight hanging from an element joining `lower` to `upper` before valve opening,
  /// N: everything that would fall away with `lower` if the element were cut (the system
  /// descends steadily, so that is the element's static load).
  virtual double weightHangingBelow(const std::string& lower, const std::string& upper) const = 0;
  /// The reduced mass m₁·m₂/(m₁ + m₂) of the two sides an element from `lower` to `upper`
  /// separates (each side: every body still joined to that end once the element is cut, apparent
  /// mass included), kg: the mass of the mode in which the two sides bounce against each other
  /// on the element, and so what a damping ratio refers to.
  virtual double massAcross(const std::string& lower, const std::string& upper) const = 0;
  /// Adds a point mass on a vertical slider from the world (positive down, like a canopy),
  /// at `height` m, weighing `ownMass` kg: the nodes of a lumped line.
  virtual SimTK::MobilizedBody addNode(const std::string& name, double height, double ownMass) = 0;
  /// The parachute of a canopy (the link of a parachute_drag element): the scenario's
  /// `parachute`, or the cluster's entry for the link. Refuses another link.
  virtual const Parachute& canopy(const std::string& link) const = 0;
  /// The canopy's drag element, which the history (its parachute force) and a cluster's line
  /// loads read.
  virtual void reportCanopyDrag(const std::string& link, const QuadraticDragForce* drag) = 0;
  /// The piston's gas is an orifice-fed cylinder with a charge of its own: the history's gas
  /// columns read it (its states are declared as any element's are, declareStates).
  virtual void useChargedCylinder(const ChargedCylinderForce* gas) = 0;
  /// The element has continuous states of its own (it allocates them): the engine samples them,
  /// interpolates them and restores them at events like every other state.
  virtual void declareStates(const ContinuousStates* states) = 0;
  /// The element adds a history column: `value` of a realized state (through Acceleration), SI,
  /// and its time derivative `rate` where it has one, so that rows between integrator steps
  /// follow it to third order (without one, rows realize their state to read it: exact, slower).
  /// Refuses a name that is not a column name (lower case, digits, _), or one taken.
  virtual void declareColumn(DeclaredColumn column, std::function<double(const SimTK::State&)> value,
                             std::function<double(const SimTK::State&)> rate = {}) = 0;
  /// The gas element already built (the gas is built before the elements that follow its
  /// force), for elements whose force follows the gas's; refuses when the model has none.
  virtual const GasForceSource& gasForce() const = 0;
  /// Records the gas element for gasForce().
  virtual void useGasForce(const GasForceSource* gas) = 0;
  /// The suspension lines' segment at the confluence point, whose load the history reports.
  virtual void reportSuspensionLine(const TensionLine* lowest) = 0;
  /// `link` is the confluence point (the history's yc): the upper end of a riser that joins the
  /// retractor's line to it. Without such a report it is the pulleys' third body.
  virtual void reportConfluencePoint(const std::string& link) = 0;
  /// The element rings fast (a stiff spring, an orifice's gas): an implicit integrator suits.
  virtual void markStiff() = 0;
  /// The wind over the drop zone, null in still air; and the ground's height in Ground, m,
  /// from which its heights count (aerodynamic elements act on the velocity relative to it).
  virtual const environment::WindField* wind() const = 0;
  virtual double groundHeight() const = 0;
  /// The standard atmosphere over the drop zone as the bodies meet it on the way down
  /// (environment/detail/air_column.hpp), when the scenario reads the air at each body's
  /// altitude (`environment.density: altitude`); null when it is held at the drop zone.
  virtual const environment::AirColumn* air() const = 0;
  /// The element's attribute, or refuses naming it when absent.
  std::string attribute(const std::string& name) const;
  /// The element's attribute as a finite number, or refuses.
  double number(const std::string& name) const;
  /// The element's attribute as a quantity of `dimension`, in SI: a bare number is SI (as URDF
  /// is), or a number with any unit of the dimension ("11.4 lbf/in"). Refuses naming it.
  double quantity(const std::string& name, units::Dimension dimension) const;
  [[noreturn]] void refuse(const std::string& what) const;
  /// "prsls:force 'TYPE'", as errors name the element.
  std::string where() const { return "prsls:force '" + element.type + "'"; }
};

/// A mass an element adds, kg, from the scenario and its description.
using MassOf = std::function<double(const Scenario&, const ModelDescription&, const ForceDescription&)>;

/// A force type, as it describes itself to the engine.
struct ForceType {
  std::string name;
  std::function<void(ForceBuild&)> build;
  /// Elements are built in this order, lower first, ties in the model's order: the gas (0)
  /// before the elements whose force follows it.
  int buildOrder = 1;
  /// How many elements of the type a model must have and may have.
  int minimum = 0, maximum = std::numeric_limits<int>::max();
  /// When the scenario asks for what only this type models, why (else ""): a model without
  /// such an element is then refused with that reason.
  std::function<std::string(const Scenario&)> neededBy;
  /// Part of the report's three-mass model, which the analytic engines solve too; other types
  /// are extensions of it (listed by `compare` as the model's additions).
  bool threeMassModel = false;
  /// The link the element acts on is a canopy (the body that carries its drag): one per canopy,
  /// and the scenario's `parachute` (one) or its `parachutes` entry for that link (a cluster).
  bool actsOnCanopy = false;
  /// The ledger channels its power goes to (LedgerChannels' names).
  std::vector<std::string> channels;
  /// Mass it adds at each of its two ends, and between them, kg (a lumped line's); none when empty.
  MassOf endMass, interiorMass;
  /// What it adds to the three-mass model, in words; "a NAME force element" when empty.
  std::function<std::string(const Scenario&, const ModelDescription&, const ForceDescription&)> describe;
};

/// Registers a type (before any engine is built with it). Throws std::invalid_argument when the
/// name is taken or the type cannot build.
void registerForceType(ForceType type);
/// The type registered under `name`, or nullptr.
const ForceType* findForceType(const std::string& name);
/// Every registered type's name, sorted.
std::vector<std::string> forceTypeNames();

/// The links an element acts on: `link`, and `to` when it joins two.
std::vector<std::string> linksActedOn(const ForceDescription& element);
/// The mass an element adds at each end and between its ends, kg (zero for types without).
double endMassOf(const Scenario& scenario, const ModelDescription& model, const ForceDescription& element);
double interiorMassOf(const Scenario& scenario, const ModelDescription& model, const ForceDescription& element);

/// What a `tension_line` element draws from the scenario: the section its `section` attribute
/// names (suspension_lines by default, or risers) and the number of segments, the model's
/// `segments` attribute if it gives one, else the section's. Refuses, naming the element, a
/// section that is unknown or absent from the scenario, or a bad count.
struct TensionLineSpec {
  std::string section;
  const Scenario::ElasticLine* line = nullptr;
  int segments = 1;
  /// Mass of one segment's share of the line, kg.
  double segmentMass(double gravity) const { return line->weight / gravity / segments; }
};
TensionLineSpec tensionLineSpec(const Scenario& scenario, const ModelDescription& model,
                                const ForceDescription& element);

}  // namespace prsls::multibody

PRSLS_PUBLIC_END
