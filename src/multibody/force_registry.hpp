#pragma once
/// @file
/// Force elements by the name a model gives them: `<prsls:force type="NAME" …/>` in a URDF
/// calls the builder registered under NAME, which adds the element to the Simbody system and
/// its power to a ledger channel. Adding a force element to the project is one class (see
/// force_elements.hpp) and one entry in forceBuilders() (force_registry.cpp); the README's
/// "Adding a body" walks through it.

#include <Simbody.h>

#include <functional>
#include <map>
#include <string>

#include "multibody/force_elements.hpp"
#include "multibody/model_description.hpp"
#include "physics/three_mass_system.hpp"
#include "scenario/scenario.hpp"

namespace prsls::multibody {

/// The energy ledger's channels. Every element adds its power to one (or, when it is both
/// elastic and dissipative, two); the WorkMeter integrates each into the work it reports.
struct LedgerChannels {
  SumOfPowers gas;      ///< gas pressure on the piston
  SumOfPowers drag;     ///< aerodynamic drag
  SumOfPowers elastic;  ///< springs: minus the change of their elastic energy
  SumOfPowers damping;  ///< dampers (never positive)
  SumOfPowers friction; ///< the retractor's seal and sheaves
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
  /// The piston's gas is an orifice-fed cylinder with a charge of its own (state variables
  /// the engine carries through interpolation, events and the history's gas columns).
  virtual void useChargedCylinder(const ChargedCylinderForce* gas) = 0;
  /// The gas element already built (gas_pressure elements are built before the others), for
  /// elements whose force follows the gas's; refuses when the model has none.
  virtual const GasForceSource& gasForce() const = 0;
  /// Records the gas element for gasForce().
  virtual void useGasForce(const GasForceSource* gas) = 0;
  /// The suspension lines' segment at the confluence point, whose load the history reports.
  virtual void reportSuspensionLine(const TensionLine* lowest) = 0;
  /// The element's attribute, or refuses naming it when absent.
  std::string attribute(const std::string& name) const;
  /// The element's attribute as a finite number, or refuses.
  double number(const std::string& name) const;
  [[noreturn]] void refuse(const std::string& what) const;
  /// "prsls:force 'TYPE'", as errors name the element.
  std::string where() const { return "prsls:force '" + element.type + "'"; }
};

using ForceBuilder = std::function<void(ForceBuild&)>;

/// The registered builders, by type name.
const std::map<std::string, ForceBuilder>& forceBuilders();

/// The links an element acts on: `link`, and `to` when it joins two.
std::vector<std::string> linksActedOn(const ForceDescription& element);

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

/// Mass an element adds at each of its two ends, kg: half a segment for a `tension_line`, none
/// for the others.
double lineEndMass(const Scenario& scenario, const ModelDescription& model, const ForceDescription& element);
/// Mass an element carries between its ends, kg: a lumped line's M − 1 nodes.
double interiorMass(const Scenario& scenario, const ModelDescription& model, const ForceDescription& element);

}  // namespace prsls::multibody
