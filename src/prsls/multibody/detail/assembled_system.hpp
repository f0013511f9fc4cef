#pragma once
/// @file
/// The Simbody system the multibody engine integrates, built once from a model description and
/// a scenario: a slider per link (one walk of the URDF tree, parents first), the couplings (the
/// pulleys, and any rigid ties), the force elements by their registered types, the weight of
/// matter, the work meter, ground contact for every link, and the events (full stroke, bottom
/// stop, first contact). Immutable once built; every run integrates a fresh state of it.
///
/// The engine finds what it needs by the roles the model declares (model_description.hpp):
/// the payload and the piston, the canopies (the links of `parachute_drag` elements), the
/// pulleys (the coupling with the piston's joint, whose third body is the retractor line's
/// end), the ground reference. No link name is written into the engine.
///
/// Frames: URDF's, z up; no body rotates, so each body's motion in Ground is its parents'
/// slides plus its own along its joint's axis.

#include <Simbody.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "prsls/multibody/force_elements.hpp"
#include "prsls/multibody/force_registry.hpp"
#include "prsls/multibody/ground_contact.hpp"
#include "prsls/multibody/detail/apparent_air.hpp"
#include "prsls/multibody/detail/line_coupling.hpp"
#include "prsls/multibody/detail/state_motion.hpp"
#include "prsls/multibody/slider_form.hpp"
#include "prsls/environment/detail/wind_field.hpp"
#include "prsls/multibody/model_description.hpp"
#include "prsls/numerics/dense_output.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/physics/parachute.hpp"
#include "prsls/physics/three_mass_system.hpp"
#include "prsls/physics/valve_opening.hpp"
#include "prsls/scenario/scenario.hpp"

namespace prsls::multibody {

/// One body of the system: a link of the model, or a node the engine added (a lumped line).
struct BodyRecord {
  std::string name;
  SimTK::MobilizedBody mobilizedBody;
  int parent = -1;        ///< index in bodies(); −1 for the world
  SimTK::Vec3 axis;       ///< the slider's axis in Ground
  double mass = 0;        ///< kg, own and apparent (the body's in Simbody)
  double ownMass = 0;     ///< kg, what weighs
  double startHeight = 0; ///< m, of its origin at valve opening
  bool isLink = true;     ///< a link of the model (not a node the engine added)
  SimTK::Vec3 startPosition{0}; ///< m, of its origin at valve opening, in Ground
  /// kg: where the density follows the altitude, the part of a canopy's apparent mass a phantom
  /// body carries (AirBody), at the drop zone's density; 0 otherwise.
  double airMass = 0;
};

/// A canopy: the body that carries a parachute's drag, and that parachute.
struct CanopyRecord {
  std::size_t body = 0;  ///< index in bodies()
  Parachute parachute;
  const QuadraticDragForce* drag = nullptr;
};

/// Where the density follows the altitude (`environment.density: altitude`), the air a canopy
/// carries beyond what its body holds (apparent_air.hpp): the canopy's body holds the apparent
/// mass at the density ratio r_b of a height 1 km above its start, m0·r_b, and a phantom body of
/// mass m0·(1 − r_b) moves at g(h) = √((r(h) − r_b)/(1 − r_b)) times the canopy's velocity, so
/// that the two carry m0·r(h) between them at every height the canopy reaches below that.
struct AirBody {
  std::size_t canopy = 0;  ///< index in bodies()
  SimTK::MobilizedBody phantom;
  const ApparentAirCoupling* coupling = nullptr;
  SimTK::Constraint constraint;  ///< the coupling's handle
};

/// A linear coupling Σ cᵢ·qᵢ = 0 between slider coordinates: the pulleys, or a rigid tie.
/// For a line (line_coupling.hpp) `bodies` are its sliders and `coefficients` its terms' c_j
/// and its ends' s_k; its velocity row then depends on the positions (velocityRow()).
struct CouplingRecord {
  std::vector<SimTK::MobilizedBody> bodies;
  std::vector<double> coefficients;
  SimTK::Constraint constraint;
  const LineLengthCoupling* line = nullptr;  ///< a line's law; null for a linear coupling
  /// Where the pulleys' tension is read: the term's place among `bodies`, and its coefficient
  /// (the multiplier's force on it divided by this is the tension).
  int tensionTerm = -1;
  double tensionCoefficient = 1;
  /// Σ c·u's coefficients in `state` (a linear coupling's own; a line's at its positions).
  std::vector<double> velocityRow(const SimTK::State& state) const;
  /// The constraint's violation Φ (the pulleys' gap: negative slack) and its acceleration Φ̈.
  double violation(const SimTK::State& state) const;
  double violationAcceleration(const SimTK::State& state) const;
};

/// The work channels, as the WorkMeter integrates them: the standard ones in this order, then
/// the model's extension channels (extensionChannels()).
enum StandardWork : std::size_t { kGasWork, kGravityWork, kDragWork, kElasticWork, kDampingWork, kFrictionWork, kStandardWork };

/// A history column an element (or the engine) declared, with how to read it off a realized state
/// and, where it has one, off a plain motion (slider_form.hpp: the direct solver's).
struct ColumnSource {
  DeclaredColumn column;
  std::function<double(const SimTK::State&)> value, rate;  ///< rate may be empty
  std::function<double(const SliderMotion&)> plainValue, plainRate;  ///< empty without a plain form
};

/// A column from one reading of a motion, `value(motion)` and `rate(motion)` (generic lambdas
/// over StateMotion and SliderMotion), in both forms.
template <typename Value, typename Rate>
ColumnSource columnOf(DeclaredColumn column, Value value, Rate rate) {
  ColumnSource source;
  source.column = std::move(column);
  source.value = [value](const SimTK::State& state) { return value(StateMotion(state)); };
  source.rate = [rate](const SimTK::State& state) { return rate(StateMotion(state)); };
  source.plainValue = [value](const SliderMotion& motion) { return value(motion); };
  source.plainRate = [rate](const SliderMotion& motion) { return rate(motion); };
  return source;
}

class AssembledSystem {
public:
  /// Throws InputError naming the model element when the model lacks what the scenario needs
  /// or contradicts it.
  AssembledSystem(const Scenario& scenario, const ModelDescription& model, const SimbodySettings& settings);
  AssembledSystem(const AssembledSystem&) = delete;
  AssembledSystem& operator=(const AssembledSystem&) = delete;

  /// The state at valve opening: everything descends at terminal velocity.
  SimTK::State initialState() const;
  /// The index of a link's or a body's record, bodies().size() when there is none.
  std::size_t indexOfLink(const std::string& name) const;
  std::size_t indexOfBody(const SimTK::MobilizedBody& body) const;

  const Scenario& scenario() const { return scenario_; }
  const SimbodySettings& settings() const { return settings_; }
  const ThreeMassSystem& physics() const { return physics_; }
  const SimTK::MultibodySystem& system() const { return system_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  const SimTK::GeneralForceSubsystem& forceSubsystem() const { return forces_; }
  const std::vector<BodyRecord>& bodies() const { return bodies_; }

  const SimTK::MobilizedBody& payload() const { return bodies_[payloadIndex_].mobilizedBody; }
  const SimTK::MobilizedBody& piston() const { return bodies_[pistonIndex_].mobilizedBody; }
  std::size_t payloadIndex() const { return payloadIndex_; }
  std::size_t pistonIndex() const { return pistonIndex_; }
  /// The canopies, in the model's order of their drag elements.
  const std::vector<CanopyRecord>& canopies() const { return canopies_; }
  /// The pulleys' third body, whose coupling force is the line tension: the retractor line's
  /// end. It is the confluence point itself unless an elastic riser joins the two, and then
  /// the confluence point (the motion columns' yc) is the riser's upper end.
  std::size_t lineEndIndex() const { return lineEndIndex_; }
  std::size_t confluenceIndex() const { return confluenceIndex_; }
  /// The couplings: the pulleys first, then the rigid ties.
  const std::vector<CouplingRecord>& couplings() const { return couplings_; }
  /// The line end's term in the pulleys, and the pulleys' coefficients of the line end and of
  /// the payload.
  int confluenceTermInPulleys() const { return confluenceTermInPulleys_; }
  double confluenceCoefficient() const { return confluenceCoefficient_; }
  double payloadCoefficient() const { return payloadCoefficient_; }

  /// Work channels metered: the standard ones and the extensions.
  std::size_t workChannels() const { return kStandardWork + extensionChannels_.size(); }
  const std::vector<std::string>& extensionChannels() const { return extensionChannels_; }
  const WorkMeter& workMeter() const { return *workMeter_; }
  /// The orifice-fed cylinder's gas, when the valve is an orifice; else null.
  const ChargedCylinderForce* chargedCylinder() const { return chargedCylinder_; }
  /// Elements with continuous states of their own, and where each one's begin among them all.
  const std::vector<const ContinuousStates*>& stateOwners() const { return stateOwners_; }
  const std::vector<std::size_t>& stateOffsets() const { return stateOffsets_; }
  std::size_t stateCount() const { return stateCount_; }
  std::size_t chargeOffset() const { return chargeOffset_; }  ///< the charged cylinder's
  /// The columns the elements and the engine declared, in their order.
  const std::vector<ColumnSource>& columns() const { return columns_; }
  /// The suspension lines' segment at the confluence point, and its two bodies; null without.
  const TensionLine* suspensionLine() const { return suspensionLine_; }
  std::size_t suspensionLower() const { return suspensionLower_; }
  std::size_t suspensionUpper() const { return suspensionUpper_; }
  const ValveOpening& valve() const { return valve_; }
  double terminalVelocity() const { return terminalVelocity_; }
  /// The payload's side (payload, piston and their children) carries no force but gravity,
  /// the gas and the stops: the line tension then follows from the payload's equation of
  /// motion at interpolated instants, without realizing a state.
  bool payloadSideClosed() const { return payloadSideClosed_; }
  const std::vector<bool>& onPayloadSide() const { return onPayloadSide_; }
  /// Springs, lines or an orifice: stiff, for an explicit integrator.
  bool stiff() const { return stiff_; }
  /// Whether the body of record `body` (bodies() order) is a canopy.
  bool isCanopy(std::size_t body) const;
  /// The pulleys are a line between the payload and the canopy (a planar model): its lower and
  /// upper bodies; the run then has a drift, a swing and their columns.
  bool planar() const { return couplings_.front().line != nullptr; }
  std::size_t lineLower() const { return lineLower_; }
  std::size_t lineUpper() const { return lineUpper_; }
  /// The wind, null in still air; the ground's height in Ground (m) its heights count from.
  const environment::WindField* wind() const { return wind_.get(); }
  /// The air column the bodies fall through when the density follows the altitude, else null;
  /// and then the canopies' phantom bodies of air.
  const environment::AirColumn* air() const { return air_.get(); }
  const std::vector<AirBody>& airBodies() const { return airBodies_; }
  /// A canopy's kinetic energy beyond its body's, J, at `height` m above ground moving at
  /// `speedSquared` m²/s²: its phantom's (0 without one).
  double airKineticEnergy(const AirBody& air, double height, double speedSquared) const;
  double groundHeight() const { return groundHeight_; }
  /// A body's origin in Ground, and its velocity, from its slider chain's coordinates.
  SimTK::Vec3 originOf(const std::vector<numerics::Kinematic>& coordinates, std::size_t body) const;
  SimTK::Vec3 velocityOf(const std::vector<numerics::Kinematic>& coordinates, std::size_t body) const;

  /// Ground contact, one per link, the ground reference's first; empty without an activation
  /// height (there is no ground to reach).
  const std::vector<const GroundContactForce*>& contacts() const { return contacts_; }
  /// The landing pad under the ground reference, when the scenario follows a landing (and has
  /// an activation height); null otherwise.
  const PadContactForce* pad() const { return pad_; }
  /// The body the activation height and the impact refer to (the ground_reference role).
  std::size_t groundReferenceIndex() const { return groundReferenceIndex_; }
  /// z in Ground of a plane `height` m below the ground reference's origin at valve opening.
  double planeBelowReference(double height) const { return bodies_[groundReferenceIndex_].startHeight - height; }

private:
  class Build;
  struct Side {
    double weight = 0, mass = 0;  ///< N and kg of what one side of an element holds
  };
  [[noreturn]] void refuse(const ModelDescription& model, int line, const std::string& element,
                           const std::string& what) const;
  /// Why a column called `name` cannot be declared ("" if it can).
  std::string columnProblem(const std::string& name, bool readable) const;
  /// The parachute of a canopy link (the scenario's cluster entry, or its one parachute).
  const Scenario::Parachute& parachuteOf(const std::string& link) const;
  double ownMassOf(const ModelDescription& model, const LinkDescription& link, bool apparent) const;
  SimTK::MobilizedBody addSlider(SimTK::MobilizedBody& parent, int parentIndex, const std::string& name,
                                 const SimTK::Vec3& axis, const SimTK::Vec3& origin, double ownMass, double mass,
                                 double startHeight, bool isLink);
  Side sideOf(const ModelDescription& model, const ForceDescription& element, std::size_t end, std::size_t other,
              bool isBelow = true) const;
  void checkModel(const ModelDescription& model) const;
  void checkCanopies(const ModelDescription& model) const;
  void addBodies(const ModelDescription& model);
  void addCouplings(const ModelDescription& model);
  SimTK::Constraint addCoupling(const std::vector<SimTK::MobilizedBody>& coupled, const std::vector<double>& coefficients);
  void addForces(const ModelDescription& model);
  void addCanopyTensionColumns();
  void addWeightAndMeter();
  void addGroundContactAndEvents();
  void addLandingPad();
  void addPlanarColumns();
  void makeWind();
  void makeAir();
  void checkPlanar(const ModelDescription& model) const;
  void addLine(const ModelDescription& model, const CouplingDescription& description, CouplingRecord& record);
  void ownStates(const ContinuousStates* states);

  Scenario scenario_;
  SimbodySettings settings_;
  ThreeMassSystem physics_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_{system_};
  SimTK::GeneralForceSubsystem forces_{system_};
  std::vector<BodyRecord> bodies_;
  std::string payloadLink_, pistonLink_, groundReferenceLink_;
  std::size_t payloadIndex_ = 0, pistonIndex_ = 0, groundReferenceIndex_ = 0;
  std::vector<std::string> canopyLinks_;
  std::vector<CanopyRecord> canopies_;
  std::size_t lineEndIndex_ = 0, confluenceIndex_ = 0;
  std::vector<CouplingRecord> couplings_;
  int confluenceTermInPulleys_ = -1;
  double confluenceCoefficient_ = -1, payloadCoefficient_ = -1;
  LedgerChannels ledger_;
  std::vector<std::string> extensionChannels_;
  const WorkMeter* workMeter_ = nullptr;
  const ChargedCylinderForce* chargedCylinder_ = nullptr;
  std::vector<const ContinuousStates*> stateOwners_;
  std::vector<std::size_t> stateOffsets_;
  std::size_t stateCount_ = 0;
  std::size_t chargeOffset_ = 0;
  std::vector<ColumnSource> columns_;
  const PadContactForce* pad_ = nullptr;
  const GasForceSource* gasForce_ = nullptr;
  const TensionLine* suspensionLine_ = nullptr;
  std::size_t suspensionLower_ = 0, suspensionUpper_ = 0;
  ValveOpening valve_{0};
  double terminalVelocity_ = 0;
  bool payloadSideClosed_ = true;
  std::vector<bool> onPayloadSide_;
  bool stiff_ = false;
  std::vector<const GroundContactForce*> contacts_;
  std::size_t lineLower_ = 0, lineUpper_ = 0;
  std::unique_ptr<environment::WindField> wind_;
  double groundHeight_ = 0;
  std::unique_ptr<environment::AirColumn> air_;
  std::vector<AirBody> airBodies_;
};

}  // namespace prsls::multibody
