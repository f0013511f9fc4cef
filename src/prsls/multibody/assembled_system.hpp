#pragma once
/// @file
/// The Simbody system the multibody engine integrates, built once from a model description and
/// a scenario: a slider per link (one walk of the URDF tree, parents first), the pulleys'
/// coupling constraint, the force elements by their registered types, the weight of matter,
/// the work meter, and the events (full stroke, bottom stop, ground). Immutable once built;
/// every run integrates a fresh state of it.
///
/// Frames: URDF's, z up; no body rotates, so each body's motion in Ground is its parents'
/// slides plus its own along its joint's axis.

#include <Simbody.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "prsls/multibody/force_elements.hpp"
#include "prsls/multibody/force_registry.hpp"
#include "prsls/multibody/model_description.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/physics/three_mass_system.hpp"
#include "prsls/physics/valve_opening.hpp"
#include "prsls/scenario/scenario.hpp"

namespace prsls::multibody {

/// One body of the system: a link of the model, or a node the engine added (a lumped line).
struct BodyRecord {
  std::string name;
  SimTK::MobilizedBody mobilizedBody;
  int parent = -1;        ///< index in AssembledSystem::bodies; −1 for the world
  SimTK::Vec3 axis;       ///< the slider's axis in Ground
  double mass = 0;        ///< kg, own and apparent
  double ownMass = 0;     ///< kg, what weighs
  double startHeight = 0; ///< m, of its origin at valve opening
};

/// The work channels, as the WorkMeter integrates them: the standard ones in this order, then
/// the model's extension channels (AssembledSystem::extensionChannels).
enum StandardWork : std::size_t { kGasWork, kGravityWork, kDragWork, kElasticWork, kDampingWork, kFrictionWork, kStandardWork };

/// A history column an element declared, with how to read it off a realized state.
struct ColumnSource {
  DeclaredColumn column;
  std::function<double(const SimTK::State&)> value, rate;  ///< rate may be empty
};

struct AssembledSystem {
  /// Throws InputError naming the model element when the model lacks what the scenario needs
  /// or contradicts it.
  AssembledSystem(const Scenario& scenario, const ModelDescription& model, const SimbodySettings& settings);
  AssembledSystem(const AssembledSystem&) = delete;
  AssembledSystem& operator=(const AssembledSystem&) = delete;

  /// The state at valve opening: everything descends at terminal velocity.
  SimTK::State initialState() const;
  std::size_t indexOfLink(const std::string& name) const;
  std::size_t indexOfBody(const SimTK::MobilizedBody& body) const;
  /// Work channels metered: the standard ones and the extensions.
  std::size_t workChannels() const { return kStandardWork + extensionChannels.size(); }

  Scenario scenario;
  SimbodySettings settings;
  ThreeMassSystem physics;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::vector<BodyRecord> bodies;
  SimTK::MobilizedBody payload, piston;
  std::size_t payloadIndex = 0, pistonIndex = 0;
  /// The body that carries the canopy's drag.
  std::size_t canopyIndex = 0;
  /// The pulleys' third body, whose coupling force is the line tension: the retractor line's
  /// end. It is the confluence point itself unless an elastic riser joins the two, and then
  /// the confluence point (the motion columns' yc) is the riser's upper end.
  std::size_t lineEndIndex = 0, confluenceIndex = 0;
  SimTK::Constraint pulleys;
  int confluenceTermInPulleys = -1;
  double confluenceCoefficient = -1, payloadCoefficient = -1;
  std::vector<SimTK::MobilizedBody> coupledBodies;
  std::vector<double> couplingCoefficients;
  LedgerChannels ledger;
  std::vector<std::string> extensionChannels;
  const WorkMeter* workMeter = nullptr;
  const ChargedCylinderForce* chargedCylinder = nullptr;
  /// Elements with continuous states of their own, and where each one's begin among them all.
  std::vector<const ContinuousStates*> stateOwners;
  std::vector<std::size_t> stateOffsets;
  std::size_t stateCount = 0;
  std::size_t chargeOffset = 0;  ///< the charged cylinder's, when there is one
  /// The columns the elements declared, in their order.
  std::vector<ColumnSource> columns;
  const GasForceSource* gasForce = nullptr;
  const TensionLine* suspensionLine = nullptr;
  std::size_t suspensionLower = 0, suspensionUpper = 0;  ///< its bodies
  ValveOpening valve{0};
  double terminalVelocity = 0;
  /// The payload's side (payload, piston and their children) carries no force but gravity,
  /// the gas and the stops: the line tension then follows from the payload's equation of
  /// motion at interpolated instants, without realizing a state.
  bool payloadSideClosed = true;
  std::vector<bool> onPayloadSide;  ///< per body
  /// Springs, lines or an orifice: stiff, for an explicit integrator.
  bool stiff = false;

private:
  class Build;
  struct Side {
    double weight = 0, mass = 0;  ///< N and kg of what one side of an element holds
  };
  [[noreturn]] void refuse(const ModelDescription& model, int line, const std::string& element,
                           const std::string& what) const;
  double ownMassOf(const ModelDescription& model, const LinkDescription& link, bool apparent) const;
  SimTK::MobilizedBody addSlider(SimTK::MobilizedBody& parent, int parentIndex, const std::string& name,
                                 const SimTK::Vec3& axis, const SimTK::Vec3& origin, double ownMass, double mass,
                                 double startHeight);
  Side sideOf(const ModelDescription& model, const ForceDescription& element, std::size_t end, std::size_t other,
              bool isBelow = true) const;
  void checkModel(const ModelDescription& model) const;
  void addBodies(const ModelDescription& model);
  void addPulleys(const ModelDescription& model);
  void addForces(const ModelDescription& model);
  void addWeightMeterAndEvents();
};

}  // namespace prsls::multibody
