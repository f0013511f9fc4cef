#include "prsls/sweep/design.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "prsls/util/number_format.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/sweep/case_study.hpp"
#include "prsls/touchdown/detail/ground_dependence.hpp"
#include "prsls/touchdown/detail/sensor_setting.hpp"

namespace prsls {
namespace {

/// Scanned values at most (the resolution may not be finer than the range / this).
constexpr long kMaxScan = 100000;
/// Bisections of a band's edge (to a thousandth of the resolution) and golden-section steps in
/// a dip or about the best margin: each a bounded search.
constexpr int kEdgeBisections = 10;
constexpr int kGoldenSteps = 24;
/// Dips of the worst impact between values that do not land, looked into at most.
constexpr int kMaxDips = 400;

/// Keys whose values are even integers, tried one by one.
bool isEvenIntegerKey(const std::string& key) { return key == "retractor.mechanical_advantage"; }

/// The scalar at a dotted key of a document, or an undefined node.
YAML::Node valueAt(const YAML::Node& root, const std::string& dotted) {
  std::stringstream path(dotted);
  YAML::Node node = YAML::Clone(root);
  for (std::string part; std::getline(path, part, '.');) {
    if (!node.IsMap() || !node[part]) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node next = node[part];
    node.reset(next);
  }
  return node;
}

/// The design's evaluations, each value judged once.
class Search {
public:
  Search(const YAML::Node& base, const std::string& file, const std::string& baseDirectory, const DesignRequest& request,
         DesignAnswer& answer)
      : file_(file), baseDirectory_(baseDirectory), request_(request), answer_(answer), prepared_(YAML::Clone(base)) {
    if (request.formulation) setDottedKey(prepared_, "simulation.formulation", toString(*request.formulation));
    if (request.scheme) setDottedKey(prepared_, "simulation.scheme", toString(*request.scheme));
  }

  YAML::Node documentWith(double value) const {
    YAML::Node document = YAML::Clone(prepared_);
    const std::string number = formatRoundTrip(value, request_.key.c_str());
    setDottedKey(document, request_.key, answer_.unit.empty() ? number : number + " " + answer_.unit);
    return document;
  }

  const DesignEvaluation& at(double value) {
    if (const auto found = done_.find(value); found != done_.end()) return found->second;
    DesignEvaluation e = judge(value);
    answer_.tried.push_back(e);
    return done_.emplace(value, e).first->second;
  }
  bool lands(double value) { return at(value).lands; }
  double worst(double value) { return at(value).worstImpact; }

  /// The study at `value` (made again: the evaluations keep only their verdicts).
  std::optional<ActivationStudy> studyAt(double value, std::string* formulation) const {
    const Scenario scenario = scenarioFromYaml(documentWith(value), file_, baseDirectory_);
    const Engine engine = caseEngine(request_.engine, scenario);
    *formulation = engine == Engine::Simbody ? "consistent" : toString(scenario.simulation.formulation);
    return activationStudyOf(caseDescent(engine, scenario), settings());
  }

private:
  StudySettings settings() const {
    return {request_.altimeterError, request_.targetSpeed, request_.cliffMargin, std::nullopt};
  }

  DesignEvaluation judge(double value) const {
    DesignEvaluation e;
    e.value = value;
    e.worstImpact = std::numeric_limits<double>::infinity();
    Scenario scenario;
    try {
      scenario = scenarioFromYaml(documentWith(value), file_, baseDirectory_);
    } catch (const InputError& error) {
      e.verdict = "refused: " + error.reason();
      e.speedMargin = -e.worstImpact;
      return e;
    }
    const CaseDescent descent = caseDescent(caseEngine(request_.engine, scenario), scenario);
    const Summary run = summarize(descent.run, request_.targetSpeed);
    const std::optional<ActivationStudy> study = activationStudyOf(descent, settings());
    if (request_.minProbability && study && study->robustFound) e.trigger = bestTriggerSetting(descent, scenario, *study);
    if (study && study->robustFound) e.worstImpact = study->robust.speed;
    e.speedMargin = request_.targetSpeed - e.worstImpact;
    const std::string speed = study && study->robustFound ? speedForPeople(study->robust.speed) : "";
    if (run.stall && !run.fullStroke)
      e.verdict = "stalls: the piston does not reach its stroke";
    else if (run.iterationLimit)
      e.verdict = "not judged: " + run.iterationLimit->iteration + " gave up (an iteration limit; --scheme adaptive "
                  "integrates in time instead)";
    else if (run.payloadThrownUpward)
      e.verdict = "thrown upward: the retractor lifts the payload (over-pressure)";
    else if (!study)
      e.verdict = "does not land: max_time before full stroke";
    else if (!study->robustFound)
      e.verdict = study->optimal.hover ? "hovers: the retractor holds the payload up, no landing"
                                       : "no height keeps its band " + formatForPeople(report_units::feet(request_.cliffMargin), 3) +
                                             " ft below the cliff";
    else if (study->robust.speed > request_.targetSpeed)
      e.verdict = "lands too hard: at worst " + speed;
    else if (e.trigger && e.trigger->probability < *request_.minProbability)
      e.verdict = "too seldom soft: " + percentForPeople(e.trigger->probability) + " of draws at best (set at " +
                  formatForPeople(e.trigger->feet(), 4) + " ft)";
    else {
      e.verdict = "lands: at worst " + speed +
                  (e.trigger ? ", " + percentForPeople(e.trigger->probability) + " of draws soft (set at " +
                                   formatForPeople(e.trigger->feet(), 4) + " ft)"
                             : std::string());
      e.lands = true;
    }
    return e;
  }

  /// The sensor's setting with the most soft landings over the request's draws, on the setting
  /// grid within the window either side of the robust height (each draw read off the descent).
  TriggerSetting bestTriggerSetting(const CaseDescent& descent, const Scenario& scenario, const ActivationStudy& study) const {
    const ImpactCurve curve(descent.run, descent.tail);
    return bestSensorSettingNear(curve, scenario, descent.run.terminalVelocity, study.robust.activationHeight,
                                 request_.triggerWindow, request_.settingStep, request_.triggerDraws, request_.targetSpeed);
  }

  static std::string percentForPeople(double share) { return formatForPeople(100 * share, 3) + " %"; }

  std::string file_, baseDirectory_;
  const DesignRequest& request_;
  DesignAnswer& answer_;
  YAML::Node prepared_;
  std::map<double, DesignEvaluation> done_;
};

/// The edge between `outside` (does not land) and `inside` (lands), to a thousandth of the
/// resolution; the side that lands.
double edgeBetween(Search& search, double outside, double inside) {
  for (int i = 0; i < kEdgeBisections; ++i) {
    const double mid = (outside + inside) / 2;
    (search.lands(mid) ? inside : outside) = mid;
  }
  return inside;
}

/// Golden section for the least of f on [a, b] (bounded steps); the abscissa of the least value seen.
template <typename F>
double goldenLeast(F f, double a, double b) {
  const double r = (std::sqrt(5.0) - 1) / 2;
  double c = b - r * (b - a), d = a + r * (b - a);
  double fc = f(c), fd = f(d);
  double best = fc <= fd ? c : d, fbest = std::min(fc, fd);
  for (int i = 0; i < kGoldenSteps; ++i) {
    if (fc <= fd) {
      b = d, d = c, fd = fc, c = b - r * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd, d = a + r * (b - a), fd = f(d);
    }
    if (fc < fbest) best = c, fbest = fc;
    if (fd < fbest) best = d, fbest = fd;
  }
  return best;
}

/// A value as a person sets it: to a tenth of the resolution's decade, rounded `direction`
/// (−1 down, +1 up, 0 to nearest).
double settable(double value, double resolution, int direction) {
  // The step as a power of ten: divided by an exact 10^d (or multiplied by one), the value is
  // the double nearest its decimal (249.7, not 249.70000000000002).
  const int decimals = 1 - static_cast<int>(std::floor(std::log10(resolution)));
  const double scale = std::pow(10.0, std::abs(decimals));
  const double steps = decimals >= 0 ? value * scale : value / scale;
  const double rounded = direction < 0 ? std::floor(steps + 1e-9) : direction > 0 ? std::ceil(steps - 1e-9) : std::round(steps);
  return decimals >= 0 ? rounded / scale : rounded * scale;
}

}  // namespace

const char* toString(DesignCriterion criterion) {
  switch (criterion) {
    case DesignCriterion::Margin: return "margin";
    case DesignCriterion::Smallest: return "smallest";
    case DesignCriterion::Largest: return "largest";
  }
  return "?";
}

DesignAnswer designFor(const YAML::Node& base, const std::string& file, const std::string& baseDirectory,
                       const DesignRequest& request) {
  DesignAnswer answer;
  answer.key = request.key;
  const YAML::Node start = valueAt(base, request.key);
  if (!start.IsDefined() || !start.IsScalar())
    throw InputError(file, 0, request.key, "the scenario has no value here to design from");
  const auto parts = splitNumberAndUnit(start.Scalar());
  if (!parts || !(parts->first > 0))
    throw InputError(file, 0, request.key, "expected a positive number to design from, got '" + start.Scalar() + "'");
  const Scenario nominal = scenarioFromYaml(base, file, baseDirectory);
  requireAirIndependentOfGround(nominal, "a design search");
  answer.unit = parts->second;
  answer.discrete = isEvenIntegerKey(request.key);
  answer.criterion = request.criterion.value_or(request.key == "payload.weight" ? DesignCriterion::Largest : DesignCriterion::Margin);
  std::tie(answer.low, answer.high) = request.range.value_or(std::make_pair(parts->first / 4, parts->first * 4));
  if (request.maximum) answer.high = std::min(answer.high, *request.maximum);
  if (!(answer.high > answer.low))
    throw InputError("", 0, "--max", "leaves nothing of the range to search (" + formatForPeople(answer.low) + " and up)");
  if (request.minProbability) {
    if (!firesBySensor(nominal))
      throw InputError(file, 0, "--min-probability", "needs a sensor: expected trigger.sensor probe or altimeter in the scenario");
    if (!(*request.minProbability > 0 && *request.minProbability <= 1) || request.triggerDraws < 1)
      throw InputError("", 0, "--min-probability", "expected a share above 0 and at most 1, and at least one draw");
  }
  answer.resolution = answer.discrete ? 2 : request.resolution.value_or((answer.high - answer.low) / 1000);
  if (!(answer.resolution > 0) || (answer.high - answer.low) / answer.resolution > kMaxScan)
    throw InputError("", 0, "--resolution", "expected at least the range / " + std::to_string(kMaxScan));

  Search search(base, file, baseDirectory, request, answer);
  // The scan: every value a resolution apart (the even integers of a discrete key).
  std::vector<double> scan;
  if (answer.discrete) {
    for (long n = 2 * static_cast<long>(std::ceil(answer.low / 2)); static_cast<double>(n) <= answer.high && n <= 1000; n += 2)
      scan.push_back(static_cast<double>(n));
  } else {
    const long intervals = static_cast<long>(std::ceil((answer.high - answer.low) / answer.resolution - 1e-9));
    for (long i = 0; i <= intervals; ++i)
      scan.push_back(std::min(answer.high, answer.low + static_cast<double>(i) * answer.resolution));
  }
  std::vector<char> landed;
  for (double v : scan) landed.push_back(search.lands(v));
  // Bands of values that land, their edges refined; dips between values that do not land looked into.
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!landed[i]) continue;
    std::size_t j = i;
    while (j + 1 < scan.size() && landed[j + 1]) ++j;
    double from = scan[i], to = scan[j];
    if (!answer.discrete && i > 0) from = edgeBetween(search, scan[i - 1], scan[i]);
    if (!answer.discrete && j + 1 < scan.size()) to = edgeBetween(search, scan[j + 1], scan[j]);
    answer.bands.emplace_back(from, to);
    i = j;
  }
  if (!answer.discrete) {
    int dips = 0;
    for (std::size_t i = 1; i + 1 < scan.size() && dips < kMaxDips; ++i) {
      if (landed[i - 1] || landed[i] || landed[i + 1]) continue;
      const double w = search.worst(scan[i]);
      if (!std::isfinite(w) || !(w < search.worst(scan[i - 1]) && w <= search.worst(scan[i + 1]))) continue;
      ++dips;
      const double least = goldenLeast([&](double v) { return search.worst(v); }, scan[i - 1], scan[i + 1]);
      if (!search.lands(least)) continue;
      answer.bands.emplace_back(edgeBetween(search, scan[i - 1], least), edgeBetween(search, scan[i + 1], least));
    }
    std::sort(answer.bands.begin(), answer.bands.end());
  }

  if (answer.bands.empty()) {
    // The nearest: the least worst impact; with a minimum probability, the most probable soft
    // landing reached (the least worst impact among equals).
    const auto nearer = [&](const DesignEvaluation& e, const DesignEvaluation& than) {
      if (request.minProbability) {
        const double p = e.trigger ? e.trigger->probability : -1, q = than.trigger ? than.trigger->probability : -1;
        if (p != q) return p > q;
      }
      return e.worstImpact < than.worstImpact;
    };
    for (const DesignEvaluation& e : answer.tried)
      if (!answer.nearest || nearer(e, *answer.nearest)) answer.nearest = e;
    return answer;
  }

  // The choice.
  double chosen = 0;
  int direction = 0;
  const auto widest = [&] {
    return *std::max_element(answer.bands.begin(), answer.bands.end(),
                             [](const auto& a, const auto& b) { return a.second - a.first < b.second - b.first; });
  };
  switch (answer.criterion) {
    case DesignCriterion::Smallest:
      chosen = answer.bands.front().first, direction = +1;
      answer.why = "the smallest value that lands (the lower edge of the first band)";
      break;
    case DesignCriterion::Largest:
      chosen = answer.bands.back().second, direction = -1;
      answer.why = "the largest value that lands (the upper edge of the last band)";
      break;
    case DesignCriterion::Margin: {
      const DesignEvaluation* best = nullptr;
      for (const DesignEvaluation& e : answer.tried)
        if (e.lands && (!best || e.speedMargin > best->speedMargin)) best = &e;
      // A plateau of equal margins: the middle of the widest band.
      int tied = 0;
      for (const DesignEvaluation& e : answer.tried)
        if (e.lands && e.speedMargin >= best->speedMargin - 1e-9 * std::abs(best->speedMargin)) ++tied;
      if (tied > 2) {
        const auto [from, to] = widest();
        chosen = (from + to) / 2;
        answer.why = "the largest speed margin, the same over a plateau: the middle of the widest band";
      } else {
        chosen = best->value;
        if (!answer.discrete) {
          const double lo = std::max(answer.low, chosen - answer.resolution), hi = std::min(answer.high, chosen + answer.resolution);
          const double refined = goldenLeast([&](double v) { return -search.at(v).speedMargin; }, lo, hi);
          if (search.at(refined).lands && search.at(refined).speedMargin > search.at(chosen).speedMargin) chosen = refined;
        }
        answer.why = "the largest speed margin (target − worst impact within the altimeter error) of the values that land";
      }
      break;
    }
  }
  // Rounded to what a person sets, and judged there; inward a step at a time if the rounding
  // left the band (at most ten steps).
  double value = answer.discrete ? chosen : settable(chosen, answer.resolution, direction);
  const double step = std::pow(10.0, std::floor(std::log10(answer.resolution))) / 10;
  for (int k = 0; k < 10 && !answer.discrete && !search.lands(value); ++k) {
    const double inward = direction > 0 ? +step : direction < 0 ? -step : (chosen > value ? +step : -step);
    value = settable(value + inward, answer.resolution, 0);
  }
  if (!search.lands(value)) value = chosen;  // the unrounded value lands by construction
  answer.value = value;
  answer.trigger = search.at(value).trigger;
  answer.study = search.studyAt(value, &answer.formulation);
  answer.scenario = search.documentWith(value);
  const Scenario designed = scenarioFromYaml(answer.scenario, file, baseDirectory);
  const bool sensor = firesBySensor(designed);
  if (sensor && answer.trigger) {
    // The sensor set where it lands most often: its threshold, or the probe's length.
    setDottedKey(answer.scenario, designed.trigger.sensor == TriggerSensor::Probe ? "trigger.length" : "trigger.threshold",
                 formatRoundTrip(answer.trigger->feet(), "setting") + " ft");
  } else if (answer.study) {
    // Fired at the robust height: a sensor the search did not set gives way to the ideal trigger.
    if (sensor) answer.scenario.remove("trigger");
    setDottedKey(answer.scenario, "simulation.activation_height",
                 formatRoundTrip(std::round(report_units::feet(answer.study->robust.activationHeight) * 1000) / 1000,
                                 "height") +
                     " ft");
  }
  return answer;
}

}  // namespace prsls
