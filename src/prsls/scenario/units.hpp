#pragma once
/// @file
/// Physical units at the program's boundary. Inside, everything is SI (m, kg, s, N, Pa);
/// quantities are converted from the user's unit when read and to the report's
/// inch/pound-force/second units when written. Unit definitions come from udunits2
/// (the UCAR units database), so any unit it knows is accepted if its dimension fits.

#include <stdexcept>
#include <string>

#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls::units {

/// The dimensions a scenario value can have, each with its SI unit.
enum class Dimension {
  Length, Volume, Force, Pressure, Time, Density, Acceleration, Velocity, Temperature, GasConstant,
  Mass, Area, Stiffness, Damping, Energy, Power, Frequency, Angle, AngularVelocity, MomentOfInertia
};

/// The SI unit of a dimension, as udunits spells it ("m", "m^3", ...).
const char* siUnit(Dimension dimension);
/// A human name of a dimension ("length", "volume", ...), for error messages.
const char* dimensionName(Dimension dimension);

/// Thrown when a unit string is unknown or of the wrong dimension; the message says which.
class UnitError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// SI value of one `unit` (e.g. siPerUnit("in", Length) == 0.0254). Throws UnitError.
/// Thread-safe (udunits itself is not; calls are serialised).
double siPerUnit(const std::string& unit, Dimension dimension);

/// `value` expressed in `unit`, converted to SI.
inline double toSI(double value, const std::string& unit, Dimension dimension) {
  return value * siPerUnit(unit, dimension);
}
/// An SI value expressed in `unit`.
inline double fromSI(double siValue, const std::string& unit, Dimension dimension) {
  return siValue / siPerUnit(unit, dimension);
}

}  // namespace prsls::units

PRSLS_PUBLIC_END
