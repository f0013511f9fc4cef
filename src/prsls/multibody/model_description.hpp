#pragma once
/// @file
/// A multibody model as written in a URDF file: links, prismatic joints, linear couplings
/// between joint coordinates (the pulleys), force elements and apparent masses. Read once,
/// immutable, engine-neutral (Pinocchio's model/data split): an engine builds its system
/// from this description and a scenario, and keeps per-run data elsewhere.
///
/// Frames: URDF's, z up. A prismatic joint's coordinate is the child's travel along the
/// joint axis, expressed in the parent link's frame (the joint axis sets the sign: the
/// shipped model uses +z for the payload and the piston, −z for the parachute, which are the
/// seed's conventions). SI units, as URDF.
///
/// Extension elements (urdfdom drops unknown elements; they are read from the same file with
/// TinyXML, which urdfdom parses with):
///   <prsls:coupling name="…"> <prsls:term joint="…" coefficient="C"/> … </prsls:coupling>
///       keeps Σ C·q = 0; C is a number, or `mechanical_advantage` / `-mechanical_advantage`
///       (the scenario's N).
///   <prsls:coupling name="…" kind="line" from="LOWER" to="UPPER"> terms … </prsls:coupling>
///       keeps |r_UPPER − r_LOWER| = ℓ0 − Σ C·q: a line between the links' origins (one term
///       suffices: the piston's, with coefficient mechanical_advantage).
///   <prsls:force type="…" joint="…" link="…" …/>   a force element, by registered type name.
///   <prsls:apparent_mass link="…" [model="hemisphere"]/>   air carried along by a link (the
///       canopy); how much is the scenario's parachute.apparent_mass, which `model`, if
///       given, must repeat.
///   <prsls:force type="tension_line" link="LOWER" to="UPPER"/>   elements joining two links
///       name the second with `to`.
///   <prsls:role name="ROLE" link="…"/>   which link plays a role the engine needs (Role):
///       the payload, the piston, the ground reference; a link called as the role is by
///       default (`payload`, `piston`; the ground reference is the payload). Canopies are the
///       links of `parachute_drag` elements; the pulleys' coupling is the one with the piston.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

struct LinkDescription {
  std::string name;
  std::optional<double> mass;  ///< kg; absent when the scenario supplies it
  int line = 0;                ///< in the model file, for errors
};

struct JointDescription {
  std::string name;
  std::string type;  ///< URDF joint type; the engines accept "prismatic"
  std::string parent, child;
  std::array<double, 3> axis{0, 0, 1};    ///< unit, in the parent frame
  std::array<double, 3> origin{0, 0, 0};  ///< joint frame origin in the parent frame, m
  double lower = 0, upper = 0;            ///< travel limits, m
  int line = 0;
};

struct CouplingTerm {
  std::string joint;
  double coefficient = 0;                 ///< multiplies N when `timesMechanicalAdvantage`
  bool timesMechanicalAdvantage = false;
};

/// Linear: Σ C·q = 0. Line: a line of length ℓ0 − Σ C·q between the origins of two links,
///   |r_to − r_from| = ℓ0 − Σ C·q   (ℓ0 their distance at valve opening),
/// for models whose bodies move in a plane: the retractor's line from the payload to the
/// canopy, shortened by N × the piston's travel.
enum class CouplingKind { Linear, Line };

struct CouplingDescription {
  std::string name;
  std::vector<CouplingTerm> terms;
  CouplingKind kind = CouplingKind::Linear;
  std::string from, to;  ///< a line's lower and upper links
  int line = 0;
};

struct ForceDescription {
  std::string type;
  std::string joint;  ///< "" when the force acts on a link
  std::string link;   ///< "" when the force acts on a joint
  std::map<std::string, std::string> attributes;
  int line = 0;
};

struct ApparentMassDescription {
  std::string link;
  std::string model;  ///< "hemisphere", "porosity_corrected", or "" (the scenario's)
  int line = 0;
};

/// The roles a link can play, by the names `<prsls:role name=…>` gives them.
enum class Role { Payload, Piston, GroundReference };
/// "payload", "piston", "ground_reference".
const char* toString(Role role);

struct RoleDescription {
  Role role;
  std::string link;
  int line = 0;
};

struct ModelDescription {
  std::string file;
  std::string name;
  std::string rootLink;                   ///< the fixed world link
  std::vector<LinkDescription> links;     ///< moving links, parents before children
  std::vector<JointDescription> joints;   ///< joints[i] carries links[i]
  std::vector<CouplingDescription> couplings;
  std::vector<ForceDescription> forces;
  std::vector<ApparentMassDescription> apparentMasses;
  std::vector<RoleDescription> roles;  ///< as declared; roleLink() applies the defaults

  const LinkDescription* findLink(const std::string& name) const;
  const JointDescription* findJoint(const std::string& name) const;
  /// The joint whose child is `link`, or null for the root.
  const JointDescription* jointCarrying(const std::string& link) const;
  /// The link that plays `role`: the declared one, else the default (payload: "payload",
  /// piston: "piston", ground reference: the payload's link).
  std::string roleLink(Role role) const;
};

/// Reads a URDF model. Throws InputError naming the file, line and element when the file is
/// missing, not URDF, or uses anything the engines cannot build (a non-prismatic joint, a
/// coupling naming an unknown joint, ...).
ModelDescription loadModelDescription(const std::string& path);
/// The same from URDF text; `displayName` names it in errors.
ModelDescription loadModelDescriptionText(const std::string& xml, const std::string& displayName);

}  // namespace prsls

PRSLS_PUBLIC_END
