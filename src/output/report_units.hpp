#pragma once
/// @file
/// The units of every output (the report's): inch, pound-force, second. SI values from the
/// engines are divided by these factors when written.

namespace prsls::report_units {

/// SI value of one output unit, looked up once in the units database.
struct Factors {
  double inch;            ///< m
  double poundForce;      ///< N
  double inchPoundForce;  ///< J
  double psi;             ///< Pa
};
const Factors& factors();

inline double inches(double meters) { return meters / factors().inch; }
inline double poundsForce(double newtons) { return newtons / factors().poundForce; }
inline double inchPounds(double joules) { return joules / factors().inchPoundForce; }
inline double psi(double pascals) { return pascals / factors().psi; }

}  // namespace prsls::report_units
