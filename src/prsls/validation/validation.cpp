#include "prsls/validation/validation.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/input_file.hpp"
#include "prsls/results/summary.hpp"

namespace prsls {
namespace {

int lineOf(const YAML::Node& node) { return node.Mark().is_null() ? 0 : node.Mark().line + 1; }

double number(const YAML::Node& node, const std::string& file, const std::string& key) {
  try {
    const double value = node.as<double>();
    if (std::isfinite(value)) return value;
  } catch (const YAML::Exception&) {
  }
  throw InputError(file, lineOf(node), key, "expected a number");
}

}  // namespace

Reference loadReference(const std::string& path) {
  const YAML::Node root = parseYamlDocument(readInputFile(path, "reference", kMaxYamlInputBytes), path, "reference");
  if (!root.IsMap()) throw InputError(path, lineOf(root), "", "expected a mapping with name and points");
  for (const auto& entry : root) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
    if (key != "name" && key != "points") throw InputError(path, lineOf(entry.first), key, "unknown key; expected name, points");
  }
  if (!root["points"] || !root["points"].IsSequence())
    throw InputError(path, lineOf(root), "points", "expected a list of measured points");
  if (root["points"].size() == 0)
    throw InputError(path, lineOf(root["points"]), "points", "expected at least one measured point, got none");
  Reference reference;
  reference.file = path;
  reference.name = path;
  if (root["name"]) {
    if (!root["name"].IsScalar() || root["name"].Scalar().empty())
      throw InputError(path, lineOf(root["name"]), "name", "expected a non-empty string");
    reference.name = root["name"].Scalar();
  }
  const std::vector<std::string> known = numericSummaryKeys();
  std::map<std::string, int> seen;  // quantity -> the line it was first given at
  for (std::size_t i = 0; i < root["points"].size(); ++i) {
    const YAML::Node point = root["points"][i];
    const std::string where = "points[" + std::to_string(i) + "]";
    if (!point.IsMap() || !point["quantity"] || !point["value"] || !point["uncertainty"] || !point["source"])
      throw InputError(path, lineOf(point), where, "expected quantity, value, uncertainty and source");
    for (const auto& entry : point) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "?";
      if (key != "quantity" && key != "value" && key != "uncertainty" && key != "source")
        throw InputError(path, lineOf(entry.first), where + "." + key,
                         "unknown key; expected quantity, value, uncertainty, source");
    }
    MeasuredPoint m;
    if (!point["quantity"].IsScalar() || !point["source"].IsScalar())
      throw InputError(path, lineOf(point), where, "expected quantity and source as text");
    m.quantity = point["quantity"].Scalar();
    m.source = point["source"].Scalar();
    if (std::find(known.begin(), known.end(), m.quantity) == known.end()) {
      std::string list;
      for (const auto& key : known) list += (list.empty() ? "" : ", ") + key;
      throw InputError(path, lineOf(point["quantity"]), where + ".quantity",
                       "'" + m.quantity + "' is not a numeric quantity of summary.json; expected one of " + list);
    }
    if (const auto [first, inserted] = seen.emplace(m.quantity, lineOf(point["quantity"])); !inserted)
      throw InputError(path, lineOf(point["quantity"]), where + ".quantity",
                       m.quantity + " is measured twice (first at line " + std::to_string(first->second) +
                           "); give each quantity once, with its uncertainty");
    m.value = number(point["value"], path, where + ".value");
    m.uncertainty = number(point["uncertainty"], path, where + ".uncertainty");
    if (!(m.uncertainty > 0)) throw InputError(path, lineOf(point["uncertainty"]), where + ".uncertainty", "expected > 0");
    if (m.source.empty()) throw InputError(path, lineOf(point), where + ".source", "expected where the value comes from");
    reference.points.push_back(m);
  }
  return reference;
}

int ValidatedModel::within() const {
  int count = 0;
  for (const PointComparison& p : points) count += p.withinUncertainty ? 1 : 0;
  return count;
}

std::vector<PointComparison> comparePoints(const Reference& reference, const Summary& summary) {
  const std::vector<SummaryField> fields = summaryFields(summary);
  std::vector<PointComparison> result;
  for (const MeasuredPoint& m : reference.points) {
    const auto field = std::find_if(fields.begin(), fields.end(), [&](const SummaryField& f) { return f.key == m.quantity; });
    if (field == fields.end() || !field->number())
      throw InputError(reference.file, 0, m.quantity, "not a numeric summary quantity of this run");
    PointComparison c;
    c.measured = m;
    c.model = *field->number();
    c.deviation = c.model - m.value;
    c.withinUncertainty = std::abs(c.deviation) <= m.uncertainty;
    result.push_back(c);
  }
  return result;
}

}  // namespace prsls
