#pragma once
// A seeded generator of plausible retractors over the whole design space, for tests that must
// hold for every draw (engines agree, ledgers close, verdicts match). Ranges:
//   cargo (suspended weight) 20 to 5000 lbf, log-uniform;
//   terminal velocity 15 to 32 ft/s, drag coefficient 0.7 to 0.9 (the canopy's size follows);
//   mechanical advantage N 4 to 12 (even), stroke 12 to 60 in;
//   gas force at valve opening 0.85 to 3 times N times the weight (below about 1 the piston
//   cannot start: those draws test the stall), tank pressure 150 to 3000 psi (the piston's
//   size follows), tank 0.6 to 3 swept volumes;
//   piston 0.5 to 3 % of the cargo; adiabatic (k = 1.4) or isothermal; 100 to 300 stations.
// Draws are a pure function of (seed, index): SplitMix64, no library distribution, so the same
// draw comes out on every platform.

#include <cmath>
#include <cstdint>
#include <string>

#include "prsls/scenario/scenario.hpp"
#include "prsls/scenario/units.hpp"

namespace prsls::test {

class DrawStream {
public:
  DrawStream(std::uint64_t seed, long index) : state_(mix(seed ^ mix(static_cast<std::uint64_t>(index) + 1))) {}
  /// Uniform in [0, 1).
  double unit() { return static_cast<double>(mix(state_ += 0x9E3779B97F4A7C15ull) >> 11) / 9007199254740992.0; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  double logUniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }
  int pick(int count) { return static_cast<int>(unit() * count); }

private:
  static std::uint64_t mix(std::uint64_t x) {
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
  }
  std::uint64_t state_;
};

struct RetractorDraw {
  Scenario scenario;
  double gasForceRatio = 0;  ///< gas force at valve opening over N times the weight
};

/// Draw `index` of the stream `seed`, in the report's environment, seed formulation and
/// listing scheme (tests set what they compare).
inline RetractorDraw plausibleRetractor(std::uint64_t seed, long index) {
  using units::Dimension;
  using units::toSI;
  DrawStream draw(seed, index);
  RetractorDraw result;
  Scenario& s = result.scenario;
  s.name = "draw " + std::to_string(index) + " of seed " + std::to_string(seed);
  s.environment = reportEnvironment();
  const double weightLbf = draw.logUniform(20, 5000);
  const double terminalFtS = draw.uniform(15, 32);
  const double dragCoefficient = draw.uniform(0.7, 0.9);
  const int advantage = 4 + 2 * draw.pick(5);
  const double strokeIn = draw.uniform(12, 60);
  result.gasForceRatio = draw.uniform(0.85, 3.0);
  const double pressurePsi = draw.logUniform(150, 3000);
  const double sweptVolumes = draw.uniform(0.6, 3.0);
  const double pistonShare = draw.uniform(0.005, 0.03);
  const bool adiabatic = draw.unit() < 0.5;
  const int stations[] = {100, 150, 200, 240, 300};
  const int stationCount = stations[draw.pick(5)];

  s.payload.suspendedWeight = toSI(weightLbf, "lbf", Dimension::Force);
  s.parachute.dragCoefficient = dragCoefficient;
  const double terminal = toSI(terminalFtS, "ft/s", Dimension::Velocity);
  // W = ρ·π·(D/2)²·Cd·VT²/2.
  s.parachute.diameter =
      2 * std::sqrt(2 * s.payload.suspendedWeight / (s.environment.airDensity * M_PI * dragCoefficient * terminal * terminal));
  s.retractor.mechanicalAdvantage = advantage;
  s.retractor.stroke = toSI(strokeIn, "in", Dimension::Length);
  s.retractor.initialGaugePressure = toSI(pressurePsi, "psi", Dimension::Pressure);
  const double area = result.gasForceRatio * advantage * s.payload.suspendedWeight / s.retractor.initialGaugePressure;
  s.retractor.pistonRadius = std::sqrt(area / M_PI);
  s.retractor.tankVolume = sweptVolumes * area * s.retractor.stroke;
  s.retractor.pistonWeight = pistonShare * s.payload.suspendedWeight;
  s.gas.process = adiabatic ? GasProcess::Adiabatic : GasProcess::Isothermal;
  s.gas.specificHeatRatio = 1.4;
  s.simulation.pistonStep = s.retractor.stroke / stationCount;
  s.simulation.maxTime = 10;
  s.simulation.formulation = Formulation::Report;
  s.simulation.scheme = Scheme::Listing;
  s.modelFile = std::string(PRSLS_SOURCE_DIR) + "/models/prsls.urdf";
  return result;
}

}  // namespace prsls::test
