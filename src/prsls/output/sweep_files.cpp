#include "prsls/output/sweep_files.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "prsls/util/detail/atomic_file.hpp"
#include "prsls/util/proportion.hpp"
#include "prsls/output/plots.hpp"
#include "prsls/scenario/output_units.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

/// Cases shown as dots in a scatter plot, at most: every k-th of a larger sweep.
constexpr std::size_t kMaxDots = 20000;

/// A share in per cent, three significant digits; round-off of an exact 0 or 1 (a Wilson bound
/// of 6.9e-16) shown as what it is.
std::string percent(double fraction) {
  if (std::abs(fraction) < 1e-12) fraction = 0;
  if (std::abs(fraction - 1) < 1e-12) fraction = 1;
  return formatForPeople(100 * fraction, 3) + " %";
}

/// A column's standard deviation as the report shows it: 0 where the values differ only by
/// round-off (the line tension at valve opening of every case of a drag-coefficient Monte
/// Carlo, 2e-14 lbf apart), which "2.364e-14" would make look like a finding. sweep.json keeps
/// the number itself.
std::string spreadForPeople(const ColumnStatistics& c) {
  if (c.count < 2) return "undefined (one case)";
  return c.standardDeviation <= 1e-12 * std::abs(c.mean) ? "0" : formatForPeople(c.standardDeviation, 4);
}

nlohmann::ordered_json optionalNumber(const std::optional<double>& value) {
  return value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
}

/// What a sweep's pictures are drawn from, read in one pass over sweep.csv.
struct Cases {
  std::string impactColumn;  ///< impact_speed_in_s when cases land, else the best (min_impact_speed_in_s)
  ColumnStatistics impact;   ///< its statistics (extremes, count, distribution)
  /// The histogram of impact speeds: `bins` bins of `binWidth` from impact.minimum, the cases
  /// landing during the retraction and after the stroke counted apart.
  int bins = 0;
  double binWidth = 1;
  std::vector<double> retractingBins, afterStrokeBins;
  std::vector<std::vector<double>> keyValues;    ///< per varied key, per impact (every k-th: dots)
  std::vector<double> dotImpact;
  std::vector<char> dotAfterStroke;
  std::size_t dotStride = 1;  ///< the dots are every dotStride-th landing case
  /// A grid over two keys: per grid point (first key's value, second key's), the sums of the
  /// mapped impact speeds (mapColumn) and of the optimal heights over its cases and their
  /// counts, in case order, and its cases' outcomes.
  std::string mapColumn;  ///< impact_speed_in_s when cases land, else robust_worst_impact_speed_in_s
  struct GridPoint {
    double impact = 0, optimalHeight = 0;
    int impacts = 0, optimalHeights = 0;
    std::map<std::string, int> outcomes;
  };
  std::vector<std::vector<GridPoint>> gridPoints;
};

Cases readCases(const std::string& csv, const SweepPlan& plan, const SweepStatistics& s) {
  Cases cases;
  const auto impactStats = std::find_if(s.metrics.begin(), s.metrics.end(), [](const auto& m) {
    return m.first == "impact_speed_in_s";
  });
  cases.impactColumn = impactStats != s.metrics.end() && impactStats->second.count > 0 ? "impact_speed_in_s"
                                                                                       : "min_impact_speed_in_s";
  for (const auto& [name, c] : s.metrics)
    if (name == cases.impactColumn) cases.impact = c;
  cases.bins = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(cases.impact.count))), 10, 60);
  if (cases.impact.maximum > cases.impact.minimum) cases.binWidth = (cases.impact.maximum - cases.impact.minimum) / cases.bins;
  cases.retractingBins.assign(static_cast<std::size_t>(cases.bins), 0);
  cases.afterStrokeBins.assign(static_cast<std::size_t>(cases.bins), 0);
  std::ifstream in(csv, std::ios::binary);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = splitCsv(line);
  const auto indexOf = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  cases.mapColumn = cases.impactColumn == "impact_speed_in_s" ? "impact_speed_in_s" : "robust_worst_impact_speed_in_s";
  const std::size_t impact = indexOf(cases.impactColumn), phase = indexOf("impact_phase"),
                    verdict = indexOf("verdict"), optimal = indexOf("optimal_activation_height_in"),
                    mapped = indexOf(cases.mapColumn), outcome = indexOf("outcome");
  const std::size_t keys = plan.columns().size();
  cases.keyValues.assign(keys, {});
  const bool maps = plan.grid.size() == 2;
  if (maps) cases.gridPoints.assign(plan.grid[0].values.size(), std::vector<Cases::GridPoint>(plan.grid[1].values.size()));
  const std::size_t every = cases.dotStride = std::max<std::size_t>(1, static_cast<std::size_t>(s.valid) / kMaxDots + 1);
  std::size_t seen = 0;
  std::vector<std::string_view> cells;
  while (std::getline(in, line)) {
    splitCsv(line, cells);
    if (cells.size() != header.size()) continue;
    if (maps) {
      const auto& a = plan.grid[0].values;
      const auto& b = plan.grid[1].values;
      const auto ia = static_cast<std::size_t>(std::find(a.begin(), a.end(), cellValue(cells[1])) - a.begin());
      const auto ib = static_cast<std::size_t>(std::find(b.begin(), b.end(), cellValue(cells[2])) - b.begin());
      if (ia < a.size() && ib < b.size()) {
        Cases::GridPoint& point = cases.gridPoints[ia][ib];
        const double height = optimal < cells.size() ? cellValue(cells[optimal]) : std::nan("");
        const double speed = mapped < cells.size() ? cellValue(cells[mapped]) : std::nan("");
        if (!std::isnan(speed)) point.impact += speed, ++point.impacts;
        if (!std::isnan(height)) point.optimalHeight += height, ++point.optimalHeights;
        if (outcome < cells.size()) ++point.outcomes[std::string(cells[outcome])];
      }
    }
    if (cells[verdict].rfind("invalid", 0) == 0 || cells[verdict].rfind("failed", 0) == 0) continue;
    const double v = impact < cells.size() ? cellValue(cells[impact]) : std::nan("");
    const bool after = phase < cells.size() && cells[phase] == "after_stroke";
    if (std::isnan(v)) continue;
    const int bin = std::clamp(static_cast<int>((v - cases.impact.minimum) / cases.binWidth), 0, cases.bins - 1);
    (after ? cases.afterStrokeBins : cases.retractingBins)[static_cast<std::size_t>(bin)] += 1;
    if (seen++ % every == 0) {
      cases.dotImpact.push_back(v);
      cases.dotAfterStroke.push_back(after ? 1 : 0);
      for (std::size_t k = 0; k < keys; ++k) cases.keyValues[k].push_back(cellValue(cells[1 + k]));
    }
  }
  return cases;
}

const char* kRetracting = "#1f5fa8";
const char* kAfterStroke = "#c0392b";

std::vector<PlotSpec> sweepPlots(const SweepPlan& plan, const SweepStatistics& s, Cases cases) {
  std::vector<PlotSpec> plots;
  if (cases.impact.count == 0) return plots;
  const double target = s.targetSpeedInS;
  const std::string what = cases.impactColumn == "impact_speed_in_s" ? "impact speed" : "impact speed at the best height";
  const std::string axis = what + " (in/s)";
  // Histogram, the two landing phases stacked.
  const int bins = cases.bins;
  const double lowest = cases.impact.minimum, width = cases.binWidth;
  const std::vector<double>&retracting = cases.retractingBins, &after = cases.afterStrokeBins;
  PlotSpec histogram{"Impact speed histogram", axis, "cases", {}};
  Series total{"lands after the stroke (piston locked)", {}, {}}, during{"lands during the retraction", {}, {}};
  total.style = during.style = Series::Style::Boxes;
  total.color = kAfterStroke;
  during.color = kRetracting;
  double tallest = 0;
  for (int b = 0; b < bins; ++b) {
    const double centre = lowest + (b + 0.5) * width;
    const auto k = static_cast<std::size_t>(b);
    total.x.push_back(centre);
    total.y.push_back(retracting[k] + after[k]);
    during.x.push_back(centre);
    during.y.push_back(retracting[k]);
    tallest = std::max(tallest, retracting[k] + after[k]);
  }
  histogram.series = {total, during, {"target " + formatForPeople(target, 4) + " in/s", {target, target}, {0, tallest}}};
  // The bins whole, from the lowest case to the highest, and the target in view.
  histogram.xRange = std::make_pair(std::min(lowest, target) - width / 2, std::max(lowest + bins * width, target) + width / 2);
  histogram.series.back().color = "#111111";
  histogram.caption = "How many cases land at each " + what + ", those landing during the retraction and after the "
                      "piston locks stacked apart; the vertical line is the target.";
  plots.push_back(histogram);
  // The distribution, as the share of cases at or under each speed.
  PlotSpec cdf{"Impact speed CDF", axis, "share of cases at or under it", {}};
  Series curve{"all cases", {}, {}};
  const std::vector<double>& points = cases.impact.distribution;  // ranks 0, step, 2 step, …, then the largest
  const auto n = static_cast<double>(cases.impact.count);
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    curve.x.push_back(points[i]);
    curve.y.push_back(static_cast<double>(i * cases.impact.distributionStep + 1) / n);
  }
  curve.x.push_back(points.back());
  curve.y.push_back(1);
  cdf.series = {curve, {"target " + formatForPeople(target, 4) + " in/s", {target, target}, {0, 1}}};
  cdf.series.back().color = "#111111";
  cdf.caption = "The share of cases that land at or under each " + what + "; where the curve meets the target line, "
                "the share that lands soft enough.";
  plots.push_back(cdf);
  // Against each varied key, a dot per case (every k-th of a large sweep).
  const std::vector<std::string> columns = plan.columns();
  for (std::size_t k = 0; k < columns.size(); ++k) {
    // A key in words (simulation.scheme: [listing, adaptive]) has no axis of numbers: its cases
    // compare in sweep.csv and the report's tables, not against a scale.
    if (std::any_of(cases.keyValues[k].begin(), cases.keyValues[k].end(), [](double v) { return !std::isfinite(v); }))
      continue;
    PlotSpec scatter{"Impact speed vs " + columns[k].substr(0, columns[k].find(' ')), columns[k], axis, {}};
    Series during2{"lands during the retraction", {}, {}}, after2{"lands after the stroke", {}, {}};
    during2.style = after2.style = Series::Style::Dots;
    during2.color = kRetracting;
    after2.color = kAfterStroke;
    for (std::size_t i = 0; i < cases.dotImpact.size(); ++i)
      (cases.dotAfterStroke[i] ? after2 : during2).x.push_back(cases.keyValues[k][i]),
          (cases.dotAfterStroke[i] ? after2 : during2).y.push_back(cases.dotImpact[i]);
    for (Series* series : {&during2, &after2})
      if (!series->x.empty()) scatter.series.push_back(*series);
    const auto [kmin, kmax] = std::minmax_element(cases.keyValues[k].begin(), cases.keyValues[k].end());
    scatter.series.push_back({"target " + formatForPeople(target, 4) + " in/s", {*kmin, *kmax}, {target, target}});
    scatter.series.back().color = "#111111";
    const bool thinned = cases.dotImpact.size() < static_cast<std::size_t>(cases.impact.count);
    scatter.caption = what + " of each case against " + columns[k] +
                      (thinned ? " (every " + ordinal(static_cast<long>(cases.dotStride)) + " case)" : "") +
                      ", coloured by when it lands; the horizontal line is the target.";
    plots.push_back(scatter);
  }
  // A grid over two numeric keys: maps over them, a cell per grid point (its cases' mean over
  // their draws), a cell without a value in its outcome's colour (the most common of its cases').
  if (plan.grid.size() == 2 && plan.grid[0].words.empty() && plan.grid[1].words.empty()) {
    const GridAxis &a = plan.grid[0], &b = plan.grid[1];
    const auto map = [&](double Cases::GridPoint::*sum, int Cases::GridPoint::*count, const std::string& title,
                         const std::string& zLabel, std::optional<double> centre, const std::string& caption) {
      HeatMap heat{b.values, a.values, {}, zLabel, centre, centre ? "target " + formatForPeople(*centre, 4) : ""};
      heat.z.assign(a.values.size(), std::vector<double>(b.values.size(), 0.0));
      heat.category.assign(a.values.size(), std::vector<std::string>(b.values.size()));
      for (std::size_t i = 0; i < a.values.size(); ++i)
        for (std::size_t j = 0; j < b.values.size(); ++j) {
          const Cases::GridPoint& point = cases.gridPoints[i][j];
          heat.z[i][j] = point.*count ? point.*sum / point.*count : std::nan("");
          if (point.*count) continue;
          int most = 0;
          for (const auto& [name, howMany] : point.outcomes)
            if (howMany > most && name != "soft" && name != "hard") most = howMany, heat.category[i][j] = name;
          if (heat.category[i][j].empty()) heat.category[i][j] = "not_landed";
        }
      PlotSpec plot{title, columns[1], columns[0], {}};
      plot.heatMap = heat;
      plot.caption = caption;
      plots.push_back(plot);
    };
    const bool own = cases.mapColumn == "impact_speed_in_s";
    const std::string mapped = own ? "impact speed" : "worst impact at the robust height";
    map(&Cases::GridPoint::impact, &Cases::GridPoint::impacts, "Impact speed map", mapped + " (in/s)", target,
        "The " + mapped + " of each case, a cell per case centred on its two values, white at the target (blue "
        "lands under it, red over it); stalled, thrown-up, hovering and never-landing cases in their own colours.");
    map(&Cases::GridPoint::optimalHeight, &Cases::GridPoint::optimalHeights, "Optimal activation height map",
        "optimal activation height (in)", std::nullopt,
        "The best height to fire the retractor at, a cell per case centred on its two values.");
  }
  return plots;
}

}  // namespace

nlohmann::ordered_json sweepJson(const SweepStatistics& s) {
  nlohmann::ordered_json j;
  j["cases"] = s.cases;
  j["valid"] = s.valid;
  j["invalid"] = s.invalid;
  j["target_speed_in_s"] = s.targetSpeedInS;
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
  for (const auto& [name, c] : s.metrics) {
    nlohmann::ordered_json m;
    m["count"] = c.count;
    const bool any = c.count > 0;
    for (const auto& [key, value] : std::vector<std::pair<const char*, double>>{
             {"mean", c.mean}, {"std", c.standardDeviation}, {"min", c.minimum}, {"max", c.maximum}, {"p01", c.p01},
             {"p05", c.p05}, {"p50", c.p50}, {"p95", c.p95}, {"p99", c.p99}})
      m[key] = any ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
    // The sample standard deviation divides by n − 1: undefined for a single case.
    if (c.count < 2) {
      m["std"] = nullptr;
      if (any) m["std_note"] = "undefined: the sample standard deviation needs at least two cases";
    }
    metrics[name] = m;
  }
  j["metrics"] = metrics;
  nlohmann::ordered_json exceedance = nlohmann::ordered_json::object();
  for (const auto& [name, e] : s.exceedance)
    exceedance[name] = {{"limit_in_s", e.limit},
                        {"count", e.count},
                        {"of", e.of},
                        {"probability", optionalNumber(e.probability)},
                        {"ci95", e.ci95 ? nlohmann::ordered_json({e.ci95->first, e.ci95->second}) : nlohmann::ordered_json(nullptr)}};
  j["exceedance"] = exceedance;
  j["impact_phase"] = {{"retracting", s.retracting}, {"after_stroke", s.afterStroke}, {"none", s.noImpact}};
  nlohmann::ordered_json outcomes = nlohmann::ordered_json::object();
  for (const char* name : {"soft", "hard", "hover", "stalled", "thrown_up", "not_landed", "invalid"})
    outcomes[name] = s.outcomes.count(name) ? s.outcomes.at(name) : 0;
  j["outcomes"] = outcomes;
  if (s.landings) {
    const auto share = [&](long count) {
      return *s.landings > 0 ? nlohmann::ordered_json(static_cast<double>(count) / static_cast<double>(*s.landings))
                             : nlohmann::ordered_json(nullptr);
    };
    j["landing"] = {{"landed_on_the_pad", *s.landings}, {"over_g", s.overG}, {"share_over_g", share(s.overG)},
                    {"bottomed_out", s.bottomedOut}, {"share_bottomed_out", share(s.bottomedOut)}};
  }
  if (s.tipOverJudged) {
    const long n = *s.tipOverJudged;
    const auto share = [&](long count) {
      return n > 0 ? nlohmann::ordered_json(static_cast<double>(count) / static_cast<double>(n)) : nlohmann::ordered_json(nullptr);
    };
    const auto interval = [&](long count) {
      if (n == 0) return nlohmann::ordered_json(nullptr);
      const auto [low, high] = wilsonInterval(count, n);
      return nlohmann::ordered_json({low, high});
    };
    j["tip_over"] = {{"judged", n},
                     {"tipped_over", s.tippedOver},
                     {"share_tipped_over", share(s.tippedOver)},
                     {"share_tipped_over_ci95", interval(s.tippedOver)},
                     {"hard_or_tipped_over", s.hardOrTippedOver},
                     {"share_hard_or_tipped_over", share(s.hardOrTippedOver)},
                     {"share_hard_or_tipped_over_ci95", interval(s.hardOrTippedOver)}};
  }
  nlohmann::ordered_json sensitivity = nlohmann::ordered_json::object();
  for (const auto& [metric, correlations] : s.sensitivity) {
    nlohmann::ordered_json m = nlohmann::ordered_json::object();
    for (const auto& [column, rho] : correlations) m[column.substr(0, column.find(" ["))] = optionalNumber(rho);  // the key, without its unit
    sensitivity[metric] = m;
  }
  j["sensitivity"] = sensitivity;
  return j;
}

std::string outcomesInWords(const SweepStatistics& s) {
  std::string text;
  for (const char* name : {"soft", "hard", "hover", "stalled", "thrown_up", "not_landed", "invalid"}) {
    const auto found = s.outcomes.find(name);
    if (found == s.outcomes.end() || found->second == 0) continue;
    const std::string word = std::string(name) == "thrown_up" ? "thrown up" : std::string(name) == "not_landed" ? "never land" : name;
    text += (text.empty() ? "" : ", ") + std::to_string(found->second) + " " + word;
  }
  return text.empty() ? "no case" : text;
}

/// "; on the pad: 3 of 100 over 10 g, 1 bottomed out", or nothing without a pad.
std::string landingInWords(const SweepStatistics& s, const SweepPlan& plan) {
  if (!s.landings) return "";
  return "; on the pad: " + std::to_string(s.overG) + " of " + std::to_string(*s.landings) + " over " +
         formatForPeople(plan.settings.loadFactorLimit, 4) + " g, " + std::to_string(s.bottomedOut) + " bottomed out";
}

/// "; 12 of 200 tip over (hard or tipped over: 40)", or nothing without tip-over margins.
std::string tipOverInWords(const SweepStatistics& s) {
  if (!s.tipOverJudged || *s.tipOverJudged == 0) return "";
  return "; " + std::to_string(s.tippedOver) + " of " + std::to_string(*s.tipOverJudged) + " tip over (hard or tipped over: " +
         std::to_string(s.hardOrTippedOver) + ")";
}

std::string sweepVerdict(const SweepStatistics& s, const SweepPlan& plan) {
  if (!plan.random.empty())
    return exceedanceInWords(s) + "; outcomes: " + outcomesInWords(s) + landingInWords(s, plan) + tipOverInWords(s);
  // A grid is a set of designs, not a sample: counts, no interval.
  const double feetPerSecond = report_units::feetFromInches(s.targetSpeedInS);
  return "of " + std::to_string(s.cases) + (s.cases == 1 ? " design: " : " designs: ") + outcomesInWords(s) + " (soft: at or under " +
         formatForPeople(feetPerSecond, 3) + " ft/s" +
         (s.exceedance.count("impact_speed_in_s") && s.exceedance.at("impact_speed_in_s").of > 0
              ? ""
              : " anywhere within ±" + formatForPeople(report_units::feet(plan.settings.altimeterError), 3) +
                    " ft of the robust height") +
         ")" + landingInWords(s, plan) + tipOverInWords(s);
}

std::string exceedanceInWords(const SweepStatistics& s) {
  const double feetPerSecond = report_units::feetFromInches(s.targetSpeedInS);
  for (const char* metric : {"impact_speed_in_s", "min_impact_speed_in_s"}) {
    const auto found = s.exceedance.find(metric);
    if (found == s.exceedance.end() || !found->second.probability) continue;
    const Exceedance& e = found->second;
    std::string text = percent(*e.probability) + " of " + (std::string(metric) == "impact_speed_in_s" ? "drops land" : "designs land, even at their best height,") +
                       " above " + formatForPeople(feetPerSecond, 3) + " ft/s (95 % CI " + percent(e.ci95->first) + " to " +
                       percent(e.ci95->second) + ", " + std::to_string(e.count) + " of " + std::to_string(e.of) + ")";
    if (std::string(metric) == "impact_speed_in_s" && e.count > 0)
      text += s.exceedingAfterStroke == e.count ? "; all of them after the stroke ends"
              : s.exceedingAfterStroke == 0     ? "; all of them during the retraction"
                                                : "; " + std::to_string(s.exceedingAfterStroke) + " of them after the stroke ends";
    return text;
  }
  return "no case reaches the ground or full stroke, so none lands";
}

std::string sweepStatisticsText(const SweepStatistics& s, const SweepPlan& plan) {
  std::ostringstream out;
  out << "  " << s.valid << " valid, " << s.invalid << " invalid; " << sweepVerdict(s, plan) << "\n";
  for (const auto& [name, c] : s.metrics)
    if ((name == "impact_speed_in_s" || name == "min_impact_speed_in_s") && c.count > 0)
      out << "  " << name << ": mean " << formatForPeople(c.mean, 4) << ", 5th to 95th percentile "
          << formatForPeople(c.p05, 4) << " to " << formatForPeople(c.p95, 4) << " (" << c.count << " cases)\n";
  return out.str();
}

SweepStatistics writeSweepResults(const std::string& directory, const SweepPlan& plan, const std::string& command,
                                  SweepFigures* figures, int threads) {
  const std::string csv = (fs::path(directory) / "sweep.csv").string();
  const SweepStatistics s =
      sweepStatistics(csv, plan.columns().size(), report_units::asEntered(report_units::inches(plan.settings.targetSpeed)),
                      (fs::path(directory) / ".statistics").string(), threads, kStatisticsRunValues, plan.wordColumns());
  writeFileAtomically((fs::path(directory) / "sweep.json").string(), sweepJson(s).dump(2) + "\n");

  ReportContent report;
  report.title = "PRSLS sweep: " + fs::path(plan.file).filename().string();
  report.command = command;
  report.headline.subject = std::to_string(s.cases) + " cases of " + plan.baseFile + " on the " + plan.settings.engine + " engine";
  report.headline.verdict = sweepVerdict(s, plan);
  for (const auto& [name, c] : s.metrics)
    if ((name == "impact_speed_in_s" || name == "min_impact_speed_in_s") && c.count > 0) {
      report.headline.numbers.push_back({summaryLabel(name) + ", mean", formatForPeople(c.mean, 4)});
      report.headline.numbers.push_back({summaryLabel(name) + ", 95th percentile", formatForPeople(c.p95, 4)});
    }
  report.headline.numbers.push_back({"landed during the retraction / after the stroke / not at all",
                                     std::to_string(s.retracting) + " / " + std::to_string(s.afterStroke) + " / " +
                                         std::to_string(s.noImpact)});
  if (s.invalid > 0) report.warnings.push_back(std::to_string(s.invalid) + " cases are invalid (see their verdicts in sweep.csv)");
  ReportTable planTable{"The plan", {"what", "how"}, {}};
  planTable.rows.push_back({"base scenario", plan.baseFile});
  planTable.rows.push_back({"engine", plan.settings.engine == "auto" ? "auto (each case on the engine prsls run chooses)"
                                                                     : plan.settings.engine});
  if (plan.settings.formulation) planTable.rows.push_back({"formulation", toString(*plan.settings.formulation)});
  if (plan.settings.scheme) planTable.rows.push_back({"scheme", toString(*plan.settings.scheme)});
  planTable.rows.push_back({"soft landing", "at or under " + speedForPeople(plan.settings.targetSpeed)});
  planTable.rows.push_back({"activation study", "robust height for ±" +
                                                    formatForPeople(report_units::feet(plan.settings.altimeterError), 3) +
                                                    " ft of altimeter error, its band " +
                                                    formatForPeople(report_units::feet(plan.settings.cliffMargin), 3) +
                                                    " ft or more below the cliff"});
  for (const auto& [key, how] : describeAxes(plan)) planTable.rows.push_back({key, how});
  if (!plan.random.empty()) {
    planTable.rows.push_back({"draws", std::to_string(plan.samples) + (plan.grid.empty() ? "" : " per grid point")});
    planTable.rows.push_back({"seed", std::to_string(plan.seed)});
  }
  planTable.rows.push_back({"cases", std::to_string(s.cases)});
  ReportTable statistics{"Statistics over the valid cases",
                         {"result", "cases", "mean", "std", "min", "5th pct", "median", "95th pct", "max"}, {}};
  for (const auto& [name, c] : s.metrics)
    if (c.count > 0)
      statistics.rows.push_back({summaryLabel(name), std::to_string(c.count), formatForPeople(c.mean, 5),
                                 spreadForPeople(c), formatForPeople(c.minimum, 5),
                                 formatForPeople(c.p05, 5), formatForPeople(c.p50, 5), formatForPeople(c.p95, 5),
                                 formatForPeople(c.maximum, 5)});
  ReportTable sensitivity{"What the impact speed follows (Spearman's rank correlation)", {"impact speed", "varied key", "ρ"}, {}};
  const auto hasValues = [&](const std::string& metric) {
    for (const auto& [name, c] : s.metrics)
      if (name == metric) return c.count > 0;
    return false;
  };
  for (const auto& [metric, correlations] : s.sensitivity)
    for (const auto& [key, rho] : correlations)
      if (hasValues(metric))  // a drop that never lands has no impact speed to follow
        sensitivity.rows.push_back({summaryLabel(metric), key, rho ? formatForPeople(*rho, 3) : "undefined (constant)"});
  report.tables = {planTable, statistics, sensitivity};

  const std::vector<PlotSpec> plots = sweepPlots(plan, s, readCases(csv, plan, s));
  if (!plots.empty()) {
    std::string problem;
    const std::string folder = (fs::path(directory) / "plots").string();
    if (const auto stems = renderPlots(plots, folder, &problem, threads)) {
      for (std::size_t i = 0; i < stems->size(); ++i)
        report.figures.push_back({folder + "/" + (*stems)[i] + ".png", captionOf(plots[i])});
    } else {
      report.notes.push_back(problem);
      if (figures) figures->problem = problem;
    }
  }
  if (figures) {
    figures->figures = report.figures;
    figures->count = static_cast<long>(report.figures.size());
  }
  writeReport(directory, report);
  return s;
}

}  // namespace prsls
