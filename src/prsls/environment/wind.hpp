#pragma once
/// @file
/// The wind over the drop zone: a mean horizontal wind with its profile in height, a steady
/// vertical wind, a discrete 1 − cos gust, and Dryden turbulence (the low-altitude form of
/// MIL-HDBK-1797), all as one field of time and height above ground. SI units.
///
/// Sign conventions: x is downwind (the mean wind blows along +x), z up; the horizontal
/// component u is along +x, the vertical w positive up (an updraft). Heights are above the
/// ground the payload lands on.
///
/// Mean profile u(h), from the speed U at the reference height h_ref:
///   uniform    u = U
///   power_law  u = U·(h/h_ref)^α                          (α: exponent, 1/7 by default)
///   log_law    u = U·ln(h/z0)/ln(h_ref/z0), zero below z0   (z0: roughness length)
/// Within kProfileFloor of the ground the power law goes linearly to zero, so that its slope
/// stays finite where a body touches down.
///
/// Gust: amplitude A over duration d from start time t0 on one axis,
///   g(t) = A/2·(1 − cos(2π·(t − t0)/d)) for t0 ≤ t ≤ t0 + d, zero outside.
///
/// Turbulence (Dryden, low altitude; h in ft clamped to 10..1000, W20 the wind at 20 ft):
///   σ_w = 0.1·W20,  σ_u = σ_w/(0.177 + 0.000823·h)^0.4,
///   L_w = h,        L_u = h/(0.177 + 0.000823·h)^1.2,
/// turned into times by the descent speed V (T = L/V): u_g is first-order Gauss–Markov,
///   R_u(τ) = σ_u²·e^(−τ/T_u),
/// w_g the Dryden vertical form (a double pole and a zero: spectrum ∝ (1 + 3(T·ω)²)/(1 + (T·ω)²)²),
///   R_w(τ) = σ_w²·(1 − τ/(2T_w))·e^(−τ/T_w).
/// Both are drawn, stationary from the first point, on a fixed time grid from the seed by the
/// processes' exact discrete transitions, and interpolated between grid points by cubic
/// Catmull–Rom (continuous value and slope): independent of any integrator's steps, the same
/// for every engine, the same bytes for the same seed. The scales are those at one height (the
/// run's start), held over the run: the few seconds of a retraction change them little.

#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls::environment {

enum class WindProfile { Uniform, PowerLaw, LogLaw };
enum class Turbulence { None, Dryden };
enum class GustAxis { Horizontal, Vertical };
/// What a scenario says of the wind. All zero: still air.
struct WindSpec {
  double speed = 0;                 ///< m/s, U at the reference height, along +x
  double referenceHeight = 10;      ///< m above ground
  WindProfile profile = WindProfile::Uniform;
  double exponent = 1.0 / 7.0;      ///< power law's α
  double roughnessLength = 0.03;    ///< m, log law's z0
  double vertical = 0;              ///< m/s, up
  Turbulence turbulence = Turbulence::None;
  double turbulenceWind20ft = 0;    ///< m/s, W20
  struct Gust {
    double amplitude = 0;           ///< m/s
    double duration = 1;            ///< s
    double startTime = 0;           ///< s, from valve opening
    GustAxis axis = GustAxis::Horizontal;
  } gust;
  double seed = 7;                  ///< a whole number: the turbulence draws
};

}  // namespace prsls::environment

PRSLS_PUBLIC_END
