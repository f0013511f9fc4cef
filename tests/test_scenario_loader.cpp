#include <gtest/gtest.h>

#include <regex>

#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/scenario/input_error.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

const char* kValid = R"(name: test
retractor:
  initial_pressure: 220 psi
  tank_volume: 212 in^3
  piston_radius: 1.25 in
  stroke: 24 in
  mechanical_advantage: 10
  piston_weight: 1 lbf
payload:
  weight: 62.5 lbf
parachute:
  diameter: 14 ft
  drag_coefficient: 0.75
gas:
  process: adiabatic
  specific_heat_ratio: 1.4
simulation:
  piston_step: 0.1 in
  max_time: 4 s
)";

std::string replaced(const std::string& from, const std::string& to) {
  std::string text = kValid;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

/// The error for `text`, which must be an InputError.
InputError errorFor(const std::string& text) {
  try {
    loadScenarioText(text, "bad.yaml");
  } catch (const InputError& error) {
    return error;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return InputError("", 0, "", "");
}

TEST(ScenarioLoader, ReadsTheExtensionKeysInSIUnits) {
  const Scenario s = loadScenarioText(replaced("  piston_weight: 1 lbf\n", "  piston_weight: 1 lbf\n  valve_opening_time: 50 ms\n") +
                                          "suspension_lines:\n  length: 14 ft\n  rated_load: 8800 lbf\n"
                                          "  elongation_at_rated_load: 0.3\n  damping_ratio: 0.05\n  weight: 1.3 lbf\n"
                                          "  segments: 4\n",
                                      "ext.yaml");
  EXPECT_DOUBLE_EQ(s.retractor.valveOpeningTime, 0.05);
  ASSERT_TRUE(s.suspensionLines);
  EXPECT_DOUBLE_EQ(s.suspensionLines->length, 14 * 0.3048);
  EXPECT_EQ(s.suspensionLines->segments, 4);
  EXPECT_NEAR(s.suspensionLines->stiffness(), 8800 * 4.4482216152605 / (0.3 * 14 * 0.3048), 1e-9);
  EXPECT_EQ(s.parachute.apparentMass, ApparentMassModel::Hemisphere);
}

TEST(ScenarioLoader, RefusesAPolytropicExponentOutsideOneToK) {
  const std::string polytropic = replaced("  process: adiabatic\n", "  process: polytropic\n  polytropic_exponent: 1.5\n");
  const InputError error = errorFor(polytropic);
  EXPECT_EQ(error.key(), "gas.polytropic_exponent");
  EXPECT_NE(std::string(error.what()).find("at most 1.4"), std::string::npos) << error.what();
  EXPECT_EQ(errorFor(replaced("  specific_heat_ratio: 1.4\n", "  specific_heat_ratio: 1.4\n  polytropic_exponent: 1.2\n")).key(),
            "gas.polytropic_exponent");  // only with process polytropic
}

TEST(ScenarioLoader, RefusesAPorosityCorrectionWithoutAPorosity) {
  const std::string text = replaced("  drag_coefficient: 0.75\n", "  drag_coefficient: 0.75\n  apparent_mass: porosity_corrected\n");
  EXPECT_EQ(errorFor(text).key(), "parachute.porosity");
}

TEST(ScenarioLoader, RefusesLumpedLinesWithoutWeightAndFractionalSegments) {
  const std::string lines = "suspension_lines:\n  length: 14 ft\n  rated_load: 8800 lbf\n  elongation_at_rated_load: 0.3\n";
  EXPECT_EQ(errorFor(std::string(kValid) + lines + "  segments: 4\n").key(), "suspension_lines.segments");
  EXPECT_EQ(errorFor(std::string(kValid) + lines + "  weight: 1 lbf\n  segments: 2.5\n").key(), "suspension_lines.segments");
  EXPECT_EQ(errorFor(std::string(kValid) + "suspension_lines:\n  length: 14 ft\n").key(), "suspension_lines.rated_load");
}

TEST(ScenarioLoader, ReadsTheRiserWithTheLinesKeysAndNamesItsOwnInErrors) {
  const std::string riser = "risers:\n  length: 3 ft\n  rated_load: 2500 lbf\n  elongation_at_rated_load: 0.25\n";
  const Scenario s = loadScenarioText(std::string(kValid) + riser + "  weight: 0.15 lbf\n  segments: 2\n", "riser.yaml");
  ASSERT_TRUE(s.risers);
  EXPECT_FALSE(s.suspensionLines);
  EXPECT_EQ(s.elasticLine("risers"), &*s.risers);
  EXPECT_EQ(s.elasticLine("suspension_lines"), nullptr);
  EXPECT_NEAR(s.risers->stiffness(), 2500 * 4.4482216152605 / (0.25 * 3 * 0.3048), 1e-9);
  EXPECT_EQ(errorFor(std::string(kValid) + riser + "  segments: 3\n").key(), "risers.segments");
  EXPECT_EQ(errorFor(std::string(kValid) + riser + "  stiffness: 3\n").key(), "risers.stiffness");
}

TEST(ScenarioLoader, TheAnalyticEngineRefusesAValveOpeningTimeNamingTheKey) {
  Scenario s = test::tustin();
  s.retractor.valveOpeningTime = 0.1;
  try {
    runAnalytic(s);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.key(), "retractor.valve_opening_time");
    EXPECT_NE(std::string(error.what()).find("--engine simbody"), std::string::npos);
  }
}

TEST(ScenarioLoader, AModelPathTheSystemRefusesIsNotACrash) {
  // Found by fuzz_scenario: a path too long for the file system made std::filesystem throw
  // while the model was looked for. It is a model that is not there, for the engine to say.
  const std::string text = "model: " + std::string(5000, 'm') + "\n" + kValid;
  const Scenario s = loadScenarioText(text, "long.yaml");
  EXPECT_NE(s.modelFile.find(std::string(5000, 'm')), std::string::npos);
}

TEST(ScenarioLoader, ReadsTustinInSIUnits) {
  const Scenario s = test::tustin();
  EXPECT_EQ(s.name, "Tustin MCAS drop test, 20 April 1994");
  EXPECT_DOUBLE_EQ(s.retractor.initialGaugePressure, 220 * 4.4482216152605 / (0.0254 * 0.0254));
  EXPECT_NEAR(s.retractor.tankVolume, 212 * 0.0254 * 0.0254 * 0.0254, 1e-15 * s.retractor.tankVolume);
  EXPECT_DOUBLE_EQ(s.retractor.pistonRadius, 1.25 * 0.0254);
  EXPECT_EQ(s.retractor.mechanicalAdvantage, 10);
  EXPECT_DOUBLE_EQ(s.payload.suspendedWeight, 62.5 * 4.4482216152605);
  EXPECT_DOUBLE_EQ(s.parachute.diameter, 14 * 0.3048);
  EXPECT_EQ(s.gas.process, GasProcess::Adiabatic);
  EXPECT_EQ(s.simulation.formulation, Formulation::Report);
  EXPECT_DOUBLE_EQ(s.environment.gravity, 32.174 * 0.3048);
}

TEST(ScenarioLoader, BareNumbersAreInTheDefaultUnit) {
  const Scenario withUnits = loadScenarioText(kValid, "a.yaml");
  const Scenario bare = loadScenarioText(replaced("initial_pressure: 220 psi", "initial_pressure: 220"), "b.yaml");
  EXPECT_EQ(withUnits.retractor.initialGaugePressure, bare.retractor.initialGaugePressure);
}

TEST(ScenarioLoader, IsothermalNeedsNoSpecificHeatRatio) {
  const Scenario s = loadScenarioText(
      replaced("  process: adiabatic\n  specific_heat_ratio: 1.4\n", "  process: isothermal\n"), "iso.yaml");
  EXPECT_EQ(s.gas.process, GasProcess::Isothermal);
}

TEST(ScenarioLoader, DefaultsToTheBuiltInModel) {
  const Scenario s = loadScenarioText(kValid, "a.yaml");
  EXPECT_NE(s.modelFile.find("prsls.urdf"), std::string::npos);
}

struct BadCase {
  const char* label;
  std::string text;
  const char* key;
  int line;
};
inline void PrintTo(const BadCase& c, std::ostream* os) { *os << c.label; }


class ScenarioLoaderRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(ScenarioLoaderRejects, WithOneLineNamingFileLineAndKey) {
  const BadCase& c = GetParam();
  const InputError error = errorFor(c.text);
  const std::string message = error.what();
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_EQ(message.rfind("bad.yaml", 0), 0u) << message;
  EXPECT_EQ(error.key(), c.key) << message;
  if (c.line > 0) {
    EXPECT_EQ(error.line(), c.line) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    BadScenarios, ScenarioLoaderRejects,
    ::testing::Values(
        BadCase{"missing_key", replaced("  stroke: 24 in\n", ""), "retractor.stroke", 0},
        BadCase{"unknown_key", replaced("  stroke: 24 in\n", "  stroke: 24 in\n  strok: 3 in\n"), "retractor.strok", 7},
        BadCase{"duplicate_key", replaced("  stroke: 24 in\n", "  stroke: 24 in\n  stroke: 25 in\n"),
                "retractor.stroke", 7},
        BadCase{"wrong_unit", replaced("stroke: 24 in", "stroke: 24 psi"), "retractor.stroke", 6},
        BadCase{"unknown_unit", replaced("stroke: 24 in", "stroke: 24 inchez"), "retractor.stroke", 6},
        BadCase{"negative", replaced("tank_volume: 212 in^3", "tank_volume: -212 in^3"), "retractor.tank_volume", 4},
        BadCase{"zero", replaced("piston_radius: 1.25 in", "piston_radius: 0 in"), "retractor.piston_radius", 5},
        BadCase{"nan", replaced("weight: 62.5 lbf", "weight: .nan"), "payload.weight", 10},
        BadCase{"infinite", replaced("weight: 62.5 lbf", "weight: 1e999 lbf"), "payload.weight", 10},
        BadCase{"absurd", replaced("diameter: 14 ft", "diameter: 14e9 ft"), "parachute.diameter", 12},
        BadCase{"not_a_number", replaced("diameter: 14 ft", "diameter: fourteen ft"), "parachute.diameter", 12},
        BadCase{"list_value", replaced("diameter: 14 ft", "diameter: [14, ft]"), "parachute.diameter", 12},
        BadCase{"odd_advantage", replaced("mechanical_advantage: 10", "mechanical_advantage: 9"),
                "retractor.mechanical_advantage", 7},
        BadCase{"fractional_advantage", replaced("mechanical_advantage: 10", "mechanical_advantage: 10.5"),
                "retractor.mechanical_advantage", 7},
        BadCase{"advantage_with_unit", replaced("mechanical_advantage: 10", "mechanical_advantage: 10 in"),
                "retractor.mechanical_advantage", 7},
        BadCase{"heavy_piston", replaced("piston_weight: 1 lbf", "piston_weight: 70 lbf"), "retractor.piston_weight", 8},
        BadCase{"step_above_stroke", replaced("piston_step: 0.1 in", "piston_step: 30 in"), "simulation.piston_step", 18},
        BadCase{"tiny_step", replaced("piston_step: 0.1 in", "piston_step: 1e-9 in"), "simulation.piston_step", 18},
        BadCase{"k_not_above_one", replaced("specific_heat_ratio: 1.4", "specific_heat_ratio: 1"),
                "gas.specific_heat_ratio", 16},
        BadCase{"adiabatic_without_k", replaced("  specific_heat_ratio: 1.4\n", ""), "gas.specific_heat_ratio", 0},
        BadCase{"unknown_process", replaced("process: adiabatic", "process: polytropical"), "gas.process", 15},
        BadCase{"unknown_formulation", replaced("max_time: 4 s", "max_time: 4 s\n  formulation: best"),
                "simulation.formulation", 20},
        BadCase{"negative_activation_height",
                replaced("max_time: 4 s", "max_time: 4 s\n  activation_height: -3 ft"), "simulation.activation_height", 20},
        BadCase{"section_not_mapping", replaced("payload:\n  weight: 62.5 lbf", "payload: 62.5 lbf"), "payload", 9},
        BadCase{"unknown_section", std::string(kValid) + "extras:\n  a: 1\n", "extras", 20},
        BadCase{"top_not_mapping", "- 1\n- 2\n", "", 1},
        BadCase{"empty", "", "", 0},
        BadCase{"not_yaml", "name: [unclosed\n", "", 0},
        BadCase{"binary", std::string("\x7f" "ELF\0\x01\x02", 7), "", 0}),
    [](const auto& testInfo) { return std::string(testInfo.param.label); });

TEST(ScenarioLoader, MissingFileIsAnInputError) {
  EXPECT_THROW(loadScenarioFile("/nonexistent/scenario.yaml"), InputError);
}

TEST(ScenarioLoader, ErrorMessageSaysWhatWasExpected) {
  const InputError error = errorFor(replaced("stroke: 24 in", "stroke: 24 psi"));
  EXPECT_NE(std::string(error.what()).find("length"), std::string::npos) << error.what();
}

TEST(ScenarioLoader, CommandLineLengthParses) {
  EXPECT_DOUBLE_EQ(parseLength("0.01 in", "--piston-step"), 0.000254);
  EXPECT_DOUBLE_EQ(parseLength("2.5 mm", "--piston-step"), 0.0025);
  EXPECT_THROW(parseLength("2.5 psi", "--piston-step"), InputError);
}

}  // namespace
}  // namespace prsls
