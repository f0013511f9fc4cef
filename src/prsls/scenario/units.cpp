#include "prsls/scenario/units.hpp"

#include <udunits2.h>

#include <cctype>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <utility>

namespace prsls::units {
namespace {

struct UnitDeleter {
  void operator()(ut_unit* unit) const { ut_free(unit); }
};
using UnitPtr = std::unique_ptr<ut_unit, UnitDeleter>;

/// The udunits database, read once per process. udunits keeps global state and is not
/// thread-safe, so every use goes through one mutex and results are cached.
class Registry {
public:
  static Registry& instance() {
    static Registry registry;
    return registry;
  }

  double siPerUnit(const std::string& unit, Dimension dimension) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto key = std::make_pair(unit, dimension);
    if (auto found = cache_.find(key); found != cache_.end()) return found->second;
    const double factor = lookUp(unit, dimension);
    cache_.emplace(key, factor);
    return factor;
  }

private:
  Registry() {
    ut_set_error_message_handler(ut_ignore);
    system_ = ut_read_xml(nullptr);
    if (system_) {
      defineSlugExactly();
      defineFieldNames();
    }
  }

  /// udunits defines the slug as 14.59390 kg, 2e-7 short of its definition, 1 lbf·s²/ft
  /// (14.5939029 kg); that would shift every result by a tenth of a part per million.
  void defineSlugExactly() {
    UnitPtr exact(ut_parse(system_, "lbf.s2/ft", UT_ASCII));
    if (!exact) return;
    for (const char* name : {"slug", "slugs"}) {
      ut_unmap_name_to_unit(system_, name, UT_ASCII);
      ut_map_name_to_unit(name, UT_ASCII, exact.get());
    }
  }
  /// The names airdrop and weather people write that udunits lacks: deg (its arc_degree) and
  /// kn, kt (its knot, the international one: 1852 m/h).
  void defineFieldNames() {
    const std::pair<const char*, const char*> names[] = {{"deg", "arc_degree"}, {"kn", "knot"}, {"kt", "knot"}};
    for (const auto& [name, unit] : names) {
      UnitPtr known(ut_parse(system_, unit, UT_ASCII));
      if (known && !UnitPtr(ut_parse(system_, name, UT_ASCII))) ut_map_name_to_unit(name, UT_ASCII, known.get());
    }
  }
  ~Registry() {
    if (system_) ut_free_system(system_);
  }

  double lookUp(const std::string& unit, Dimension dimension) const {
    if (!system_)
      throw UnitError("the udunits2 database could not be read (is libudunits2-data installed?)");
    // udunits would read "2 in" or "in in" as units; a unit here is one symbol expression.
    if (unit.empty() || !std::isalpha(static_cast<unsigned char>(unit.front())))
      throw UnitError("'" + unit + "' is not a unit");
    for (char c : unit)
      if (std::isspace(static_cast<unsigned char>(c)))
        throw UnitError("'" + unit + "' is not a unit (no spaces inside a unit)");
    UnitPtr parsed(ut_parse(system_, unit.c_str(), UT_ASCII));
    if (!parsed) throw UnitError("unknown unit '" + unit + "'");
    UnitPtr si(ut_parse(system_, units::siUnit(dimension), UT_ASCII));
    if (!si || !ut_are_convertible(parsed.get(), si.get()))
      throw UnitError("'" + unit + "' is not a unit of " + dimensionName(dimension));
    cv_converter* converter = ut_get_converter(parsed.get(), si.get());
    if (!converter) throw UnitError("cannot convert '" + unit + "' to " + units::siUnit(dimension));
    const double zero = cv_convert_double(converter, 0.0);
    const double one = cv_convert_double(converter, 1.0);
    cv_free(converter);
    // Offset units (degC and the like) have no place among these quantities.
    if (zero != 0.0 || !std::isfinite(one) || one <= 0.0)
      throw UnitError("'" + unit + "' is not a proportional unit of " + dimensionName(dimension));
    return one;
  }

  ut_system* system_ = nullptr;
  std::mutex mutex_;
  std::map<std::pair<std::string, Dimension>, double> cache_;
};

}  // namespace

const char* siUnit(Dimension dimension) {
  switch (dimension) {
    case Dimension::Length: return "m";
    case Dimension::Volume: return "m^3";
    case Dimension::Force: return "N";
    case Dimension::Pressure: return "Pa";
    case Dimension::Time: return "s";
    case Dimension::Density: return "kg/m^3";
    case Dimension::Acceleration: return "m/s^2";
    case Dimension::Velocity: return "m/s";
    case Dimension::Temperature: return "K";
    case Dimension::GasConstant: return "J/kg/K";
    case Dimension::Mass: return "kg";
    case Dimension::Area: return "m^2";
    case Dimension::Stiffness: return "N/m";
    case Dimension::Damping: return "N.s/m";
    case Dimension::Energy: return "J";
    case Dimension::Power: return "W";
    case Dimension::Frequency: return "Hz";
    case Dimension::Angle: return "rad";
    case Dimension::AngularVelocity: return "rad/s";
    case Dimension::MomentOfInertia: return "kg.m2";
  }
  return "";
}

const char* dimensionName(Dimension dimension) {
  switch (dimension) {
    case Dimension::Length: return "length";
    case Dimension::Volume: return "volume";
    case Dimension::Force: return "force";
    case Dimension::Pressure: return "pressure";
    case Dimension::Time: return "time";
    case Dimension::Density: return "density";
    case Dimension::Acceleration: return "acceleration";
    case Dimension::Velocity: return "velocity";
    case Dimension::Temperature: return "absolute temperature";
    case Dimension::GasConstant: return "specific gas constant";
    case Dimension::Mass: return "mass";
    case Dimension::Area: return "area";
    case Dimension::Stiffness: return "stiffness (force per length)";
    case Dimension::Damping: return "damping (force per speed)";
    case Dimension::Energy: return "energy";
    case Dimension::Power: return "power";
    case Dimension::Frequency: return "frequency";
    case Dimension::Angle: return "angle";
    case Dimension::AngularVelocity: return "angular velocity";
    case Dimension::MomentOfInertia: return "moment of inertia";
  }
  return "";
}

double siPerUnit(const std::string& unit, Dimension dimension) {
  return Registry::instance().siPerUnit(unit, dimension);
}

}  // namespace prsls::units
