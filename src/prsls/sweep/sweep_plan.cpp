#include "prsls/sweep/sweep_plan.hpp"

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include <boost/math/special_functions/erf.hpp>
#include <iomanip>
#include <sstream>

#include "prsls/scenario/detail/bundled_model.hpp"
#include "prsls/version.hpp"
#include "prsls/util/number_format.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/input_file.hpp"
#include "prsls/scenario/quantities.hpp"
#include "prsls/scenario/units.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/sweep/case_study.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

constexpr long kMaxCases = 100000000;
/// A truncated law is drawn by rejection while a draw of the untruncated law lands inside at
/// least this often (the draws are then those of the untruncated law that land inside, the same
/// as ever), and by the inverse of its CDF below it.
constexpr double kLeastAcceptance = 1e-3;
constexpr long kRejectionAttempts = 100000;

int lineOf(const YAML::Node& node) { return node.Mark().is_null() ? 0 : node.Mark().line + 1; }

/// A number with its unit from a YAML scalar.
std::pair<double, std::string> quantity(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (!node.IsScalar()) throw InputError(file, lineOf(node), key, "expected a value such as '220 psi' or 0.75");
  const auto parts = splitNumberAndUnit(node.Scalar());
  if (!parts || !std::isfinite(parts->first))
    throw InputError(file, lineOf(node), key, "expected a value such as '220 psi' or 0.75, got '" + node.Scalar() + "'");
  return *parts;
}

/// `value` given in `unit` expressed in `into`, for the varied key `key` ("" is the key's
/// default unit: a bare number means it, as in a scenario file). Mixed units in a law or a grid
/// ([164.3 in, 1 ft]) are converted so; a key without a dimension takes no unit.
double convertedInto(double value, const std::string& unit, const std::string& into, const std::string& key,
                     const std::string& file, int line, const std::string& where) {
  if (unit == into) return value;
  const QuantityDeclaration* declaration = findQuantity(key);
  if (!declaration || !declaration->dimension)
    throw InputError(file, line, where, key + " is a plain number; expected no unit, got '" + (unit.empty() ? into : unit) + "'");
  const auto perUnit = [&](const std::string& name) {
    try {
      return units::siPerUnit(name.empty() ? declaration->unit : name, *declaration->dimension);
    } catch (const units::UnitError& error) {
      throw InputError(file, line, where, error.what());
    }
  };
  return value * perUnit(unit) / perUnit(into);
}

/// The two values of a [a, b] list, in the first's unit.
std::pair<std::pair<double, double>, std::string> pairOf(const YAML::Node& node, const std::string& file,
                                                         const std::string& key, const std::string& variedKey) {
  if (!node.IsSequence() || node.size() != 2)
    throw InputError(file, lineOf(node), key, "expected a list of two values, e.g. [13 ft, 15 ft]");
  const auto a = quantity(node[0], file, key), b = quantity(node[1], file, key);
  return {{a.first, convertedInto(b.first, b.second, a.second, variedKey, file, lineOf(node[1]), key)}, a.second};
}

/// A whole number written as digits (or in exponent notation, 1e3) from lowest to highest.
long wholeNumber(const YAML::Node& node, const std::string& file, const std::string& key, long lowest, long highest) {
  const std::string expected = "expected a whole number from " + std::to_string(lowest) + " to " +
                               std::to_string(highest);
  if (!node.IsScalar()) throw InputError(file, lineOf(node), key, expected);
  const std::string& text = node.Scalar();
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(value) || value != std::floor(value) ||
      value < static_cast<double>(lowest) || value > static_cast<double>(highest))
    throw InputError(file, lineOf(node), key, expected + ", got '" + text + "'");
  return static_cast<long>(value);
}

/// A seed: digits only, 0 to 2^64 − 1 (every draw is a function of it and the case).
std::uint64_t seedOf(const YAML::Node& node, const std::string& file) {
  const std::string expected = "expected a whole number from 0 to 18446744073709551615";
  if (!node.IsScalar() || node.Scalar().empty() || node.Scalar().size() > 20 ||
      node.Scalar().find_first_not_of("0123456789") != std::string::npos)
    throw InputError(file, lineOf(node), "monte_carlo.seed",
                     expected + (node.IsScalar() ? ", got '" + node.Scalar() + "'" : std::string()));
  errno = 0;
  const unsigned long long value = std::strtoull(node.Scalar().c_str(), nullptr, 10);
  if (errno == ERANGE) throw InputError(file, lineOf(node), "monte_carlo.seed", expected + ", got '" + node.Scalar() + "'");
  return value;
}

/// Keys the loader reads as numbers without a declaration of their own (whole numbers).
bool isWholeNumberKey(const std::string& key) {
  return key == "retractor.mechanical_advantage" || key == "suspension_lines.segments" || key == "risers.segments";
}

/// The words of a word key, or nullptr.
const std::vector<std::string>* wordsOf(const std::string& key) {
  for (const auto& [name, words] : wordKeys())
    if (name == key) return &words;
  return nullptr;
}

/// A key a sweep may vary: a declared quantity, one of the loader's whole-number keys or a word key.
void checkVariedKey(const std::string& key, const std::string& file, int line, const std::string& where) {
  if (findQuantity(key) || isWholeNumberKey(key) || wordsOf(key)) return;
  throw InputError(file, line, where,
                   "not a scenario key a sweep can vary; expected a numeric key of the scenario's table (README), "
                   "e.g. retractor.initial_pressure");
}

/// `value` in `unit` checked as the loader checks its key alone (its range), at the sweep file's line.
void checkVariedValue(const std::string& key, double value, const std::string& unit, const std::string& file, int line,
                      const std::string& where) {
  const QuantityDeclaration* declaration = findQuantity(key);
  if (!declaration) return;  // a whole-number key: the loader decides, case by case
  const std::string number = formatRoundTrip(value, key.c_str());
  try {
    declaredValueFromText(*declaration, unit.empty() ? number : number + " " + unit, file, line);
  } catch (const InputError& error) {
    throw InputError(file, line, where, error.reason());
  }
}

/// count × factor, or nullopt past kMaxCases (no overflow on the way).
std::optional<long> timesWithin(long count, long factor) {
  if (factor <= 0 || count > kMaxCases / factor) return std::nullopt;
  return count * factor;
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

/// The largest |z| a Box–Muller draw of unitDraw's can reach (u1 is at least 2^-54): 8.65. A
/// normal law reaches no further than this many standard deviations from its mean, so whether
/// a law can leave a key's range is decided exactly, not by a tail probability.
const double kFarthestNormalDraw = std::sqrt(-2 * std::log(0.5 / 9007199254740992.0));

/// The standard normal's probability below z, and its inverse, from the complementary error
/// function (Boost.Math) so that tails keep their digits: Φ(z) = erfc(−z/√2)/2.
double normalBelow(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

/// A draw of the standard normal truncated to [lo, hi] by the inverse of its CDF, from u in
/// (0, 1). Far in a tail the side's own tail probability is used (Φ(−z) for an interval above
/// the mean), where Φ itself would round to 1.
double truncatedStandardNormal(double lo, double hi, double u) {
  if (lo > 0) return -truncatedStandardNormal(-hi, -lo, 1 - u);  // the upper tail, mirrored
  // Here lo ≤ 0: Φ(lo) keeps its digits; Φ(hi) may be near 1 only if the interval is wide.
  const double plo = normalBelow(lo), phi = normalBelow(hi);
  const double p = std::clamp(plo + u * (phi - plo), std::numeric_limits<double>::min(), 1.0);
  const double z = -std::sqrt(2.0) * boost::math::erfc_inv(2 * p);
  return std::clamp(z, lo, hi);
}

/// The law's standardised truncation bounds (of z, or of the logarithm's z for a lognormal).
std::pair<double, double> standardBounds(const RandomAxis& axis) {
  const double inf = std::numeric_limits<double>::infinity();
  const bool log = axis.law == RandomAxis::Law::Lognormal;
  const auto z = [&](std::optional<double> bound, double otherwise) {
    if (!bound) return otherwise;
    if (log) return *bound > 0 ? (std::log(*bound) - std::log(axis.a)) / axis.b : -inf;
    return (*bound - axis.a) / axis.b;
  };
  return {z(axis.min, -inf), z(axis.max, inf)};
}

/// One draw of `axis` for case `index`.
double drawOf(const RandomAxis& axis, std::uint64_t seed, long index, std::size_t r) {
  const bool truncatable = axis.law == RandomAxis::Law::Normal || axis.law == RandomAxis::Law::Lognormal;
  const auto fromStandard = [&](double z) {
    return axis.law == RandomAxis::Law::Normal ? axis.a + axis.b * z : axis.a * std::exp(axis.b * z);
  };
  if (truncatable && axis.inverseCdf) {
    const auto [lo, hi] = standardBounds(axis);
    return std::clamp(fromStandard(truncatedStandardNormal(lo, hi, unitDraw(seed, index, r, 0))),
                      axis.min.value_or(-std::numeric_limits<double>::infinity()),
                      axis.max.value_or(std::numeric_limits<double>::infinity()));
  }
  // Rejection: attempt k uses the axis's streams 2·(r + 1000·k) and 2·(r + 1000·k) + 1, so
  // attempt 0 is the first draw of the untruncated law, whatever the truncation. The plan
  // draws this way only while a draw lands inside at least once in kLeastAcceptance, so the
  // budget fails once in e^100.
  for (long attempt = 0; attempt < kRejectionAttempts; ++attempt) {
    const std::size_t stream = r + 1000 * static_cast<std::size_t>(attempt);
    const double u1 = unitDraw(seed, index, stream, 0);
    double value = 0;
    switch (axis.law) {
      case RandomAxis::Law::Uniform: value = axis.a + (axis.b - axis.a) * u1; break;
      case RandomAxis::Law::Triangular: {
        const double lo = axis.a, mode = axis.b, hi = axis.c;
        const double split = hi > lo ? (mode - lo) / (hi - lo) : 0.5;
        value = u1 < split ? lo + std::sqrt(u1 * (hi - lo) * (mode - lo)) : hi - std::sqrt((1 - u1) * (hi - lo) * (hi - mode));
        break;
      }
      case RandomAxis::Law::Normal:
      case RandomAxis::Law::Lognormal: {
        const double u2 = unitDraw(seed, index, stream, 1);  // Box–Muller
        value = fromStandard(std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2));
        break;
      }
    }
    if ((!axis.min || value >= *axis.min) && (!axis.max || value <= *axis.max)) return value;
  }
  const auto [lo, hi] = standardBounds(axis);
  return fromStandard(truncatedStandardNormal(lo, hi, unitDraw(seed, index, r, 0)));
}

}  // namespace

const std::vector<std::pair<std::string, std::vector<std::string>>>& wordKeys() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> keys = {
      {"simulation.formulation", formulationWords()},
      {"simulation.scheme", {"adaptive", "listing", "refined"}},
      {"gas.process", {"adiabatic", "isothermal", "polytropic"}},
      {"retractor.valve_model", {"pressure_ramp", "orifice"}},
      {"parachute.apparent_mass", {"hemisphere", "porosity_corrected"}},
  };
  return keys;
}

std::string CaseSettings::describe() const {
  std::ostringstream text;
  text.precision(17);
  text << "engine " << engine << "; formulation " << (formulation ? toString(*formulation) : "the base's") << "; scheme "
       << (scheme ? toString(*scheme) : "the base's") << "; target " << targetSpeed << " m/s; altimeter error "
       << altimeterError << " m; cliff margin " << cliffMargin << " m";
  if (loadFactorLimit != 10) text << "; g limit " << loadFactorLimit;  // the default's plans keep their fingerprint
  return text.str();
}

std::string describeLaw(const RandomAxis& axis) {
  std::ostringstream text;
  text.precision(6);
  const std::string unit = axis.unit.empty() ? "" : " " + axis.unit;
  switch (axis.law) {
    case RandomAxis::Law::Normal: text << "normal, mean " << axis.a << unit << ", sd " << axis.b << unit; break;
    case RandomAxis::Law::Lognormal: text << "lognormal, median " << axis.a << unit << ", sd of the logarithm " << axis.b; break;
    case RandomAxis::Law::Uniform: text << "uniform from " << axis.a << " to " << axis.b << unit; break;
    case RandomAxis::Law::Triangular:
      text << "triangular from " << axis.a << " to " << axis.c << unit << ", most likely " << axis.b << unit;
      break;
  }
  // The bounds as the law's own numbers are written (six significant digits), not to_string's
  // six decimals ("[0.450000, 1.050000]").
  if (axis.min || axis.max) {
    text << ", truncated to [";
    if (axis.min) text << *axis.min; else text << "-inf";
    text << ", ";
    if (axis.max) text << *axis.max; else text << "inf";
    text << "]" << unit;
    if (axis.inverseCdf)
      text << " (drawn by the inverse of its CDF: only " << std::setprecision(2) << axis.acceptance * 100
           << " % of the untruncated law lies inside)";
  }
  return text.str();
}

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
  for (std::size_t r = 0; r < random.size(); ++r) values.push_back(drawOf(random[r], seed, index, r));
  return values;
}

std::vector<std::string> SweepPlan::columns() const {
  std::vector<std::string> names;
  const auto name = [](const std::string& key, const std::string& unit) { return key + " [" + (unit.empty() ? "-" : unit) + "]"; };
  for (const auto& axis : grid) names.push_back(name(axis.key, axis.unit));
  for (const auto& axis : random) names.push_back(name(axis.key, axis.unit));
  return names;
}

std::vector<std::string> SweepPlan::valueTexts(long index) const {
  const std::vector<double> values = valuesOf(index);
  std::vector<std::string> texts;
  for (std::size_t i = 0; i < values.size(); ++i)
    texts.push_back(i < grid.size() && !grid[i].words.empty() ? grid[i].words[static_cast<std::size_t>(values[i])]
                                                               : formatRoundTrip(values[i], "varied value"));
  return texts;
}

std::vector<std::string> SweepPlan::wordColumns() const {
  std::vector<std::string> names;
  const std::vector<std::string> all = columns();
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (!grid[i].words.empty()) names.push_back(all[i]);
  return names;
}

YAML::Node SweepPlan::documentOf(long index) const {
  YAML::Node document = YAML::Clone(base);
  const std::vector<double> values = valuesOf(index);
  std::size_t i = 0;
  for (const auto& axis : grid) {
    if (!axis.words.empty()) {
      setDottedKey(document, axis.key, axis.words[static_cast<std::size_t>(values[i++])]);
      continue;
    }
    const std::string number = formatRoundTrip(values[i++], axis.key.c_str());
    setDottedKey(document, axis.key, axis.unit.empty() ? number : number + " " + axis.unit);
  }
  if (settings.formulation) setDottedKey(document, "simulation.formulation", toString(*settings.formulation));
  if (settings.scheme) setDottedKey(document, "simulation.scheme", toString(*settings.scheme));
  for (const auto& axis : random) {
    const std::string number = formatRoundTrip(values[i++], axis.key.c_str());
    setDottedKey(document, axis.key, axis.unit.empty() ? number : number + " " + axis.unit);
  }
  return document;
}

Scenario SweepPlan::scenarioOf(long index) const {
  // A case's document is a copy without the base's line marks: its keys are at the base's
  // lines, and a varied key's value (the sweep file's) at none.
  const auto isVaried = [&](const std::string& key) {
    for (const auto& axis : grid)
      if (axis.key == key) return true;
    for (const auto& axis : random)
      if (axis.key == key) return true;
    return false;
  };
  const auto lineOfKey = [&](const std::string& key) {
    return !baseScenario || isVaried(key) ? 0 : baseScenario->lineOf(key);
  };
  if (baseScenario && !directKeys.empty()) {
    try {
      Scenario scenario = *baseScenario;
      const std::vector<double> values = valuesOf(index);
      std::size_t i = 0;
      const auto set = [&](const std::string& key, const std::string& unit) {
        if (!directKeys[i]) {  // simulation.formulation or simulation.scheme, in words
          const std::string& word = grid[i].words[static_cast<std::size_t>(values[i])];
          ++i;
          if (key == "simulation.formulation")
            scenario.simulation.formulation = *formulationNamed(word);
          else
            scenario.simulation.scheme = word == "listing" ? Scheme::Listing : word == "refined" ? Scheme::Refined : Scheme::Adaptive;
          scenario.keyLines.erase(key);
          return;
        }
        const QuantityDeclaration& declaration = *directKeys[i];
        const std::string number = formatRoundTrip(values[i++], key.c_str());
        const double si = declaredValueFromText(declaration, unit.empty() ? number : number + " " + unit, baseFile, 0);
        if (key == "simulation.activation_height") scenario.simulation.activationHeight.emplace();
        if (key == "parachute.distance_from_payload") scenario.parachute.distanceFromPayload.emplace();
        if (key == "gas.initial_temperature") scenario.chargeTemperatureGiven = true;
        *declaration.field(scenario) = si;
        scenario.keyLines.erase(key);
      };
      for (const auto& axis : grid) set(axis.key, axis.unit);
      for (const auto& axis : random) set(axis.key, axis.unit);
      deriveAtmosphere(scenario);  // the drop zone's air from a varied elevation or offset
      chooseBundledModel(scenario);  // a varied wind or swing takes the planar model, as the loader would
      if (settings.formulation) scenario.simulation.formulation = *settings.formulation;
      if (settings.scheme) scenario.simulation.scheme = *settings.scheme;
      if (!basePistonStepGiven) scenario.simulation.pistonStep = defaultPistonStep(scenario.retractor.stroke);
      if (pistonLighterThanPayload(scenario) && pistonStepWithinStroke(scenario) && atMostAMillionStations(scenario))
        return scenario;
    } catch (const InputError&) {
    }
  }
  try {
    Scenario scenario = scenarioFromYaml(documentOf(index), baseFile, baseDirectory);
    if (baseScenario) {
      scenario.keyLines.clear();
      for (const auto& [key, line] : baseScenario->keyLines)
        if (!isVaried(key)) scenario.keyLines.emplace(key, line);
    }
    return scenario;
  } catch (const InputError& error) {
    // One rule for every case: a varied key's value is the sweep file's, at its line there; a
    // check across keys that refuses the case is blamed on the varied key it names (else the
    // first), since the base alone passed it.
    auto blamed = variedAt.find(error.key());
    if (blamed == variedAt.end())
      for (auto it = variedAt.begin(); it != variedAt.end(); ++it)
        if (error.reason().find(it->first) != std::string::npos) blamed = it;
    if (blamed == variedAt.end()) blamed = variedAt.begin();
    if (blamed == variedAt.end()) throw InputError(error.file(), lineOfKey(error.key()), error.key(), error.reason());
    const std::string reason = blamed->first == error.key() ? error.reason() : error.key() + " " + error.reason();
    throw InputError(file, blamed->second.first, blamed->second.second, reason);
  }
}

std::vector<std::pair<std::string, std::string>> describeAxes(const SweepPlan& plan) {
  std::vector<std::pair<std::string, std::string>> axes;
  const auto withUnit = [](double v, const std::string& unit) {
    std::ostringstream text;
    text.precision(6);
    text << v;
    return text.str() + (unit.empty() ? "" : " " + unit);
  };
  for (const GridAxis& axis : plan.grid)
    axes.emplace_back(axis.key, axis.values.size() == 1
                                    ? "fixed at " + withUnit(axis.values.front(), axis.unit)
                                    : "a grid of " + std::to_string(axis.values.size()) + " values from " +
                                          withUnit(axis.values.front(), "") + " to " + withUnit(axis.values.back(), axis.unit));
  for (const RandomAxis& axis : plan.random) axes.emplace_back(axis.key, describeLaw(axis));
  return axes;
}

std::string describePlan(const SweepPlan& plan) {
  std::string text;
  for (const auto& [key, how] : describeAxes(plan)) text += (text.empty() ? "" : "; ") + key + " " + how;
  if (!plan.random.empty())
    text += " (" + std::to_string(plan.samples) + " draws" + (plan.grid.empty() ? "" : " per grid point") + ", seed " +
            std::to_string(plan.seed) + ")";
  return text.empty() ? "the base scenario alone" : text;
}

namespace {

/// Whether a case may drift: the base or a varied key asks for what only a planar model moves.
/// A steady vertical wind alone moves nothing sideways (it runs on the one-dimensional models).
bool mayDrift(const SweepPlan& plan) {
  const YAML::Node& base = plan.base;
  bool drifts = false;
  if (const YAML::Node wind = base["wind"]; wind && wind.IsMap())
    for (const auto& entry : wind) drifts = drifts || entry.first.as<std::string>() != "vertical";
  for (const char* key : kPlanarKeys) {
    const std::string dotted(key);
    const std::size_t dot = dotted.find('.');
    drifts = drifts || (base[dotted.substr(0, dot)] && base[dotted.substr(0, dot)][dotted.substr(dot + 1)]);
  }
  for (const std::string& column : plan.columns()) {
    drifts = drifts || (column.rfind("wind.", 0) == 0 && column != "wind.vertical");
    for (const char* key : kPlanarKeys) drifts = drifts || column.rfind(key, 0) == 0;
  }
  return drifts;
}

}  // namespace

SweepPlan loadSweepPlan(const std::string& path, const SweepOverrides& overrides) {
  std::error_code ignored;
  const YAML::Node root = parseYamlDocument(readInputFile(path, "sweep", kMaxYamlInputBytes), path, "sweep");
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
  plan.base = parseYamlDocument(readInputFile(plan.baseFile, "scenario", kMaxYamlInputBytes), plan.baseFile, "scenario");
  const Scenario baseScenario = scenarioFromYaml(plan.base, plan.baseFile, plan.baseDirectory);  // must be valid
  if (root["engine"]) {
    plan.settings.engine = root["engine"].IsScalar() ? root["engine"].Scalar() : std::string();
    if (plan.settings.engine != "auto" && plan.settings.engine != "analytic" && plan.settings.engine != "simbody")
      throw InputError(path, lineOf(root["engine"]), "engine", "expected auto, analytic or simbody");
  }
  if (overrides.engine) plan.settings.engine = *overrides.engine;
  plan.settings.formulation = overrides.formulation;
  plan.settings.scheme = overrides.scheme;
  if (overrides.targetSpeed) plan.settings.targetSpeed = *overrides.targetSpeed;
  if (overrides.altimeterError) plan.settings.altimeterError = *overrides.altimeterError;
  if (overrides.cliffMargin) plan.settings.cliffMargin = *overrides.cliffMargin;
  if (overrides.loadFactorLimit) plan.settings.loadFactorLimit = *overrides.loadFactorLimit;

  std::map<std::string, std::pair<int, std::string>> varied;  // key -> its line and section in the sweep file
  if (const YAML::Node grid = root["grid"]) {
    if (!grid.IsMap()) throw InputError(path, lineOf(grid), "grid", "expected a mapping of dotted keys to values");
    // Keys and counts are checked before any axis is expanded: a plan of a billion cases is
    // refused from its numbers, not after it has filled the memory.
    long count = 1;
    for (const auto& entry : grid) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
      const std::string where = "grid." + key;
      checkVariedKey(key, path, lineOf(entry.first), where);
      if (!varied.emplace(key, std::make_pair(lineOf(entry.first), where)).second) throw InputError(path, lineOf(entry.first), where, "varied twice");
      const YAML::Node spec = entry.second;
      long values = 0;
      if (spec.IsSequence()) {
        values = static_cast<long>(spec.size());
      } else if (spec.IsMap() && spec["from"] && spec["to"] && spec["steps"] && spec.size() == 3) {
        values = wholeNumber(spec["steps"], path, where + ".steps", 1, 1000000);
      } else {
        throw InputError(path, lineOf(spec), where, "expected a list of values or {from, to, steps}");
      }
      if (values == 0) throw InputError(path, lineOf(spec), where, "expected at least one value");
      const auto grown = timesWithin(count, values);
      if (!grown) throw InputError(path, lineOf(entry.first), where, "the grid has more than 1e8 cases; a sweep may have at most 1e8");
      count = *grown;
    }
    for (const auto& entry : grid) {
      const std::string key = entry.first.Scalar();
      const std::string where = "grid." + key;
      GridAxis axis{key, "", {}, {}};
      const YAML::Node spec = entry.second;
      if ((key == "simulation.formulation" && overrides.formulation) || (key == "simulation.scheme" && overrides.scheme))
        throw InputError(path, lineOf(entry.first), where, "the command line sets it for every case too; expected one of the two");
      if (const std::vector<std::string>* words = wordsOf(key)) {
        if (!spec.IsSequence())
          throw InputError(path, lineOf(spec), where, "expected a list of words, e.g. [" + words->front() + ", " + words->back() + "]");
        for (std::size_t i = 0; i < spec.size(); ++i) {
          const std::string word = spec[i].IsScalar() ? spec[i].Scalar() : std::string();
          const auto found = std::find(words->begin(), words->end(), word);
          if (found == words->end()) {
            std::string list;
            for (const std::string& w : *words) list += (list.empty() ? "" : ", ") + w;
            throw InputError(path, lineOf(spec[i]), where, "expected one of " + list + ", got '" + word + "'");
          }
          if (std::find(axis.words.begin(), axis.words.end(), word) != axis.words.end())
            throw InputError(path, lineOf(spec[i]), where, "'" + word + "' is given twice");
          axis.values.push_back(static_cast<double>(axis.words.size()));
          axis.words.push_back(word);
        }
      } else if (spec.IsSequence()) {
        for (std::size_t i = 0; i < spec.size(); ++i) {
          const auto [given, unit] = quantity(spec[i], path, where);
          if (i == 0) axis.unit = unit;
          const double value = convertedInto(given, unit, axis.unit, key, path, lineOf(spec[i]), where);
          checkVariedValue(key, value, axis.unit, path, lineOf(spec[i]), where);
          axis.values.push_back(value);
        }
      } else {
        const auto from = quantity(spec["from"], path, where), toGiven = quantity(spec["to"], path, where);
        const long steps = wholeNumber(spec["steps"], path, where + ".steps", 1, 1000000);
        axis.unit = from.second;
        const double to = convertedInto(toGiven.first, toGiven.second, axis.unit, key, path, lineOf(spec["to"]), where);
        checkVariedValue(key, from.first, axis.unit, path, lineOf(spec["from"]), where);
        checkVariedValue(key, to, axis.unit, path, lineOf(spec["to"]), where);
        for (long i = 0; i < steps; ++i)
          axis.values.push_back(steps == 1 ? from.first
                                           : from.first + (to - from.first) * static_cast<double>(i) /
                                                              static_cast<double>(steps - 1));
      }
      plan.grid.push_back(axis);
    }
  }
  if (const YAML::Node mc = root["monte_carlo"]) {
    if (!mc.IsMap() || !mc["samples"] || !mc["vary"] || !mc["vary"].IsMap())
      throw InputError(path, lineOf(mc), "monte_carlo", "expected samples, seed and vary");
    for (const auto& entry : mc) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string("?");
      if (key != "samples" && key != "seed" && key != "vary")
        throw InputError(path, lineOf(entry.first), "monte_carlo." + key, "unknown key; expected samples, seed, vary");
    }
    plan.samples = wholeNumber(mc["samples"], path, "monte_carlo.samples", 1, kMaxCases);
    plan.seed = mc["seed"] ? seedOf(mc["seed"], path) : 0;
    for (const auto& entry : mc["vary"]) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
      const std::string where = "monte_carlo.vary." + key;
      checkVariedKey(key, path, lineOf(entry.first), where);
      if (!varied.emplace(key, std::make_pair(lineOf(entry.first), where)).second) throw InputError(path, lineOf(entry.first), where, "varied twice");
      RandomAxis axis;
      axis.key = key;
      const YAML::Node spec = entry.second;
      static const std::vector<std::pair<std::string, RandomAxis::Law>> laws = {
          {"normal", RandomAxis::Law::Normal}, {"lognormal", RandomAxis::Law::Lognormal},
          {"uniform", RandomAxis::Law::Uniform}, {"triangular", RandomAxis::Law::Triangular}};
      std::string law;
      if (spec.IsMap())
        for (const auto& [name, value] : laws)
          if (spec[name]) law = name, axis.law = value;
      const bool truncatable = axis.law == RandomAxis::Law::Normal || axis.law == RandomAxis::Law::Lognormal;
      if (law.empty() || !spec.IsMap() ||
          spec.size() != 1u + (spec["min"] ? 1u : 0u) + (spec["max"] ? 1u : 0u) || (!truncatable && spec.size() != 1u))
        throw InputError(path, lineOf(spec), where,
                         "expected {normal: [mean, sd]}, {lognormal: [median, sd of the log]} (either with optional "
                         "min: and max:), {uniform: [low, high]} or {triangular: [low, mode, high]}");
      const YAML::Node parameters = spec[law];
      if (axis.law == RandomAxis::Law::Triangular) {
        if (!parameters.IsSequence() || parameters.size() != 3)
          throw InputError(path, lineOf(spec), where, "expected [low, mode, high]");
        const auto lo = quantity(parameters[0], path, where), modeGiven = quantity(parameters[1], path, where),
                   hiGiven = quantity(parameters[2], path, where);
        const double mode = convertedInto(modeGiven.first, modeGiven.second, lo.second, key, path, lineOf(parameters[1]), where);
        const double hi = convertedInto(hiGiven.first, hiGiven.second, lo.second, key, path, lineOf(parameters[2]), where);
        if (!(lo.first <= mode && mode <= hi && lo.first < hi))
          throw InputError(path, lineOf(spec), where, "expected low <= mode <= high, low < high");
        axis.a = lo.first, axis.b = mode, axis.c = hi, axis.unit = lo.second;
      } else {
        const auto [ab, unit] = pairOf(parameters, path, where, key);
        std::tie(axis.a, axis.b) = ab;
        axis.unit = unit;
        // A lognormal's second parameter is the logarithm's sd, a plain number: convert back.
        if (axis.law == RandomAxis::Law::Lognormal && parameters[1].IsScalar()) {
          const auto sd = quantity(parameters[1], path, where);
          if (!sd.second.empty())
            throw InputError(path, lineOf(parameters[1]), where, "the sd of the logarithm is a plain number; expected no unit");
          axis.b = sd.first;
        }
        if (axis.law == RandomAxis::Law::Uniform && !(axis.b >= axis.a))
          throw InputError(path, lineOf(spec), where, "expected lower <= upper");
        if (truncatable && !(axis.b >= 0))
          throw InputError(path, lineOf(spec), where, "expected a non-negative standard deviation");
        if (axis.law == RandomAxis::Law::Lognormal && !(axis.a > 0))
          throw InputError(path, lineOf(spec), where, "expected a positive median");
      }
      for (const char* bound : {"min", "max"})
        if (spec[bound]) {
          const auto [given, unit] = quantity(spec[bound], path, where + "." + bound);
          const double value = convertedInto(given, unit, axis.unit, key, path, lineOf(spec[bound]), where + "." + bound);
          (std::string(bound) == "min" ? axis.min : axis.max) = value;
        }
      if (axis.min && axis.max && !(*axis.max > *axis.min))
        throw InputError(path, lineOf(spec), where, "expected min < max");
      if (truncatable && (axis.min || axis.max)) {
        if (!(axis.b > 0))
          throw InputError(path, lineOf(spec), where, "expected a positive standard deviation for a truncated law");
        const auto [lo, hi] = standardBounds(axis);
        axis.acceptance = std::max(0.0, normalBelow(hi) - normalBelow(lo));
        if (lo > 0) axis.acceptance = normalBelow(-lo) - normalBelow(-hi);  // the upper tail's own digits
        if (!(hi > lo))
          throw InputError(path, lineOf(spec), where, describeLaw(axis) + " has no room between min and max");
        axis.inverseCdf = axis.acceptance < kLeastAcceptance;
      }
      // Whatever the law can draw must be a value the key accepts, or the plan is refused now
      // rather than its cases one by one later.
      if (const QuantityDeclaration* declared = findQuantity(key)) {
        // The law's own unit must be one of the key's dimension (a grid's is checked as it is read).
        const auto perUnitOf = [&](const std::string& unit) {
          try {
            return units::siPerUnit(unit, *declared->dimension);
          } catch (const units::UnitError& error) {
            throw InputError(path, lineOf(spec), where,
                             std::string(error.what()) + "; expected a " + units::dimensionName(*declared->dimension) +
                                 " such as '1 " + declared->unit + "' (a bare number is in " + declared->unit + ")");
          }
        };
        const double perUnit = declared->dimension ? perUnitOf(axis.unit.empty() ? declared->unit : axis.unit) : 1.0;
        const double perDeclared = declared->dimension ? units::siPerUnit(declared->unit, *declared->dimension) : 1.0;
        const double scale = perUnit / perDeclared;
        double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
        if (axis.law == RandomAxis::Law::Uniform) lo = axis.a, hi = axis.b;
        if (axis.law == RandomAxis::Law::Triangular) lo = axis.a, hi = axis.c;
        if (axis.law == RandomAxis::Law::Normal)
          lo = axis.a - kFarthestNormalDraw * axis.b, hi = axis.a + kFarthestNormalDraw * axis.b;
        if (axis.law == RandomAxis::Law::Lognormal)
          lo = axis.a * std::exp(-kFarthestNormalDraw * axis.b), hi = axis.a * std::exp(kFarthestNormalDraw * axis.b);
        if (axis.min) lo = std::max(lo, *axis.min);
        if (axis.max) hi = std::min(hi, *axis.max);
        const bool zeroAllowed = declared->lowerExclusive < 0 && declared->lowerExclusive > -1e-200;
        const bool below = zeroAllowed ? lo * scale < 0 : !(lo * scale > declared->lowerExclusive);
        if (below || !(hi * scale <= declared->upperInclusive))
          throw InputError(path, lineOf(spec), where,
                           describeLaw(axis) + " can draw values outside " + key + "'s range (" + rangeText(*declared) +
                               "); truncate it with min: and max: inside that range");
      }
      plan.random.push_back(axis);
    }
  }
  {
    long count = plan.samples;
    for (const GridAxis& axis : plan.grid) {
      const auto grown = timesWithin(count, static_cast<long>(axis.values.size()));
      if (!grown)
        throw InputError(path, lineOf(root["monte_carlo"]["samples"]), "monte_carlo.samples",
                         "the grid's points times the draws are more than 1e8 cases; a sweep may have at most 1e8");
      count = *grown;
    }
  }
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
    add(plan.settings.describe());
    add(PRSLS_VERSION_STRING);
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
    plan.fingerprint = hex;
  }
  plan.baseScenario = std::make_shared<const Scenario>(baseScenario);
  const YAML::Node& base = plan.base;  // const: looking a key up must not add it
  plan.basePistonStepGiven = base["simulation"] && base["simulation"]["piston_step"];
  // Keys scenarioOf may set straight into the base scenario: declared quantities the loader
  // reads whenever the base gives them, with no bound that depends on another key (a
  // polytropic exponent is bounded by k) and outside the elastic lines' sections (whose checks
  // across keys stay with the loader); and the activation height, which a base may omit.
  std::vector<std::string> keys;
  for (const GridAxis& axis : plan.grid) keys.push_back(axis.key);
  for (const RandomAxis& axis : plan.random) keys.push_back(axis.key);
  for (const std::string& key : keys) {
    if (key == "simulation.formulation" || key == "simulation.scheme") {
      plan.directKeys.push_back(nullptr);  // set as words (scenarioOf)
      continue;
    }
    const QuantityDeclaration* declaration = findQuantity(key);
    const bool direct = declaration && key != "gas.polytropic_exponent" && key != "gas.specific_heat_ratio" &&
                        key.rfind("suspension_lines.", 0) != 0 && key.rfind("risers.", 0) != 0 &&
                        (declaration->present(baseScenario) || key == "simulation.activation_height");
    if (!direct) {
      plan.directKeys.clear();
      break;
    }
    plan.directKeys.push_back(declaration);
  }
  plan.variedAt = varied;
  // Every varied key must be one the loader accepts for this base whatever its value (a key of
  // the orifice valve in a scenario without one is not, nor a line's length without the rest
  // of its section): try the first case. A refusal of its values across keys (a payload lighter
  // than the piston) is that case's alone, a row like any other's.
  try {
    plan.scenarioOf(0);
  } catch (const InputError& error) {
    const std::string& reason = error.reason();
    const bool structural = reason.find("applies to") != std::string::npos ||
                            reason.find("missing required key") != std::string::npos ||
                            reason.find("unknown key") != std::string::npos;
    if (structural) throw;
  }
  const YAML::Node pad = plan.documentOf(0)["landing"]["pad"];
  plan.landingColumns = pad && pad.IsScalar() && pad.Scalar() != "none";
  plan.driftColumns = mayDrift(plan);
  return plan;
}

}  // namespace prsls
