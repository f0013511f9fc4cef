#include <gtest/gtest.h>

#include <vector>

#include <cctype>
#include <cmath>

#include <cstring>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/output/plots.hpp"
#include "prsls/output/report.hpp"
#include "prsls/results/summary.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;
using test::slurp;

fs::path scratch() { return test::scratchFolder("prsls-plots-"); }

/// PNG width and height from the IHDR chunk.
std::pair<int, int> pngSize(const std::string& bytes) {
  const auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(bytes[at]) << 24) | (static_cast<unsigned char>(bytes[at + 1]) << 16) |
           (static_cast<unsigned char>(bytes[at + 2]) << 8) | static_cast<unsigned char>(bytes[at + 3]);
  };
  return {static_cast<int>(be32(16)), static_cast<int>(be32(20))};
}

RunTable tustinTable(Formulation formulation) {
  Scenario s = test::tustin();
  s.simulation.formulation = formulation;
  const RunResult run = runAnalytic(s);
  return tableFromRun(run, summarize(run));
}

TEST(Plots, FileNamesAreTheTitlesInKebabCase) {
  EXPECT_EQ(kebabCase("Line tension vs time"), "line-tension-vs-time");
  EXPECT_EQ(kebabCase("Payload velocity vs payload displacement"), "payload-velocity-vs-payload-displacement");
}

TEST(Plots, CatalogueHoldsTheTwentyPlotsOfAppendixB) {
  const auto plots = runPlots({tustinTable(Formulation::Report)});
  std::vector<std::string> names;
  for (const auto& p : plots) names.push_back(kebabCase(p.title));
  for (const char* expected :
       {"piston-acceleration-vs-time", "confluence-acceleration-vs-time", "payload-acceleration-vs-time",
        "piston-velocity-vs-time", "confluence-velocity-vs-time", "payload-velocity-vs-time",
        "piston-displacement-vs-time", "confluence-displacement-vs-time", "payload-displacement-vs-time",
        "piston-work-vs-retraction", "piston-force-vs-displacement", "piston-work-vs-displacement",
        "piston-force-vs-time", "piston-work-vs-time", "line-tension-vs-time", "parachute-force-vs-time",
        "retraction-vs-time", "retraction-rate-vs-time", "retraction-acceleration-vs-time",
        "payload-velocity-vs-payload-displacement"})
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  for (const auto& p : plots) {
    EXPECT_FALSE(p.xLabel.empty());
    EXPECT_NE(p.yLabel.find('('), std::string::npos) << p.title << ": units in the axis label";
  }
}

TEST(Plots, EveryPlotIsAValidPngAndSvgWithItsTitle) {
  const fs::path dir = scratch();
  std::string problem;
  const auto stems = renderPlots(runPlots({tustinTable(Formulation::Report)}), dir.string(), &problem);
  ASSERT_TRUE(stems.has_value()) << problem;
  EXPECT_GE(stems->size(), 20u);
  for (const auto& stem : *stems) {
    const std::string png = slurp(dir / (stem + ".png"));
    ASSERT_GT(png.size(), 24u) << stem;
    EXPECT_EQ(png.substr(1, 3), "PNG") << stem;
    EXPECT_EQ(pngSize(png), std::make_pair(kPlotWidth, kPlotHeight)) << stem;
    const std::string svg = slurp(dir / (stem + ".svg"));
    EXPECT_NE(svg.find("<svg"), std::string::npos) << stem;
    EXPECT_NE(svg.find("width=\"" + std::to_string(kPlotWidth)), std::string::npos) << stem;
  }
  EXPECT_NE(slurp(dir / "line-tension-vs-time.svg").find("Line tension vs time"), std::string::npos);
  for (const auto& entry : fs::directory_iterator(dir)) EXPECT_NE(entry.path().filename().string()[0], '.');
}

TEST(Plots, AnOverlayOfTwoRunsHasTwoLabelledSeries) {
  const fs::path dir = scratch();
  std::string problem;
  ASSERT_TRUE(renderPlots(runPlots({tustinTable(Formulation::Report), tustinTable(Formulation::Consistent)}),
                          dir.string(), &problem))
      << problem;
  const std::string svg = slurp(dir / "payload-velocity-vs-time.svg");
  EXPECT_NE(svg.find("(analytic, report)"), std::string::npos);
  EXPECT_NE(svg.find("(analytic, consistent)"), std::string::npos);
}

TEST(Plots, AKeyOfLongModelNamesIsDrawnInOneColumnOnATallerCanvas) {
  // Several models named at length: gnuplot leaves the key empty when an entry outgrows its
  // column, and cuts a key wider than the canvas, so each name is drawn, shortened about an
  // ellipsis to its start and its end (where the engine is), as text of its own.
  const fs::path dir = scratch();
  PlotSpec plot{"Long names", "x (-)", "y (-)", {}};
  for (int i = 0; i < 8; ++i)
    plot.series.push_back({"model " + std::to_string(i) + " " + std::string(130, 'n') + " (simbody, consistent)", {0, 1}, {0, double(i)}});
  std::string problem;
  ASSERT_TRUE(renderPlots({plot}, dir.string(), &problem)) << problem;
  const std::string svg = slurp(dir / "long-names.svg");
  for (int i = 0; i < 8; ++i) {
    const std::size_t at = svg.find("<text>model " + std::to_string(i) + " ");
    ASSERT_NE(at, std::string::npos) << i;
    const std::string drawn = svg.substr(at + 6, svg.find("</text>", at) - at - 6);
    EXPECT_NE(drawn.find(" … "), std::string::npos) << drawn;
    EXPECT_NE(drawn.find("(simbody, consistent)"), std::string::npos) << drawn;
    EXPECT_LE(drawn.size(), 84u + 4) << drawn;  // characters, the ellipsis three bytes
  }
  const auto [width, height] = pngSize(slurp(dir / "long-names.png"));
  EXPECT_EQ(width, kPlotWidth);
  EXPECT_GT(height, kPlotHeight);
}

// Found in the shipped Monte Carlo's pictures: "simulation.activation_height" was drawn as
// "simulation.activation" with a subscript h (gnuplot's enhanced text). Keys, units and model
// names are written as they are.
TEST(Plots, TitlesAxesAndKeysAreDrawnAsWrittenUnderscoresAndCaretsIncluded) {
  const fs::path dir = scratch();
  PlotSpec plot{"Impact vs simulation.activation_height", "simulation.activation_height [ft]", "volume [in^3]", {}};
  plot.series.push_back({"model_a@b~c{d}", {0, 1}, {0, 1}});
  std::string problem;
  ASSERT_TRUE(renderPlots({plot}, dir.string(), &problem)) << problem;
  const std::string svg = slurp(dir / "impact-vs-simulation-activation-height.svg");
  for (const char* text : {"Impact vs simulation.activation_height", "simulation.activation_height [ft]",
                           "volume [in^3]", "model_a@b~c{d}"})
    EXPECT_NE(svg.find("<text>" + std::string(text) + "</text>"), std::string::npos) << text;  // one piece of drawn text
}

// Found in the shipped grid's report: both heat maps were empty frames with a colour bar (gnuplot
// drew no pm3d under `set pm3d map` and `unset surface` beside the contour's series). A map with
// values must draw a filled cell per square of its grid more than the same map without any.
TEST(Plots, AHeatMapFillsItsCells) {
  const fs::path dir = scratch();
  const auto filledPolygons = [&](const std::vector<std::vector<double>>& z, const std::string& title) {
    PlotSpec plot{title, "x (-)", "y (-)", {}};
    plot.heatMap = HeatMap{{1, 2, 3}, {10, 20, 30}, z, "z (-)", 100.0, "target"};
    std::string problem;
    EXPECT_TRUE(renderPlots({plot}, dir.string(), &problem)) << problem;
    const std::string svg = slurp(dir / (kebabCase(title) + ".svg"));
    std::size_t count = 0;
    for (std::size_t at = 0; (at = svg.find("<polygon fill = 'rgb", at)) != std::string::npos; ++at) ++count;
    return count;
  };
  const double nan = std::nan("");
  const std::size_t none = filledPolygons({{nan, nan, nan}, {nan, nan, nan}, {nan, nan, nan}}, "Empty map");
  const std::size_t full = filledPolygons({{50, 100, 150}, {60, 110, 160}, {70, 120, 170}}, "Full map");
  EXPECT_GE(full, none + 4);  // 2 x 2 squares between the 3 x 3 values
}

TEST(Plots, AnActivationStudyWithoutARobustHeightIsStillDrawnAndWritten) {
  // Found by hand: with no height keeping its band the cliff margin below the cliff the robust
  // marker's speed is infinite, the plot refused it ("non-finite value for plot y") and the
  // study wrote nothing at all.
  const auto dir = test::scratchFolder("prsls-no-robust-");
  const auto o = test::runPrsls({"activation", test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"), "--from", "13 ft", "--to",
                                 "15 ft", "--step", "1 ft", "--cliff-margin", "30 ft", "--out", (dir / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(test::slurp(dir / "out/activation.json").find("\"robust_found\": false"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "out/plots"));
  EXPECT_NE(o.out.find("no height keeps its"), std::string::npos) << o.out;
}

TEST(Plots, WithoutGnuplotSaysSoAndDrawsNothing) {
  // The process's PATH, back as it was for the tests after this one in the same process.
  struct RestorePath {
    std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
    ~RestorePath() { ::setenv("PATH", saved.c_str(), 1); }
  } restore;
  ::setenv("PATH", "/nonexistent", 1);
  const fs::path dir = scratch();
  std::string problem;
  EXPECT_FALSE(renderPlots(runPlots({tustinTable(Formulation::Report)}), dir.string(), &problem).has_value());
  EXPECT_NE(problem.find("gnuplot"), std::string::npos);
  EXPECT_EQ(problem.find('\n'), std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Report, IsOneSelfContainedPageWithInputsVersionAndCommand) {
  const fs::path dir = scratch();
  ASSERT_EQ(test::runPrsls({"run", test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"), "--plots", "--out",
                                 dir.string()}).code,
            0);
  const std::string html = slurp(dir / "report.html");
  EXPECT_NE(html.find("retractor.initial_pressure"), std::string::npos);
  EXPECT_NE(html.find(">220 psi<"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("prsls run"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);  // nothing fetched
  EXPECT_EQ(html.find("src=\"plots/"), std::string::npos);
}

TEST(Report, ListsTheExtensionKeysAScenarioSetsAndNoOthers) {
  const std::vector<std::string> friction{"retractor.sheave_efficiency", "retractor.seal_friction"};
  const std::vector<std::string> elastic{"risers.rated_load", "suspension_lines.segments", "retractor.valve_opening_time"};
  const fs::path dir = scratch();
  for (const auto& [scenario, set, unset] : {std::tuple{"friction", friction, elastic}, std::tuple{"elastic", elastic, friction}}) {
    ASSERT_EQ(test::runPrsls({"run", test::sourcePath(std::string("assets/scenarios/tustin-1994-04-20-") + scenario + ".yaml"),
                                   "--force", "--out", dir.string()}).code,
            0);
    const std::string html = slurp(dir / "report.html");
    for (const std::string& key : set) EXPECT_NE(html.find(key), std::string::npos) << scenario << ": " << key;
    for (const std::string& key : unset) EXPECT_EQ(html.find(key), std::string::npos) << scenario << ": " << key;
  }
}

/// Loads a page in headless Chromium; returns the DOM and the browser's log.
std::pair<std::string, std::string> loadInChromium(const fs::path& page) {
  const fs::path log = page.parent_path() / "chromium.log";
  const std::string command =
      "chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking "
      "--disable-component-update --disable-sync --user-data-dir=" + (page.parent_path() / "profile").string() +
      " --enable-logging=stderr --v=0 --virtual-time-budget=10000 --dump-dom file://" + page.string() + " 2>" +
      log.string();
  std::string dom;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    std::array<char, 4096> buffer;
    for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) dom.append(buffer.data(), n);
    ::pclose(pipe);
  }
  return {dom, slurp(log)};
}

TEST(Report, LoadsInHeadlessChromiumWithEveryImageDecodedAndNoConsoleErrors) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0) {
    if (std::getenv("CI")) FAIL() << "chromium is not installed (.ci/setup installs it)";
    GTEST_SKIP() << "chromium is not installed";
  }
  const fs::path dir = scratch();
  ASSERT_EQ(test::runPrsls({"compare", test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"), "--out",
                                 dir.string()}).code,
            0);
  const auto [dom, log] = loadInChromium(dir / "report.html");
  const auto at = dom.find("data-images-decoded=\"");
  ASSERT_NE(at, std::string::npos) << "the page's load handler did not run:\n" << dom.substr(0, 500);
  const std::string decoded = dom.substr(at + 21, dom.find('"', at + 21) - at - 21);
  const auto slash = decoded.find('/');
  EXPECT_EQ(decoded.substr(0, slash), decoded.substr(slash + 1)) << decoded;
  EXPECT_GT(std::stoi(decoded.substr(0, slash)), 20) << decoded;
  EXPECT_EQ(log.find("CONSOLE"), std::string::npos) << log;
}

/// The text a reader sees: the DOM without scripts, styles and tags, entities decoded.
std::string visibleText(std::string dom) {
  for (const char* element : {"script", "style"})
    for (std::size_t at; (at = dom.find(std::string("<") + element)) != std::string::npos;) {
      const std::size_t end = dom.find(std::string("</") + element + ">", at);
      dom.erase(at, end == std::string::npos ? std::string::npos : end - at + std::strlen(element) + 3);
    }
  std::string text;
  bool inTag = false;
  for (char c : dom) {
    if (c == '<') inTag = true;
    if (!inTag) text += c;
    if (c == '>') {
      inTag = false;
      text += ' ';
    }
  }
  for (const auto& [entity, character] : {std::pair{"&amp;", "&"}, {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}})
    for (std::size_t at; (at = text.find(entity)) != std::string::npos;) text.replace(at, std::strlen(entity), character);
  return text;
}

/// Numbers in `text` written with more than `limit` significant digits (paths and the command
/// line, in the footer, excepted).
std::vector<std::string> overPrecise(const std::string& text, int limit) {
  std::vector<std::string> found;
  for (std::size_t i = 0; i < text.size();) {
    if (!std::isdigit(static_cast<unsigned char>(text[i])) || (i > 0 && (std::isalnum(static_cast<unsigned char>(text[i - 1])) ||
                                                                         text[i - 1] == '/' || text[i - 1] == '-' || text[i - 1] == '_'))) {
      ++i;
      continue;
    }
    std::size_t j = i;
    int digits = 0;
    bool leading = true;
    while (j < text.size() && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '.')) {
      if (text[j] != '.') {
        if (text[j] != '0') leading = false;
        if (!leading) ++digits;
      }
      ++j;
    }
    if (digits > limit && (j >= text.size() || text[j] != '/')) found.push_back(text.substr(i, j - i));
    i = j;
  }
  return found;
}

/// The cells of the report table row labelled `label`.
std::vector<std::string> rowCells(const std::string& html, const std::string& label) {
  std::vector<std::string> cells;
  const auto row = html.find(label + "</td>");
  if (row == std::string::npos) return cells;
  const auto end = html.find("</tr>", row);
  for (auto at = html.find("<td", row); at < end; at = html.find("<td", at + 1)) {
    const auto open = html.find('>', at) + 1;
    cells.push_back(html.substr(open, html.find("</td>", open) - open));
  }
  return cells;
}

/// The report.html of a sweep over `base` (a path in the source tree) with `plan` (the sweep
/// file's lines after its base), run on two threads in a scratch folder of its own.
std::string sweepReport(const std::string& name, const std::string& base, const std::string& plan) {
  const fs::path dir = scratch() / name;
  fs::create_directories(dir);
  std::ofstream(dir / "sweep.yaml") << "base: " << test::sourcePath(base) << "\n" << plan;
  const auto o = test::runPrsls({"sweep", (dir / "sweep.yaml").string(), "--out", (dir / "out").string(), "--threads", "2"});
  EXPECT_EQ(o.code, 0) << o.err;
  return test::slurp(dir / "out" / "report.html");
}

// Found in the shipped Monte Carlo's report: the line tension at valve opening, the same in
// every case but for round-off, had a standard deviation of "2.364e-14" lbf.
TEST(Report, ASpreadOfRoundOffIsShownAsZero) {
  const std::string html = sweepReport("round-off", "assets/scenarios/tustin-1994-04-20.yaml",
                                       "monte_carlo:\n  samples: 12\n  seed: 3\n  vary:\n"
                                       "    parachute.drag_coefficient: {normal: [0.75, 0.0375]}\n");
  const auto constant = rowCells(html, "line tension at valve opening (lbf)");
  const auto varying = rowCells(html, "terminal velocity (in/s)");
  ASSERT_EQ(constant.size(), 8u);  // cases, mean, std, min, percentiles, max
  ASSERT_EQ(varying.size(), 8u);
  EXPECT_EQ(constant[2], "0");
  EXPECT_NE(varying[2], "0");
}

TEST(Report, OrdinalsAreEnglish) {
  EXPECT_EQ(ordinal(1), "1st");
  EXPECT_EQ(ordinal(2), "2nd");
  EXPECT_EQ(ordinal(3), "3rd");
  EXPECT_EQ(ordinal(4), "4th");
  EXPECT_EQ(ordinal(11), "11th");
  EXPECT_EQ(ordinal(12), "12th");
  EXPECT_EQ(ordinal(13), "13th");
  EXPECT_EQ(ordinal(22), "22nd");
  EXPECT_EQ(ordinal(101), "101st");
  EXPECT_EQ(ordinal(112), "112th");
}

// Found in a 40,000-case Monte Carlo's report: its scatter plots showed every 3rd case (the
// stride is the cases over the 20,000 dots at most, plus one) and the caption said "every 2th
// case", the cases over the dots shown, with an English slip.
TEST(Report, AScatterOfEveryKthCaseSaysWhichK) {
  const std::string html = sweepReport("every-kth", "tests/data/tustin-adaptive.yaml",
                                       "monte_carlo:\n  samples: 20001\n  seed: 3\n  vary:\n"
                                       "    simulation.activation_height: {uniform: [10 ft, 16 ft]}\n");
  EXPECT_NE(html.find("simulation.activation_height [ft] (every 2nd case)"), std::string::npos);
  EXPECT_EQ(html.find("th case"), std::string::npos);
}

TEST(ReportText, OverPreciseNumbersAreFoundAndPathsSpared) {
  const auto found = overPrecise(visibleText("<p>peak <b>107.87663545772078</b> lbf</p><script>var x=1.23456789012;</script>"
                                             "<p>/tmp/run-123456789012/a, 83.19 in/s, 0.000012345 s</p>"),
                                 8);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0], "107.87663545772078");
}

struct ReportCase {
  const char* name;
  std::vector<std::string> arguments;  ///< after the command, before --out
  bool figures;
};

class EveryReport : public ::testing::TestWithParam<ReportCase> {};

// What the issue asks of every report: a headline, no "null", no number with more than 8
// significant digits, every image decoded, no console errors; and a screenshot, for a person.
TEST_P(EveryReport, ReadsCleanlyInHeadlessChromium) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0) {
    if (std::getenv("CI")) FAIL() << "chromium is not installed (.ci/setup installs it)";
    GTEST_SKIP() << "chromium is not installed";
  }
  const ReportCase& c = GetParam();
  const fs::path dir = scratch() / c.name;
  std::vector<std::string> arguments = c.arguments;
  for (std::string& a : arguments)
    if (a.rfind("assets/", 0) == 0) a = test::sourcePath(a);
  arguments.insert(arguments.end(), {"--out", (dir / "out").string()});
  const auto o = test::runPrsls(arguments);
  ASSERT_EQ(o.code, 0) << o.err;
  const auto [dom, log] = loadInChromium(dir / "out" / "report.html");
  EXPECT_NE(dom.find("class=\"headline\""), std::string::npos) << c.name;
  const std::string text = visibleText(dom.substr(0, dom.find("<footer")));
  EXPECT_EQ(text.find("null"), std::string::npos) << c.name << ": " << text.substr(text.find("null") - std::min<std::size_t>(text.find("null"), 80), 160);
  const auto numbers = overPrecise(text, 8);
  EXPECT_TRUE(numbers.empty()) << c.name << ": " << numbers.size() << " numbers such as " << (numbers.empty() ? "" : numbers[0]);
  const auto at = dom.find("data-images-decoded=\"");
  if (c.figures) {
    ASSERT_NE(at, std::string::npos) << c.name;
    const std::string decoded = dom.substr(at + 21, dom.find('"', at + 21) - at - 21);
    const auto slash = decoded.find('/');
    EXPECT_EQ(decoded.substr(0, slash), decoded.substr(slash + 1)) << c.name << ": " << decoded;
    EXPECT_GT(std::stoi(decoded.substr(0, slash)), 0) << c.name;
  }
  EXPECT_EQ(log.find("CONSOLE"), std::string::npos) << c.name << ": " << log;
  const std::string shot = "chromium --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir=" +
                           (dir / "profile").string() + " --window-size=1200,1600 --screenshot=" +
                           (dir / "screenshot.png").string() + " file://" + (dir / "out" / "report.html").string() +
                           " >/dev/null 2>&1";
  EXPECT_EQ(std::system(shot.c_str()), 0);
  EXPECT_GT(fs::file_size(dir / "screenshot.png"), 10000u) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    Commands, EveryReport,
    ::testing::Values(
        ReportCase{"run", {"run", "assets/scenarios/tustin-1994-04-20.yaml", "--plots"}, true},
        ReportCase{"compare", {"compare", "assets/scenarios/tustin-1994-04-20.yaml"}, true},
        ReportCase{"activation", {"activation", "assets/scenarios/tustin-1994-04-20.yaml"}, true},
        ReportCase{"validate",
                   {"validate", "assets/scenarios/tustin-1994-04-20.yaml", "assets/reference/tustin-1994-04-20-measured.yaml"},
                   true},
        ReportCase{"design", {"design", "assets/scenarios/tustin-1994-04-20.yaml", "--target-speed", "10 ft/s"}, false},
        ReportCase{"sweep", {"sweep", "assets/sweeps/tustin-pressure-weight-grid.yaml"}, true}),
    [](const ::testing::TestParamInfo<ReportCase>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace prsls
