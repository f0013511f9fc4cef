#include "prsls/results/history_columns.hpp"

#include <functional>

#include "prsls/scenario/output_units.hpp"

namespace prsls {
namespace {

using report_units::inches;
using report_units::inchPounds;
using report_units::poundsForce;

struct Column {
  std::string name;
  std::function<double(const Station&)> value;  ///< in output units
};

const std::vector<Column>& columns() {
  static const std::vector<Column> table = {
      {"step", [](const Station& s) { return static_cast<double>(s.step); }},
      {"time_s", [](const Station& s) { return s.time; }},
      {"dt_s", [](const Station& s) { return s.timeStep; }},
      {"piston_force_lbf", [](const Station& s) { return poundsForce(s.gasForce); }},
      {"piston_disp_in", [](const Station& s) { return inches(s.motion.pistonDisplacement); }},
      {"confluence_disp_in", [](const Station& s) { return inches(s.motion.confluenceDisplacement); }},
      {"payload_disp_in", [](const Station& s) { return inches(s.motion.payloadDisplacement); }},
      {"piston_acc_in_s2", [](const Station& s) { return inches(s.motion.pistonAcceleration); }},
      {"confluence_acc_in_s2", [](const Station& s) { return inches(s.motion.confluenceAcceleration); }},
      {"payload_acc_in_s2", [](const Station& s) { return inches(s.motion.payloadAcceleration); }},
      {"piston_vel_in_s", [](const Station& s) { return inches(s.motion.pistonVelocity); }},
      {"confluence_vel_in_s", [](const Station& s) { return inches(s.motion.confluenceVelocity); }},
      {"payload_vel_in_s", [](const Station& s) { return inches(s.motion.payloadVelocity); }},
      {"piston_work_inlbf", [](const Station& s) { return inchPounds(s.pistonWork); }},
      {"line_tension_lbf", [](const Station& s) { return poundsForce(s.lineTension); }},
      {"parachute_force_lbf", [](const Station& s) { return poundsForce(s.parachuteForce); }},
      {"retraction_in", [](const Station& s) { return inches(s.retraction); }},
      {"retraction_vel_in_s", [](const Station& s) { return inches(s.retractionRate); }},
      {"retraction_acc_in_s2", [](const Station& s) { return inches(s.retractionAcceleration); }},
      {"gas_pressure_psia", [](const Station& s) { return report_units::psi(s.gasPressure); }},
      {"gas_temperature_ratio", [](const Station& s) { return s.gasTemperatureRatio; }},
      {"kinetic_energy_inlbf", [](const Station& s) { return inchPounds(s.kineticEnergy); }},
      {"gas_work_inlbf", [](const Station& s) { return inchPounds(s.gasWork); }},
      {"gravity_work_inlbf", [](const Station& s) { return inchPounds(s.gravityWork); }},
      {"drag_work_inlbf", [](const Station& s) { return inchPounds(s.dragWork); }},
      {"line_elastic_work_inlbf", [](const Station& s) { return inchPounds(s.elasticWork); }},
      {"line_damping_work_inlbf", [](const Station& s) { return inchPounds(s.dampingWork); }},
      {"retractor_friction_work_inlbf", [](const Station& s) { return inchPounds(s.frictionWork); }},
      {"impact_work_inlbf", [](const Station& s) { return inchPounds(s.impactWork); }},
      {"energy_residual_inlbf", [](const Station& s) { return inchPounds(s.energyResidual); }},
      {"piston_locked", [](const Station& s) { return s.pistonLocked ? 1.0 : 0.0; }},
      {"suspension_tension_lbf", [](const Station& s) { return poundsForce(s.suspensionLoad()); }},
  };
  return table;
}

}  // namespace

const std::vector<std::string>& historyColumns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> result;
    for (const auto& column : columns()) result.push_back(column.name);
    return result;
  }();
  return names;
}

namespace {

/// The outputs' unit of each dimension (the report's inch, pound-force, second), as it is
/// written in a column's name and as udunits spells it.
struct OutputUnit {
  const char* suffix;
  const char* unit;
};
OutputUnit outputUnitOf(units::Dimension dimension) {
  using units::Dimension;
  switch (dimension) {
    case Dimension::Length: return {"in", "in"};
    case Dimension::Volume: return {"in3", "in^3"};
    case Dimension::Force: return {"lbf", "lbf"};
    case Dimension::Pressure: return {"psi", "psi"};
    case Dimension::Time: return {"s", "s"};
    case Dimension::Density: return {"lb_ft3", "lb/ft^3"};
    case Dimension::Acceleration: return {"in_s2", "in/s^2"};
    case Dimension::Velocity: return {"in_s", "in/s"};
    case Dimension::Temperature: return {"K", "K"};
    case Dimension::GasConstant: return {"J_kg_K", "J/kg/K"};
    case Dimension::Mass: return {"lb", "lb"};
    case Dimension::Area: return {"in2", "in^2"};
    case Dimension::Stiffness: return {"lbf_in", "lbf/in"};
    case Dimension::Damping: return {"lbf_s_in", "lbf.s/in"};
    case Dimension::Energy: return {"inlbf", "in.lbf"};
    case Dimension::Power: return {"inlbf_s", "in.lbf/s"};
    case Dimension::Frequency: return {"hz", "Hz"};
    case Dimension::Angle: return {"deg", "deg"};
    case Dimension::AngularVelocity: return {"deg_s", "deg/s"};
    case Dimension::MomentOfInertia: return {"lb_in2", "lb.in2"};
  }
  return {"", ""};
}

}  // namespace

std::string outputUnitSuffix(const std::optional<units::Dimension>& dimension) {
  return dimension ? outputUnitOf(*dimension).suffix : "";
}

double outputUnitInSI(const std::optional<units::Dimension>& dimension) {
  return dimension ? units::siPerUnit(outputUnitOf(*dimension).unit, *dimension) : 1.0;
}

std::vector<std::string> historyColumns(const RunResult& run) {
  std::vector<std::string> names = historyColumns();
  for (const std::string& channel : run.extensionChannels) names.push_back(channel + "_work_inlbf");
  for (const DeclaredColumn& column : run.declaredColumns) {
    const std::string suffix = outputUnitSuffix(column.dimension);
    names.push_back(suffix.empty() ? column.name : column.name + "_" + suffix);
  }
  return names;
}

double historyValue(const Station& station, std::size_t column) {
  const std::size_t standard = columns().size();
  if (column < standard) return columns()[column].value(station);
  return inchPounds(station.extensionWork.at(column - standard));
}

double historyValue(const RunResult& run, const Station& station, std::size_t column) {
  const std::size_t declaredFrom = columns().size() + run.extensionChannels.size();
  if (column < declaredFrom) return historyValue(station, column);
  const std::size_t k = column - declaredFrom;
  return station.declaredValues.at(k) / outputUnitInSI(run.declaredColumns.at(k).dimension);
}


}  // namespace prsls
