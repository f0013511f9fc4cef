#include "output/report_units.hpp"

#include "scenario/units.hpp"

namespace prsls::report_units {

const Factors& factors() {
  static const Factors cached = [] {
    using units::Dimension;
    Factors f{};
    f.inch = units::siPerUnit("in", Dimension::Length);
    f.poundForce = units::siPerUnit("lbf", Dimension::Force);
    f.inchPoundForce = f.inch * f.poundForce;
    f.psi = units::siPerUnit("psi", Dimension::Pressure);
    return f;
  }();
  return cached;
}

}  // namespace prsls::report_units
