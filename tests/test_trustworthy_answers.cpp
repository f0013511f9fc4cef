// Answers an engineer can trust: what a new user's questions found wrong (a design search that
// missed a band, zero margins at the wrong end, heat maps that averaged neighbours, outcomes
// that called a hover soft, units that meant inches here and feet there, messages comparing
// the wrong things) and the behaviour that replaced it.

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "design_space.hpp"
#include "prsls/output/plots.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/sweep/case_study.hpp"
#include "prsls/sweep/design.hpp"
#include "prsls/sweep/sweep_plan.hpp"
#include "prsls/engines/run_engine.hpp"
#include "prsls/touchdown/trigger.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;
using test::Outcome;
using test::slurp;

Outcome prsls(const std::vector<std::string>& args) { return test::runPrsls(args); }
fs::path scratch() { return test::scratchFolder("prsls-trust-"); }
std::string tustinPath() { return test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"); }
void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// ---------------------------------------------------------------------------------------------
// The design search against a brute-force scan of the same key, over the design space.

/// A scenario file's text for a drawn retractor, in engineering units (the consistent formulation
/// on the adaptive scheme: a trade study's).
std::string scenarioText(const Scenario& s) {
  using units::Dimension;
  using units::fromSI;
  std::ostringstream text;
  text.precision(17);
  text << "name: " << s.name << "\nretractor:\n  initial_pressure: " << fromSI(s.retractor.initialGaugePressure, "psi", Dimension::Pressure)
       << " psi\n  tank_volume: " << fromSI(s.retractor.tankVolume, "in^3", Dimension::Volume)
       << " in^3\n  piston_radius: " << fromSI(s.retractor.pistonRadius, "in", Dimension::Length)
       << " in\n  stroke: " << fromSI(s.retractor.stroke, "in", Dimension::Length)
       << " in\n  mechanical_advantage: " << s.retractor.mechanicalAdvantage
       << "\n  piston_weight: " << fromSI(s.retractor.pistonWeight, "lbf", Dimension::Force)
       << " lbf\npayload:\n  weight: " << fromSI(s.payload.suspendedWeight, "lbf", Dimension::Force)
       << " lbf\nparachute:\n  diameter: " << fromSI(s.parachute.diameter, "ft", Dimension::Length)
       << " ft\n  drag_coefficient: " << s.parachute.dragCoefficient << "\ngas:\n  process: "
       << toString(s.gas.process) << (s.gas.process == GasProcess::Adiabatic ? "\n  specific_heat_ratio: 1.4" : "")
       << "\nsimulation:\n  max_time: 10 s\n  formulation: consistent\n  scheme: adaptive\n";
  return text.str();
}

struct Scan {
  std::vector<double> values;
  std::vector<char> lands;
  std::vector<double> margins;  ///< m/s
};

/// The brute force: every value `resolution` apart, judged by the activation study alone (its
/// robust height within ±E, the band a foot below the cliff, at or under the target).
Scan bruteForce(const YAML::Node& base, const std::string& file, double lo, double hi, double resolution,
                const DesignRequest& request) {
  Scan scan;
  const long n = static_cast<long>(std::ceil((hi - lo) / resolution - 1e-9));
  for (long i = 0; i <= n; ++i) {
    const double value = std::min(hi, lo + static_cast<double>(i) * resolution);
    YAML::Node document = YAML::Clone(base);
    document["retractor"]["initial_pressure"] = std::to_string(value) + " psi";
    bool lands = false;
    double margin = -std::numeric_limits<double>::infinity();
    try {
      const Scenario scenario = scenarioFromYaml(document, file, ".");
      const CaseDescent descent = caseDescent(Engine::Analytic, scenario);
      const Summary run = summarize(descent.run, request.targetSpeed);
      const auto study =
          activationStudyOf(descent, {request.altimeterError, request.targetSpeed, request.cliffMargin, std::nullopt});
      if (study && study->robustFound && !(run.stall && !run.fullStroke) && !run.payloadThrownUpward) {
        margin = request.targetSpeed - study->robust.speed;
        lands = margin >= 0;
      }
    } catch (const InputError&) {
    }
    scan.values.push_back(value);
    scan.lands.push_back(lands);
    scan.margins.push_back(margin);
  }
  return scan;
}

TEST(DesignSearch, FindsEveryBandTheBruteForceScanFindsWithItsEdgesAndItsBestMargin) {
  constexpr int kDesigns = 54;
  int withBands = 0, withoutBands = 0;
  for (int i = 0; i < kDesigns; ++i) {
    const test::RetractorDraw draw = test::plausibleRetractor(20261218, i);
    const std::string file = "draw-" + std::to_string(i) + ".yaml";
    const YAML::Node base = YAML::Load(scenarioText(draw.scenario));
    const double psi = units::fromSI(draw.scenario.retractor.initialGaugePressure, "psi", units::Dimension::Pressure);
    DesignRequest request;
    request.targetSpeed = 10 * 0.3048;
    request.altimeterError = (i % 3) * 0.3048;  // 0, 1 and 2 ft
    request.engine = "analytic";
    request.range = std::make_pair(psi / 2, std::min(3 * psi, 9999.0));
    const double resolution = (request.range->second - request.range->first) / 200;
    request.resolution = resolution;
    const std::string what = "draw " + std::to_string(i);
    const DesignAnswer answer = designFor(base, file, ".", request);
    const Scan scan = bruteForce(base, file, request.range->first, request.range->second, resolution, request);
    const bool scanLands = std::any_of(scan.lands.begin(), scan.lands.end(), [](char l) { return l != 0; });
    ASSERT_EQ(scanLands, answer.value.has_value()) << what;
    if (!scanLands) {
      ++withoutBands;
      continue;
    }
    ++withBands;
    // Every band of the scan is one of the design's, its edges to the resolution.
    for (std::size_t k = 0; k < scan.values.size(); ++k) {
      if (!scan.lands[k]) continue;
      std::size_t j = k;
      while (j + 1 < scan.values.size() && scan.lands[j + 1]) ++j;
      const double from = scan.values[k], to = scan.values[j];
      const bool matched = std::any_of(answer.bands.begin(), answer.bands.end(), [&](const auto& band) {
        return std::abs(band.first - from) <= resolution + 1e-9 && std::abs(band.second - to) <= resolution + 1e-9;
      });
      EXPECT_TRUE(matched) << what << ": the scan's band " << from << " to " << to << " psi";
      k = j;
    }
    // The design's value lands, and its margin is the scan's best to a resolution's change of it.
    ASSERT_TRUE(answer.study.has_value()) << what;
    EXPECT_LE(answer.study->robust.speed, request.targetSpeed) << what;
    double best = -std::numeric_limits<double>::infinity(), step = 0;
    for (std::size_t k = 0; k < scan.values.size(); ++k) {
      if (!scan.lands[k]) continue;
      best = std::max(best, scan.margins[k]);
      for (std::size_t n : {k - 1, k + 1})
        if (n < scan.values.size() && scan.lands[n]) step = std::max(step, std::abs(scan.margins[n] - scan.margins[k]));
    }
    EXPECT_GE(answer.study->speedMargin, best - step - 1e-9) << what;
    EXPECT_LE(answer.study->speedMargin, best + step + 1e-9) << what;
    EXPECT_GE(*answer.study->cliffMargin, request.cliffMargin - 1e-9) << what;
  }
  EXPECT_GE(withBands, 20);
  EXPECT_GE(withoutBands, 1);
}

// Item 1: a band of about 260 psi lay between two of the old search's 17 values, 470 psi apart,
// and the answer was "nothing lands". A 1500 lbf cargo on a 60 ft canopy, ±2 ft, 500–8000 psi.
TEST(DesignSearch, TheNarrowBandTheOldSearchMissedIsFound) {
  const fs::path dir = scratch();
  const Outcome o = prsls({"design", test::sourcePath("assets/scenarios/cargo-1500lbf.yaml"), "--target-speed", "10 ft/s",
                           "--altimeter-error", "2 ft", "--cliff-margin", "0", "--range", "500 psi", "8000 psi", "--out",
                           (dir / "d").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const auto j = nlohmann::json::parse(slurp(dir / "d/design.json"));
  ASSERT_EQ(j["found"], true) << o.out;
  ASSERT_GE(j["bands"].size(), 1u);
  const double from = j["bands"][0]["from"], to = j["bands"][0]["to"];
  EXPECT_NEAR(from, 1490, 15);
  EXPECT_NEAR(to, 1720, 40);
  EXPECT_GT(static_cast<double>(j["value"]), from);
  EXPECT_LT(static_cast<double>(j["value"]), to);
  EXPECT_NE(o.out.find("speed margin"), std::string::npos) << o.out;
}

// Item 2: the payload weight's design returned the smallest payload (33.7 lbf); a user sizing a
// retractor wants the largest it soft-lands.
TEST(DesignSearch, APayloadWeightIsDesignedForTheLargestThatLands) {
  const std::string file = tustinPath();
  DesignRequest request;
  request.key = "payload.weight";
  request.targetSpeed = 10 * 0.3048;
  request.engine = "analytic";
  const DesignAnswer answer = designFor(YAML::LoadFile(file), file, test::sourcePath("assets/scenarios"), request);
  ASSERT_TRUE(answer.value.has_value());
  EXPECT_EQ(answer.criterion, DesignCriterion::Largest);
  EXPECT_NEAR(*answer.value, answer.bands.back().second, answer.resolution);
  EXPECT_GT(*answer.value, 62.5);  // Tustin's own 62.5 lbf lands with room to spare
}

TEST(DesignSearch, AMinimumProbabilityKeepsOnlyValuesWhoseSensorSoftLandsThatShare) {
  const std::string file = test::sourcePath("assets/scenarios/tustin-1994-04-20-altimeter.yaml");
  DesignRequest request;
  request.targetSpeed = 8 * 0.3048;
  request.altimeterError = 0.3048;
  request.range = std::make_pair(150.0, 350.0);
  request.resolution = 4;
  request.minProbability = 0.95;
  request.triggerDraws = 80;
  const DesignAnswer answer = designFor(YAML::LoadFile(file), file, test::sourcePath("assets/scenarios"), request);
  ASSERT_TRUE(answer.value && answer.trigger);
  EXPECT_GE(answer.trigger->probability, 0.95);
  bool filtered = false;  // a value soft at its robust height that lands too seldom with the sensor
  for (const DesignEvaluation& e : answer.tried) {
    if (!e.trigger) continue;
    EXPECT_EQ(e.lands, e.trigger->probability >= 0.95 && e.worstImpact <= request.targetSpeed) << e.value << ": " << e.verdict;
    filtered = filtered || e.verdict.rfind("too seldom soft", 0) == 0;
  }
  EXPECT_TRUE(filtered);
  // The chosen value's share, every draw run on its own at the chosen setting.
  YAML::Node designed = YAML::Clone(answer.scenario);
  Scenario s = scenarioFromYaml(designed, file, test::sourcePath("assets/scenarios"));
  s.trigger.threshold = answer.trigger->setting;
  const double vt = runEngine(Engine::Analytic, pastAnyGround(s)).terminalVelocity;
  long soft = 0;
  for (long d = 0; d < request.triggerDraws; ++d) {
    Scenario own = s;
    const TriggerFiring firing = fireTrigger(s, vt, static_cast<std::uint64_t>(d));
    own.trigger.sensor = TriggerSensor::Ideal;
    own.simulation.activationHeight = firing.openingHeight;
    const RunResult run = runEngine(Engine::Analytic, own);
    soft += run.impact && run.impact->speed <= request.targetSpeed;
  }
  EXPECT_EQ(soft, answer.trigger->soft);
  // Asked for more than any value reaches: no value, and the most probable one reported.
  request.minProbability = 0.999;
  request.targetSpeed = 6 * 0.3048;
  const DesignAnswer unreachable = designFor(YAML::LoadFile(file), file, test::sourcePath("assets/scenarios"), request);
  EXPECT_FALSE(unreachable.value.has_value());
  ASSERT_TRUE(unreachable.nearest && unreachable.nearest->trigger);
  for (const DesignEvaluation& e : unreachable.tried) {
    if (!e.trigger) continue;
    EXPECT_LE(e.trigger->probability, unreachable.nearest->trigger->probability);
  }
}

TEST(DesignSearch, TheDesignedScenarioOfASensorsScenarioRunsAsWritten) {
  // Found writing the minimum probability: design.yaml set simulation.activation_height beside
  // the scenario's altimeter, and the loader refuses that pair. With a probability asked the
  // altimeter is set; without, the ideal trigger fires at the robust height.
  const fs::path dir = scratch();
  const std::string file = test::sourcePath("assets/scenarios/tustin-1994-04-20-altimeter.yaml");
  for (const bool probable : {false, true}) {
    std::vector<std::string> args = {"design", file, "--target-speed", "8 ft/s", "--resolution", "8", "--out",
                                     (dir / (probable ? "p" : "h")).string()};
    if (probable) args.insert(args.end(), {"--min-probability", "0.9", "--trigger-draws", "40"});
    const test::Outcome designed = test::runPrsls(args);
    ASSERT_EQ(designed.code, 0) << designed.err;
    const std::string yaml = test::slurp(dir / (probable ? "p" : "h") / "design.yaml");
    EXPECT_EQ(yaml.find("activation_height") != std::string::npos, !probable) << yaml;
    EXPECT_EQ(yaml.find("threshold") != std::string::npos, probable) << yaml;
    const test::Outcome ran = test::runPrsls({"run", (dir / (probable ? "p" : "h") / "design.yaml").string(), "--out",
                                               (dir / (probable ? "pr" : "hr")).string()});
    EXPECT_EQ(ran.code, 0) << ran.err;
  }
}

// Item 7: 7000 psi "does not land (no full stroke)" though it reaches full stroke in 0.4 s: it
// throws the payload upward, and the table says so; where the listing's own iteration gives up
// (its canopy fixed point at such a pressure), the table says that, not "no full stroke".
TEST(DesignSearch, AnOverPressuredValueIsNamedThrownUpward) {
  const std::string file = tustinPath();
  DesignRequest request;
  request.targetSpeed = 10 * 0.3048;
  request.range = std::make_pair(6900.0, 7000.0);
  request.resolution = 50;
  request.scheme = Scheme::Adaptive;
  DesignAnswer answer = designFor(YAML::LoadFile(file), file, test::sourcePath("assets/scenarios"), request);
  ASSERT_FALSE(answer.tried.empty());
  for (const DesignEvaluation& e : answer.tried) EXPECT_EQ(e.verdict.rfind("thrown upward", 0), 0u) << e.verdict;
  request.scheme.reset();  // Tustin's listing scheme
  answer = designFor(YAML::LoadFile(file), file, test::sourcePath("assets/scenarios"), request);
  for (const DesignEvaluation& e : answer.tried) EXPECT_NE(e.verdict.find("iteration limit"), std::string::npos) << e.verdict;
}

// ---------------------------------------------------------------------------------------------
// Heat maps of cases (item 3): each cell at its case's values, in that case's colour.

/// RGB pixels of an 8-bit RGB or RGBA PNG, decoded with zlib (filters 0–4).
struct Picture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes a pixel, rows top first
  unsigned at(int x, int y) const {
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
    return (unsigned{rgb[i]} << 16) | (unsigned{rgb[i + 1]} << 8) | rgb[i + 2];
  }
};

Picture decodePng(const std::string& bytes) {
  Picture p;
  const auto u32 = [&](std::size_t i) {
    return (std::uint32_t{static_cast<std::uint8_t>(bytes[i])} << 24) | (std::uint32_t{static_cast<std::uint8_t>(bytes[i + 1])} << 16) |
           (std::uint32_t{static_cast<std::uint8_t>(bytes[i + 2])} << 8) | std::uint32_t{static_cast<std::uint8_t>(bytes[i + 3])};
  };
  std::string idat;
  int channels = 3;
  for (std::size_t i = 8; i + 8 <= bytes.size();) {
    const std::uint32_t length = u32(i);
    const std::string type = bytes.substr(i + 4, 4);
    if (type == "IHDR") {
      p.width = static_cast<int>(u32(i + 8));
      p.height = static_cast<int>(u32(i + 12));
      channels = bytes[i + 17] == 6 ? 4 : 3;
    } else if (type == "IDAT") {
      idat += bytes.substr(i + 8, length);
    }
    i += 12 + length;
  }
  const std::size_t stride = static_cast<std::size_t>(p.width) * static_cast<std::size_t>(channels);
  std::vector<std::uint8_t> raw((stride + 1) * static_cast<std::size_t>(p.height));
  uLongf size = static_cast<uLongf>(raw.size());
  if (uncompress(raw.data(), &size, reinterpret_cast<const Bytef*>(idat.data()), static_cast<uLong>(idat.size())) != Z_OK)
    return {};
  std::vector<std::uint8_t> pixels(stride * static_cast<std::size_t>(p.height));
  for (int y = 0; y < p.height; ++y) {
    const std::uint8_t filter = raw[static_cast<std::size_t>(y) * (stride + 1)];
    const std::uint8_t* line = &raw[static_cast<std::size_t>(y) * (stride + 1) + 1];
    std::uint8_t* out = &pixels[static_cast<std::size_t>(y) * stride];
    const std::uint8_t* up = y > 0 ? out - stride : nullptr;
    for (std::size_t x = 0; x < stride; ++x) {
      const int a = x >= static_cast<std::size_t>(channels) ? out[x - static_cast<std::size_t>(channels)] : 0;
      const int b = up ? up[x] : 0;
      const int c = up && x >= static_cast<std::size_t>(channels) ? up[x - static_cast<std::size_t>(channels)] : 0;
      int predicted = 0;
      switch (filter) {
        case 1: predicted = a; break;
        case 2: predicted = b; break;
        case 3: predicted = (a + b) / 2; break;
        case 4: {
          const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
          predicted = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
          break;
        }
        default: break;
      }
      out[x] = static_cast<std::uint8_t>(line[x] + predicted);
    }
  }
  for (std::size_t i = 0; i < pixels.size(); i += static_cast<std::size_t>(channels))
    p.rgb.insert(p.rgb.end(), pixels.begin() + static_cast<long>(i), pixels.begin() + static_cast<long>(i) + 3);
  return p;
}

TEST(HeatMap, ThePixelAtEachCellsCentreHasThatCasesColour) {
  const fs::path dir = scratch();
  // Uneven spacing, a value on each side of the target, and a stalled case.
  HeatMap map{{40, 50, 80}, {160, 200, 220}, {{81, 95, 120}, {130, 160, 210}, {60, std::nan(""), 100}}, "speed (in/s)",
              120.0, "target 120"};
  map.category = {{"", "", ""}, {"", "", ""}, {"", "stalled", ""}};
  PlotSpec plot{"Three by three", "weight (lbf)", "pressure (psi)", {}};
  plot.heatMap = map;
  std::string problem;
  ASSERT_TRUE(renderPlots({plot}, dir.string(), &problem)) << problem;
  const Picture picture = decodePng(slurp(dir / "three-by-three.png"));
  ASSERT_EQ(picture.width, kPlotWidth);
  // The cells' edges: half way to each neighbour, as far beyond the outer values.
  const double x0 = 40 - 5, x1 = 80 + 15, y0 = 160 - 20, y1 = 220 + 10;
  for (std::size_t j = 0; j < 3; ++j)
    for (std::size_t i = 0; i < 3; ++i) {
      const double fx = kHeatMapLeft + (kHeatMapRight - kHeatMapLeft) * (map.x[i] - x0) / (x1 - x0);
      const double fy = kHeatMapBottom + (kHeatMapTop - kHeatMapBottom) * (map.y[j] - y0) / (y1 - y0);
      const int px = static_cast<int>(fx * picture.width), py = static_cast<int>((1 - fy) * picture.height);
      const unsigned expected = std::isfinite(map.z[j][i]) ? heatMapColour(map, map.z[j][i]) : categoryColour("stalled");
      const unsigned got = picture.at(px, py);
      for (int shift : {16, 8, 0})
        EXPECT_NEAR(static_cast<int>((got >> shift) & 0xff), static_cast<int>((expected >> shift) & 0xff), 2)
            << "cell (" << i << ", " << j << ") at pixel " << px << ", " << py << std::hex << ": got " << got << ", expected " << expected;
    }
  // White is the target exactly: the palette is centred on it.
  EXPECT_EQ(heatMapColour(map, 120), kHeatMapCentre);
}

// ---------------------------------------------------------------------------------------------
// Outcomes (item 5).

TEST(Outcomes, AGridsHeadlineCountsDesignsByOutcomeWithoutAnInterval) {
  const fs::path dir = scratch();
  const Outcome o = prsls({"sweep", test::sourcePath("assets/sweeps/tustin-pressure-weight-grid.yaml"), "--out",
                           (dir / "grid").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("of 48 designs: "), std::string::npos) << o.out;
  EXPECT_NE(o.out.find(" stalled"), std::string::npos) << o.out;
  EXPECT_EQ(o.out.find("95 % CI"), std::string::npos) << o.out;
  const auto j = nlohmann::json::parse(slurp(dir / "grid/sweep.json"));
  long total = 0;
  for (const auto& [name, count] : j["outcomes"].items()) total += count.get<long>();
  EXPECT_EQ(total, 48);
}

TEST(Outcomes, AKnifeEdgeHoverIsNoSoftLanding) {
  // Over-pressure stops the payload dead near the ground: the old optimum was a landing at
  // 0.09 in/s after hanging in the last foot, which the canopy would drift and drop.
  Scenario s = test::tustin();
  s.simulation.formulation = Formulation::Consistent;
  s.simulation.scheme = Scheme::Adaptive;
  s.retractor.initialGaugePressure = 300 * 6894.757293168361;
  s.payload.suspendedWeight = 62.5 * 4.4482216152605;
  const auto study = activationStudyOf(Engine::Analytic, s, {0.3048, 10 * 0.3048, 0.3048, {}});
  ASSERT_TRUE(study.has_value());
  bool anyHover = false;
  for (const ImpactPoint& p : study->grid) anyHover = anyHover || p.hover;
  EXPECT_FALSE(study->optimal.hover);
  if (anyHover) {
    for (const auto& [lo, hi] : study->window)
      for (const ImpactPoint& p : study->grid) {
        if (p.activationHeight >= lo && p.activationHeight <= hi) {
          EXPECT_FALSE(p.hover) << p.activationHeight;
        }
      }
  }
  EXPECT_EQ(toString(landingOutcome(false, false, 0.002, 0.8, 3.048)), std::string("hover"));
  EXPECT_EQ(toString(landingOutcome(false, false, 0.002, 0.2, 3.048)), std::string("soft"));
}

// Item 13: a run without a ground said its least speed was "at or under the 10 ft/s goal".
TEST(Outcomes, ARunWithoutAGroundIsNotJudgedAgainstTheGoal) {
  const fs::path dir = scratch();
  const Outcome o = prsls({"run", tustinPath(), "--out", (dir / "r").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string html = slurp(dir / "r/report.html");
  EXPECT_EQ(html.find("at or under the 10 ft/s goal"), std::string::npos);
  EXPECT_NE(html.find("not_landed"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "r/summary.json"))["outcome"], "not_landed");
}

// ---------------------------------------------------------------------------------------------
// One rule for bare numbers (item 6).

TEST(BareNumbers, AHeightIsInFeetWhereverItIsGiven) {
  const fs::path dir = scratch();
  const Outcome o = prsls({"activation", tustinPath(), "--from", "14", "--to", "15", "--step", "1 in", "--no-plots", "--out",
                           (dir / "a").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.err.find("--from 14 is 14 ft"), std::string::npos) << o.err;
  const auto j = nlohmann::json::parse(slurp(dir / "a/activation.json"));
  EXPECT_NEAR(static_cast<double>(j["from_in"]), 168, 1e-9);
}

TEST(BareNumbers, AMixedUnitLawIsConverted) {
  const fs::path dir = scratch();
  write(dir / "s.yaml", "base: " + tustinPath() +
                            "\nmonte_carlo:\n  samples: 10\n  vary:\n    simulation.activation_height: {uniform: [164.3 in, 15 ft]}\n");
  const SweepPlan plan = loadSweepPlan((dir / "s.yaml").string());
  ASSERT_EQ(plan.random.size(), 1u);
  EXPECT_EQ(plan.random[0].unit, "in");
  EXPECT_NEAR(plan.random[0].b, 180, 1e-9);
}

TEST(BareNumbers, AModelAttributeTakesAUnit) {
  const fs::path dir = scratch();
  std::string model = slurp(test::sourcePath("models/payload-pod.urdf"));
  model = std::regex_replace(model, std::regex("stiffness=\"2000\" damping=\"20\""),
                             "stiffness=\"11.42 lbf/in\" damping=\"0.1142 lbf.s/in\"");
  write(dir / "pod.urdf", model);
  std::string scenario = slurp(test::sourcePath("assets/scenarios/tustin-1994-04-20-pod.yaml"));
  scenario = std::regex_replace(scenario, std::regex("model: [^\n]*"), "model: " + (dir / "pod.urdf").string());
  write(dir / "pod.yaml", scenario);
  const Outcome withUnits = prsls({"run", (dir / "pod.yaml").string(), "--out", (dir / "u").string()});
  ASSERT_EQ(withUnits.code, 0) << withUnits.err;
  const Outcome bare = prsls({"run", test::sourcePath("assets/scenarios/tustin-1994-04-20-pod.yaml"), "--out", (dir / "b").string()});
  ASSERT_EQ(bare.code, 0) << bare.err;
  // 11.42 lbf/in is 1999.95 N/m: within 3e-5 of the bare 2000 N/m, and so the runs.
  const double a = nlohmann::json::parse(slurp(dir / "u/summary.json"))["min_payload_speed_in_s"];
  const double b = nlohmann::json::parse(slurp(dir / "b/summary.json"))["min_payload_speed_in_s"];
  EXPECT_NEAR(a, b, 1e-4 * b);
}

// ---------------------------------------------------------------------------------------------
// Messages (item 7).

TEST(Messages, AStallComparesTheGasWithWhatHoldsThePistonBack) {
  const fs::path dir = scratch();
  std::string text = std::regex_replace(slurp(tustinPath()), std::regex("initial_pressure: 220 psi"), "initial_pressure: 40 psi");
  write(dir / "weak.yaml", text);
  const Outcome o = prsls({"run", (dir / "weak.yaml").string(), "--out", (dir / "r").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  // 40 psi on a 1.25 in piston: 196.3 lbf, against 10 × 62.5 lbf + 1 lbf.
  EXPECT_NE(o.out.find("the gas pushes the piston with 196.3 lbf there, against 626.0 lbf holding it back"), std::string::npos)
      << o.out;
}

// ---------------------------------------------------------------------------------------------
// Sweeps that say how to run (item 8).

TEST(SweepOptions, TheCommandLineSetsFormulationSchemeAndAltimeterErrorAndTheyAreInThePlan) {
  const fs::path dir = scratch();
  write(dir / "s.yaml", "base: " + tustinPath() + "\ngrid:\n  retractor.initial_pressure: [200 psi, 220 psi]\n");
  const Outcome o = prsls({"sweep", (dir / "s.yaml").string(), "--formulation", "consistent", "--scheme", "adaptive",
                           "--altimeter-error", "2", "--out", (dir / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("consistent formulation"), std::string::npos) << o.out;
  const std::string csv = slurp(dir / "out/sweep.csv");
  EXPECT_NE(csv.find(",consistent,"), std::string::npos);
  EXPECT_NE(slurp(dir / "out/report.html").find("±2 ft of altimeter error"), std::string::npos);
}

TEST(SweepOptions, WordsAreSweepValues) {
  const fs::path dir = scratch();
  const SweepPlan plan = loadSweepPlan(
      (write(dir / "s.yaml", "base: " + tustinPath() + "\ngrid:\n  simulation.formulation: [consistent, seed]\n"), (dir / "s.yaml").string()));
  ASSERT_EQ(plan.caseCount(), 2);
  EXPECT_EQ(plan.valueTexts(0)[0], "consistent");
  EXPECT_EQ(plan.scenarioOf(0).simulation.formulation, Formulation::Consistent);
  EXPECT_EQ(plan.scenarioOf(1).simulation.formulation, Formulation::Report);
  write(dir / "bad.yaml", "base: " + tustinPath() + "\ngrid:\n  simulation.formulation: [consistent, exact]\n");
  EXPECT_THROW(loadSweepPlan((dir / "bad.yaml").string()), InputError);
}

TEST(SweepOptions, AGridOverAWordKeyWritesEveryFileWithoutAScatterAgainstIt) {
  // Found by hand: the scatter of impact speed against simulation.scheme took each word's cell
  // as a number (NaN), the plot refused it, and the finished sweep wrote nothing.
  const fs::path dir = scratch();
  write(dir / "s.yaml", "base: " + tustinPath() +
                            "\ngrid:\n  retractor.initial_pressure: {from: 200 psi, to: 240 psi, steps: 2}\n"
                            "  simulation.scheme: [listing, adaptive]\n");
  const test::Outcome outcome = test::runPrsls({"sweep", (dir / "s.yaml").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(outcome.code, 0) << outcome.err;
  EXPECT_TRUE(fs::exists(dir / "out/sweep.csv"));
  EXPECT_TRUE(fs::exists(dir / "out/plots/impact-speed-vs-retractor-initial-pressure.png"));
  for (const auto& entry : fs::directory_iterator(dir / "out/plots"))
    EXPECT_EQ(entry.path().filename().string().find("scheme"), std::string::npos) << entry.path();
}

TEST(SweepOptions, AnAutoEngineRunsEachCaseOnTheEngineRunWouldChoose) {
  const fs::path dir = scratch();
  // The elastic scenario has a valve opening time: the analytic engine refuses it, so every
  // case failed as invalid on it; auto runs it on the multibody engine, as `prsls run` does.
  write(dir / "s.yaml", "base: " + test::sourcePath("assets/scenarios/tustin-1994-04-20-elastic.yaml") +
                            "\ngrid:\n  parachute.drag_coefficient: [0.75]\n");
  const SweepPlan plan = loadSweepPlan((dir / "s.yaml").string());
  EXPECT_EQ(plan.settings.engine, "auto");
  const Outcome o = prsls({"sweep", (dir / "s.yaml").string(), "--threads", "1", "--out", (dir / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(slurp(dir / "out/sweep.csv").find("invalid"), std::string::npos) << slurp(dir / "out/sweep.csv");
  EXPECT_NE(slurp(dir / "out/sweep.csv").find(",consistent,"), std::string::npos) << "the multibody model is consistent";
}

TEST(SweepOptions, TheDefaultThreadCountGivesTheSameBytesAsOne) {
  const fs::path dir = scratch();
  write(dir / "s.yaml", "base: " + tustinPath() +
                            "\nmonte_carlo:\n  samples: 40\n  seed: 3\n  vary:\n    parachute.drag_coefficient: {uniform: [0.7, 0.8]}\n");
  ASSERT_EQ(prsls({"sweep", (dir / "s.yaml").string(), "--out", (dir / "many").string()}).code, 0);
  ASSERT_EQ(prsls({"sweep", (dir / "s.yaml").string(), "--threads", "1", "--out", (dir / "one").string()}).code, 0);
  EXPECT_EQ(slurp(dir / "many/sweep.csv"), slurp(dir / "one/sweep.csv"));
  EXPECT_EQ(slurp(dir / "many/sweep.json"), slurp(dir / "one/sweep.json"));
}

// ---------------------------------------------------------------------------------------------
// Items 4 and 9–14.

// Item 4: with a valve opening time the piston waits on its bottom stop, which the history
// called locked, so the first heights were labelled after_stroke and the curve drew a false
// straight line from 12 in to the cliff.
TEST(LandingPhase, AValveOpeningTimeDoesNotMakeTheFirstHeightsLandAfterTheStroke) {
  const fs::path dir = scratch();
  const Outcome o = prsls({"activation", test::sourcePath("assets/scenarios/tustin-1994-04-20-elastic.yaml"), "--engine",
                           "simbody", "--to", "17 ft", "--step", "6 in", "--no-plots", "--out", (dir / "a").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  std::istringstream csv(slurp(dir / "a/activation.csv"));
  std::string line;
  std::getline(csv, line);
  double cliff = nlohmann::json::parse(slurp(dir / "a/activation.json"))["drop_at_full_stroke_in"];
  int rows = 0;
  while (std::getline(csv, line)) {
    const double height = std::stod(line.substr(0, line.find(',')));
    const bool after = line.find(",after_stroke,") != std::string::npos;
    EXPECT_EQ(after, height > cliff) << line;
    ++rows;
  }
  EXPECT_GT(rows, 20);
  EXPECT_GT(cliff, 150);
}

// Item 9: compare's headline gave one time for three ends, its relative differences no label,
// and a residual's as "+8.94e+02".
TEST(ComparisonText, GivesEachEngineItsEndAndLabelsRelativeDifferences) {
  const fs::path dir = scratch();
  const Outcome o = prsls({"compare", tustinPath(), "--out", (dir / "c").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string html = slurp(dir / "c/report.html");
  EXPECT_NE(html.find("analytic-report: Full stroke at 1.468 s"), std::string::npos);
  EXPECT_NE(html.find("analytic-consistent: Full stroke at 1.481 s"), std::string::npos);
  EXPECT_NE(html.find("relative to consistent"), std::string::npos);
  EXPECT_EQ(html.find("e+02"), std::string::npos);
  EXPECT_NE(o.out.find("(relative)"), std::string::npos) << o.out;
}

// Item 10: the deviation plot's key covered the points beyond 1.5 σ, the measured points were not
// on the time histories, and the contents read "Inputs Inputs Inputs".
TEST(ValidationReport, DrawsTheMeasuredValuesOnTheHistoriesAndNamesEachInputsTable) {
  const fs::path dir = scratch();
  const Outcome o = prsls({"validate", tustinPath(), test::sourcePath("assets/reference/tustin-1994-04-20-measured.yaml"),
                           "--also", test::sourcePath("assets/scenarios/tustin-1994-04-20-friction.yaml"), "--out",
                           (dir / "v").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(slurp(dir / "v/plots/line-tension-vs-time.svg").find("measured peak 100"), std::string::npos);
  EXPECT_NE(slurp(dir / "v/plots/payload-velocity-vs-time.svg").find("measured terminal velocity"), std::string::npos);
  const std::string html = slurp(dir / "v/report.html");
  EXPECT_NE(html.find("Inputs: Tustin MCAS drop test, 20 April 1994"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "v/tustin-1994-04-20-friction/summary.json")) << "a model's folder named after its scenario";
  const std::string script = slurp(dir / "v/plots/deviation-from-the-measured-points.svg");
  EXPECT_FALSE(script.empty());
}

// Item 11: three runs overlaid put 22 entries in one ledger key, colours going round, the key cut
// at the right; an activation folder was refused.
TEST(PlotOverlay, GivesEachRunItsLedgerAndDrawsActivationFolders) {
  const fs::path dir = scratch();
  for (const char* name : {"tustin-1994-04-20", "tustin-1994-04-20-isothermal", "tustin-1994-04-20-friction"})
    ASSERT_EQ(prsls({"run", test::sourcePath(std::string("assets/scenarios/") + name + ".yaml"), "--out",
                     (dir / name).string()}).code, 0);
  ASSERT_EQ(prsls({"activation", tustinPath(), "--no-plots", "--out", (dir / "act").string()}).code, 0);
  const Outcome o = prsls({"plot", (dir / "tustin-1994-04-20").string(), (dir / "tustin-1994-04-20-isothermal").string(),
                           (dir / "tustin-1994-04-20-friction").string(), (dir / "act").string(), "--out",
                           (dir / "overlay").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  for (int run = 1; run <= 3; ++run)
    EXPECT_TRUE(fs::exists(dir / ("overlay/plots/energy-ledger-vs-time-run-" + std::to_string(run) + ".svg")));
  EXPECT_TRUE(fs::exists(dir / "overlay/plots/impact-speed-vs-activation-height.svg"));
  EXPECT_FALSE(fs::exists(dir / "overlay/plots/plots")) << "the plots are in OUT/plots";
}

// Item 12: design.yaml gave the model as an absolute path of the build tree, and values to 17 digits.
TEST(DesignYaml, NamesItsModelRelativeToItsFolderAndItsValuesAsAPersonSetsThem) {
  const fs::path dir = scratch();
  // A scenario that names its model (the bundled three masses, so the analytic engine runs it).
  std::string text = slurp(tustinPath());
  text = std::regex_replace(text, std::regex("\nretractor:"), "\nmodel: " + test::sourcePath("models/prsls.urdf") + "\nretractor:");
  write(dir / "named.yaml", text);
  const Outcome design = prsls({"design", (dir / "named.yaml").string(), "--target-speed", "10", "--engine", "analytic",
                                "--resolution", "5", "--out", (dir / "d").string()});
  ASSERT_EQ(design.code, 0) << design.err;
  const std::string yaml = slurp(dir / "d/design.yaml");
  const YAML::Node document = YAML::Load(yaml);
  ASSERT_TRUE(document["model"]);
  EXPECT_FALSE(fs::path(document["model"].Scalar()).is_absolute()) << document["model"].Scalar();
  EXPECT_TRUE(fs::exists(dir / "d" / document["model"].Scalar()));
  const std::string pressure = document["retractor"]["initial_pressure"].Scalar();
  EXPECT_LE(pressure.size(), std::string("1234.5 psi").size()) << pressure;
  // And it runs as written.
  EXPECT_EQ(prsls({"run", (dir / "d/design.yaml").string(), "--engine", "analytic", "--out", (dir / "run").string()}).code, 0);
}

// Item 14, the polish.
TEST(Polish, HelpAndCompletionAnswer) {
  const Outcome help = prsls({"help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("sweep"), std::string::npos);
  const Outcome sweepHelp = prsls({"help", "sweep"});
  EXPECT_EQ(sweepHelp.code, 0);
  EXPECT_NE(sweepHelp.out.find("--threads"), std::string::npos);
  const Outcome completion = prsls({"completion"});
  EXPECT_EQ(completion.code, 0);
  EXPECT_NE(completion.out.find("complete -o filenames -F _prsls prsls"), std::string::npos);
  EXPECT_EQ(prsls({"validate", "--help"}).out.find("{false}"), std::string::npos);
}

TEST(Polish, QuietPrintsOnlyTheAnswer) {
  const fs::path dir = scratch();
  write(dir / "s.yaml", "base: " + tustinPath() + "\ngrid:\n  retractor.initial_pressure: [200 psi, 220 psi]\n");
  const Outcome o = prsls({"sweep", (dir / "s.yaml").string(), "--quiet", "--out", (dir / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out.find("  2 cases\n"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("of 2 designs"), std::string::npos) << o.out;
}

TEST(Polish, TheTerminalAndTheReportRoundAlike) {
  const fs::path dir = scratch();
  const Outcome o = prsls({"run", tustinPath(), "--out", (dir / "r").string()});
  ASSERT_EQ(o.code, 0);
  EXPECT_NE(o.out.find("107.9 lbf"), std::string::npos);
  const std::string html = slurp(dir / "r/report.html");
  EXPECT_NE(html.find("107.9 lbf"), std::string::npos);
  EXPECT_EQ(html.find("107.88 lbf"), std::string::npos);
}

TEST(Polish, AnExactZeroIntervalIsZeroPerCent) {
  const fs::path dir = scratch();
  write(dir / "s.yaml", "base: " + tustinPath() +
                            "\nmonte_carlo:\n  samples: 20\n  seed: 3\n  vary:\n    parachute.drag_coefficient: {uniform: [0.74, 0.76]}\n");
  const Outcome o = prsls({"sweep", (dir / "s.yaml").string(), "--out", (dir / "out").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out.find("e-1"), std::string::npos) << o.out;
}

TEST(Polish, TheHistogramShowsItsOuterBinsWhole) {
  const fs::path dir = scratch();
  write(dir / "s.yaml", "base: " + tustinPath() +
                            "\nmonte_carlo:\n  samples: 50\n  seed: 3\n  vary:\n    simulation.activation_height: {uniform: [12 ft, 14 ft]}\n");
  ASSERT_EQ(prsls({"sweep", (dir / "s.yaml").string(), "--out", (dir / "out").string()}).code, 0);
  // In the SVG, the plot area's left edge is where its first horizontal line starts, and every
  // bar (a filled polygon above the bottom axis) starts to the right of it: gnuplot scaled the
  // axis to the outer bins' centres before, cutting the first and last bars in half.
  const std::string svg = slurp(dir / "out/plots/impact-speed-histogram.svg");
  const std::smatch axis = [&] {
    std::smatch m;
    std::regex_search(svg, m, std::regex("d='M([0-9.]+),([0-9.]+) L[0-9.]+,\\2  '"));
    return m;
  }();
  ASSERT_FALSE(axis.empty());
  const double left = std::stod(axis[1]), bottom = std::stod(axis[2]);
  double leftmostBar = std::numeric_limits<double>::infinity();
  int bars = 0;
  const std::regex polygon("points = '([0-9.]+),([0-9.]+) [^']*'");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), polygon); it != std::sregex_iterator(); ++it)
    if (std::stod((*it)[2]) <= bottom + 0.01) {
      leftmostBar = std::min(leftmostBar, std::stod((*it)[1]));
      ++bars;
    }
  ASSERT_GT(bars, 5);
  EXPECT_GT(leftmostBar, left + 1) << "the first bar starts at the plot's edge: cut";
}

TEST(Polish, TheReadmeDocumentsEverySummaryKey) {
  const std::string readme = slurp(test::sourcePath("README.md"));
  const auto section = readme.find("### `summary.json`");
  ASSERT_NE(section, std::string::npos);
  const std::string text = readme.substr(section, readme.find("\n## ", section) - section);
  Summary every;
  every.strokeTime = 0;
  every.lock = RunResult::Lock{};
  every.impact = RunResult::Impact{};
  every.impactEnergy = 0;
  for (const SummaryField& field : summaryFields(every)) EXPECT_NE(text.find(field.key), std::string::npos) << field.key;
}

}  // namespace
}  // namespace prsls
