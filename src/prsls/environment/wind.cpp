#include "prsls/environment/detail/wind_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "prsls/util/detail/kept_results.hpp"
#include "prsls/util/detail/random_draws.hpp"

namespace prsls::environment {
namespace {

constexpr double kFoot = 0.3048;
/// Grid points per shortest correlation time: Catmull–Rom then follows the draws closely.
constexpr double kPointsPerCorrelationTime = 16;
/// The turbulence's stream of the project's draws.
constexpr std::uint32_t kTurbulenceSalt = 0x57d1u;

}  // namespace

const char* toString(WindProfile profile) {
  switch (profile) {
    case WindProfile::Uniform: return "uniform";
    case WindProfile::PowerLaw: return "power_law";
    case WindProfile::LogLaw: return "log_law";
  }
  return "";
}

const char* toString(Turbulence turbulence) { return turbulence == Turbulence::Dryden ? "dryden" : "none"; }
const char* toString(GustAxis axis) { return axis == GustAxis::Vertical ? "vertical" : "horizontal"; }

DrydenScales drydenScales(double height, double wind20ft) {
  const double feet = std::clamp(height / kFoot, 10.0, 1000.0);
  const double base = 0.177 + 0.000823 * feet;
  DrydenScales scales;
  scales.verticalSigma = 0.1 * wind20ft;
  scales.horizontalSigma = scales.verticalSigma / std::pow(base, 0.4);
  scales.verticalLength = feet * kFoot;
  scales.horizontalLength = feet / std::pow(base, 1.2) * kFoot;
  return scales;
}

WindField::WindField(const WindSpec& spec, double descentSpeed, double turbulenceHeight, double startTime, double endTime)
    : spec_(spec), identity_(newIdentity()), start_(startTime) {
  if (spec.turbulence != Turbulence::Dryden || !(spec.turbulenceWind20ft > 0)) return;
  if (!(descentSpeed > 0) || !(endTime > startTime)) throw std::invalid_argument("wind: turbulence needs a descent and a span");
  scales_ = drydenScales(turbulenceHeight, spec.turbulenceWind20ft);
  const double tu = scales_.horizontalLength / descentSpeed, tw = scales_.verticalLength / descentSpeed;
  // Two points of margin each side for the interpolation's neighbours.
  interval_ = std::min(tu, tw) / kPointsPerCorrelationTime;
  const double span = endTime - startTime;
  if (span / interval_ + 4 > static_cast<double>(kMaxGridPoints)) interval_ = span / static_cast<double>(kMaxGridPoints - 4);
  start_ = startTime - 2 * interval_;
  const auto points = static_cast<std::size_t>(std::ceil(span / interval_)) + 5;
  turbulenceU_.resize(points);
  turbulenceW_.resize(points);
  RandomDraws draws(static_cast<std::uint64_t>(spec.seed), 0, kTurbulenceSalt);

  // u: first-order Gauss–Markov, exact transition over one interval.
  const double phiU = std::exp(-interval_ / tu), sigmaU = scales_.horizontalSigma;
  double u = sigmaU * draws.normal();
  // w: x1'' + 2a·x1' + a²·x1 = white noise of intensity q, w = x1 + √3·T·x2 (x2 = x1'), whose
  // variance is q/a³: q = σ_w²·a³. Stationary covariance diag(q/(4a³), q/(4a)); the exact
  // transition Φ = e^(−aΔ)·[[1 + aΔ, Δ], [−a²Δ, 1 − aΔ]]; its noise covariance P − Φ·P·Φᵀ.
  const double a = 1 / tw, dt = interval_, sigmaW = scales_.verticalSigma;
  const double q = sigmaW * sigmaW * a * a * a;
  const double p11 = q / (4 * a * a * a), p22 = q / (4 * a);
  const double decay = std::exp(-a * dt);
  const double f11 = decay * (1 + a * dt), f12 = decay * dt, f21 = -decay * a * a * dt, f22 = decay * (1 - a * dt);
  const double q11 = p11 - (f11 * f11 * p11 + f12 * f12 * p22);
  const double q12 = -(f11 * f21 * p11 + f12 * f22 * p22);
  const double q22 = p22 - (f21 * f21 * p11 + f22 * f22 * p22);
  // Cholesky of the 2×2 noise covariance.
  const double l11 = std::sqrt(std::max(q11, 0.0));
  const double l21 = l11 > 0 ? q12 / l11 : 0.0;
  const double l22 = std::sqrt(std::max(q22 - l21 * l21, 0.0));
  double x1 = std::sqrt(p11) * draws.normal(), x2 = std::sqrt(p22) * draws.normal();
  const double zeroGain = std::sqrt(3.0) * tw;
  for (std::size_t k = 0; k < points; ++k) {
    turbulenceU_[k] = u;
    turbulenceW_[k] = x1 + zeroGain * x2;
    u = phiU * u + sigmaU * std::sqrt(1 - phiU * phiU) * draws.normal();
    const double n1 = draws.normal(), n2 = draws.normal();
    const double next1 = f11 * x1 + f12 * x2 + l11 * n1;
    const double next2 = f21 * x1 + f22 * x2 + l21 * n1 + l22 * n2;
    x1 = next1;
    x2 = next2;
  }
}

double WindField::meanHorizontal(double height) const {
  const double speed = spec_.speed;
  if (speed == 0) return 0;
  switch (spec_.profile) {
    case WindProfile::Uniform: return speed;
    case WindProfile::PowerLaw: {
      if (height <= 0) return 0;
      if (height < kProfileFloor) return speed * std::pow(kProfileFloor / spec_.referenceHeight, spec_.exponent) * height / kProfileFloor;
      return speed * std::pow(height / spec_.referenceHeight, spec_.exponent);
    }
    case WindProfile::LogLaw: {
      const double z0 = spec_.roughnessLength;
      if (height <= z0) return 0;
      return speed * std::log(height / z0) / std::log(spec_.referenceHeight / z0);
    }
  }
  return speed;
}

double WindField::meanHorizontalSlope(double height) const { return slopeOfMean(height, meanHorizontal(height)); }

double WindField::slopeOfMean(double height, double mean) const {
  const double speed = spec_.speed;
  if (speed == 0) return 0;
  switch (spec_.profile) {
    case WindProfile::Uniform: return 0;
    case WindProfile::PowerLaw:
      if (height <= 0) return 0;
      if (height < kProfileFloor) return speed * std::pow(kProfileFloor / spec_.referenceHeight, spec_.exponent) / kProfileFloor;
      return spec_.exponent * mean / height;
    case WindProfile::LogLaw:
      if (height <= spec_.roughnessLength) return 0;
      return speed / (height * std::log(spec_.referenceHeight / spec_.roughnessLength));
  }
  return 0;
}

double WindField::gust(double time) const {
  double value = 0, rate = 0;
  gustAt(time, value, rate);
  return value;
}

double WindField::gustRate(double time) const {
  double value = 0, rate = 0;
  gustAt(time, value, rate);
  return rate;
}

void WindField::gustAt(double time, double& value, double& rate) const {
  // 1 − cos and its rate from one phase: its sine and cosine taken together.
  const WindSpec::Gust& g = spec_.gust;
  value = rate = 0;
  if (g.amplitude == 0 || time < g.startTime || time > g.startTime + g.duration) return;
  const double phase = 2 * M_PI * (time - g.startTime) / g.duration;
  value = 0.5 * g.amplitude * (1 - std::cos(phase));
  rate = M_PI * g.amplitude / g.duration * std::sin(phase);
}

void WindField::interpolate(const std::vector<double>& series, double time, double& value, double& slope) const {
  value = slope = 0;
  if (series.empty()) return;
  const double position = (time - start_) / interval_;
  const double last = static_cast<double>(series.size() - 3);
  if (!(position >= 1)) {  // before the grid (or NaN): its first interior value
    value = series[1];
    return;
  }
  if (position >= last) {
    value = series[series.size() - 3];
    return;
  }
  const auto k = static_cast<std::size_t>(position);
  const double s = position - static_cast<double>(k);
  const double p0 = series[k - 1], p1 = series[k], p2 = series[k + 1], p3 = series[k + 2];
  // Catmull–Rom: Hermite with slopes (p2 − p0)/2 and (p3 − p1)/2 per interval.
  const double m1 = 0.5 * (p2 - p0), m2 = 0.5 * (p3 - p1);
  const double s2 = s * s, s3 = s2 * s;
  value = (2 * s3 - 3 * s2 + 1) * p1 + (s3 - 2 * s2 + s) * m1 + (-2 * s3 + 3 * s2) * p2 + (s3 - s2) * m2;
  slope = ((6 * s2 - 6 * s) * p1 + (3 * s2 - 4 * s + 1) * m1 + (-6 * s2 + 6 * s) * p2 + (3 * s2 - 2 * s) * m2) / interval_;
}

WindSample WindField::at(double time, double height) const {
  // A drag element asks for it at the same instant and height five times an evaluation (its
  // force, its power, the wind's power and their parts), two elements in turn.
  thread_local KeptResults<WindSample, 2> kept;
  return kept.get(identity_, time, height, [&] { return computeAt(time, height); });
}

WindSample WindField::computeAt(double time, double height) const {
  WindSample sample;
  // The profile's power taken once for the wind and its slope.
  sample.horizontal = meanHorizontal(height);
  sample.horizontalByHeight = slopeOfMean(height, sample.horizontal);
  sample.vertical = spec_.vertical;
  double gustNow = 0, gustSlope = 0;
  gustAt(time, gustNow, gustSlope);
  if (spec_.gust.axis == GustAxis::Horizontal) {
    sample.horizontal += gustNow;
    sample.horizontalByTime += gustSlope;
  } else {
    sample.vertical += gustNow;
    sample.verticalByTime += gustSlope;
  }
  double value = 0, slope = 0;
  interpolate(turbulenceU_, time, value, slope);
  sample.horizontal += value;
  sample.horizontalByTime += slope;
  interpolate(turbulenceW_, time, value, slope);
  sample.vertical += value;
  sample.verticalByTime += slope;
  return sample;
}

}  // namespace prsls::environment
