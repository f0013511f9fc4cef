#include "prsls/output/plots.hpp"

#include <algorithm>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <iterator>
#include <stdexcept>
#include <thread>

#include "prsls/util/number_format.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/scenario/detail/text.hpp"

extern char** environ;

namespace prsls {
namespace {

/// A value's colour (0xRRGGBB) on a palette from low (blue) through white to high (red).
unsigned paletteColour(const std::pair<double, double>& palette, double value);

namespace fs = std::filesystem;

struct Axis {
  const char* column;
  const char* name;  ///< in titles
  const char* label; ///< with units
};

const Axis kTime{"time_s", "time", "time (s)"};
constexpr double kStandardGravityInches = 9.80665 / 0.0254;  ///< g0 in in/s²

/// The report's Appendix B menu, in its order, with the names.
struct Catalogue {
  Axis x, y;
};

std::vector<Catalogue> appendixB() {
  const Axis pistonDisp{"piston_disp_in", "piston displacement", "piston displacement (in)"};
  return {
      {kTime, {"piston_acc_in_s2", "piston acceleration", "acceleration (in/s^2)"}},
      {kTime, {"confluence_acc_in_s2", "confluence acceleration", "acceleration (in/s^2)"}},
      {kTime, {"payload_acc_in_s2", "payload acceleration", "acceleration (in/s^2)"}},
      {kTime, {"piston_vel_in_s", "piston velocity", "velocity (in/s)"}},
      {kTime, {"confluence_vel_in_s", "confluence velocity", "velocity (in/s)"}},
      {kTime, {"payload_vel_in_s", "payload velocity", "velocity (in/s)"}},
      {kTime, {"piston_disp_in", "piston displacement", "displacement (in)"}},
      {kTime, {"confluence_disp_in", "confluence displacement", "displacement (in)"}},
      {kTime, {"payload_disp_in", "payload displacement", "displacement (in)"}},
      {{"retraction_in", "retraction", "retraction (in)"}, {"piston_work_inlbf", "piston work", "work (in-lbf)"}},
      {{"piston_disp_in", "displacement", "piston displacement (in)"}, {"piston_force_lbf", "piston force", "force (lbf)"}},
      {{"piston_disp_in", "displacement", "piston displacement (in)"}, {"piston_work_inlbf", "piston work", "work (in-lbf)"}},
      {kTime, {"piston_force_lbf", "piston force", "force (lbf)"}},
      {kTime, {"piston_work_inlbf", "piston work", "work (in-lbf)"}},
      {kTime, {"line_tension_lbf", "line tension", "tension (lbf)"}},
      {kTime, {"parachute_force_lbf", "parachute force", "force (lbf)"}},
      {kTime, {"retraction_in", "retraction", "retraction (in)"}},
      {kTime, {"retraction_vel_in_s", "retraction rate", "rate (in/s)"}},
      {kTime, {"retraction_acc_in_s2", "retraction acceleration", "acceleration (in/s^2)"}},
      {{"payload_disp_in", "payload displacement", "payload displacement (in, up)"},
       {"payload_vel_in_s", "payload velocity", "payload velocity (in/s, up)"}},
      // Beyond the report.
      {pistonDisp, {"gas_pressure_psia", "gas pressure", "pressure (psia)"}},
      {pistonDisp, {"gas_temperature_ratio", "gas temperature", "temperature (T/T0)"}},
  };
}

std::string capitalised(std::string text) {
  if (!text.empty()) text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
  return text;
}

/// A gnuplot string literal, safe by construction for any text: single-quoted, where gnuplot
/// expands nothing (a double-quoted string takes backslash escapes, and gnuplot substitutes
/// `backquoted` shell commands even inside it), its quote doubled, and every control
/// character a space, so that no line break can end the command and start another.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\'') {
      out += "''";
    } else if (const auto bad = firstControlCharacter(text.substr(i, 3)); bad && *bad == 0) {
      out += ' ';
      const unsigned char lead = static_cast<unsigned char>(c);
      i += lead == 0xC2 ? 1 : lead == 0xE2 ? 2 : 0;  // the rest of a multi-byte control character
    } else {
      out += c;
    }
  }
  return out + "'";
}

int runGnuplot(const std::string& script) {
  const char* argv[] = {"gnuplot", script.c_str(), nullptr};
  pid_t pid = 0;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, const_cast<char**>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;  // not found
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 255;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// The palette: distinct on white, none of them pale (no yellow).
const char* kPalette[] = {"#1f5fa8", "#c0392b", "#2e8b57", "#8e44ad", "#d35400", "#17808a",
                          "#5d4037", "#34495e", "#b7950b", "#e84393", "#7f8c8d", "#00a86b"};

std::string styleOf(const Series& series) {
  const std::string color = series.color.empty() ? "" : " lc rgb " + quoted(series.color);
  switch (series.style) {
    case Series::Style::Boxes: return "boxes fs solid 0.65 noborder" + color;
    // Small filled squares: two pixels across, a square looks as an antialiased disc does, and
    // cairo draws 13,000 of them in under half the time (a 40,000-case sweep's scatters).
    case Series::Style::Dots: return "points pt 5 ps 0.3" + color;
    case Series::Style::Band:
      return "filledcurves y1=" + formatRoundTrip(series.bandFrom, "band") + " fs transparent solid 0.18 noborder" + color;
    case Series::Style::Default: break;
  }
  return (series.points ? "points pt 7 ps 1.5" : "lines lw 2") + color;
}

/// The cell edges of increasing values: half way to each neighbour, and as far beyond the first
/// and the last as half way to the next (a single value gets a cell of ±0.5 of itself, or ±0.5).
std::vector<double> cellEdges(const std::vector<double>& values) {
  std::vector<double> edges;
  if (values.empty()) return edges;
  if (values.size() == 1) {
    const double half = values[0] != 0 ? 0.05 * std::abs(values[0]) : 0.5;
    return {values[0] - half, values[0] + half};
  }
  edges.push_back(values[0] - (values[1] - values[0]) / 2);
  for (std::size_t i = 0; i + 1 < values.size(); ++i) edges.push_back((values[i] + values[i + 1]) / 2);
  edges.push_back(values.back() + (values.back() - values[values.size() - 2]) / 2);
  return edges;
}

std::string hexColour(unsigned rgb) {
  char text[8];
  std::snprintf(text, sizeof text, "#%06x", rgb & 0xffffffu);
  return text;
}

/// The outcomes a cell without a value may show, in the order the key lists them.
const std::vector<std::pair<std::string, std::string>>& categoryNames() {
  static const std::vector<std::pair<std::string, std::string>> names = {
      {"stalled", "stalled"}, {"thrown_up", "thrown upward"}, {"hover", "hovers (no landing)"},
      {"not_landed", "never lands"}, {"invalid", "invalid"}};
  return names;
}

/// Writes the heat map's data blocks and returns its plot command: one rectangle a cell (with the
/// colour computed here, so that the picture shows exactly the case's colour), the palette's
/// colour box, and a key entry per category present.
std::string heatMapCommand(std::ostream& out, const std::string& name, const HeatMap& map) {
  const std::vector<double> xs = cellEdges(map.x), ys = cellEdges(map.y);
  const std::pair<double, double> palette = map.paletteRange();  // once: a 100 × 100 map has 10,000 cells
  std::map<std::string, std::string> blocks;  // category -> rows
  std::string valued;
  const auto categoryAt = [&](std::size_t j, std::size_t i) {
    return j < map.category.size() && i < map.category[j].size() ? map.category[j][i] : std::string();
  };
  for (std::size_t j = 0; j < map.y.size(); ++j)
    for (std::size_t i = 0; i < map.x.size(); ++i) {
      const double z = j < map.z.size() && i < map.z[j].size() ? map.z[j][i] : std::nan("");
      const std::string cell = formatRoundTrip(map.x[i], "map x") + ' ' + formatRoundTrip(map.y[j], "map y") + ' ' +
                               formatRoundTrip(xs[i], "cell") + ' ' + formatRoundTrip(xs[i + 1], "cell") + ' ' +
                               formatRoundTrip(ys[j], "cell") + ' ' + formatRoundTrip(ys[j + 1], "cell");
      if (std::isfinite(z))
        valued += cell + ' ' + std::to_string(paletteColour(palette, z)) + ' ' + formatRoundTrip(z, "map z") + '\n';
      else if (const std::string category = categoryAt(j, i); !category.empty())
        blocks[category] += cell + '\n';
    }
  out << "$" << name << " << EOD\n" << valued << "EOD\n";
  for (const auto& [category, rows] : blocks) out << "$" << name << "_" << category << " << EOD\n" << rows << "EOD\n";
  const auto [low, high] = map.paletteRange();
  out << "set lmargin at screen " << kHeatMapLeft << "\nset rmargin at screen " << kHeatMapRight
      << "\nset bmargin at screen " << kHeatMapBottom << "\nset tmargin at screen " << kHeatMapTop << "\n";
  out << "set xrange [" << formatRoundTrip(xs.front(), "range") << ":" << formatRoundTrip(xs.back(), "range") << "]\n";
  out << "set yrange [" << formatRoundTrip(ys.front(), "range") << ":" << formatRoundTrip(ys.back(), "range") << "]\n";
  out << "set palette defined (0 " << quoted(hexColour(kHeatMapLow)) << ", 1 " << quoted(hexColour(kHeatMapCentre))
      << ", 2 " << quoted(hexColour(kHeatMapHigh)) << ")\nset cbrange [" << formatRoundTrip(low, "cb") << ":"
      << formatRoundTrip(high, "cb") << "]\nset cblabel " << quoted(map.zLabel) << "\nset style fill solid 1.0 noborder\n";
  if (map.centre && !map.centreLabel.empty())
    out << "set cbtics add (" << quoted(map.centreLabel) << " " << formatRoundTrip(*map.centre, "centre") << ")\n";
  // The colour bar needs a plot drawn in the palette: one invisible point of it is enough (each
  // cell's, 10,000 of them, cost a 100 × 100 map a third of its drawing and half its SVG).
  std::string command = "plot $" + name + " using 1:2:3:4:5:6:7 with boxxyerror lc rgb variable notitle, $" + name +
                        " using 1:2:(NaN):8 every ::0::0 with points pt 5 ps 0 lc palette notitle";
  for (const auto& [category, label] : categoryNames())
    if (blocks.count(category))
      command += ", $" + name + "_" + category + " using 1:2:3:4:5:6 with boxxyerror lc rgb " +
                 quoted(hexColour(categoryColour(category))) + " title " + quoted(label);
  return command;
}

/// Whether a picture gnuplot wrote is whole: a PNG from its signature to its IEND chunk, an SVG
/// to its closing tag.
bool isWholePicture(const fs::path& path, bool png) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  if (png) {
    static const std::string signature("\x89PNG\r\n\x1a\n", 8);
    return bytes.size() > 8 + 12 && bytes.compare(0, 8, signature) == 0 &&
           bytes.compare(bytes.size() - 8, 4, "IEND") == 0;
  }
  const std::size_t end = bytes.rfind("</svg>");
  return end != std::string::npos && bytes.find_first_not_of(" \n\r\t", end + 6) == std::string::npos;
}

void writeDataBlock(std::ostream& out, const std::string& name, const Series& series) {
  out << "$" << name << " << EOD\n";
  for (std::size_t i = 0; i < series.x.size() && i < series.y.size(); ++i)
    out << formatRoundTrip(series.x[i], "plot x") << ' ' << formatRoundTrip(series.y[i], "plot y") << '\n';
  out << "EOD\n";
}

}  // namespace

std::pair<double, double> HeatMap::paletteRange() const {
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  for (const auto& row : z)
    for (double v : row)
      if (std::isfinite(v)) lowest = std::min(lowest, v), highest = std::max(highest, v);
  if (!std::isfinite(lowest)) return {0, 1};
  const double middle = centre.value_or((lowest + highest) / 2);
  double reach = std::max(highest - middle, middle - lowest);
  if (!(reach > 0)) reach = std::max(1e-9, 0.01 * std::abs(middle));
  return {middle - reach, middle + reach};
}

unsigned categoryColour(const std::string& category) {
  if (category == "stalled") return 0x555555;
  if (category == "thrown_up") return 0x8e44ad;
  if (category == "hover") return 0xd4a017;
  if (category == "not_landed") return 0x111111;
  return 0xbbbbbb;  // invalid
}

unsigned heatMapColour(const HeatMap& map, double value) { return paletteColour(map.paletteRange(), value); }

namespace {
unsigned paletteColour(const std::pair<double, double>& palette, double value) {
  const auto [low, high] = palette;
  const double t = std::clamp((value - low) / (high - low), 0.0, 1.0);
  const unsigned from = t <= 0.5 ? kHeatMapLow : kHeatMapCentre, to = t <= 0.5 ? kHeatMapCentre : kHeatMapHigh;
  const double u = t <= 0.5 ? 2 * t : 2 * t - 1;
  unsigned rgb = 0;
  for (int shift : {16, 8, 0}) {
    const double a = (from >> shift) & 0xff, b = (to >> shift) & 0xff;
    rgb |= static_cast<unsigned>(std::lround(a + (b - a) * u)) << shift;
  }
  return rgb;
}
}  // namespace

std::string captionOf(const PlotSpec& plot) {
  if (!plot.caption.empty()) return plot.caption;
  std::string runs;
  for (const Series& s : plot.series)
    if (!s.points && runs.find(s.label) == std::string::npos && plot.series.size() <= 4)
      runs += (runs.empty() ? "" : "; ") + s.label;
  return plot.title + ": " + plot.yLabel + " against " + plot.xLabel + (runs.empty() ? "" : " (" + runs + ")") + ".";
}

std::string kebabCase(const std::string& title) {
  std::string out;
  for (char c : title) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!out.empty() && out.back() != '-')
      out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

std::vector<PlotSpec> runPlots(const std::vector<RunTable>& runs) {
  std::vector<PlotSpec> plots;
  for (const Catalogue& entry : appendixB()) {
    PlotSpec plot{capitalised(entry.y.name) + " vs " + entry.x.name, entry.x.label, entry.y.label, {}};
    for (const RunTable& run : runs) plot.series.push_back({run.label, run.column(entry.x.column), run.column(entry.y.column)});
    plots.push_back(plot);
  }
  // Models with lines of their own: their load, which differs from the retractor's line.
  bool linesOfTheirOwn = false;
  for (const RunTable& run : runs)
    if (run.column("suspension_tension_lbf") != run.column("line_tension_lbf")) linesOfTheirOwn = true;
  if (linesOfTheirOwn) {
    PlotSpec lines{"Suspension line load vs time", kTime.label, "load (lbf)", {}};
    for (const RunTable& run : runs) {
      lines.series.push_back({run.label + ": suspension lines", run.column("time_s"), run.column("suspension_tension_lbf")});
      lines.series.push_back({run.label + ": retractor's line", run.column("time_s"), run.column("line_tension_lbf")});
    }
    lines.caption = "The suspension lines' load at the confluence point, beside the retractor's line tension: elastic "
                    "lines ring when the valve opens.";
    plots.push_back(lines);
  }
  // A landing on a pad: the g the cargo feels, and the pad's force against its crush, from contact on.
  bool landed = false;
  for (const RunTable& run : runs) landed = landed || run.columns.count("pad_force_lbf") > 0;
  if (landed) {
    PlotSpec deceleration{"Landing deceleration vs time", kTime.label, "payload deceleration (g)", {}};
    PlotSpec pad{"Pad force vs crush", "crush (in)", "pad force (lbf)", {}};
    for (const RunTable& run : runs) {
      if (!run.columns.count("pad_force_lbf")) continue;
      const std::vector<double>& crush = run.column("pad_crush_in");
      // From the contact row (crush 0), the last before the crush begins.
      const long first = std::max(0L, std::find_if(crush.begin(), crush.end(), [](double d) { return d > 0; }) - crush.begin() - 1);
      const auto after = [&](const char* column) {
        const std::vector<double>& all = run.column(column);
        return std::vector<double>(all.begin() + first, all.end());
      };
      std::vector<double> gees = after("payload_acc_in_s2");
      for (double& a : gees) a /= kStandardGravityInches;
      deceleration.series.push_back({run.label, after("time_s"), gees});
      pad.series.push_back({run.label, after("pad_crush_in"), after("pad_force_lbf")});
    }
    deceleration.caption = "The payload's upward acceleration after it meets the ground, in standard gravities "
                           "(unfiltered; summary.json gives the CFC 60 peak too).";
    pad.caption = "The pad's push against its crush: a honeycomb's plateau, then its densified spring; an airbag's gas.";
    plots.push_back(deceleration);
    plots.push_back(pad);
  }
  // A planar model's drift: the payload's path in the plane of the wind, the line's swing, and the
  // payload's horizontal and vertical speeds.
  bool drifted = false;
  for (const RunTable& run : runs) drifted = drifted || run.columns.count("payload_drift_in") > 0;
  if (drifted) {
    PlotSpec path{"Trajectory (x-z)", "downwind drift (ft)", "payload height change (ft)", {}};
    PlotSpec swing{"Swing angle vs time", kTime.label, "line from the vertical (deg, downwind +)", {}};
    PlotSpec speeds{"Payload speeds vs time", kTime.label, "payload speed (ft/s)", {}};
    for (const RunTable& run : runs) {
      if (!run.columns.count("payload_drift_in")) continue;
      const auto feet = [&](const char* column, double sign) {
        std::vector<double> values = run.column(column);
        for (double& v : values) v *= sign / 12;
        return values;
      };
      const std::string prefix = runs.size() > 1 ? run.label + ": " : "";
      path.series.push_back({run.label, feet("payload_drift_in", 1), feet("payload_disp_in", 1)});
      swing.series.push_back({run.label, run.column("time_s"), run.column("swing_angle_deg")});
      speeds.series.push_back({prefix + "horizontal", run.column("time_s"), feet("payload_horizontal_velocity_in_s", 1)});
      speeds.series.push_back({prefix + "vertical (down +)", run.column("time_s"), feet("payload_vel_in_s", -1)});
    }
    path.caption = "The payload's path from valve opening: downwind drift against its height change (up +).";
    swing.caption = "The retractor line's angle from the vertical, positive when the canopy is downwind of the payload.";
    speeds.caption = "The payload's horizontal speed (downwind +) and its descent speed; the soft-landing goal judges the descent.";
    plots.push_back(path);
    plots.push_back(swing);
    plots.push_back(speeds);
  }
  // The energy ledger of each run: every term since valve opening and what does not close. Several
  // runs get a plot each (three runs' terms in one key were 22 entries, colours going round).
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const RunTable& run = runs[r];
    PlotSpec ledger{runs.size() > 1 ? "Energy ledger vs time, run " + std::to_string(r + 1) : "Energy ledger vs time",
                    kTime.label, "energy since valve opening (in-lbf)", {}};
    if (runs.size() > 1) ledger.caption = "The energy ledger of " + run.label + ": every term since valve opening.";
    const std::string prefix;
    const auto& time = run.column("time_s");
    std::vector<double> kinetic = run.column("kinetic_energy_inlbf");
    for (double& k : kinetic) k -= run.column("kinetic_energy_inlbf").front();
    ledger.series.push_back({prefix + "kinetic energy change", time, kinetic});
    for (const auto& [column, name] : std::vector<std::pair<const char*, const char*>>{
             {"gas_work_inlbf", "gas work"}, {"gravity_work_inlbf", "gravity work"},
             {"drag_work_inlbf", "drag work"}, {"line_elastic_work_inlbf", "line spring work"},
             {"line_damping_work_inlbf", "line damping work"},
             {"retractor_friction_work_inlbf", "retractor friction work"}, {"impact_work_inlbf", "lock impact"},
             {"energy_residual_inlbf", "residual"}}) {
      if (!run.columns.count(column)) continue;
      const std::vector<double>& values = run.column(column);
      // Rigid, frictionless models have no lines or friction: those columns are zero and would
      // only crowd the key.
      const bool optionalTerm =
          std::string(column).rfind("line_", 0) == 0 || std::string(column).rfind("retractor_", 0) == 0;
      if (optionalTerm && std::all_of(values.begin(), values.end(), [](double v) { return v == 0; })) continue;
      ledger.series.push_back({prefix + name, time, values});
    }
    // Extension elements' own channels.
    for (const auto& [name, values] : run.columns)
      if (name.size() > 11 && name.compare(name.size() - 11, 11, "_work_inlbf") == 0 && name != "piston_work_inlbf" &&
          name != "gas_work_inlbf" && name != "gravity_work_inlbf" && name != "drag_work_inlbf" &&
          name != "line_elastic_work_inlbf" && name != "line_damping_work_inlbf" &&
          name != "retractor_friction_work_inlbf" && name != "impact_work_inlbf")
        ledger.series.push_back({name.substr(0, name.size() - 11) + " work", run.column("time_s"), values});
    for (std::size_t s = 0; s < ledger.series.size(); ++s) ledger.series[s].color = kPalette[s % std::size(kPalette)];
    plots.push_back(ledger);
  }
  return plots;
}

PlotSpec validationPlot(const std::vector<std::vector<PointComparison>>& models, const std::vector<RunTable>& runs) {
  PlotSpec plot{"Deviation from the measured points", "measured quantity", "(model - measured) / uncertainty", {}};
  plot.keyInside = false;  // below the plot: inside, it covered the points beyond 1.5 σ
  std::size_t count = 0;
  for (const auto& points : models) count = std::max(count, points.size());
  const double right = static_cast<double>(count) + 0.5;
  // The band first, so the models' markers stand on it: inside it, a model agrees with the
  // measurement as well as the measurement can say.
  Series band{"within the uncertainty (±1)", {0.5, right}, {1, 1}};
  band.style = Series::Style::Band;
  band.bandFrom = -1;
  band.color = "#2e8b57";
  plot.series.push_back(band);
  for (std::size_t m = 0; m < models.size(); ++m) {
    Series series{m < runs.size() ? runs[m].label : "model", {}, {}, true};
    series.color = kPalette[m % std::size(kPalette)];
    for (std::size_t i = 0; i < models[m].size(); ++i) {
      const PointComparison& p = models[m][i];
      series.x.push_back(static_cast<double>(i + 1) + 0.08 * (static_cast<double>(m) - (static_cast<double>(models.size()) - 1) / 2));
      series.y.push_back(p.deviation / p.measured.uncertainty);
    }
    plot.series.push_back(series);
  }
  if (!models.empty())
    for (std::size_t i = 0; i < models.front().size(); ++i)
      plot.xTicks.emplace_back(static_cast<double>(i + 1), summaryLabel(models.front()[i].measured.quantity));
  plot.caption = "Each model's deviation from each measured point of the drop, in units of the point's uncertainty; "
                 "inside the band the model agrees with the measurement as well as the measurement can say.";
  return plot;
}

void addMeasuredPoints(std::vector<PlotSpec>& plots, const std::vector<MeasuredPoint>& reference) {
  const auto plotTitled = [&](const std::string& title) -> PlotSpec* {
    for (PlotSpec& plot : plots)
      if (plot.title == title) return &plot;
    return nullptr;
  };
  // Each plot's extent along x, from its runs' series.
  const auto xRange = [](const PlotSpec& plot) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Series& s : plot.series)
      for (double x : s.x) lo = std::min(lo, x), hi = std::max(hi, x);
    return std::make_pair(std::isfinite(lo) ? lo : 0.0, std::isfinite(hi) ? hi : 1.0);
  };
  struct Placement {
    const char* quantity;
    const char* plot;
    double sign;          ///< the plot's sign for the quantity (payload velocity is up positive)
    bool vertical;        ///< a time: a band across x
    const char* label;
  };
  const Placement placements[] = {
      {"peak_line_tension_lbf", "Line tension vs time", 1, false, "measured peak"},
      {"final_line_tension_lbf", "Line tension vs time", 1, false, "measured final"},
      {"terminal_velocity_in_s", "Payload velocity vs time", -1, false, "measured terminal velocity"},
      {"payload_speed_at_end_in_s", "Payload velocity vs time", -1, false, "measured end speed"},
      {"stroke_time_s", "Piston displacement vs time", 1, true, "measured stroke time"},
  };
  for (const MeasuredPoint& m : reference)
    for (const Placement& p : placements) {
      if (m.quantity != p.quantity) continue;
      PlotSpec* plot = plotTitled(p.plot);
      if (!plot) continue;
      const auto [x0, x1] = xRange(*plot);
      const std::string label = std::string(p.label) + " " + formatForPeople(m.value, 4) + " ± " + formatForPeople(m.uncertainty, 3);
      if (p.vertical) {
        double y0 = std::numeric_limits<double>::infinity(), y1 = -y0;
        for (const Series& s : plot->series)
          for (double y : s.y) y0 = std::min(y0, y), y1 = std::max(y1, y);
        if (!std::isfinite(y0)) continue;
        Series band{label, {m.value - m.uncertainty, m.value - m.uncertainty, m.value + m.uncertainty, m.value + m.uncertainty, m.value - m.uncertainty},
                    {y0, y1, y1, y0, y0}};
        band.color = "#2e8b57";
        plot->series.push_back(band);
      } else {
        Series band{label, {x0, x1}, {p.sign * (m.value + m.uncertainty), p.sign * (m.value + m.uncertainty)}};
        band.style = Series::Style::Band;
        band.bandFrom = p.sign * (m.value - m.uncertainty);
        band.color = "#2e8b57";
        plot->series.push_back(band);
      }
      plot->caption = captionOf(PlotSpec{plot->title, plot->xLabel, plot->yLabel, {}}) +
                      " The green bands are the drop's measured values with their reading uncertainty.";
    }
}

PlotSpec activationOverlay(const std::vector<ActivationTable>& studies) {
  PlotSpec plot{"Impact speed vs activation height", "activation height (in)", "impact speed (in/s)", {}};
  for (std::size_t i = 0; i < studies.size(); ++i) {
    plot.series.push_back({studies[i].label, studies[i].heightsIn, studies[i].speedsInS});
    plot.series.back().color = kPalette[i % std::size(kPalette)];
  }
  plot.caption = "Impact speed against the height the retractor is fired at, one curve per study.";
  return plot;
}

PlotSpec activationPlot(const ActivationStudy& study) {
  using report_units::inches;
  PlotSpec plot{"Impact speed vs activation height", "activation height (in)", "impact speed (in/s)", {}};
  Series retracting{"lands during the retraction", {}, {}}, after{"lands after the stroke (piston locked)", {}, {}};
  for (const ImpactPoint& p : study.grid) {
    Series& s = p.phase == ImpactPhase::Retracting ? retracting : after;
    s.x.push_back(inches(p.activationHeight));
    s.y.push_back(inches(p.speed));
  }
  if (!retracting.x.empty()) plot.series.push_back(retracting);
  if (!after.x.empty()) plot.series.push_back(after);
  const double lo = inches(study.request.from), hi = inches(study.request.to), v = inches(study.request.targetSpeed);
  plot.series.push_back({"target " + formatFixed(v, 0) + " in/s", {lo, hi}, {v, v}});
  for (const auto& [a, b] : study.window)
    plot.series.push_back({"window " + formatFixed(inches(a), 1) + "-" + formatFixed(inches(b), 1) + " in",
                           {inches(a), inches(b)}, {v, v}, true});
  Series optimum{"optimum " + formatFixed(inches(study.optimal.activationHeight), 1) + " in",
                 {inches(study.optimal.activationHeight)}, {inches(study.optimal.speed)}, true};
  optimum.color = "#c0392b";
  plot.series.push_back(optimum);
  Series robust{"robust " + formatFixed(inches(study.robust.activationHeight), 1) + " in (worst " +
                    formatFixed(inches(study.robust.speed), 1) + " in/s)",
                {inches(study.robust.activationHeight)}, {inches(study.robust.speed)}, true};
  robust.color = "#2e8b57";
  if (study.robustFound) plot.series.push_back(robust);  // else it lands nowhere: no marker
  plot.caption = "Impact speed against the height the retractor is fired at: below the cliff the payload lands "
                 "during the retraction, above it after the piston locks; the target, the window, the optimum and the "
                 "robust height are marked.";
  return plot;
}

PlotSpec triggerPlot(const TriggerStudy& study) {
  const std::string setting = study.sensor == TriggerSensor::Probe ? "probe length (ft)" : "altimeter threshold (ft)";
  PlotSpec plot{"Probability of a soft landing vs trigger setting", setting, "probability of a soft landing (%)", {}};
  Series probability{"soft landings (" + std::to_string(study.draws) + " draws a setting)", {}, {}};
  Series low{"95 % interval", {}, {}}, high{"", {}, {}};
  for (const TriggerSetting& s : study.settings) {
    probability.x.push_back(s.feet());
    probability.y.push_back(100 * s.probability);
    low.x.push_back(s.feet());
    low.y.push_back(100 * s.ciLow);
    high.x.push_back(s.feet());
    high.y.push_back(100 * s.ciHigh);
  }
  low.color = high.color = "#7f8c8d";
  plot.series = {probability, low, high};
  const TriggerSetting& best = study.settings.at(study.best);
  Series marked{"best " + formatFixed(best.feet(), 2) + " ft", {best.feet()}, {100 * best.probability}, true};
  marked.color = "#2e8b57";
  plot.series.push_back(marked);
  plot.caption = "The share of the trigger's draws that land at or under the target at each setting, with the Wilson 95 % "
                 "interval; the best setting is marked.";
  return plot;
}

/// A series' entry in the key, at most kKeyCharacters long: a longer one (a scenario named at
/// length, with its engine) keeps its start and its end around an ellipsis, cut between words,
/// so that gnuplot's key fits the canvas.
constexpr std::size_t kKeyCharacters = 84;
std::string keyLabel(const std::string& label) {
  const auto length = [](const std::string& text) {
    return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) { return (c & 0xC0) != 0x80; }));
  };
  if (length(label) <= kKeyCharacters) return label;
  // Byte offsets of whole characters: the first ~55 and the last ~26.
  std::size_t head = 0, chars = 0;
  while (head < label.size() && chars < 55) {
    ++head;
    while (head < label.size() && (static_cast<unsigned char>(label[head]) & 0xC0) == 0x80) ++head;
    ++chars;
  }
  if (const std::size_t space = label.rfind(' ', head); space != std::string::npos && space > head / 2) head = space;
  std::size_t tail = label.size(), back = 0;
  while (tail > head && back < 26) {
    --tail;
    while (tail > head && (static_cast<unsigned char>(label[tail]) & 0xC0) == 0x80) --tail;
    ++back;
  }
  if (const std::size_t space = label.find(' ', tail); space != std::string::npos && space < label.size()) tail = space + 1;
  return label.substr(0, head) + " … " + label.substr(tail);
}

/// The key's columns and rows for a plot's series. Widths are estimated from the longest
/// label at the 11 pt font's average character width, plus the sample line.
struct KeyLayout {
  int columns, rows;
};
constexpr int kKeyLineHeight = 17;  // px, a key row at 11 pt
std::size_t utf8Length(const std::string& text) {  // characters: bytes that do not continue one
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) { return (c & 0xC0) != 0x80; }));
}
KeyLayout keyLayout(const std::vector<Series>& series) {
  std::size_t longest = 1;
  for (const Series& s : series) longest = std::max(longest, utf8Length(keyLabel(s.label)));
  const int entryWidth = static_cast<int>(longest) * 7 + 70;
  const int count = std::max<int>(1, static_cast<int>(series.size()));
  const int columns = std::clamp((kPlotWidth - 40) / entryWidth, 1, std::min(count, 4));
  return {columns, (count + columns - 1) / columns};
}

std::optional<std::vector<std::string>> renderPlots(const std::vector<PlotSpec>& plots, const std::string& directory,
                                                    std::string* problem, int jobs) {
  fs::create_directories(directory);
  const std::string suffix = ".tmp." + std::to_string(::getpid());
  std::vector<std::string> stems;
  for (const PlotSpec& plot : plots) stems.push_back(kebabCase(plot.title));
  // Each picture (a plot in one of its two formats) starts from gnuplot's defaults (reset), so
  // the pictures split into scripts that run side by side. Drawing costs about a point of data
  // each, three times that in PNG (cairo antialiases every marker: 13,000 dots 0.10 s in PNG,
  // 0.03 s in SVG), so the pictures go, the costliest first, to the script with the least so far.
  struct Picture {
    std::size_t plot;
    bool png;
    double cost;
  };
  std::vector<Picture> pictures;
  for (std::size_t p = 0; p < plots.size(); ++p) {
    double points = 1000;  // gnuplot's start and the axes
    for (const Series& series : plots[p].series) points += static_cast<double>(series.x.size());
    if (plots[p].heatMap) points += static_cast<double>(plots[p].heatMap->x.size() * plots[p].heatMap->y.size());
    pictures.push_back({p, true, 3 * points});
    pictures.push_back({p, false, points});
  }
  std::stable_sort(pictures.begin(), pictures.end(), [](const Picture& a, const Picture& b) { return a.cost > b.cost; });
  const std::size_t scripts = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(jobs, 1)), 1, std::max<std::size_t>(pictures.size(), 1));
  std::vector<std::vector<Picture>> assigned(scripts);
  std::vector<double> load(scripts, 0);
  for (const Picture& picture : pictures) {
    const std::size_t least = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    assigned[least].push_back(picture);
    load[least] += picture.cost;
  }
  // Each script written by the thread that runs it: with several, the writing (formatting every
  // point) goes side by side too.
  std::vector<fs::path> scriptPaths;
  for (std::size_t j = 0; j < scripts; ++j)
    scriptPaths.push_back(fs::path(directory) / (".plots" + suffix + "." + std::to_string(j) + ".gp"));
  const auto writeScript = [&](std::size_t j) {
    const fs::path& script = scriptPaths[j];
    std::ofstream out(script);
    std::vector<char> written(plots.size(), 0);  // a plot's data, once a script
    for (const Picture& picture : assigned[j]) {
      const std::size_t p = picture.plot;
      const PlotSpec& plot = plots[p];
      if (!written[p]) {
        for (std::size_t s = 0; s < plot.series.size(); ++s)
          writeDataBlock(out, "D" + std::to_string(p) + "_" + std::to_string(s), plot.series[s]);
        written[p] = 1;
      }
      std::string command = "plot ";
      const KeyLayout key = keyLayout(plot.series);
      out << "reset\nset grid\nset encoding utf8\n";
      if (plot.heatMap) {
        command = heatMapCommand(out, "H" + std::to_string(p), *plot.heatMap);
      } else {
        for (std::size_t s = 0; s < plot.series.size(); ++s)
          command += (s ? ", " : "") + std::string("$D") + std::to_string(p) + "_" + std::to_string(s) + " using 1:2 with " +
                     styleOf(plot.series[s]) + " title " + quoted(keyLabel(plot.series[s].label));
      }
      if (plot.xRange)
        out << "set xrange [" << formatRoundTrip(plot.xRange->first, "x range") << ":"
            << formatRoundTrip(plot.xRange->second, "x range") << "]\n";
      if (!plot.xTicks.empty()) {
        out << "set xtics (";
        for (std::size_t t = 0; t < plot.xTicks.size(); ++t)
          out << (t ? ", " : "") << quoted(plot.xTicks[t].second) << " " << formatRoundTrip(plot.xTicks[t].first, "tick");
        out << ") rotate by -20\n";
      }
      // The key below the plot, in as many columns as its longest entry allows: gnuplot draws
      // an empty key when an entry is wider than a column, as several models' names are. The
      // canvas grows by a line for every row of the key beyond three.
      if (plot.heatMap)  // its margins are fixed (heatMapCommand): the key goes under the plot area
        out << "set key at screen 0.45, 0.07 center horizontal box\n";
      else if (plot.keyInside)
        out << "set key inside top right box opaque\nset bmargin " << (plot.xTicks.empty() ? 4 : 7) << "\n";
      else
        out << "set key below center box maxcols " << key.columns << " Left reverse\nset bmargin "
            << 4 + key.rows + (plot.xTicks.empty() ? 0 : 5) << "\n";
      const int height = kPlotHeight + (plot.keyInside ? 0 : kKeyLineHeight * std::max(0, key.rows - 3));
      out << "set title " << quoted(plot.title) << "\nset xlabel " << quoted(plot.xLabel) << "\nset ylabel "
          << quoted(plot.yLabel) << "\n";
      const std::string size = " size " + std::to_string(kPlotWidth) + "," + std::to_string(height);
      // Text as written: gnuplot's enhanced mode would take the "_" of a key such as
      // simulation.activation_height for a subscript (and ^, @, ~, braces alike).
      const std::string terminal = picture.png ? "pngcairo noenhanced" + size + " font 'DejaVu Sans,11'"
                                               : "svg noenhanced" + size + " dynamic";
      const std::string extension = picture.png ? ".png" : ".svg";
      out << "set terminal " << terminal << "\nset output "
          << quoted((fs::path(directory) / ("." + stems[p] + extension + suffix)).string()) << "\n"
          << command << "\nunset output\n";
    }
    out.close();
    if (!out) throw std::runtime_error("cannot write the plots' script " + script.string() + " (a full disk?)");
  };
  std::vector<int> statuses(scripts, 0);
  std::vector<std::exception_ptr> failures(scripts);
  const auto writeAndRun = [&](std::size_t j) {
    try {
      writeScript(j);
      statuses[j] = runGnuplot(scriptPaths[j].string());
    } catch (...) {
      failures[j] = std::current_exception();
    }
  };
  {
    std::vector<std::thread> running;
    for (std::size_t j = 1; j < scripts; ++j) running.emplace_back(writeAndRun, j);
    writeAndRun(0);
    for (auto& thread : running) thread.join();
  }
  for (const std::exception_ptr& failure : failures)
    if (failure) {
      for (const fs::path& script : scriptPaths) fs::remove(script);
      for (const auto& stem : stems)
        for (const char* extension : {".png", ".svg"}) fs::remove(fs::path(directory) / ("." + stem + extension + suffix));
      std::rethrow_exception(failure);
    }
  for (const fs::path& script : scriptPaths) fs::remove(script);
  int status = 0;
  for (int s : statuses)
    if (s != 0 && (status == 0 || s < 0)) status = s;  // "not found" before a failure
  if (status != 0) {
    for (const auto& stem : stems)
      for (const char* extension : {".png", ".svg"}) fs::remove(fs::path(directory) / ("." + stem + extension + suffix));
    // Without gnuplot the numbers stand alone, and the report says why; gnuplot failing on
    // what it was given (a full disk among the causes) is a failure to write.
    if (status > 0) throw std::runtime_error("gnuplot failed (exit " + std::to_string(status) + "); no plot kept");
    if (problem) *problem = "gnuplot not found (apt-get install gnuplot-nox); plots skipped, numbers written";
    return std::nullopt;
  }
  // gnuplot exits 0 with a picture cut short when the disk fills: each must be whole.
  std::string broken;
  for (const auto& stem : stems)
    for (const char* extension : {".png", ".svg"})
      if (broken.empty() && !isWholePicture(fs::path(directory) / ("." + stem + extension + suffix), extension[1] == 'p'))
        broken = stem + extension;
  if (!broken.empty()) {
    for (const auto& stem : stems)
      for (const char* extension : {".png", ".svg"}) fs::remove(fs::path(directory) / ("." + stem + extension + suffix));
    throw std::runtime_error("gnuplot wrote " + broken + " empty or cut short (is the disk full?); no plot kept");
  }
  for (const auto& stem : stems)
    for (const char* extension : {".png", ".svg"})
      fs::rename(fs::path(directory) / ("." + stem + extension + suffix), fs::path(directory) / (stem + extension));
  return stems;
}

}  // namespace prsls
