#include <gtest/gtest.h>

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
  const auto plots = runPlots({tustinTable(Formulation::Seed)});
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
  const auto stems = renderPlots(runPlots({tustinTable(Formulation::Seed)}), dir.string(), &problem);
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
  ASSERT_TRUE(renderPlots(runPlots({tustinTable(Formulation::Seed), tustinTable(Formulation::Consistent)}),
                          dir.string(), &problem))
      << problem;
  const std::string svg = slurp(dir / "payload-velocity-vs-time.svg");
  EXPECT_NE(svg.find("(analytic, seed)"), std::string::npos);
  EXPECT_NE(svg.find("(analytic, consistent)"), std::string::npos);
}

TEST(Plots, AKeyOfLongModelNamesIsDrawnInOneColumnOnATallerCanvas) {
  // Several models named at length: gnuplot leaves the key empty when an entry outgrows its
  // column, so each name must appear as drawn text, not only as the series' SVG title.
  const fs::path dir = scratch();
  PlotSpec plot{"Long names", "x (-)", "y (-)", {}};
  for (int i = 0; i < 8; ++i)
    plot.series.push_back({"model " + std::to_string(i) + std::string(130, 'n'), {0, 1}, {0, double(i)}});
  std::string problem;
  ASSERT_TRUE(renderPlots({plot}, dir.string(), &problem)) << problem;
  const std::string svg = slurp(dir / "long-names.svg");
  for (int i = 0; i < 8; ++i)
    EXPECT_NE(svg.find(">model " + std::to_string(i) + std::string(130, 'n') + "</tspan>"), std::string::npos) << i;
  const auto [width, height] = pngSize(slurp(dir / "long-names.png"));
  EXPECT_EQ(width, kPlotWidth);
  EXPECT_GT(height, kPlotHeight);
}

TEST(Plots, WithoutGnuplotSaysSoAndDrawsNothing) {
  ::setenv("PATH", "/nonexistent", 1);
  const fs::path dir = scratch();
  std::string problem;
  EXPECT_FALSE(renderPlots(runPlots({tustinTable(Formulation::Seed)}), dir.string(), &problem).has_value());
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

}  // namespace
}  // namespace prsls
