#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/output/run_files.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/input_error.hpp"
#include "test_support.hpp"
#include "prsls/validation/validation.hpp"

namespace prsls {
namespace {

TEST(Validation, TustinMatchesTheDropButForThePeakTensionOfItsInstantaneousStart) {
  const Reference reference = loadReference(test::sourcePath("assets/reference/tustin-1994-04-20-measured.yaml"));
  ASSERT_GE(reference.points.size(), 5u);
  const auto points = comparePoints(reference, summarize(runAnalytic(test::tustin())));
  for (const auto& p : points) {
    EXPECT_FALSE(p.measured.source.empty());
    // The report: "this overprediction of the peak tension ... is undoubtedly due to the
    // instantaneous start assumed in the development of the model".
    EXPECT_EQ(p.withinUncertainty, p.measured.quantity != "peak_line_tension_lbf") << p.measured.quantity;
    if (p.measured.quantity == "peak_line_tension_lbf") {
      EXPECT_NEAR(p.deviation, 7.9, 0.1);
    }
  }
}

TEST(Validation, AReferenceNamingAnUnknownQuantityIsRefusedWhenRead) {
  const auto dir = test::scratchFolder("prsls-validation-");
  std::ofstream(dir / "ref.yaml") << "name: x\npoints:\n  - {quantity: peak_tension, value: 1, uncertainty: 1, source: s}\n";
  EXPECT_THROW(loadReference((dir / "ref.yaml").string()), InputError);
  // A quantity this run does not have (no ground, no impact) is refused when compared.
  std::ofstream(dir / "impact.yaml") << "name: x\npoints:\n  - {quantity: impact_speed_in_s, value: 1, uncertainty: 1, source: s}\n";
  EXPECT_THROW(comparePoints(loadReference((dir / "impact.yaml").string()), summarize(runAnalytic(test::tustin()))), InputError);
  std::ofstream(dir / "bad.yaml") << "name: x\npoints:\n  - {quantity: stroke_time_s, value: 1, uncertainty: 0, source: s}\n";
  EXPECT_THROW(loadReference((dir / "bad.yaml").string()), InputError);
}

TEST(Validation, CommandWritesValidationJson) {
  const auto dir = test::scratchFolder("prsls-validation-");
  const test::Outcome o = test::runPrsls({"validate", test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"),
                                          test::sourcePath("assets/reference/tustin-1994-04-20-measured.yaml"), "--out",
                                          (dir / "v").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const auto j = nlohmann::json::parse(test::slurp(dir / "v/validation.json"));
  ASSERT_EQ(j["models"].size(), 1u);
  EXPECT_EQ(j["models"][0]["within_uncertainty"], 4);
  EXPECT_NE(o.out.find("OUTSIDE"), std::string::npos);
}

TEST(Validation, SeveralModelsAreComparedAndPlottedTogether) {
  const auto dir = test::scratchFolder("prsls-validation-");
  const test::Outcome o = test::runPrsls({"validate", test::sourcePath("assets/scenarios/tustin-1994-04-20.yaml"),
                                          test::sourcePath("assets/reference/tustin-1994-04-20-measured.yaml"), "--also",
                                          test::sourcePath("assets/scenarios/tustin-1994-04-20-elastic.yaml"), "--out",
                                          (dir / "v").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const auto j = nlohmann::json::parse(test::slurp(dir / "v/validation.json"));
  ASSERT_EQ(j["models"].size(), 2u);
  EXPECT_EQ(j["models"][0]["engine"], "analytic");  // the three-mass scenario: auto picks analytic
  EXPECT_EQ(j["models"][1]["engine"], "simbody");   // its own model and a valve opening time
  EXPECT_TRUE(std::filesystem::exists(dir / "v/tustin-1994-04-20-elastic/summary.json"));  // named after its scenario
  EXPECT_TRUE(std::filesystem::exists(dir / "v/plots/deviation-from-the-measured-points.svg"));
  // The plot shows each model's deviations in units of the uncertainty: the three-mass
  // model's peak tension is 1.58 uncertainties high (107.9 lbf against 100 +- 5).
  const std::string report = test::slurp(dir / "v/report.html");
  EXPECT_NE(report.find("deviation-from-the-measured-points"), std::string::npos);
  EXPECT_NE(report.find("1.58"), std::string::npos);
}

}  // namespace
}  // namespace prsls
