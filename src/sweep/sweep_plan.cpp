#include "prsls/sweep/sweep_plan.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "prsls/output/number_format.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/sweep/case_study.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

constexpr long kMaxCases = 100000000;

int lineOf(const YAML::Node& node) { return node.Mark().is_null() ? 0 : node.Mark().line + 1; }

/// A number with its unit from a YAML scalar.
std::pair<double, std::string> quantity(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (!node.IsScalar()) throw InputError(file, lineOf(node), key, "expected a value such as '220 psi' or 0.75");
  const auto parts = splitNumberAndUnit(node.Scalar());
  if (!parts || !std::isfinite(parts->first))
    throw InputError(file, lineOf(node), key, "expected a value such as '220 psi' or 0.75, got '" + node.Scalar() + "'");
  return *parts;
}

/// The two values of a [a, b] list, in one unit.
std::pair<std::pair<double, double>, std::string> pairOf(const YAML::Node& node, const std::string& file,
                                                         const std::string& key) {
  if (!node.IsSequence() || node.size() != 2)
    throw InputError(file, lineOf(node), key, "expected a list of two values, e.g. [13 ft, 15 ft]");
  const auto a = quantity(node[0], file, key), b = quantity(node[1], file, key);
  if (!b.second.empty() && b.second != a.second)
    throw InputError(file, lineOf(node), key, "expected both values in one unit, got '" + a.second + "' and '" + b.second + "'");
  return {{a.first, b.first}, a.second};
}

/// SplitMix64: a counter-based generator, so draw k of case i needs no history.
std::uint64_t splitMix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Uniform in (0, 1), never 0.
double unitDraw(std::uint64_t seed, long index, std::size_t axis, int which) {
  const std::uint64_t bits = splitMix(splitMix(splitMix(seed) ^ static_cast<std::uint64_t>(index)) ^
                                      (static_cast<std::uint64_t>(axis) * 2 + static_cast<std::uint64_t>(which)));
  return (static_cast<double>(bits >> 11) + 0.5) / 9007199254740992.0;
}

}  // namespace

long SweepPlan::caseCount() const {
  long count = samples;
  for (const auto& axis : grid) count *= static_cast<long>(axis.values.size());
  return count;
}

std::vector<double> SweepPlan::valuesOf(long index) const {
  std::vector<double> values(grid.size());
  long rest = index / samples;
  for (std::size_t a = grid.size(); a-- > 0;) {
    const long n = static_cast<long>(grid[a].values.size());
    values[a] = grid[a].values[static_cast<std::size_t>(rest % n)];
    rest /= n;
  }
  for (std::size_t r = 0; r < random.size(); ++r) {
    const RandomAxis& axis = random[r];
    const double u1 = unitDraw(seed, index, r, 0);
    if (axis.law == RandomAxis::Law::Uniform) {
      values.push_back(axis.a + (axis.b - axis.a) * u1);
    } else {
      const double u2 = unitDraw(seed, index, r, 1);  // Box–Muller
      values.push_back(axis.a + axis.b * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2));
    }
  }
  return values;
}

std::vector<std::string> SweepPlan::columns() const {
  std::vector<std::string> names;
  const auto name = [](const std::string& key, const std::string& unit) { return key + " [" + (unit.empty() ? "-" : unit) + "]"; };
  for (const auto& axis : grid) names.push_back(name(axis.key, axis.unit));
  for (const auto& axis : random) names.push_back(name(axis.key, axis.unit));
  return names;
}

YAML::Node SweepPlan::documentOf(long index) const {
  YAML::Node document = YAML::Clone(base);
  const std::vector<double> values = valuesOf(index);
  std::size_t i = 0;
  for (const auto& axis : grid) {
    const std::string number = formatRoundTrip(values[i++], axis.key.c_str());
    setDottedKey(document, axis.key, axis.unit.empty() ? number : number + " " + axis.unit);
  }
  for (const auto& axis : random) {
    const std::string number = formatRoundTrip(values[i++], axis.key.c_str());
    setDottedKey(document, axis.key, axis.unit.empty() ? number : number + " " + axis.unit);
  }
  return document;
}

SweepPlan loadSweepPlan(const std::string& path) {
  std::error_code ignored;
  if (!fs::is_regular_file(path, ignored)) throw InputError(path, 0, "", "no such sweep file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& error) {
    throw InputError(path, error.mark.is_null() ? 0 : error.mark.line + 1, "", "not valid YAML: " + error.msg);
  }
  if (!root.IsMap()) throw InputError(path, 0, "", "expected a mapping with base, grid and/or monte_carlo");
  SweepPlan plan;
  plan.file = path;
  std::set<std::string> seen;
  for (const auto& entry : root) {
    const std::string key = entry.first.Scalar();
    if (!seen.insert(key).second) throw InputError(path, lineOf(entry.first), key, "duplicate key");
    if (key != "base" && key != "grid" && key != "monte_carlo" && key != "engine")
      throw InputError(path, lineOf(entry.first), key, "unknown key; expected base, engine, grid, monte_carlo");
  }
  if (!root["base"] || !root["base"].IsScalar()) throw InputError(path, lineOf(root), "base", "expected the base scenario's path");
  const fs::path here = fs::path(path).parent_path();
  plan.baseFile = (here / root["base"].Scalar()).lexically_normal().string();
  plan.baseDirectory = fs::path(plan.baseFile).parent_path().string();
  if (!fs::is_regular_file(plan.baseFile, ignored))
    throw InputError(path, lineOf(root["base"]), "base", "no scenario at '" + plan.baseFile + "'");
  try {
    plan.base = YAML::LoadFile(plan.baseFile);
  } catch (const YAML::Exception& error) {
    throw InputError(plan.baseFile, error.mark.is_null() ? 0 : error.mark.line + 1, "", "not valid YAML: " + error.msg);
  }
  const Scenario baseScenario = scenarioFromYaml(plan.base, plan.baseFile, plan.baseDirectory);  // must be valid
  if (root["engine"]) {
    plan.engine = root["engine"].as<std::string>("");
    if (plan.engine != "analytic" && plan.engine != "simbody")
      throw InputError(path, lineOf(root["engine"]), "engine", "expected analytic or simbody");
  }

  std::set<std::string> varied;
  if (const YAML::Node grid = root["grid"]) {
    if (!grid.IsMap()) throw InputError(path, lineOf(grid), "grid", "expected a mapping of dotted keys to values");
    for (const auto& entry : grid) {
      const std::string key = entry.first.Scalar();
      const std::string where = "grid." + key;
      if (!varied.insert(key).second) throw InputError(path, lineOf(entry.first), where, "varied twice");
      GridAxis axis{key, "", {}};
      const YAML::Node spec = entry.second;
      if (spec.IsSequence()) {
        if (spec.size() == 0) throw InputError(path, lineOf(spec), where, "expected at least one value");
        for (std::size_t i = 0; i < spec.size(); ++i) {
          const auto [value, unit] = quantity(spec[i], path, where);
          if (i > 0 && unit != axis.unit) throw InputError(path, lineOf(spec[i]), where, "expected every value in one unit");
          axis.unit = unit;
          axis.values.push_back(value);
        }
      } else if (spec.IsMap() && spec["from"] && spec["to"] && spec["steps"] && spec.size() == 3) {
        const auto from = quantity(spec["from"], path, where), to = quantity(spec["to"], path, where);
        if (to.second != from.second) throw InputError(path, lineOf(spec), where, "expected from and to in one unit");
        const long steps = spec["steps"].as<long>(0);
        if (steps < 1 || steps > 1000000) throw InputError(path, lineOf(spec["steps"]), where + ".steps", "expected 1 to 1000000");
        axis.unit = from.second;
        for (long i = 0; i < steps; ++i)
          axis.values.push_back(steps == 1 ? from.first
                                           : from.first + (to.first - from.first) * static_cast<double>(i) /
                                                              static_cast<double>(steps - 1));
      } else {
        throw InputError(path, lineOf(spec), where, "expected a list of values or {from, to, steps}");
      }
      plan.grid.push_back(axis);
    }
  }
  if (const YAML::Node mc = root["monte_carlo"]) {
    if (!mc.IsMap() || !mc["samples"] || !mc["vary"] || !mc["vary"].IsMap())
      throw InputError(path, lineOf(mc), "monte_carlo", "expected samples, seed and vary");
    plan.samples = mc["samples"].as<long>(0);
    if (plan.samples < 1 || plan.samples > kMaxCases)
      throw InputError(path, lineOf(mc["samples"]), "monte_carlo.samples", "expected 1 to 1e8");
    plan.seed = mc["seed"] ? mc["seed"].as<std::uint64_t>(0) : 0;
    for (const auto& entry : mc["vary"]) {
      const std::string key = entry.first.Scalar();
      const std::string where = "monte_carlo.vary." + key;
      if (!varied.insert(key).second) throw InputError(path, lineOf(entry.first), where, "varied twice");
      RandomAxis axis;
      axis.key = key;
      const YAML::Node spec = entry.second;
      if (spec.IsMap() && spec.size() == 1 && spec["normal"]) {
        axis.law = RandomAxis::Law::Normal;
        const auto [ab, unit] = pairOf(spec["normal"], path, where);
        if (!(ab.second >= 0)) throw InputError(path, lineOf(spec), where, "expected a non-negative standard deviation");
        std::tie(axis.a, axis.b) = ab;
        axis.unit = unit;
      } else if (spec.IsMap() && spec.size() == 1 && spec["uniform"]) {
        axis.law = RandomAxis::Law::Uniform;
        const auto [ab, unit] = pairOf(spec["uniform"], path, where);
        if (!(ab.second >= ab.first)) throw InputError(path, lineOf(spec), where, "expected lower <= upper");
        std::tie(axis.a, axis.b) = ab;
        axis.unit = unit;
      } else {
        throw InputError(path, lineOf(spec), where, "expected {normal: [mean, sd]} or {uniform: [low, high]}");
      }
      plan.random.push_back(axis);
    }
  }
  if (plan.caseCount() > kMaxCases) throw InputError(path, 0, "grid", "more than 1e8 cases");
  {
    std::uint64_t hash = 0xcbf29ce484222325ull;  // FNV-1a, 64 bits
    const auto add = [&hash](const std::string& bytes) {
      for (unsigned char c : bytes) hash = (hash ^ c) * 0x100000001b3ull;
      hash = (hash ^ 0xff) * 0x100000001b3ull;  // a separator, so that "ab"+"c" differs from "a"+"bc"
    };
    for (const std::string& file : {path, plan.baseFile, baseScenario.modelFile}) {
      std::ifstream in(file, std::ios::binary);
      add(std::string((std::istreambuf_iterator<char>(in)), {}));
    }
    add(plan.engine);
    add(PRSLS_VERSION);
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
    plan.fingerprint = hex;
  }
  // Every varied key must be one the loader accepts: try the first case.
  try {
    scenarioFromYaml(plan.documentOf(0), plan.baseFile, plan.baseDirectory);
  } catch (const InputError& error) {
    if (error.key().empty() || !varied.count(error.key())) throw;
    throw InputError(path, 0, error.key(), std::string("the first case is not a valid scenario: ") + error.what());
  }
  return plan;
}

}  // namespace prsls
