#include "prsls/validation/validation.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/input_file.hpp"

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
  if (!root.IsMap() || !root["points"] || !root["points"].IsSequence())
    throw InputError(path, 0, "points", "expected a list of measured points");
  Reference reference;
  reference.file = path;
  reference.name = root["name"] ? root["name"].as<std::string>("") : path;
  for (std::size_t i = 0; i < root["points"].size(); ++i) {
    const YAML::Node point = root["points"][i];
    const std::string where = "points[" + std::to_string(i) + "]";
    if (!point.IsMap() || !point["quantity"] || !point["value"] || !point["uncertainty"] || !point["source"])
      throw InputError(path, lineOf(point), where, "expected quantity, value, uncertainty and source");
    MeasuredPoint m;
    m.quantity = point["quantity"].as<std::string>("");
    m.source = point["source"].as<std::string>("");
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
