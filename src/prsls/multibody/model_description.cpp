#include "prsls/multibody/model_description.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/input_file.hpp"
#include "prsls/scenario/detail/text.hpp"

namespace prsls {
namespace {

/// Collects what urdfdom reports through console_bridge, so that its reason for refusing a
/// file becomes our one-line error instead of text on stderr.
class CapturedLog : public console_bridge::OutputHandler {
public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_.empty()) first_ = text;
  }
  const std::string& firstError() const { return first_; }

private:
  std::string first_;
};

std::mutex& parserMutex() {  // console_bridge's handler is process-wide
  static std::mutex mutex;
  return mutex;
}

std::string attribute(const TiXmlElement& element, const char* name) {
  const char* value = element.Attribute(name);
  return value ? value : "";
}

/// The line of the first <tag name="name"> in the document, 0 if none.
int lineOf(const TiXmlElement* robot, const char* tag, const std::string& name) {
  for (const TiXmlElement* e = robot->FirstChildElement(tag); e; e = e->NextSiblingElement(tag))
    if (attribute(*e, "name") == name) return e->Row();
  return 0;
}

/// urdfdom accepts a link that is the child of two joints (it keeps the last) and joints that
/// close a loop; walking such a "tree" from the root revisits links without end. The walk below
/// relies on every link but the root hanging from exactly one joint, and on every link being
/// reachable from the root, so both are checked here, before any walk.
void requireTree(const urdf::ModelInterface& urdfModel, const TiXmlElement* robot, const std::string& path) {
  std::map<std::string, std::string> jointCarrying;  // child link -> joint (by name)
  // In the file's order, so that the error names the later of two joints.
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const std::string jointName = attribute(*e, "name");
    const urdf::JointConstSharedPtr joint = urdfModel.getJoint(jointName);
    if (!joint) continue;  // urdfdom keeps the first of two joints with the same name
    const auto [earlier, inserted] = jointCarrying.emplace(joint->child_link_name, jointName);
    if (!inserted && earlier->second != jointName)
      throw InputError(path, e->Row(), "joint '" + jointName + "'",
                       "link '" + joint->child_link_name + "' is already the child of joint '" + earlier->second +
                           "'; expected a tree (each link hangs from one joint, no closed loops)");
  }
  std::set<std::string> reached{urdfModel.getRoot()->name};
  std::deque<std::string> pending{urdfModel.getRoot()->name};
  while (!pending.empty()) {  // at most one visit per link: children are unique by the check above
    const urdf::LinkConstSharedPtr link = urdfModel.getLink(pending.front());
    pending.pop_front();
    for (const auto& child : link->child_links)
      if (reached.insert(child->name).second) pending.push_back(child->name);
  }
  for (const auto& [linkName, link] : urdfModel.links_)
    if (!reached.count(linkName))
      throw InputError(path, lineOf(robot, "link", linkName), "link '" + linkName + "'",
                       "not connected to the root link '" + urdfModel.getRoot()->name +
                           "'; expected a tree (a closed loop of joints is not one)");
}

double parseCoefficient(const std::string& text, bool* timesAdvantage) {
  std::string body = text;
  double sign = 1;
  if (!body.empty() && (body[0] == '-' || body[0] == '+')) {
    sign = body[0] == '-' ? -1 : 1;
    body.erase(0, 1);
  }
  if (body == "mechanical_advantage") {
    *timesAdvantage = true;
    return sign;
  }
  *timesAdvantage = false;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value)) throw std::invalid_argument(text);
  return value;
}

void readExtensions(const TiXmlElement* robot, ModelDescription& model) {
  const std::string& file = model.file;
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->ValueStr();
    if (tag == "prsls:coupling") {
      CouplingDescription coupling;
      coupling.name = attribute(*e, "name");
      coupling.line = e->Row();
      const std::string where = "prsls:coupling '" + coupling.name + "'";
      for (const TiXmlElement* t = e->FirstChildElement("prsls:term"); t; t = t->NextSiblingElement("prsls:term")) {
        CouplingTerm term;
        term.joint = attribute(*t, "joint");
        if (!model.findJoint(term.joint))
          throw InputError(file, t->Row(), where, "term names joint '" + term.joint + "', which the model lacks");
        try {
          term.coefficient = parseCoefficient(attribute(*t, "coefficient"), &term.timesMechanicalAdvantage);
        } catch (const std::invalid_argument&) {
          throw InputError(file, t->Row(), where,
                           "coefficient '" + attribute(*t, "coefficient") +
                               "': expected a number or [-]mechanical_advantage");
        }
        // A pulley ratio is a small number; 1e308 would pass for one and break the integrator.
        const double magnitude = std::abs(term.coefficient);
        if (!(magnitude >= 1e-3 && magnitude <= 1e3))
          throw InputError(file, t->Row(), where,
                           "coefficient '" + attribute(*t, "coefficient") +
                               "': expected a magnitude from 0.001 to 1000 (a pulley ratio)");
        coupling.terms.push_back(term);
      }
      const std::string kind = attribute(*e, "kind");
      if (kind == "line") {
        coupling.kind = CouplingKind::Line;
        coupling.from = attribute(*e, "from");
        coupling.to = attribute(*e, "to");
        for (const std::string* end : {&coupling.from, &coupling.to})
          if (!model.findLink(*end))
            throw InputError(file, e->Row(), where,
                             "a line joins two links (from=\"LOWER\" to=\"UPPER\"); the model has no link '" + *end + "'");
        if (coupling.from == coupling.to) throw InputError(file, e->Row(), where, "a line joins two different links");
        if (coupling.terms.empty())
          throw InputError(file, e->Row(), where, "expected at least one <prsls:term joint=… coefficient=…/> (what shortens the line)");
      } else if (!kind.empty() && kind != "linear") {
        throw InputError(file, e->Row(), where, "kind '" + kind + "': expected linear or line");
      } else if (coupling.terms.size() < 2) {
        throw InputError(file, e->Row(), where, "expected at least two <prsls:term joint=… coefficient=…/>");
      }
      model.couplings.push_back(coupling);
    } else if (tag == "prsls:force") {
      ForceDescription force;
      force.line = e->Row();
      for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) force.attributes[a->Name()] = a->Value();
      force.type = attribute(*e, "type");
      force.joint = attribute(*e, "joint");
      force.link = attribute(*e, "link");
      if (force.type.empty()) throw InputError(file, e->Row(), "prsls:force", "missing attribute type");
      if (!force.joint.empty() && !model.findJoint(force.joint))
        throw InputError(file, e->Row(), "prsls:force '" + force.type + "'", "unknown joint '" + force.joint + "'");
      if (!force.link.empty() && !model.findLink(force.link))
        throw InputError(file, e->Row(), "prsls:force '" + force.type + "'", "unknown link '" + force.link + "'");
      model.forces.push_back(force);
    } else if (tag == "prsls:apparent_mass") {
      ApparentMassDescription added{attribute(*e, "link"), attribute(*e, "model"), e->Row()};
      if (!model.findLink(added.link))
        throw InputError(file, e->Row(), "prsls:apparent_mass", "unknown link '" + added.link + "'");
      if (!added.model.empty() && added.model != "hemisphere" && added.model != "porosity_corrected")
        throw InputError(file, e->Row(), "prsls:apparent_mass",
                         "model '" + added.model + "': expected hemisphere or porosity_corrected");
      model.apparentMasses.push_back(added);
    } else if (tag == "prsls:role") {
      const std::string name = attribute(*e, "name");
      RoleDescription role{Role::Payload, attribute(*e, "link"), e->Row()};
      const std::vector<Role> known{Role::Payload, Role::Piston, Role::GroundReference};
      const auto found = std::find_if(known.begin(), known.end(), [&](Role r) { return name == toString(r); });
      if (found == known.end())
        throw InputError(file, e->Row(), "prsls:role '" + name + "'", "unknown role; expected payload, piston or ground_reference");
      role.role = *found;
      if (!model.findLink(role.link))
        throw InputError(file, e->Row(), "prsls:role '" + name + "'", "unknown link '" + role.link + "'");
      for (const RoleDescription& other : model.roles)
        if (other.role == role.role) throw InputError(file, e->Row(), "prsls:role '" + name + "'", "declared twice");
      model.roles.push_back(role);
    } else if (tag.rfind("prsls:", 0) == 0) {
      throw InputError(file, e->Row(), tag, "unknown extension element");
    }
  }
}

}  // namespace

const LinkDescription* ModelDescription::findLink(const std::string& linkName) const {
  for (const auto& link : links)
    if (link.name == linkName) return &link;
  return nullptr;
}

const JointDescription* ModelDescription::findJoint(const std::string& jointName) const {
  for (const auto& joint : joints)
    if (joint.name == jointName) return &joint;
  return nullptr;
}

const char* toString(Role role) {
  switch (role) {
    case Role::Payload: return "payload";
    case Role::Piston: return "piston";
    case Role::GroundReference: return "ground_reference";
  }
  return "?";
}

std::string ModelDescription::roleLink(Role role) const {
  for (const RoleDescription& declared : roles)
    if (declared.role == role) return declared.link;
  return role == Role::GroundReference ? roleLink(Role::Payload) : toString(role);
}

const JointDescription* ModelDescription::jointCarrying(const std::string& link) const {
  for (const auto& joint : joints)
    if (joint.child == link) return &joint;
  return nullptr;
}

namespace {

/// TinyXML parses nested elements by recursion: 60,000 levels exhaust the stack. A URDF
/// nests a handful deep; refuse more than kMaxDepth before the parser sees it. A DOCTYPE (an
/// internal subset can define entities) has no place in one either.
void refuseDeepOrDoctype(const std::string& xml, const std::string& path) {
  constexpr int kMaxDepth = 64;
  int depth = 0, line = 1;
  for (std::size_t i = 0; i < xml.size(); ++i) {
    const char c = xml[i];
    if (c == '\n') ++line;
    if (c != '<' || i + 1 >= xml.size()) continue;
    const char next = xml[i + 1];
    if (next == '!') {
      if (xml.compare(i, 9, "<!DOCTYPE") == 0)
        throw InputError(path, line, "", "a DOCTYPE is not allowed in a URDF model");
      if (xml.compare(i, 4, "<!--") == 0) {  // skip the comment
        const std::size_t end = xml.find("-->", i + 4);
        if (end == std::string::npos) return;  // the parser will say so
        line += static_cast<int>(std::count(xml.begin() + static_cast<long>(i), xml.begin() + static_cast<long>(end), '\n'));
        i = end + 2;
      }
      continue;
    }
    if (next == '?') continue;
    if (next == '/') {
      --depth;
      continue;
    }
    const std::size_t close = xml.find('>', i);
    if (close != std::string::npos && xml[close - 1] == '/') continue;  // <empty/>
    if (++depth > kMaxDepth)
      throw InputError(path, line, "", "elements nested more than " + std::to_string(kMaxDepth) + " deep; a URDF model nests a few");
  }
}

/// A link's <inertial><mass value=…>, as written: urdfdom reads "nan" and "1e-320" without a
/// word. Bodies of a milligram to a thousand tonnes cover every airdrop; outside that the
/// integrator cannot follow them (a 1e30 kg body held Simbody for hours).
void requireLinkMass(const TiXmlElement* robot, const std::string& name, int line, const std::string& path) {
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    if (attribute(*e, "name") != name) continue;
    const TiXmlElement* inertial = e->FirstChildElement("inertial");
    const TiXmlElement* mass = inertial ? inertial->FirstChildElement("mass") : nullptr;
    if (!mass) return;
    const std::string text = attribute(*mass, "value");
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(value) || !(value >= 1e-6 && value <= 1e6))
      throw InputError(path, mass->Row() > 0 ? mass->Row() : line, "link '" + name + "' mass",
                       "expected a mass from 1e-6 to 1e6 kg, got '" + shortened(text, 40) + "'");
    return;
  }
}

}  // namespace

ModelDescription loadModelDescription(const std::string& path) {
  return loadModelDescriptionText(readInputFile(path, "model", kMaxModelInputBytes), path);
}

ModelDescription loadModelDescriptionText(const std::string& xml, const std::string& path) {
  if (const auto bad = firstInvalidUtf8(xml))
    throw InputError(path, lineAt(xml, *bad), "", "not UTF-8 text (byte " + std::to_string(*bad) + "); expected URDF");
  if (xml.size() > kMaxModelInputBytes)
    throw InputError(path, 0, "", "a model may have at most " + std::to_string(kMaxModelInputBytes) + " bytes");
  refuseDeepOrDoctype(xml, path);
  TiXmlDocument document;
  document.Parse(xml.c_str());
  if (document.Error())
    throw InputError(path, document.ErrorRow(), "", std::string("not valid XML: ") + document.ErrorDesc());
  const TiXmlElement* robot = document.RootElement();
  if (!robot || robot->ValueStr() != "robot") throw InputError(path, 0, "", "not a URDF file: expected a <robot> root");

  urdf::ModelInterfaceSharedPtr urdfModel;
  {
    std::lock_guard<std::mutex> lock(parserMutex());
    CapturedLog captured;
    console_bridge::useOutputHandler(&captured);
    urdfModel = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    if (!urdfModel) throw InputError(path, 0, "", "not a valid URDF model: " + captured.firstError());
  }

  const urdf::LinkConstSharedPtr root = urdfModel->getRoot();
  requireTree(*urdfModel, robot, path);

  ModelDescription model;
  model.file = path;
  model.name = urdfModel->getName();
  model.rootLink = root->name;
  // Breadth-first from the root: every parent comes before its children.
  std::deque<urdf::LinkConstSharedPtr> pending(root->child_links.begin(), root->child_links.end());
  while (!pending.empty()) {
    const urdf::LinkConstSharedPtr link = pending.front();
    pending.pop_front();
    LinkDescription linkDescription{link->name, std::nullopt, lineOf(robot, "link", link->name)};
    if (link->inertial) linkDescription.mass = link->inertial->mass;
    requireLinkMass(robot, link->name, linkDescription.line, path);
    const urdf::JointConstSharedPtr joint = link->parent_joint;
    JointDescription jointDescription;
    jointDescription.name = joint->name;
    jointDescription.line = lineOf(robot, "joint", joint->name);
    jointDescription.parent = joint->parent_link_name;
    jointDescription.child = joint->child_link_name;
    switch (joint->type) {
      case urdf::Joint::PRISMATIC: jointDescription.type = "prismatic"; break;
      case urdf::Joint::REVOLUTE: jointDescription.type = "revolute"; break;
      case urdf::Joint::CONTINUOUS: jointDescription.type = "continuous"; break;
      case urdf::Joint::FIXED: jointDescription.type = "fixed"; break;
      case urdf::Joint::FLOATING: jointDescription.type = "floating"; break;
      case urdf::Joint::PLANAR: jointDescription.type = "planar"; break;
      default: jointDescription.type = "unknown"; break;
    }
    if (jointDescription.type != "prismatic")
      throw InputError(path, jointDescription.line, "joint '" + joint->name + "'",
                       "type " + jointDescription.type + "; expected prismatic (every body slides: vertically, or along x and z in a planar model)");
    const urdf::Vector3& axis = joint->axis;
    const double norm = std::sqrt(axis.x * axis.x + axis.y * axis.y + axis.z * axis.z);
    if (!(norm > 0)) throw InputError(path, jointDescription.line, "joint '" + joint->name + "'", "zero axis");
    jointDescription.axis = {axis.x / norm, axis.y / norm, axis.z / norm};
    const urdf::Rotation& rotation = joint->parent_to_joint_origin_transform.rotation;
    if (std::abs(rotation.x) + std::abs(rotation.y) + std::abs(rotation.z) > 1e-12)
      throw InputError(path, jointDescription.line, "joint '" + joint->name + "'",
                       "origin rpy must be zero; give the axis in the parent link's frame");
    const urdf::Vector3& origin = joint->parent_to_joint_origin_transform.position;
    jointDescription.origin = {origin.x, origin.y, origin.z};
    if (joint->limits) {
      jointDescription.lower = joint->limits->lower;
      jointDescription.upper = joint->limits->upper;
    }
    model.links.push_back(linkDescription);
    model.joints.push_back(jointDescription);
    pending.insert(pending.end(), link->child_links.begin(), link->child_links.end());
  }
  readExtensions(robot, model);
  return model;
}

}  // namespace prsls
