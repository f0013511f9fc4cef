#include "prsls/scenario/scenario_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <sstream>
#include <vector>

#include "prsls/scenario/data_directory.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/input_file.hpp"
#include "prsls/scenario/quantities.hpp"
#include "prsls/scenario/detail/text.hpp"
#include "prsls/scenario/detail/bundled_model.hpp"
#include "prsls/scenario/units.hpp"


namespace prsls {
namespace {

namespace fs = std::filesystem;
using units::Dimension;

/// Limits on the number of analytic stations: the run's cost and memory are proportional.
constexpr double kMaxStations = 1.0e6;
/// Stations per stroke when the scenario gives no piston step: the report's 240.
constexpr double kDefaultStationsPerStroke = 240;

int lineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    default: return "an undefined value";
  }
}

std::string joinKeys(const std::vector<std::string>& keys) {
  std::string joined;
  for (const auto& key : keys) joined += (joined.empty() ? "" : ", ") + key;
  return joined;
}

/// One YAML mapping of the scenario: checks its keys on construction, hands out values.
class Mapping {
public:
  Mapping(const YAML::Node& node, std::string path, std::string file,
          std::vector<std::string> allowed)
      : node_(node), path_(std::move(path)), file_(std::move(file)) {
    if (!node_.IsMap())
      throw InputError(file_, lineOf(node_), path_.empty() ? "" : path_,
                       "expected a mapping of keys (" + joinKeys(allowed) + "), got " +
                           describe(node_));
    std::set<std::string> seen;
    for (const auto& entry : node_) {
      const YAML::Node& keyNode = entry.first;
      const std::string key = keyNode.IsScalar() ? keyNode.Scalar() : describe(keyNode);
      if (!seen.insert(key).second)
        throw InputError(file_, lineOf(keyNode), dotted(key), "duplicate key");
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        throw InputError(file_, lineOf(keyNode), dotted(key),
                         "unknown key; expected one of: " + joinKeys(allowed));
    }
  }

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  YAML::Node required(const std::string& key) const {
    YAML::Node value = node_[key];
    if (!value)
      throw InputError(file_, lineOf(node_), dotted(key), "missing required key");
    return value;
  }

  std::string dotted(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& file() const { return file_; }

  /// A sub-mapping; an absent optional one reads as an empty mapping.
  Mapping child(const std::string& key, std::vector<std::string> allowed, bool isRequired = true) const {
    if (!isRequired && !has(key)) return Mapping(YAML::Node(YAML::NodeType::Map), dotted(key), file_, allowed);
    return Mapping(required(key), dotted(key), file_, std::move(allowed));
  }

private:
  YAML::Node node_;
  std::string path_;
  std::string file_;
};

/// How one quantity is read: its dimension, its default unit and its allowed range
/// (lower bound exclusive, upper inclusive, both in the default unit).
struct QuantitySpec {
  Dimension dimension;
  const char* defaultUnit;
  double lowerExclusive;
  double upperInclusive;
};

struct NumberAndUnit {
  double number;
  std::string unit;
};

/// Splits "<number> <unit>" (unit optional); nullopt if the text does not start with a
/// decimal number. The grammar of ^\s*([+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?)\s*(.*?)\s*$,
/// scanned by hand: std::regex took a fifth of a sweep case's scenario.
std::optional<NumberAndUnit> splitQuantity(const std::string& text) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r'; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n && space(text[i])) ++i;
  const std::size_t start = i;
  if (i < n && (text[i] == '+' || text[i] == '-')) ++i;
  const std::size_t integer = i;
  while (i < n && digit(text[i])) ++i;
  if (i > integer) {
    if (i < n && text[i] == '.')
      for (++i; i < n && digit(text[i]);) ++i;
  } else if (i + 1 < n && text[i] == '.' && digit(text[i + 1])) {
    for (++i; i < n && digit(text[i]);) ++i;
  } else {
    return std::nullopt;
  }
  if (i < n && (text[i] == 'e' || text[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < n && (text[j] == '+' || text[j] == '-')) ++j;
    if (j < n && digit(text[j])) {
      while (j < n && digit(text[j])) ++j;
      i = j;
    }
  }
  const std::string number = text.substr(start, i - start);
  while (i < n && space(text[i])) ++i;
  std::size_t end = n;
  while (end > i && space(text[end - 1])) --end;
  return NumberAndUnit{std::strtod(number.c_str(), nullptr), text.substr(i, end - i)};
}

std::string formatNumber(double value) { return compactNumber(value); }

/// "above L", or "of at least 0" for the ranges that admit zero (their bound is −1e-300).
std::string lowerBoundText(double lowerExclusive) {
  return lowerExclusive < 0 && lowerExclusive > -1e-200 ? "of at least 0" : "above " + formatNumber(lowerExclusive);
}

/// Converts text to SI for `spec`; `where` locates errors.
double quantityFromText(const std::string& text, const QuantitySpec& spec, const std::string& file,
                        int line, const std::string& key) {
  const std::string dimension = units::dimensionName(spec.dimension);
  const std::string expected = std::string(std::string("aeiou").find(dimension[0]) != std::string::npos ? "an " : "a ") +
                               dimension +
                               " such as '1 " + spec.defaultUnit + "' (a bare number is in " +
                               spec.defaultUnit + ")";
  const auto parts = splitQuantity(text);
  if (!parts) throw InputError(file, line, key, "expected " + expected + ", got '" + text + "'");
  const std::string unit = parts->unit.empty() ? std::string(spec.defaultUnit) : parts->unit;
  double perUnit = 0;
  try {
    perUnit = units::siPerUnit(unit, spec.dimension);
  } catch (const units::UnitError& error) {
    throw InputError(file, line, key, std::string(error.what()) + "; expected " + expected);
  }
  const double si = parts->number * perUnit;
  // In the default unit itself the number is checked as written (120 in is at most 120 in).
  const double inDefault = unit == spec.defaultUnit ? parts->number : si / units::siPerUnit(spec.defaultUnit, spec.dimension);
  if (!std::isfinite(si) || !(inDefault > spec.lowerExclusive) || !(inDefault <= spec.upperInclusive))
    throw InputError(file, line, key,
                     "expected a value " + lowerBoundText(spec.lowerExclusive) + " and at most " +
                         formatNumber(spec.upperInclusive) + " " + spec.defaultUnit + ", got '" +
                         text + "'");
  return si;
}

double readQuantity(const Mapping& mapping, const std::string& key, const QuantitySpec& spec) {
  const YAML::Node node = mapping.required(key);
  if (!node.IsScalar())
    throw InputError(mapping.file(), lineOf(node), mapping.dotted(key),
                     std::string("expected a ") + units::dimensionName(spec.dimension) + " such as '1 " +
                         spec.defaultUnit + "', got " + describe(node));
  return quantityFromText(node.Scalar(), spec, mapping.file(), lineOf(node), mapping.dotted(key));
}

/// A plain number (no unit) in (lower, upper] from its text; `where` locates errors.
double numberFromText(const std::string& text, double lowerExclusive, double upperInclusive, const std::string& file,
                      int line, const std::string& where) {
  const std::string range = "a number " + lowerBoundText(lowerExclusive) + " and at most " + formatNumber(upperInclusive);
  const auto parts = splitQuantity(text);
  if (!parts || !parts->unit.empty())
    throw InputError(file, line, where, "expected " + range + " (no unit), got '" + text + "'");
  if (!std::isfinite(parts->number) || !(parts->number > lowerExclusive) || !(parts->number <= upperInclusive))
    throw InputError(file, line, where, "expected " + range + ", got '" + text + "'");
  return parts->number;
}

/// A plain number (no unit) in (lower, upper].
double readNumber(const Mapping& mapping, const std::string& key, double lowerExclusive,
                  double upperInclusive) {
  const YAML::Node node = mapping.required(key);
  const std::string where = mapping.dotted(key);
  if (!node.IsScalar())
    throw InputError(mapping.file(), lineOf(node), where,
                     "expected a number " + lowerBoundText(lowerExclusive) + " and at most " +
                         formatNumber(upperInclusive) + ", got " + describe(node));
  return numberFromText(node.Scalar(), lowerExclusive, upperInclusive, mapping.file(), lineOf(node), where);
}

std::string readString(const Mapping& mapping, const std::string& key) {
  const YAML::Node node = mapping.required(key);
  if (!node.IsScalar() || node.Scalar().empty())
    throw InputError(mapping.file(), lineOf(node), mapping.dotted(key),
                     "expected a non-empty string, got " + describe(node));
  return node.Scalar();
}

/// The declaration of a mapping's key (scenario/quantities.hpp).
const QuantityDeclaration& declared(const Mapping& mapping, const std::string& key) {
  const QuantityDeclaration* declaration = findQuantity(mapping.dotted(key));
  if (!declaration) throw std::logic_error("no declaration for " + mapping.dotted(key));
  return *declaration;
}

/// A declared quantity read under the declaration of `declarationKey` (a cluster's canopies are
/// read as parachute's keys are), its dimension, unit and range from that declaration.
double readDeclaredAs(const Mapping& mapping, const std::string& key, const std::string& declarationKey) {
  const QuantityDeclaration* found = findQuantity(declarationKey);
  if (!found) throw std::logic_error("no declaration for " + declarationKey);
  const QuantityDeclaration& d = *found;
  if (d.dimension)
    return readQuantity(mapping, key, QuantitySpec{*d.dimension, d.unit.c_str(), d.lowerExclusive, d.upperInclusive});
  return readNumber(mapping, key, d.lowerExclusive, d.upperInclusive);
}

/// A declared quantity, its dimension, unit and range from its declaration.
double readDeclared(const Mapping& mapping, const std::string& key) {
  return readDeclaredAs(mapping, key, declared(mapping, key).key);
}

double readOptionalDeclared(const Mapping& mapping, const std::string& key, double fallback) {
  return mapping.has(key) ? readDeclared(mapping, key) : fallback;
}

template <typename Enum>
Enum readChoice(const Mapping& mapping, const std::string& key,
                const std::vector<std::pair<std::string, Enum>>& choices) {
  const std::string text = readString(mapping, key);
  std::vector<std::string> names;
  for (const auto& [name, value] : choices) {
    if (name == text) return value;
    names.push_back(name);
  }
  throw InputError(mapping.file(), lineOf(mapping.required(key)), mapping.dotted(key),
                   "expected one of " + joinKeys(names) + ", got '" + text + "'");
}

std::string resolveModelPath(const std::string& requested, const std::string& baseDirectory) {
  const fs::path path(requested);
  if (path.is_absolute()) return path.string();
  // The scenario's own folder, the working folder, then the bundled data (share/prsls).
  for (const fs::path& base : {fs::path(baseDirectory), fs::current_path(), fs::path(dataDirectory())}) {
    if (base.empty()) continue;
    const fs::path candidate = base / path;
    std::error_code error;  // a path the system refuses (too long, say) is simply not found
    if (fs::exists(candidate, error)) return candidate.lexically_normal().string();
  }
  return (fs::path(baseDirectory) / path).lexically_normal().string();
}

/// The piston step on the command line: a length up to the longest stroke.
const QuantitySpec kPistonStep{Dimension::Length, "in", 0.0, 1.0e4};

/// An elastic line's section (`suspension_lines` or `risers`), absent when the scenario has none.
std::optional<Scenario::ElasticLine> readElasticLine(const std::string& file, const Mapping& top,
                                                     const std::string& section) {
  if (!top.has(section)) return std::nullopt;
  const Mapping lines =
      top.child(section, {"length", "rated_load", "elongation_at_rated_load", "damping_ratio", "weight", "segments"});
  Scenario::ElasticLine l;
  l.length = readDeclared(lines, "length");
  l.ratedLoad = readDeclared(lines, "rated_load");
  l.elongationAtRatedLoad = readDeclared(lines, "elongation_at_rated_load");
  l.dampingRatio = readOptionalDeclared(lines, "damping_ratio", 0.0);
  l.weight = readOptionalDeclared(lines, "weight", 0.0);
  if (lines.has("segments")) {
    const double segments = readNumber(lines, "segments", 0.0, 200.0);
    if (segments != std::floor(segments))
      throw InputError(file, lineOf(lines.required("segments")), lines.dotted("segments"),
                       "expected a whole number of segments from 1 to 200, got '" +
                           lines.required("segments").Scalar() + "'");
    l.segments = static_cast<int>(segments);
  }
  if (l.segments > 1 && !(l.weight > 0))
    throw InputError(file, lineOf(lines.required("segments")), lines.dotted("segments"),
                     "more than one segment needs " + lines.dotted("weight") + " (the nodes between segments carry it)");
  return l;
}

}  // namespace


std::optional<std::pair<double, std::string>> splitNumberAndUnit(const std::string& text) {
  const auto parts = splitQuantity(text);
  if (!parts) return std::nullopt;
  return std::make_pair(parts->number, parts->unit);
}

/// The line of every dotted key under `node`.
static void recordKeyLines(const YAML::Node& node, const std::string& prefix, std::map<std::string, int>& lines) {
  if (!node.IsMap()) return;
  for (const auto& entry : node) {
    if (!entry.first.IsScalar()) continue;
    const std::string key = prefix.empty() ? entry.first.Scalar() : prefix + "." + entry.first.Scalar();
    lines[key] = lineOf(entry.first);
    recordKeyLines(entry.second, key, lines);
  }
}

std::vector<std::string> parachuteKeys() {
  return {"diameter", "drag_coefficient", "apparent_mass", "porosity", "canopy_weight"};
}

/// A canopy's keys, the `parachute` section's or an entry of `parachutes` (read under the
/// section's declarations). apparent_mass is a model's word or a mass.
Scenario::Parachute readParachute(const Mapping& section) {
  Scenario::Parachute p;
  const auto read = [&](const std::string& key) { return readDeclaredAs(section, key, "parachute." + key); };
  p.diameter = read("diameter");
  p.dragCoefficient = read("drag_coefficient");
  if (section.has("apparent_mass")) {
    const YAML::Node node = section.required("apparent_mass");
    const std::string text = node.IsScalar() ? node.Scalar() : "";
    if (text == "hemisphere") {
      p.apparentMass = ApparentMassModel::Hemisphere;
    } else if (text == "porosity_corrected") {
      p.apparentMass = ApparentMassModel::PorosityCorrected;
    } else if (splitQuantity(text)) {
      // A mass from a gram to a thousand tonnes of air; a bare number is in pounds (mass).
      p.apparentMassGiven = quantityFromText(text, QuantitySpec{Dimension::Mass, "lb", 2e-3, 2e6}, section.file(),
                                             lineOf(node), section.dotted("apparent_mass"));
    } else {
      throw InputError(section.file(), lineOf(node), section.dotted("apparent_mass"),
                       "expected hemisphere, porosity_corrected or a mass such as '12 lb', got " +
                           (node.IsScalar() ? "'" + text + "'" : describe(node)));
    }
  }
  if (p.apparentMass == ApparentMassModel::PorosityCorrected || section.has("porosity")) p.porosity = read("porosity");
  p.canopyWeight = section.has("canopy_weight") ? read("canopy_weight") : 0.0;
  return p;
}

/// `parachutes:`, a list of canopies, each on the model's link it names.
std::vector<Scenario::Canopy> readCluster(const Mapping& top) {
  const YAML::Node list = top.required("parachutes");
  constexpr std::size_t kMostCanopies = 64;  // clusters of airdrop fly up to eight
  if (!list.IsSequence() || list.size() == 0 || list.size() > kMostCanopies)
    throw InputError(top.file(), lineOf(list), "parachutes",
                     "expected a list of 1 to " + std::to_string(kMostCanopies) +
                         " canopies, each a mapping of link, diameter, drag_coefficient, ...");
  std::vector<std::string> keys = parachuteKeys();
  keys.insert(keys.begin(), "link");
  std::vector<Scenario::Canopy> cluster;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Mapping entry(list[i], "parachutes[" + std::to_string(i) + "]", top.file(), keys);
    Scenario::Canopy canopy{readString(entry, "link"), readParachute(entry)};
    for (const Scenario::Canopy& other : cluster)
      if (other.link == canopy.link)
        throw InputError(top.file(), lineOf(entry.required("link")), entry.dotted("link"),
                         "link '" + canopy.link + "' has a canopy already");
    cluster.push_back(canopy);
  }
  return cluster;
}

/// The single canopy a cluster is, in the scenario's words: the same drag area Σ CD·S at the
/// first canopy's drag coefficient, and the canopies' weight (their apparent mass is summed
/// where it is computed, physics/parachute.hpp).
Scenario::Parachute clusterEquivalent(const std::vector<Scenario::Canopy>& cluster) {
  Scenario::Parachute equivalent = cluster.front().parachute;
  double dragArea = 0, weight = 0;  // Σ CD·D², Σ W
  for (const Scenario::Canopy& canopy : cluster) {
    dragArea += canopy.parachute.dragCoefficient * canopy.parachute.diameter * canopy.parachute.diameter;
    weight += canopy.parachute.canopyWeight;
  }
  equivalent.diameter = std::sqrt(dragArea / equivalent.dragCoefficient);
  equivalent.canopyWeight = weight;
  equivalent.apparentMassGiven.reset();
  return equivalent;
}

/// `environment`: the report's air (its own, or the scenario's ambient_pressure and
/// air_density), or the standard atmosphere at the drop zone's elevation and temperature
/// offset; the keys of one are refused with the other.
void readEnvironment(Scenario& scenario, const Mapping& top) {
  const Mapping environment = top.child(
      "environment", {"atmosphere", "drop_zone_elevation", "temperature_offset", "density", "ambient_pressure", "air_density", "gravity"},
      /*isRequired=*/false);
  scenario.environment = reportEnvironment();
  auto& e = scenario.environment;
  if (environment.has("atmosphere"))
    e.atmosphere = readChoice<Atmosphere>(environment, "atmosphere",
                                          {{"report", Atmosphere::Report}, {"standard", Atmosphere::Standard}});
  const bool standard = e.atmosphere == Atmosphere::Standard;
  for (const char* key : {"ambient_pressure", "air_density"})
    if (standard && environment.has(key))
      throw InputError(environment.file(), lineOf(environment.required(key)), environment.dotted(key),
                       "is the standard atmosphere's at the drop zone; expected no such key with atmosphere standard "
                       "(set environment.drop_zone_elevation and temperature_offset instead)");
  for (const char* key : {"drop_zone_elevation", "temperature_offset", "density"})
    if (!standard && environment.has(key))
      throw InputError(environment.file(), lineOf(environment.required(key)), environment.dotted(key),
                       "applies to atmosphere standard only; expected environment.atmosphere: standard with it");
  if (environment.has("density"))
    e.density = readChoice<DensityReference>(environment, "density",
                                             {{"drop_zone", DensityReference::DropZone}, {"altitude", DensityReference::Altitude}});
  e.dropZoneElevation = readOptionalDeclared(environment, "drop_zone_elevation", 0.0);
  e.temperatureOffset = readOptionalDeclared(environment, "temperature_offset", 0.0);
  e.ambientPressure = readOptionalDeclared(environment, "ambient_pressure", e.ambientPressure);
  e.airDensity = readOptionalDeclared(environment, "air_density", e.airDensity);
  e.gravity = readOptionalDeclared(environment, "gravity", e.gravity);
  deriveAtmosphere(scenario);  // in range: the keys' declared ranges lie inside the standard's
}

/// `environment.density: altitude` reads the air at each body's height above the ground: the
/// ground must be placed by an activation height, and the air the run starts in is the one
/// at valve opening (a sensor's descent before it, or an orifice's flow against the ambient,
/// would need the air of other heights).
void requirePlacedGroundForDensityAltitude(const Scenario& scenario) {
  if (scenario.environment.density != DensityReference::Altitude) return;
  const std::string file = scenario.sourceFile.empty() ? "the scenario" : scenario.sourceFile;
  const auto refuse = [&](const std::string& expected) {
    throw InputError(file, scenario.lineOf("environment.density"), "environment.density",
                     "altitude reads the air at each body's height above the ground from valve opening; expected " + expected);
  };
  if (scenario.trigger.sensor != TriggerSensor::Ideal)
    refuse("trigger.sensor ideal with simulation.activation_height (a sensor's descent before valve opening is held "
           "at the drop zone's air: density drop_zone)");
  if (!scenario.simulation.activationHeight) refuse("simulation.activation_height (the ground the heights count from)");
  if (scenario.retractor.valveModel == ValveModel::Orifice)
    refuse("retractor.valve_model pressure_ramp (the orifice's cylinder is held at the drop zone's ambient: density drop_zone)");
}

/// `wind` (environment/wind.hpp): the mean wind and its profile, a vertical wind, a gust,
/// turbulence. Each profile and the turbulence take their own keys only.
void readWind(Scenario& scenario, const Mapping& top) {
  const Mapping wind = top.child("wind", {"speed", "reference_height", "profile", "exponent", "roughness_length", "vertical",
                                          "turbulence", "turbulence_wind_20ft", "gust", "seed"},
                                 /*isRequired=*/false);
  environment::WindSpec& w = scenario.wind;
  using environment::WindProfile;
  w.speed = readOptionalDeclared(wind, "speed", 0.0);
  w.referenceHeight = readOptionalDeclared(wind, "reference_height", w.referenceHeight);
  if (wind.has("profile"))
    w.profile = readChoice<WindProfile>(wind, "profile", {{"uniform", WindProfile::Uniform},
                                                          {"power_law", WindProfile::PowerLaw},
                                                          {"log_law", WindProfile::LogLaw}});
  const auto onlyWith = [&](const char* key, bool applies, const std::string& what) {
    if (wind.has(key) && !applies)
      throw InputError(wind.file(), lineOf(wind.required(key)), wind.dotted(key), "applies to " + what + " only; expected no such key without it");
  };
  onlyWith("exponent", w.profile == WindProfile::PowerLaw, "profile power_law");
  onlyWith("roughness_length", w.profile == WindProfile::LogLaw, "profile log_law");
  w.exponent = readOptionalDeclared(wind, "exponent", w.exponent);
  w.roughnessLength = readOptionalDeclared(wind, "roughness_length", w.roughnessLength);
  if (w.profile == WindProfile::LogLaw && !(w.roughnessLength < w.referenceHeight))
    throw InputError(wind.file(), lineOf(wind.has("roughness_length") ? wind.required("roughness_length") : wind.required("profile")),
                     wind.dotted("roughness_length"), "expected less than wind.reference_height (the log law is zero below it)");
  w.vertical = readOptionalDeclared(wind, "vertical", 0.0);
  if (wind.has("turbulence"))
    w.turbulence = readChoice<environment::Turbulence>(wind, "turbulence", {{"none", environment::Turbulence::None},
                                                                            {"dryden", environment::Turbulence::Dryden}});
  const bool dryden = w.turbulence == environment::Turbulence::Dryden;
  onlyWith("turbulence_wind_20ft", dryden, "turbulence dryden");
  if (dryden) w.turbulenceWind20ft = readDeclared(wind, "turbulence_wind_20ft");
  if (wind.has("gust")) {
    const Mapping gust = wind.child("gust", {"amplitude", "duration", "start_time", "axis"});
    w.gust.amplitude = readDeclared(gust, "amplitude");
    w.gust.duration = readOptionalDeclared(gust, "duration", w.gust.duration);
    w.gust.startTime = readOptionalDeclared(gust, "start_time", w.gust.startTime);
    if (gust.has("axis"))
      w.gust.axis = readChoice<environment::GustAxis>(gust, "axis", {{"horizontal", environment::GustAxis::Horizontal},
                                                                     {"vertical", environment::GustAxis::Vertical}});
  }
  w.seed = readOptionalDeclared(wind, "seed", w.seed);
  if (w.seed != std::floor(w.seed))
    throw InputError(wind.file(), lineOf(wind.required("seed")), wind.dotted("seed"), "expected a whole number");
}

/// `trigger`: the sensor and its keys (touchdown/trigger.hpp). Each sensor takes its own keys
/// only; a sensor decides where the valve opens, so it is refused with an activation height.
void readTrigger(Scenario& scenario, const Mapping& top, const Mapping& simulation) {
  const std::vector<std::string> probeKeys = {"length", "firing_delay", "firing_delay_sd", "seed"};
  const std::vector<std::string> altimeterKeys = {
      "threshold",      "sample_rate",  "sample_phase", "latency",  "noise",          "correlated_noise",
      "correlation_time", "bias",       "resolution",   "dropout_probability", "confirm", "terrain_offset",
      "firing_delay",   "firing_delay_sd", "seed"};
  std::vector<std::string> keys = {"sensor", "length"};
  keys.insert(keys.end(), altimeterKeys.begin(), altimeterKeys.end());
  const Mapping trigger = top.child("trigger", keys, /*isRequired=*/false);
  Scenario::Trigger& t = scenario.trigger;
  if (trigger.has("sensor"))
    t.sensor = readChoice<TriggerSensor>(trigger, "sensor",
                                         {{"ideal", TriggerSensor::Ideal},
                                          {"probe", TriggerSensor::Probe},
                                          {"altimeter", TriggerSensor::Altimeter},
                                          {"none", TriggerSensor::None}});
  const std::vector<std::string> none;
  const std::vector<std::string>& allowed =
      t.sensor == TriggerSensor::Probe ? probeKeys : t.sensor == TriggerSensor::Altimeter ? altimeterKeys : none;
  for (const std::string& key : keys)
    if (key != "sensor" && trigger.has(key) && std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw InputError(trigger.file(), lineOf(trigger.required(key)), trigger.dotted(key),
                       std::string("does not apply to sensor ") + toString(t.sensor) + "; expected no such key with it");
  if (t.sensor == TriggerSensor::Ideal) return;
  if (simulation.has("activation_height") && t.sensor == TriggerSensor::None)
    throw InputError(simulation.file(), lineOf(simulation.required("activation_height")), simulation.dotted("activation_height"),
                     "is never reached with trigger.sensor none (the valve never opens); expected no activation height");
  if (t.sensor == TriggerSensor::None) return;
  if (simulation.has("activation_height"))
    throw InputError(simulation.file(), lineOf(simulation.required("activation_height")), simulation.dotted("activation_height"),
                     std::string("is where the ") + toString(t.sensor) +
                         " trigger opens the valve; expected no activation height with trigger.sensor " + toString(t.sensor));
  const auto optional = [&](const char* key, double fallback) { return readOptionalDeclared(trigger, key, fallback); };
  t.firingDelay = optional("firing_delay", 0.0);
  t.firingDelaySd = optional("firing_delay_sd", 0.0);
  t.seed = optional("seed", 1.0);
  if (t.seed != std::floor(t.seed))
    throw InputError(trigger.file(), lineOf(trigger.required("seed")), trigger.dotted("seed"), "expected a whole number");
  if (t.sensor == TriggerSensor::Probe) {
    t.probeLength = readDeclared(trigger, "length");
    return;
  }
  t.threshold = readDeclared(trigger, "threshold");
  t.sampleRate = optional("sample_rate", 20.0);
  if (trigger.has("sample_phase")) {
    t.samplePhase = readDeclared(trigger, "sample_phase");
    if (!(*t.samplePhase < 1 / t.sampleRate))
      throw InputError(trigger.file(), lineOf(trigger.required("sample_phase")), trigger.dotted("sample_phase"),
                       "expected less than one sampling period (1 / sample_rate)");
  }
  t.latency = optional("latency", 0.0);
  t.noise = optional("noise", 0.0);
  t.correlatedNoise = optional("correlated_noise", 0.0);
  t.correlationTime = optional("correlation_time", 1.0);
  t.bias = optional("bias", 0.0);
  t.resolution = optional("resolution", 0.0);
  t.dropoutProbability = optional("dropout_probability", 0.0);
  t.confirm = optional("confirm", 1.0);
  if (t.confirm != std::floor(t.confirm))
    throw InputError(trigger.file(), lineOf(trigger.required("confirm")), trigger.dotted("confirm"), "expected a whole number");
  t.terrainOffset = optional("terrain_offset", 0.0);
}

/// `landing`: the pad and its keys (physics/landing_pad.hpp). Each pad takes its own keys only.
void readLanding(Scenario& scenario, const Mapping& top) {
  const std::vector<std::string> shared = {"usable_stroke_fraction", "densified_stiffness", "canopy_release", "follow_for"};
  const std::vector<std::string> honeycombKeys = {"pad_area", "pad_thickness", "crush_stress"};
  const std::vector<std::string> airbagKeys = {"bag_area", "bag_height", "bag_initial_pressure", "vent_area",
                                               "vent_discharge_coefficient", "vent_burst_pressure", "bag_specific_heat_ratio"};
  const std::vector<std::string> soilKeys = {"soil_stiffness", "soil_exponent", "soil_restitution"};
  std::vector<std::string> keys = {"pad", "surface"};
  for (const auto* group : {&shared, &honeycombKeys, &airbagKeys, &soilKeys}) keys.insert(keys.end(), group->begin(), group->end());
  const Mapping landing = top.child("landing", keys, /*isRequired=*/false);
  Scenario::Landing& l = scenario.landing;
  if (landing.has("surface"))
    l.surface = readChoice<LandingSurface>(landing, "surface", {{"rigid", LandingSurface::Rigid}, {"soil", LandingSurface::Soil}});
  if (landing.has("pad"))
    l.pad = readChoice<LandingPad>(landing, "pad",
                                   {{"none", LandingPad::None}, {"honeycomb", LandingPad::Honeycomb}, {"airbag", LandingPad::Airbag}});
  const bool soil = l.surface == LandingSurface::Soil;
  if (soil && l.pad != LandingPad::None)
    throw InputError(landing.file(), lineOf(landing.required("pad")), landing.dotted("pad"),
                     "a pad on soil (the soil's give in series with the pad's) is not modelled yet; expected pad none with "
                     "surface soil, or surface rigid");
  std::vector<std::string> allowed;
  if (l.pad != LandingPad::None) {
    allowed = shared;
    const auto& own = l.pad == LandingPad::Honeycomb ? honeycombKeys : airbagKeys;
    allowed.insert(allowed.end(), own.begin(), own.end());
  }
  if (soil) {
    allowed = soilKeys;
    allowed.insert(allowed.end(), {"canopy_release", "follow_for"});
  }
  for (const std::string& key : keys)
    if (key != "pad" && key != "surface" && landing.has(key) && std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw InputError(landing.file(), lineOf(landing.required(key)), landing.dotted(key),
                       std::string("does not apply to pad ") + toString(l.pad) + (soil ? " on soil" : "") +
                           "; expected no such key with it");
  if (!l.followed()) return;
  if (landing.has("canopy_release"))
    l.canopyRelease = readChoice<CanopyRelease>(landing, "canopy_release",
                                                {{"at_touchdown", CanopyRelease::AtTouchdown}, {"none", CanopyRelease::None}});
  l.followFor = readOptionalDeclared(landing, "follow_for", l.followFor);
  if (soil) {
    l.soilStiffness = readDeclared(landing, "soil_stiffness");
    l.soilExponent = readOptionalDeclared(landing, "soil_exponent", l.soilExponent);
    l.soilRestitution = readOptionalDeclared(landing, "soil_restitution", l.soilRestitution);
    return;
  }
  l.usableStrokeFraction = readOptionalDeclared(landing, "usable_stroke_fraction", l.usableStrokeFraction);
  l.densifiedStiffness = readOptionalDeclared(landing, "densified_stiffness", l.densifiedStiffness);
  if (l.pad == LandingPad::Honeycomb) {
    l.padArea = readDeclared(landing, "pad_area");
    l.padThickness = readDeclared(landing, "pad_thickness");
    l.crushStress = readDeclared(landing, "crush_stress");
    return;
  }
  l.bagArea = readDeclared(landing, "bag_area");
  l.bagHeight = readDeclared(landing, "bag_height");
  l.bagInitialPressure = readOptionalDeclared(landing, "bag_initial_pressure", 0.0);
  l.ventArea = readOptionalDeclared(landing, "vent_area", 0.0);
  l.ventDischargeCoefficient = readOptionalDeclared(landing, "vent_discharge_coefficient", l.ventDischargeCoefficient);
  l.ventBurstPressure = readOptionalDeclared(landing, "vent_burst_pressure", 0.0);
  l.bagSpecificHeatRatio = readOptionalDeclared(landing, "bag_specific_heat_ratio", l.bagSpecificHeatRatio);
}

Scenario scenarioFromYaml(const YAML::Node& root, const std::string& file, const std::string& baseDirectory) {
  if (!root || root.IsNull())
    throw InputError(file, 0, "", "empty scenario; expected a YAML mapping with keys name, retractor, ...");
  const Mapping top(root, "", file,
                    {"name", "model", "retractor", "payload", "parachute", "parachutes", "suspension_lines", "risers", "gas", "environment", "wind",
                     "trigger", "landing", "simulation"});
  Scenario scenario;
  recordKeyLines(root, "", scenario.keyLines);
  scenario.sourceFile = file;
  scenario.name = readString(top, "name");
  // Without a model of its own, the report's three masses: the bundled prsls.urdf.
  const std::string defaultModel =
      dataDirectory().empty() ? std::string("models/prsls.urdf") : dataDirectory() + "/models/prsls.urdf";
  scenario.modelFile = resolveModelPath(top.has("model") ? readString(top, "model") : defaultModel, baseDirectory);
  scenario.modelGiven = top.has("model");

  const Mapping retractor = top.child("retractor", {"initial_pressure", "tank_volume", "piston_radius",
                                                    "stroke", "mechanical_advantage", "piston_weight",
                                                    "valve_opening_time", "valve_model", "valve_flow_diameter",
                                                    "valve_discharge_coefficient", "cylinder_dead_volume",
                                                    "sheave_efficiency", "seal_friction"});
  auto& r = scenario.retractor;
  r.initialGaugePressure = readDeclared(retractor, "initial_pressure");
  r.tankVolume = readDeclared(retractor, "tank_volume");
  r.pistonRadius = readDeclared(retractor, "piston_radius");
  r.stroke = readDeclared(retractor, "stroke");
  const double advantage = readNumber(retractor, "mechanical_advantage", 0.0, 1000.0);
  if (advantage != std::floor(advantage) || static_cast<long>(advantage) % 2 != 0)
    throw InputError(file, lineOf(retractor.required("mechanical_advantage")),
                     "retractor.mechanical_advantage",
                     "expected an even integer (two symmetric pulley banks), got '" +
                         retractor.required("mechanical_advantage").Scalar() + "'");
  r.mechanicalAdvantage = static_cast<int>(advantage);
  r.pistonWeight = readDeclared(retractor, "piston_weight");
  r.valveOpeningTime = readOptionalDeclared(retractor, "valve_opening_time", 0.0);
  if (retractor.has("valve_model"))
    r.valveModel = readChoice<ValveModel>(retractor, "valve_model",
                                          {{"pressure_ramp", ValveModel::PressureRamp}, {"orifice", ValveModel::Orifice}});
  if (r.valveModel == ValveModel::Orifice) {
    r.valveFlowDiameter = readDeclared(retractor, "valve_flow_diameter");
    r.valveDischargeCoefficient = readDeclared(retractor, "valve_discharge_coefficient");
    r.cylinderDeadVolume = readDeclared(retractor, "cylinder_dead_volume");
  } else {
    for (const char* key : {"valve_flow_diameter", "valve_discharge_coefficient", "cylinder_dead_volume"})
      if (retractor.has(key))
        throw InputError(file, lineOf(retractor.required(key)), retractor.dotted(key),
                         "applies to valve_model orifice only; expected no such key for valve_model pressure_ramp");
  }

  if (retractor.has("sheave_efficiency")) r.sheaveEfficiency = readDeclared(retractor, "sheave_efficiency");
  r.sealFriction = readOptionalDeclared(retractor, "seal_friction", 0.0);

  const Mapping payload = top.child("payload", {"weight", "drag_area", "inertia", "base_half_width", "cg_height",
                                                "initial_swing_angle", "initial_swing_rate"});
  Scenario::Payload& pl = scenario.payload;
  pl.suspendedWeight = readDeclared(payload, "weight");
  pl.dragArea = readOptionalDeclared(payload, "drag_area", 0.0);
  pl.pitchInertia = readOptionalDeclared(payload, "inertia", 0.0);
  pl.baseHalfWidth = readOptionalDeclared(payload, "base_half_width", 0.0);
  pl.cgHeight = readOptionalDeclared(payload, "cg_height", 0.0);
  pl.initialSwingAngle = readOptionalDeclared(payload, "initial_swing_angle", 0.0);
  pl.initialSwingRate = readOptionalDeclared(payload, "initial_swing_rate", 0.0);
  if (payload.has("base_half_width") != payload.has("cg_height"))
    throw InputError(file, lineOf(payload.required(payload.has("cg_height") ? "cg_height" : "base_half_width")),
                     payload.dotted(payload.has("cg_height") ? "cg_height" : "base_half_width"),
                     "the tip-over margin needs both payload.base_half_width and payload.cg_height; expected the other too");
  if (!pistonLighterThanPayload(scenario))
    throw InputError(file, lineOf(retractor.required("piston_weight")), "retractor.piston_weight",
                     "expected less than payload.weight (the suspended weight includes the piston)");

  if (top.has("parachutes")) {
    if (top.has("parachute"))
      throw InputError(file, lineOf(top.required("parachutes")), "parachutes",
                       "a scenario gives parachute (one canopy) or parachutes (a cluster), not both");
    scenario.cluster = readCluster(top);
    scenario.parachute = clusterEquivalent(scenario.cluster);
  } else {
    std::vector<std::string> keys = parachuteKeys();
    keys.push_back("distance_from_payload");
    const Mapping parachute = top.child("parachute", keys);
    scenario.parachute = readParachute(parachute);
    if (parachute.has("distance_from_payload"))
      scenario.parachute.distanceFromPayload = readDeclared(parachute, "distance_from_payload");
  }

  scenario.suspensionLines = readElasticLine(file, top, "suspension_lines");
  scenario.risers = readElasticLine(file, top, "risers");

  const Mapping gas = top.child("gas", {"process", "specific_heat_ratio", "polytropic_exponent", "initial_temperature",
                                       "gas_constant"});
  scenario.gas.process = readChoice<GasProcess>(gas, "process",
                                                {{"adiabatic", GasProcess::Adiabatic},
                                                 {"isothermal", GasProcess::Isothermal},
                                                 {"polytropic", GasProcess::Polytropic}});
  if (scenario.gas.process == GasProcess::Adiabatic || gas.has("specific_heat_ratio"))
    scenario.gas.specificHeatRatio = readDeclared(gas, "specific_heat_ratio");
  if (scenario.gas.process == GasProcess::Polytropic) {
    const double k = scenario.gas.specificHeatRatio;
    scenario.gas.polytropicExponent = readNumber(gas, "polytropic_exponent", 1.0, k);
  }
  scenario.chargeTemperatureGiven = gas.has("initial_temperature");
  scenario.gas.initialTemperature = readOptionalDeclared(gas, "initial_temperature", 288.15);
  scenario.gas.gasConstant = readOptionalDeclared(gas, "gas_constant", 287.05);
  if (scenario.gas.process != GasProcess::Polytropic && gas.has("polytropic_exponent")) {
    throw InputError(file, lineOf(gas.required("polytropic_exponent")), "gas.polytropic_exponent",
                     "applies to process polytropic only; expected no such key for process " +
                         std::string(toString(scenario.gas.process)));
  }

  readEnvironment(scenario, top);
  readWind(scenario, top);
  readLanding(scenario, top);
  // Sideways motion without a model of its own: the bundled planar model.
  chooseBundledModel(scenario);

  const Mapping simulation =
      top.child("simulation", {"piston_step", "max_time", "formulation", "scheme", "activation_height", "start_height"});
  // The station schemes' spacing; the report's ratio (0.1 in of a 24 in stroke) when absent.
  scenario.simulation.pistonStep = readOptionalDeclared(simulation, "piston_step", defaultPistonStep(r.stroke));
  scenario.simulation.maxTime = readDeclared(simulation, "max_time");
  if (simulation.has("formulation")) {
    scenario.simulation.formulation = readChoice<Formulation>(
        simulation, "formulation",
        {{"report", Formulation::Report}, {"consistent", Formulation::Consistent}, {"seed", Formulation::Report}});
    if (const std::string notice = formulationWordNotice(readString(simulation, "formulation")); !notice.empty())
      scenario.deprecations.push_back(file + ":" + std::to_string(lineOf(simulation.required("formulation"))) +
                                      ": simulation.formulation: " + notice);
  }
  if (simulation.has("activation_height"))
    scenario.simulation.activationHeight = readDeclared(simulation, "activation_height");
  if (simulation.has("start_height")) scenario.simulation.startHeight = readDeclared(simulation, "start_height");
  readTrigger(scenario, top, simulation);
  requirePlacedGroundForDensityAltitude(scenario);
  if (simulation.has("scheme"))
    scenario.simulation.scheme =
        readChoice<Scheme>(simulation, "scheme",
                          {{"listing", Scheme::Listing}, {"refined", Scheme::Refined}, {"adaptive", Scheme::Adaptive}});
  if (!pistonStepWithinStroke(scenario))
    throw InputError(file, lineOf(simulation.required("piston_step")), "simulation.piston_step",
                     "expected at most retractor.stroke");
  if (!atMostAMillionStations(scenario))
    throw InputError(file, lineOf(simulation.required("piston_step")), "simulation.piston_step",
                     "expected at least stroke / 1e6 (at most a million stations)");
  return scenario;
}

double defaultPistonStep(double stroke) { return stroke / kDefaultStationsPerStroke; }

bool pistonLighterThanPayload(const Scenario& s) { return s.retractor.pistonWeight < s.payload.suspendedWeight; }
bool pistonStepWithinStroke(const Scenario& s) { return s.simulation.pistonStep <= s.retractor.stroke; }
bool atMostAMillionStations(const Scenario& s) { return !(s.retractor.stroke / s.simulation.pistonStep > kMaxStations); }

double declaredValueFromText(const QuantityDeclaration& d, const std::string& text, const std::string& file, int line) {
  if (d.dimension)
    return quantityFromText(text, QuantitySpec{*d.dimension, d.unit.c_str(), d.lowerExclusive, d.upperInclusive}, file,
                            line, d.key);
  return numberFromText(text, d.lowerExclusive, d.upperInclusive, file, line, d.key);
}

Scenario loadScenarioText(const std::string& text, const std::string& displayName,
                          const std::string& baseDirectory) {
  if (text.size() > kMaxYamlInputBytes)
    throw InputError(displayName, 0, "", "a scenario may have at most " + std::to_string(kMaxYamlInputBytes) + " bytes");
  return scenarioFromYaml(parseYamlDocument(text, displayName, "scenario"), displayName, baseDirectory);
}

Scenario loadScenarioFile(const std::string& path) {
  const std::string text = readInputFile(path, "scenario", kMaxYamlInputBytes);
  const fs::path parent = fs::path(path).parent_path();
  return loadScenarioText(text, path, parent.empty() ? "." : parent.string());
}

double parseQuantity(const std::string& text, const std::string& key, units::Dimension dimension,
                     const std::string& defaultUnit, double lowerExclusive, double upperInclusive) {
  return quantityFromText(text, {dimension, defaultUnit.c_str(), lowerExclusive, upperInclusive}, "", 0, key);
}

double parseLength(const std::string& text, const std::string& key) {
  return quantityFromText(text, kPistonStep, "", 0, key);
}

// Command-line quantities: a bare number is in the unit named; zero allowed where it means "none".
double parseHeight(const std::string& text, const std::string& key) {
  return quantityFromText(text, {Dimension::Length, "ft", -1e-300, 1.0e4}, "", 0, key);
}

double parseSpeed(const std::string& text, const std::string& key) {
  return quantityFromText(text, {Dimension::Velocity, "ft/s", 0.0, 1.0e4}, "", 0, key);
}

double parseDuration(const std::string& text, const std::string& key) {
  return quantityFromText(text, {Dimension::Time, "s", -1e-300, 3600.0}, "", 0, key);
}

Formulation formulationOptionValue(const std::string& word, std::ostream& warnings) {
  if (const std::string notice = formulationWordNotice(word); !notice.empty())
    warnings << "prsls: warning: --formulation: " << notice << '\n';
  const std::optional<Formulation> named = formulationNamed(word);
  if (!named) throw InputError("", 0, "--formulation", "expected report or consistent, got '" + word + "'");
  return *named;
}

void applySimulationOverrides(Scenario& scenario, const SimulationOverrides& overrides, std::ostream& warnings) {
  if (!overrides.formulation.empty())
    scenario.simulation.formulation = formulationOptionValue(overrides.formulation, warnings);
  if (!overrides.scheme.empty()) {
    const std::string& word = overrides.scheme;
    if (word != "listing" && word != "refined" && word != "adaptive")
      throw InputError("", 0, "--scheme", "expected listing, refined or adaptive, got '" + word + "'");
    scenario.simulation.scheme = word == "listing" ? Scheme::Listing : word == "refined" ? Scheme::Refined : Scheme::Adaptive;
  }
  if (!overrides.pistonStep.empty()) {
    const double step = parseLength(overrides.pistonStep, "--piston-step");
    if (step > scenario.retractor.stroke || scenario.retractor.stroke / step > 1e6)
      throw InputError("", 0, "--piston-step", "expected a length between stroke/1e6 and the stroke");
    scenario.simulation.pistonStep = step;
  }
}

}  // namespace prsls
