// The README's "Adding a body" stays true: every code block it quotes from a file is in that
// file, and the scenario it builds runs and balances its energy.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/results/summary.hpp"
#include "test_support.hpp"

namespace prsls {
namespace {

struct Quoted {
  std::string file, text;
};

/// The blocks that follow a `<!-- from: PATH -->` line in the README.
std::vector<Quoted> quotedBlocks() {
  const std::string readme = test::slurp(test::sourcePath("README.md"));
  static const std::regex block(R"(<!-- from: (\S+) -->\n```[a-z]*\n([\s\S]*?)```)");
  std::vector<Quoted> blocks;
  for (auto it = std::sregex_iterator(readme.begin(), readme.end(), block); it != std::sregex_iterator(); ++it)
    blocks.push_back({(*it)[1].str(), (*it)[2].str()});
  return blocks;
}

TEST(Walkthrough, EveryQuotedBlockIsInTheFileItNames) {
  const auto blocks = quotedBlocks();
  ASSERT_GE(blocks.size(), 6u);
  for (const Quoted& quoted : blocks) {
    const std::string file = test::slurp(test::sourcePath(quoted.file));
    ASSERT_FALSE(file.empty()) << quoted.file;
    EXPECT_NE(file.find(quoted.text), std::string::npos) << "README block not in " << quoted.file << ":\n" << quoted.text;
  }
}

TEST(Walkthrough, ThePodScenarioRunsWithTheNewBodyAndBalancesItsEnergy) {
  const auto dir = test::scratchFolder("prsls-walkthrough-");
  const test::Outcome o = test::runPrsls(
      {"run", test::sourcePath("assets/scenarios/tustin-1994-04-20-pod.yaml"), "--out", (dir / "pod").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("engine simbody"), std::string::npos) << o.out;  // auto: the scenario has its own model

  const Scenario pod = loadScenarioFile(test::sourcePath("assets/scenarios/tustin-1994-04-20-pod.yaml"));
  const RunResult run = runSimbody(pod);
  const Summary summary = summarize(run);
  EXPECT_LT(summary.maxEnergyResidual, 1e-6 * summary.finalGasWork);
  // The mount's spring and damper work: the pod bounces as the payload is lifted.
  EXPECT_LT(run.history.back().dampingWork, 0);
  // The parachute carries the pod's 2 kg too: VT grows as the square root of the weight.
  const Summary plain = summarize(runSimbody(test::tustin()));
  const double weight = pod.payload.suspendedWeight, podWeight = 2 * pod.environment.gravity;
  EXPECT_NEAR(summary.terminalVelocity / plain.terminalVelocity, std::sqrt((weight + podWeight) / weight), 1e-12);
}

}  // namespace
}  // namespace prsls
