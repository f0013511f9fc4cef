#pragma once
/// @file
/// Dense output between two integrator steps: quintic Hermite interpolation of a coordinate
/// from its value, rate and second rate at both ends (so position, velocity and acceleration
/// at a sample are mutually consistent and exact at the ends), and cubic Hermite for
/// quantities known with their first derivative only (the work integrals). Samples cost
/// arithmetic only, where a Simbody realization per sample would cost far more than the
/// integration itself.

namespace prsls::numerics {

/// A coordinate and its first two time derivatives.
struct Kinematic {
  double value = 0, rate = 0, secondRate = 0;
};

/// The quintic through `start` at t0 and `end` at t1, evaluated (with its derivatives) at t.
Kinematic interpolateQuintic(double t0, const Kinematic& start, double t1, const Kinematic& end, double t);

/// The cubic through (value, rate) at t0 and t1, evaluated at t.
double interpolateCubic(double t0, double value0, double rate0, double t1, double value1, double rate1, double t);

}  // namespace prsls::numerics
