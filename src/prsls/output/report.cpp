#include "prsls/output/report.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "prsls/version.hpp"
#include "prsls/util/detail/atomic_file.hpp"
#include "prsls/output/run_files.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/scenario/quantities.hpp"
#include "prsls/scenario/units.hpp"


namespace prsls {
namespace {

using report_units::inches;
using report_units::poundsForce;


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

/// "report-plots" from a caption, for anchors.
std::string anchor(const std::string& text) {
  std::string out;
  for (char c : text)
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!out.empty() && out.back() != '-')
      out += '-';
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "section" : out;
}

const char* kStyle = R"(
:root{--ink:#1d2330;--muted:#5b6372;--rule:#d5d9e0;--band:#f3f5f8;--accent:#1f5fa8;--warn:#8a5a00;--warnbg:#fff4d6}
body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;margin:0;color:var(--ink);line-height:1.4}
main{max-width:1080px;margin:0 auto;padding:1.5em 2em 3em}
h1{font-size:1.55em;margin:.2em 0 .6em}h2{font-size:1.15em;margin:1.8em 0 .5em;border-bottom:1px solid var(--rule);padding-bottom:.2em}
.headline{background:var(--band);border:1px solid var(--rule);border-radius:6px;padding:1em 1.3em;margin-bottom:1.2em}
.headline .subject{color:var(--muted);margin:0 0 .3em}.headline .verdict{font-size:1.2em;font-weight:bold;margin:0 0 .7em}
.numbers{display:grid;grid-template-columns:repeat(auto-fill,minmax(230px,1fr));gap:.6em 1.2em;margin:0}
.numbers div{background:#fff;border:1px solid var(--rule);border-radius:4px;padding:.45em .7em}
.numbers dt{font-size:.8em;color:var(--muted)}.numbers dd{margin:0;font-size:1.05em;font-weight:bold;font-variant-numeric:tabular-nums;overflow-wrap:anywhere}
.warn{background:var(--warnbg);border-left:4px solid #e0a800;color:var(--warn);padding:.45em .8em;margin:.4em 0;border-radius:3px}
nav.toc{font-size:.9em;margin:.8em 0 0}nav.toc a{color:var(--accent);margin-right:1.1em;text-decoration:none}
table{border-collapse:collapse;margin:.4em 0 1em;font-size:.9em}
th,td{border-bottom:1px solid var(--rule);padding:.3em .8em;text-align:left;vertical-align:top}
th{background:var(--band);font-weight:bold}td.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
.grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(300px,1fr));gap:1em}
figure{margin:0;border:1px solid var(--rule);border-radius:4px;padding:.4em;background:#fff;page-break-inside:avoid}
figure img{width:100%;height:auto;cursor:zoom-in;display:block}figcaption{font-size:.82em;color:var(--muted);margin-top:.3em}
#lightbox{display:none;position:fixed;inset:0;background:rgba(20,24,32,.85);z-index:10;align-items:center;justify-content:center;cursor:zoom-out}
#lightbox img{max-width:96vw;max-height:92vh;background:#fff}
pre{font-size:.75em;overflow-x:auto;background:var(--band);padding:.6em}
footer{margin-top:2.5em;font-size:.8em;color:var(--muted);border-top:1px solid var(--rule);padding-top:.6em}
@media print{main{max-width:none;padding:0}nav.toc,#lightbox{display:none!important}.grid{grid-template-columns:repeat(2,1fr)}
h2{page-break-after:avoid}table,figure,.headline{page-break-inside:avoid}a{color:inherit;text-decoration:none}}
body.sheet table{font-size:1.25em}body.sheet td,body.sheet th{padding:.55em 1em}body.sheet .verdict{font-size:1.3em}
@media print{@page{size:landscape;margin:10mm}body.sheet nav.toc,body.sheet .appendix,body.sheet footer{display:none}
body.sheet table{font-size:13pt;width:100%}body.sheet h1{font-size:18pt;margin:0 0 .3em}body.sheet h2~h2{break-before:page}}
)";

bool looksNumeric(const std::string& text) {
  return !text.empty() && (std::isdigit(static_cast<unsigned char>(text[0])) ||
                           ((text[0] == '-' || text[0] == '+') && text.size() > 1 &&
                            std::isdigit(static_cast<unsigned char>(text[1]))));
}

void writeTable(std::ostringstream& out, const ReportTable& table) {
  out << "<h2 id=\"" << anchor(table.caption) << "\">" << escaped(table.caption) << "</h2>\n<table><tr>";
  for (const auto& cell : table.header) out << "<th>" << escaped(cell) << "</th>";
  out << "</tr>\n";
  for (const auto& row : table.rows) {
    out << "<tr>";
    for (const auto& cell : row) out << (looksNumeric(cell) ? "<td class=\"n\">" : "<td>") << escaped(cell) << "</td>";
    out << "</tr>\n";
  }
  out << "</table>\n";
}

std::string quantityText(double si, const std::string& unit, units::Dimension dimension, int digits) {
  return formatForPeople(units::fromSI(si, unit, dimension), digits) + " " + unit;
}

}  // namespace

std::string ordinal(long n) {
  const long lastTwo = std::abs(n) % 100, last = std::abs(n) % 10;
  const char* suffix = lastTwo >= 11 && lastTwo <= 13 ? "th" : last == 1 ? "st" : last == 2 ? "nd" : last == 3 ? "rd" : "th";
  return std::to_string(n) + suffix;
}

ReportTable inputsTable(const Scenario& scenario) {
  ReportTable t{"Inputs: " + scenario.name, {"input", "value", "key"}, {}};
  const auto add = [&t](const std::string& label, const std::string& value, const std::string& key) {
    t.rows.push_back({label, value, key});
  };
  add("scenario", scenario.name, "name");
  add("scenario file", scenario.sourceFile, "");
  add("mechanical advantage N", std::to_string(scenario.retractor.mechanicalAdvantage), "retractor.mechanical_advantage");
  add("gas process", toString(scenario.gas.process), "gas.process");
  if (scenario.retractor.valveModel == ValveModel::Orifice)
    add("valve model", toString(scenario.retractor.valveModel), "retractor.valve_model");
  if (scenario.parachute.apparentMass != ApparentMassModel::Hemisphere)
    add("apparent mass", toString(scenario.parachute.apparentMass), "parachute.apparent_mass");
  Scenario copy = scenario;  // the declarations hand out fields of a scenario they may write
  for (const QuantityDeclaration& d : quantityDeclarations()) {
    if (!d.present(scenario)) continue;
    const double* value = d.field(copy);
    if (!value) continue;
    add(d.label,
        d.dimension ? quantityText(*value, d.unit, *d.dimension, d.significantDigits)
                    : formatForPeople(*value, d.significantDigits),
        d.key);
  }
  for (const char* section : {"suspension_lines", "risers"})
    if (const Scenario::ElasticLine* line = scenario.elasticLine(section))
      add(std::string(section) == "risers" ? "riser segments" : "suspension line segments", std::to_string(line->segments),
          std::string(section) + ".segments");
  add("formulation", toString(scenario.simulation.formulation), "simulation.formulation");
  add("scheme", toString(scenario.simulation.scheme), "simulation.scheme");
  add("model", scenario.modelFile, "model");
  return t;
}

std::string verdictInWords(const Summary& s) {
  std::string text;
  switch (s.endReason) {
    case EndReason::FullStroke: text = "Full stroke at " + formatForPeople(s.strokeTime.value_or(s.endTime), 4) + " s"; break;
    case EndReason::Touchdown:
      text = "Touchdown at " + (s.impact ? speedForPeople(s.impact->speed) : std::string("?")) +
             (s.impact && s.impact->phase == ImpactPhase::AfterStroke ? ", after the piston locked at full stroke"
                                                                      : ", during the retraction");
      break;
    case EndReason::Stalled:
      text = "Stalled: the piston stops at " + formatForPeople(inches(s.stall ? s.stall->pistonDisplacement : 0), 4) +
             " in, short of its stroke";
      break;
    case EndReason::MaxTime:
      text = s.fullStroke ? "Full stroke at " + formatForPeople(s.strokeTime.value_or(0), 4) + " s; ran on to max_time"
                          : "max_time came before full stroke (piston at " +
                                formatForPeople(inches(s.finalPistonDisplacement), 4) + " in)";
      break;
    case EndReason::IterationLimit: text = "Iteration limit: the run could not go on (see the warning)"; break;
  }
  return text;
}

Headline runHeadline(const Summary& s) {
  Headline h;
  h.subject = s.scenario + ": " + s.engine + " engine" + (s.integrator.empty() ? "" : " (" + s.integrator + ")") + ", " +
              s.formulation + " formulation, " + s.gasProcess + " gas";
  h.verdict = verdictInWords(s);
  // Only an impact is judged against the goal: without a ground the least speed is no landing.
  h.numbers.push_back({"outcome", std::string(toString(s.outcome)) +
                                      (s.impact ? " (the goal: " + speedForPeople(s.targetSpeed) + ")"
                                                : s.outcome == Outcome::NotLanded
                                                    ? " (no ground: give simulation.activation_height, or run prsls activation)"
                                                    : "")});
  if (s.impact)
    h.numbers.push_back({"impact speed", speedForPeople(s.impact->speed)});
  // A drifting touchdown: its sideways speed, and whether the cargo stays on its base.
  if (s.drift) {
    h.numbers.push_back({"horizontal speed at touchdown", speedForPeople(s.drift->horizontalSpeed)});
    if (const std::optional<double>& margin = s.drift->tipOverMargin)
      h.numbers.push_back({"tip-over", std::string(*margin < 0 ? "tips over" : "stays upright") + " (margin " +
                                           formatForPeople(report_units::footPounds(*margin), 4) + " ft·lbf)"});
  }
  h.numbers.push_back({"minimum payload speed", speedForPeople(s.minPayloadSpeed)});
  if (s.strokeTime) h.numbers.push_back({"stroke time", formatForPeople(*s.strokeTime, 4) + " s"});
  h.numbers.push_back({"peak line tension", formatForPeople(poundsForce(s.peakLineTension), 4) + " lbf"});
  h.numbers.push_back({"peak payload deceleration", formatForPeople(report_units::gees(s.peakPayloadDeceleration), 3) + " g"});
  h.numbers.push_back({"terminal velocity", speedForPeople(s.terminalVelocity)});
  return h;
}

ReportTable summaryTableOf(const Summary& s) {
  ReportTable t{"Results", {"result", "value"}, {}};
  const auto add = [&t](const std::string& label, const std::string& value) { t.rows.push_back({label, value}); };
  const auto force = [](double newtons) { return formatForPeople(poundsForce(newtons), 4) + " lbf"; };
  add("how it ended", verdictInWords(s));
  add("outcome", toString(s.outcome));
  add("terminal velocity before valve opening", speedForPeople(s.terminalVelocity));
  add("line tension at valve opening", force(s.initialLineTension));
  add("peak line tension", force(s.peakLineTension));
  if (std::abs(s.peakSuspensionTension - s.peakLineTension) > 1e-9 * s.peakLineTension)
    add("peak suspension line load", force(s.peakSuspensionTension));
  add("final line tension", force(s.finalLineTension));
  add("minimum payload speed", speedForPeople(s.minPayloadSpeed) + " at " + formatForPeople(s.timeOfMinPayloadSpeed, 4) +
                                   " s, after a drop of " + formatForPeople(inches(s.payloadDropAtMinSpeed), 4) + " in");
  add("payload speed at the end", speedForPeople(s.payloadSpeedAtEnd));
  if (s.strokeTime) add("stroke time", formatForPeople(*s.strokeTime, 4) + " s");
  if (!s.fullStroke) add("farthest piston travel", formatForPeople(inches(s.maxPistonDisplacement), 4) + " in");
  add("peak payload deceleration", formatForPeople(report_units::gees(s.peakPayloadDeceleration), 4) + " g");
  if (s.lock)
    add("payload speed at the lock", speedForPeople(s.lock->payloadSpeedBefore) + " before, " +
                                         speedForPeople(s.lock->payloadSpeedAfter) + " after");
  if (s.impact) {
    add("impact speed", speedForPeople(s.impact->speed) + " at " + formatForPeople(s.impact->time, 4) + " s");
    add("landed", s.impact->phase == ImpactPhase::Retracting ? "during the retraction" : "after the piston locked");
  }
  if (s.impactEnergy)
    add("impact energy", formatForPeople(report_units::footPounds(*s.impactEnergy), 4) + " ft·lbf");
  add("gas work to the end", formatForPeople(report_units::inchPounds(s.finalGasWork), 5) + " in·lbf");
  add("energy ledger's largest residual", formatForPeople(report_units::inchPounds(s.maxEnergyResidual), 3) + " in·lbf");
  add("payload thrown upward", s.payloadThrownUpward ? "yes (over-pressure)" : "no");
  return t;
}

namespace {

std::optional<ReportTable> landingTableOf(const Summary& s) {
  if (!s.landing) return std::nullopt;
  const RunResult::Landing& l = *s.landing;
  ReportTable t{"Landing", {"on the pad", "value"}, {}};
  const auto add = [&t](const std::string& label, const std::string& value) { t.rows.push_back({label, value}); };
  const auto gees = [](double value) { return formatForPeople(value, 4) + " g"; };
  add("contact speed", speedForPeople(l.contactSpeed));
  add("peak load factor (what the cargo's accelerometer reads)", gees(l.peakLoadFactor));
  add("peak load factor, CFC 60 (SAE J211)", gees(l.peakLoadFactorFiltered));
  add("peak deceleration", gees(report_units::gees(l.peakDeceleration)) + " at " +
                               formatForPeople(l.peakTime - l.contactTime, 4) + " s after contact");
  add("mean deceleration to the first stop", gees(report_units::gees(l.meanDeceleration)));
  add("pad crushed", formatForPeople(inches(l.strokeUsed), 4) + " in" + (l.bottomedOut ? ": bottomed out" : ""));
  add("rebound", formatForPeople(inches(l.reboundHeight), 4) + " in");
  add("at rest", l.timeToRest ? formatForPeople(*l.timeToRest, 4) + " s after contact" : "not by the end of the follow");
  add("energy the pad took", formatForPeople(report_units::footPounds(l.energyAbsorbed), 5) + " ft·lbf");
  add("the landing ended", l.endedBy == "rest" ? "at rest" : "at the end of landing.follow_for");
  return t;
}

std::optional<ReportTable> driftTableOf(const Summary& s) {
  if (!s.drift) return std::nullopt;
  const RunResult::Drift& d = *s.drift;
  ReportTable t{"Drift and swing", {"at touchdown", "value"}, {}};
  const auto add = [&t](const std::string& label, const std::string& value) { t.rows.push_back({label, value}); };
  const auto degrees = [](double radians) { return formatForPeople(radians * 180 / M_PI, 3); };
  add("vertical speed", speedForPeople(d.verticalSpeed));
  add("horizontal speed (downwind +)", speedForPeople(d.horizontalSpeed));
  add("resultant speed", speedForPeople(std::hypot(d.verticalSpeed, d.horizontalSpeed)));
  add("drift from valve opening", formatForPeople(report_units::feet(d.distance), 4) + " ft");
  add("line's swing from the vertical (downwind +)", degrees(d.swingAngle) + "°, at " + degrees(d.swingRate) + "°/s");
  if (d.tipOverMargin)
    add("tip-over margin", formatForPeople(report_units::footPounds(*d.tipOverMargin), 4) + " ft·lbf" +
                               (*d.tipOverMargin < 0 ? ": it tips over" : ": it stays upright"));
  else
    add("tip-over margin", "not judged (give payload.base_half_width and payload.cg_height)");
  return t;
}

}  // namespace

std::vector<ReportTable> touchdownTablesOf(const Summary& summary) {
  std::vector<ReportTable> tables;
  for (const std::optional<ReportTable>& table : {driftTableOf(summary), landingTableOf(summary)})
    if (table) tables.push_back(*table);
  return tables;
}

std::string reportHtml(const ReportContent& c) {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>"
      << escaped(c.title) << "</title>\n<style>" << kStyle << "</style></head>\n<body" << (c.fieldSheet ? " class=\"sheet\"" : "") << ">\n<main>\n<h1>" << escaped(c.title)
      << "</h1>\n";
  out << "<section class=\"headline\" id=\"headline\">\n";
  if (!c.headline.subject.empty()) out << "<p class=\"subject\">" << escaped(c.headline.subject) << "</p>\n";
  if (!c.headline.verdict.empty()) out << "<p class=\"verdict\">" << escaped(c.headline.verdict) << "</p>\n";
  if (!c.headline.numbers.empty()) {
    out << "<dl class=\"numbers\">";
    for (const HeadlineNumber& n : c.headline.numbers)
      out << "<div><dt>" << escaped(n.label) << "</dt><dd>" << escaped(n.value) << "</dd></div>";
    out << "</dl>\n";
  }
  for (const auto& warning : c.warnings) out << "<div class=\"warn\">&#9888; " << escaped(warning) << "</div>\n";
  out << "</section>\n<nav class=\"toc\"><b>Contents:</b> ";
  for (const ReportTable& table : c.tables)
    out << "<a href=\"#" << anchor(table.caption) << "\">" << escaped(table.caption) << "</a>";
  if (!c.figures.empty()) out << "<a href=\"#plots\">Plots</a>";
  for (const ReportTable& table : c.appendix)
    out << "<a href=\"#" << anchor(table.caption) << "\">" << escaped(table.caption) << "</a>";
  out << "</nav>\n";
  for (const auto& note : c.notes)
    out << (note.find('\n') == std::string::npos ? "<p>" + escaped(note) + "</p>\n" : "<pre>" + escaped(note) + "</pre>\n");
  for (const ReportTable& table : c.tables) writeTable(out, table);
  if (!c.figures.empty()) {
    out << "<h2 id=\"plots\">Plots</h2>\n<div class=\"grid\">\n";
    for (const ReportFigure& figure : c.figures) {
      std::ifstream in(figure.image, std::ios::binary);
      std::ostringstream bytes;
      bytes << in.rdbuf();
      out << "<figure id=\"" << escaped(std::filesystem::path(figure.image).stem().string()) << "\"><img alt=\"" << escaped(figure.caption) << "\" src=\"data:image/png;base64," << base64(bytes.str())
          << "\" onclick=\"prslsZoom(this)\"><figcaption>" << escaped(figure.caption) << "</figcaption></figure>\n";
    }
    out << "</div>\n<div id=\"lightbox\" onclick=\"this.style.display='none'\"><img alt=\"\"></div>\n";
  }
  if (!c.appendix.empty()) {
    out << "<div class=\"appendix\">\n";
    for (const ReportTable& table : c.appendix) writeTable(out, table);
    out << "</div>\n";
  }
  out << "<footer>Made by prsls " << PRSLS_VERSION_STRING << " with: <code>" << escaped(c.command) << "</code></footer>\n</main>\n";
  // Full size on click; and, once every image has decoded, a mark a headless browser can check.
  out << "<script>function prslsZoom(i){var b=document.getElementById('lightbox');b.firstChild.src=i.src;"
         "b.style.display='flex';}\nwindow.addEventListener('load',function(){var i=document.images,n=0,t=0;"
         "for(var k=0;k<i.length;k++){if(!i[k].getAttribute('src'))continue;t++;if(i[k].complete&&i[k].naturalWidth>0)n++;}"
         "document.body.setAttribute('data-images-decoded',n+'/'+t);});</script>\n";
  out << "</body></html>\n";
  return out.str();
}

void writeReport(const std::string& directory, const ReportContent& content) {
  writeFileAtomically(directory + "/report.html", reportHtml(content));
}

}  // namespace prsls
