#include "prsls/output/report.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "prsls/output/atomic_file.hpp"
#include "prsls/output/number_format.hpp"
#include "prsls/scenario/units.hpp"

#ifndef PRSLS_VERSION
#define PRSLS_VERSION "unknown"
#endif

namespace prsls {
namespace {

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {alphabet[v >> 18], alphabet[(v >> 12) & 63], alphabet[(v >> 6) & 63], alphabet[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {alphabet[v >> 18], alphabet[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += {alphabet[v >> 18], alphabet[(v >> 12) & 63], alphabet[(v >> 6) & 63], '='};
  }
  return out;
}

std::string quantity(double si, const char* unit, units::Dimension dimension, int decimals = 4) {
  return formatFixed(units::fromSI(si, unit, dimension), decimals) + " " + unit;
}

const char* kStyle = R"(body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;margin:2em auto;max-width:1040px;color:#222}
h1{font-size:1.5em}h2{font-size:1.15em;margin-top:1.6em}table{border-collapse:collapse;margin:.5em 0}
td,th{border:1px solid #bbb;padding:.2em .6em;text-align:left;font-size:.9em}th{background:#eee}
td.n{text-align:right;font-variant-numeric:tabular-nums}.warn{background:#fff3cd;border:1px solid #e0b400;padding:.4em .8em;margin:.3em 0}
pre{font-size:.75em;overflow-x:auto}figure{margin:1em 0;page-break-inside:avoid}img{max-width:100%}footer{margin-top:2em;font-size:.8em;color:#666}
@media print{body{margin:0;max-width:none}})";

bool looksNumeric(const std::string& text) {
  return !text.empty() && (std::isdigit(static_cast<unsigned char>(text[0])) || text[0] == '-' || text[0] == '+');
}

}  // namespace

ReportTable inputsTable(const Scenario& s) {
  using units::Dimension;
  ReportTable t{"Inputs", {"key", "value"}, {}};
  const auto add = [&t](const std::string& key, const std::string& value) { t.rows.push_back({key, value}); };
  add("name", s.name);
  add("scenario file", s.sourceFile);
  add("retractor.initial_pressure (gauge)", quantity(s.retractor.initialGaugePressure, "psi", Dimension::Pressure, 2));
  add("retractor.tank_volume", quantity(s.retractor.tankVolume, "in^3", Dimension::Volume, 2));
  add("retractor.piston_radius", quantity(s.retractor.pistonRadius, "in", Dimension::Length));
  add("retractor.stroke", quantity(s.retractor.stroke, "in", Dimension::Length, 3));
  add("retractor.mechanical_advantage", std::to_string(s.retractor.mechanicalAdvantage));
  add("retractor.piston_weight", quantity(s.retractor.pistonWeight, "lbf", Dimension::Force));
  if (s.retractor.valveOpeningTime > 0)
    add("retractor.valve_opening_time", quantity(s.retractor.valveOpeningTime, "s", Dimension::Time, 4));
  if (s.retractor.valveModel == ValveModel::Orifice) {
    add("retractor.valve_model", toString(s.retractor.valveModel));
    add("retractor.valve_flow_diameter", quantity(s.retractor.valveFlowDiameter, "in", Dimension::Length, 4));
    add("retractor.valve_discharge_coefficient", formatFixed(s.retractor.valveDischargeCoefficient, 3));
    add("retractor.cylinder_dead_volume", quantity(s.retractor.cylinderDeadVolume, "in^3", Dimension::Volume, 3));
    add("gas.initial_temperature", quantity(s.gas.initialTemperature, "K", Dimension::Temperature, 2));
    add("gas.gas_constant", quantity(s.gas.gasConstant, "J/kg/K", Dimension::GasConstant, 2));
  }
  if (s.retractor.sheaveEfficiency < 1) add("retractor.sheave_efficiency", formatFixed(s.retractor.sheaveEfficiency, 4));
  if (s.retractor.sealFriction > 0)
    add("retractor.seal_friction", quantity(s.retractor.sealFriction, "lbf", Dimension::Force, 3));
  add("payload.weight", quantity(s.payload.suspendedWeight, "lbf", Dimension::Force, 3));
  add("parachute.diameter", quantity(s.parachute.diameter, "ft", Dimension::Length, 3));
  add("parachute.drag_coefficient", formatFixed(s.parachute.dragCoefficient, 4));
  add("parachute.apparent_mass", toString(s.parachute.apparentMass));
  if (s.parachute.apparentMass == ApparentMassModel::PorosityCorrected)
    add("parachute.porosity", formatFixed(s.parachute.porosity, 4));
  if (s.parachute.canopyWeight > 0)
    add("parachute.canopy_weight", quantity(s.parachute.canopyWeight, "lbf", Dimension::Force, 3));
  for (const char* section : {"suspension_lines", "risers"})
    if (const Scenario::ElasticLine* l = s.elasticLine(section)) {
      const std::string key = std::string(section) + ".";
      add(key + "length", quantity(l->length, "ft", Dimension::Length, 3));
      add(key + "rated_load", quantity(l->ratedLoad, "lbf", Dimension::Force, 1));
      add(key + "elongation_at_rated_load", formatFixed(l->elongationAtRatedLoad, 4));
      add(key + "damping_ratio", formatFixed(l->dampingRatio, 4));
      add(key + "weight", quantity(l->weight, "lbf", Dimension::Force, 3));
      add(key + "segments", std::to_string(l->segments));
    }
  add("gas.process", toString(s.gas.process));
  if (s.gas.process == GasProcess::Adiabatic) add("gas.specific_heat_ratio", formatFixed(s.gas.specificHeatRatio, 4));
  if (s.gas.process == GasProcess::Polytropic) add("gas.polytropic_exponent", formatFixed(s.gas.polytropicExponent, 4));
  add("environment.ambient_pressure", quantity(s.environment.ambientPressure, "psi", Dimension::Pressure, 3));
  add("environment.air_density", quantity(s.environment.airDensity, "slug/ft^3", Dimension::Density, 7));
  add("environment.gravity", quantity(s.environment.gravity, "ft/s^2", Dimension::Acceleration, 3));
  add("simulation.piston_step", quantity(s.simulation.pistonStep, "in", Dimension::Length));
  add("simulation.max_time", quantity(s.simulation.maxTime, "s", Dimension::Time, 3));
  add("simulation.formulation", toString(s.simulation.formulation));
  add("simulation.scheme", toString(s.simulation.scheme));
  if (s.simulation.activationHeight)
    add("simulation.activation_height", quantity(*s.simulation.activationHeight, "ft", Dimension::Length, 3));
  add("model", s.modelFile);
  return t;
}

std::string reportHtml(const ReportContent& c) {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << escaped(c.title)
      << "</title>\n<style>" << kStyle << "</style></head>\n<body>\n<h1>" << escaped(c.title) << "</h1>\n";
  for (const auto& warning : c.warnings) out << "<div class=\"warn\">&#9888; " << escaped(warning) << "</div>\n";
  for (const auto& note : c.notes)
    out << (note.find('\n') == std::string::npos ? "<p>" + escaped(note) + "</p>\n"
                                                   : "<pre>" + escaped(note) + "</pre>\n");
  for (const ReportTable& table : c.tables) {
    out << "<h2>" << escaped(table.caption) << "</h2>\n<table><tr>";
    for (const auto& cell : table.header) out << "<th>" << escaped(cell) << "</th>";
    out << "</tr>\n";
    for (const auto& row : table.rows) {
      out << "<tr>";
      for (const auto& cell : row) out << (looksNumeric(cell) ? "<td class=\"n\">" : "<td>") << escaped(cell) << "</td>";
      out << "</tr>\n";
    }
    out << "</table>\n";
  }
  if (!c.images.empty()) out << "<h2>Plots</h2>\n";
  for (const auto& path : c.images) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string name = std::filesystem::path(path).stem().string();
    out << "<figure><img alt=\"" << escaped(name) << "\" src=\"data:image/png;base64," << base64(bytes.str())
        << "\"><figcaption>" << escaped(name) << "</figcaption></figure>\n";
  }
  out << "<footer>Made by prsls " << PRSLS_VERSION << " with: <code>" << escaped(c.command) << "</code></footer>\n";
  // Marks the page once every image has decoded, so a headless browser can check it.
  out << "<script>window.addEventListener('load',function(){var i=document.images,n=0;"
         "for(var k=0;k<i.length;k++){if(i[k].complete&&i[k].naturalWidth>0)n++;}"
         "document.body.setAttribute('data-images-decoded',n+'/'+i.length);});</script>\n";
  out << "</body></html>\n";
  return out.str();
}

void writeReport(const std::string& directory, const ReportContent& content) {
  writeFileAtomically(directory + "/report.html", reportHtml(content));
}

}  // namespace prsls
