#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "prsls/multibody/model_description.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/scenario/input_error.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

std::string shippedModel() {
  std::ifstream in(test::sourcePath("models/prsls.urdf"));
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string edited(const std::string& from, const std::string& to) {
  std::string text = shippedModel();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

/// A temporary model path of this test's own (ctest runs tests in parallel).
fs::path temporaryModel() {
  return fs::temp_directory_path() /
         ("prsls-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".urdf");
}

/// Writes `urdf` to a temporary file, loads it and builds the engine; returns the error.
std::string errorFor(const std::string& urdf) {
  const fs::path path = temporaryModel();
  std::ofstream(path) << urdf;
  try {
    SimbodyEngine engine(test::tustin(), loadModelDescription(path.string()));
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.find('\n'), std::string::npos);
    EXPECT_EQ(message.rfind(path.string(), 0), 0u) << message;
    return message;
  }
  ADD_FAILURE() << "model accepted";
  return "";
}

TEST(ModelLoader, ReadsTheShippedModelInTreeOrder) {
  const ModelDescription model = loadModelDescription(test::sourcePath("models/prsls.urdf"));
  EXPECT_EQ(model.rootLink, "world");
  ASSERT_EQ(model.links.size(), 3u);
  EXPECT_EQ(model.jointCarrying("piston")->parent, "payload");
  EXPECT_DOUBLE_EQ(model.jointCarrying("parachute")->axis[2], -1.0);
  ASSERT_EQ(model.couplings.size(), 1u);
  EXPECT_EQ(model.couplings[0].terms.size(), 3u);
  EXPECT_TRUE(model.couplings[0].terms[0].timesMechanicalAdvantage);
  EXPECT_EQ(model.forces.size(), 3u);  // gas, drag, and the friction the scenario may give
  EXPECT_EQ(model.apparentMasses.size(), 1u);
}

TEST(ModelLoader, RejectsAMissingRequiredLink) {
  const std::string urdf = edited(R"(  <link name="piston"/>
  <joint name="piston_slide" type="prismatic">
    <parent link="payload"/>
    <child link="piston"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="10" effort="0" velocity="0"/>
  </joint>)", "");
  // Without the piston the coupling and gas force name a joint that is gone.
  EXPECT_NE(errorFor(urdf).find("piston_slide"), std::string::npos);
}

TEST(ModelLoader, RejectsARenamedRequiredLink) {
  std::string urdf = shippedModel();
  for (std::size_t at; (at = urdf.find("\"payload\"")) != std::string::npos;) urdf.replace(at, 9, "\"load\"");
  EXPECT_NE(errorFor(urdf).find("link 'payload'"), std::string::npos);
}

TEST(ModelLoader, NamesTheConfluenceAndCanopyLinksFreely) {
  // Only payload and piston are named by the engine; the confluence point is the pulleys'
  // third body and the canopy the drag's.
  std::string urdf = shippedModel();
  for (std::size_t at; (at = urdf.find("\"parachute\"")) != std::string::npos;) urdf.replace(at, 11, "\"canopy\"");
  const fs::path path = temporaryModel();
  std::ofstream(path) << urdf;
  const RunResult renamed = SimbodyEngine(test::tustin(), loadModelDescription(path.string())).run();
  const RunResult shipped = runSimbody(test::tustin());
  EXPECT_EQ(renamed.history.back().time, shipped.history.back().time);
  EXPECT_EQ(renamed.history.back().lineTension, shipped.history.back().lineTension);
}

TEST(ModelLoader, RejectsANonPrismaticJoint) {
  const std::string message = errorFor(edited(R"(<joint name="piston_slide" type="prismatic">)",
                                              R"(<joint name="piston_slide" type="revolute">)"));
  EXPECT_NE(message.find("joint 'piston_slide'"), std::string::npos) << message;
  EXPECT_NE(message.find("prismatic"), std::string::npos) << message;
}

TEST(ModelLoader, RejectsAModelWithoutCoupling) {
  const std::string text = shippedModel();
  const auto begin = text.find("  <prsls:coupling");
  const auto end = text.find("</prsls:coupling>") + std::string("</prsls:coupling>").size();
  const std::string message = errorFor(text.substr(0, begin) + text.substr(end));
  EXPECT_NE(message.find("prsls:coupling"), std::string::npos) << message;
}

TEST(ModelLoader, RejectsACouplingOnAnUnknownJoint) {
  const std::string message = errorFor(edited(R"(<prsls:term joint="payload_slide")", R"(<prsls:term joint="pay_slide")"));
  EXPECT_NE(message.find("pay_slide"), std::string::npos) << message;
}

TEST(ModelLoader, RejectsAMassThatContradictsTheScenario) {
  const std::string message = errorFor(
      edited(R"(<link name="payload"/>)", R"(<link name="payload"><inertial><mass value="20"/>)"
                                          R"(<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>)"));
  EXPECT_NE(message.find("link 'payload'"), std::string::npos) << message;
  EXPECT_NE(message.find("contradicts"), std::string::npos) << message;
}

TEST(ModelLoader, AcceptsAMassThatAgreesWithTheScenario) {
  const Scenario s = test::tustin();
  const double mass = (s.payload.suspendedWeight - s.retractor.pistonWeight) / s.environment.gravity;
  const fs::path path = temporaryModel();
  std::ofstream(path) << edited(R"(<link name="payload"/>)",
                                "<link name=\"payload\"><inertial><mass value=\"" + std::to_string(mass) +
                                    "\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
                                    "</inertial></link>");
  // std::to_string keeps six decimals: agreement is checked to 1e-9, so that is a contradiction.
  EXPECT_THROW(SimbodyEngine(s, loadModelDescription(path.string())), InputError);
  char exact[64];
  std::snprintf(exact, sizeof exact, "%.17g", mass);
  std::ofstream(path) << edited(R"(<link name="payload"/>)",
                                std::string("<link name=\"payload\"><inertial><mass value=\"") + exact +
                                    "\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
                                    "</inertial></link>");
  EXPECT_NO_THROW(SimbodyEngine(s, loadModelDescription(path.string())));
}

TEST(ModelLoader, RejectsAStrokeBeyondThePistonJointLimit) {
  const std::string message = errorFor(edited(R"(<limit lower="0" upper="10")", R"(<limit lower="0" upper="0.3")"));
  EXPECT_NE(message.find("joint 'piston_slide'"), std::string::npos) << message;
}

TEST(ModelLoader, RejectsAnUnknownForceType) {
  const std::string message = errorFor(edited(R"(type="parachute_drag")", R"(type="magic_drag")"));
  EXPECT_NE(message.find("magic_drag"), std::string::npos) << message;
}

TEST(ModelLoader, RejectsMalformedXmlWithItsLine) {
  const std::string message = errorFor(edited("</robot>", "</robt>"));
  EXPECT_NE(message.find("XML"), std::string::npos) << message;
}

TEST(ModelLoader, RejectsAMissingFile) {
  EXPECT_THROW(loadModelDescription("/nonexistent/model.urdf"), InputError);
}

TEST(ModelLoader, RejectsInvalidUrdfWithUrdfdomsReason) {
  const std::string message = errorFor(edited(R"(<parent link="world"/>
    <child link="payload"/>)", R"(<parent link="nowhere"/>
    <child link="payload"/>)"));
  EXPECT_NE(message.find("URDF"), std::string::npos) << message;
}

}  // namespace
}  // namespace prsls
