#include "prsls/touchdown/trigger.hpp"

#include "prsls/touchdown/detail/ground_dependence.hpp"

#include "prsls/environment/detail/wind_field.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/util/proportion.hpp"
#include "prsls/util/detail/random_draws.hpp"

#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <random>

namespace prsls {
namespace {

/// The draws of one firing: the trigger's stream of the project's draws.
class Draws : public RandomDraws {
public:
  Draws(std::uint64_t seed, std::uint64_t draw) : RandomDraws(seed, draw, 0x7219u) {}
};

/// Normal (mean, sd) truncated at zero, by its inverse CDF.
double delayDrawn(double mean, double sd, Draws& draws) {
  if (sd <= 0) return std::max(0.0, mean);
  const boost::math::normal law(mean, sd);
  const double below = boost::math::cdf(law, 0.0);
  const double u = below + (1 - below) * draws.uniform();
  return std::max(0.0, boost::math::quantile(law, std::min(u, 1 - 1e-16)));
}

/// A hanging probe's tip below the payload's base: its length along the swung line, L·cos θ (θ
/// the line's swing from the vertical, held through the steady descent before valve opening).
double probeReach(const Scenario& s) { return s.trigger.probeLength * std::cos(s.payload.initialSwingAngle); }

/// The trigger's reach: the height at which it decides in the steady descent, nominally.
double reach(const Scenario& s) {
  switch (s.trigger.sensor) {
    case TriggerSensor::Probe: return probeReach(s);
    case TriggerSensor::Altimeter: return s.trigger.threshold - s.trigger.terrainOffset - s.trigger.bias;
    case TriggerSensor::Ideal:
    case TriggerSensor::None: break;
  }
  return s.simulation.activationHeight.value_or(0);
}

}  // namespace

bool airDependsOnGround(const Scenario& s) {
  return environment::windDependsOnGround(s.wind) || s.environment.density == DensityReference::Altitude;
}

void requireAirIndependentOfGround(const Scenario& s, const std::string& what) {
  if (!airDependsOnGround(s)) return;
  const std::string file = s.sourceFile.empty() ? "the scenario" : s.sourceFile;
  const std::string standsFor = " one run past the ground cannot stand for every activation height in " + what;
  if (!environment::windDependsOnGround(s.wind))
    throw InputError(file, s.lineOf("environment.density"), "environment.density",
                     "altitude reads the air at each body's height above the ground, so" + standsFor +
                         "; expected density drop_zone, `prsls activation` (it runs each height), or a sweep over "
                         "simulation.activation_height");
  const bool sheared = environment::windSheared(s.wind);
  const char* key = sheared ? "wind.profile" : "wind.turbulence";
  throw InputError(file, s.lineOf(key), key,
                   std::string(sheared ? "a " + std::string(environment::toString(s.wind.profile)) + " wind changes"
                                       : "Dryden turbulence changes (its scales and draws follow the height)") +
                       " with the height above the ground, so" + standsFor +
                       "; expected a uniform wind without turbulence, `prsls activation` (it runs each height and each "
                       "trigger draw), or a sweep over simulation.activation_height (or trigger.seed)");
}

Scenario pastAnyGround(const Scenario& scenario) {
  requireAirIndependentOfGround(scenario, "an activation study");
  Scenario past = scenario;
  past.trigger.sensor = TriggerSensor::Ideal;
  past.simulation.activationHeight = 1e9;  // m
  return past;
}

Scenario withoutRetraction(const Scenario& scenario) {
  Scenario falling = scenario;
  falling.trigger = Scenario::Trigger{};
  falling.trigger.sensor = TriggerSensor::None;
  falling.simulation.activationHeight.reset();
  return falling;
}

double startHeight(const Scenario& scenario, double terminalVelocity) {
  if (scenario.simulation.startHeight) return *scenario.simulation.startHeight;
  return std::max(0.0, reach(scenario)) + 3 * terminalVelocity;
}

TriggerFiring fireTrigger(const Scenario& s, double airspeed, std::uint64_t draw) {
  const Scenario::Trigger& t = s.trigger;
  // Over the ground the steady descent is the airspeed less a steady updraft (the gust and the
  // turbulence act after valve opening only).
  const double descent = airspeed - s.wind.vertical;
  if (!(descent > 0))
    throw InputError(s.sourceFile, s.lineOf("wind.vertical"), "wind.vertical",
                     "an updraft at least the descent speed: the payload never comes down to the trigger");
  TriggerFiring firing;
  const double start = startHeight(s, descent);
  const auto heightAt = [&](double time) { return start - descent * time; };
  Draws draws(static_cast<std::uint64_t>(t.seed), draw);
  switch (t.sensor) {
    case TriggerSensor::None:  // the valve never opens: the payload lands as it falls
      firing.decisionTime = firing.openingTime = start / descent;
      return firing;
    case TriggerSensor::Ideal:
      firing.openingHeight = s.simulation.activationHeight.value_or(0);
      firing.decisionTime = firing.openingTime = (start - firing.openingHeight) / descent;
      firing.reading = firing.openingHeight;
      firing.fired = firing.openingHeight > 0;
      return firing;
    case TriggerSensor::Probe:
      firing.reading = probeReach(s);
      firing.decisionTime = (start - firing.reading) / descent;
      break;
    case TriggerSensor::Altimeter: {
      const double period = 1 / t.sampleRate;
      const double phase = t.samplePhase ? *t.samplePhase : period * draws.uniform();
      const double rho = std::exp(-period / t.correlationTime);
      const double innovation = std::sqrt(1 - rho * rho) * t.correlatedNoise;
      double correlated = t.correlatedNoise * draws.normal();  // stationary from the start
      long confirmed = 0;
      const long needed = static_cast<long>(t.confirm);
      // Samples until one decides or the payload is on the ground: a bounded walk.
      const long most = static_cast<long>(std::ceil((start / descent - phase) * t.sampleRate)) + 1;
      bool decided = false;
      for (long k = 0; k <= most; ++k) {
        const double time = phase + static_cast<double>(k) * period;
        if (k > 0) correlated = rho * correlated + innovation * draws.normal();
        const double white = t.noise * draws.normal();
        const bool lost = t.dropoutProbability > 0 && draws.uniform() < t.dropoutProbability;
        ++firing.samples;
        if (heightAt(time) < 0) break;
        if (lost) continue;
        double reading = heightAt(time) + t.terrainOffset + t.bias + white + correlated;
        if (t.resolution > 0) reading = std::round(reading / t.resolution) * t.resolution;
        confirmed = reading <= t.threshold ? confirmed + 1 : 0;
        if (confirmed >= needed) {
          firing.reading = reading;
          firing.decisionTime = time + t.latency;
          decided = true;
          break;
        }
      }
      if (!decided) return firing;  // on the ground before it decided
      break;
    }
  }
  firing.openingTime = firing.decisionTime + delayDrawn(t.firingDelay, t.firingDelaySd, draws);
  firing.openingHeight = std::max(0.0, heightAt(firing.openingTime));
  firing.fired = firing.openingHeight > 0;
  return firing;
}

TriggerStudy studyTrigger(const ImpactCurve& curve, const Scenario& scenario, double terminalVelocity, double from,
                          double to, double step, long draws, double targetSpeed) {
  if (scenario.trigger.sensor != TriggerSensor::Probe && scenario.trigger.sensor != TriggerSensor::Altimeter)
    throw std::invalid_argument("a trigger study needs a probe or an altimeter trigger (trigger.sensor)");
  if (!(draws > 0 && step > 0 && to >= from)) throw std::invalid_argument("expected draws > 0 and a grid from below to");
  TriggerStudy study;
  study.draws = draws;
  study.sensor = scenario.trigger.sensor;
  Scenario trial = scenario;
  const long count = static_cast<long>(std::floor((to - from) / step + 1e-9)) + 1;
  if (static_cast<double>(count) * static_cast<double>(draws) > kMostTriggerFirings)
    throw std::invalid_argument("expected at most 1e8 firings (settings times draws), got " + std::to_string(count) + " x " +
                                std::to_string(draws));
  std::vector<double> impacts(static_cast<std::size_t>(draws));
  for (long i = 0; i < count; ++i) {
    TriggerSetting setting;
    setting.setting = from + static_cast<double>(i) * step;
    (trial.trigger.sensor == TriggerSensor::Probe ? trial.trigger.probeLength : trial.trigger.threshold) = setting.setting;
    setting.draws = draws;
    double sum = 0;
    for (long d = 0; d < draws; ++d) {
      const TriggerFiring firing = fireTrigger(trial, terminalVelocity, static_cast<std::uint64_t>(d));
      const std::optional<ImpactPoint> impact = firing.fired ? curve.at(firing.openingHeight) : std::nullopt;
      const double speed = firing.fired ? (impact ? impact->speed : std::numeric_limits<double>::infinity()) : terminalVelocity;
      if (speed <= targetSpeed && !(impact && impact->hover)) ++setting.soft;
      impacts[static_cast<std::size_t>(d)] = speed;
      sum += speed;
    }
    setting.probability = static_cast<double>(setting.soft) / static_cast<double>(draws);
    std::tie(setting.ciLow, setting.ciHigh) = wilsonInterval(setting.soft, draws);
    setting.meanImpact = sum / static_cast<double>(draws);
    std::sort(impacts.begin(), impacts.end());
    // The 95th percentile by linear interpolation between order statistics (numpy's default).
    const double rank = 0.95 * static_cast<double>(draws - 1);
    const auto below = static_cast<std::size_t>(std::floor(rank));
    const std::size_t above = std::min(below + 1, impacts.size() - 1);
    setting.p95Impact = impacts[below] + (rank - std::floor(rank)) * (impacts[above] - impacts[below]);
    study.settings.push_back(setting);
  }
  // The most soft landings; where several settings tie (a plateau at or near 100 %), the middle
  // of the longest run of them, as far from both edges of the plateau as the grid allows.
  long most = 0;
  for (const TriggerSetting& setting : study.settings) most = std::max(most, setting.soft);
  std::size_t runStart = 0, bestStart = 0, bestLength = 0;
  for (std::size_t i = 0; i <= study.settings.size(); ++i) {
    if (i < study.settings.size() && study.settings[i].soft == most) continue;
    if (i - runStart > bestLength) bestStart = runStart, bestLength = i - runStart;
    runStart = i + 1;
  }
  study.best = bestStart + (bestLength - 1) / 2;
  return study;
}

}  // namespace prsls
