// prsls as a library: loads the payload_drag plugin, runs a scenario whose model uses it on the
// multibody engine, and prints what the drag did. With --check, exits 1 unless the drag's ledger
// channel equals the integral of its power over the history and the energy ledger closes.
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include <prsls/multibody/plugins.hpp>
#include <prsls/prsls.hpp>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s PLUGIN SCENARIO [--check]\n", argv[0]);
    return 2;
  }
  const bool check = argc > 3 && std::string(argv[3]) == "--check";
  try {
    prsls::loadPlugin(argv[1]);

    const prsls::Scenario scenario = prsls::loadScenarioFile(argv[2]);
    const prsls::RunResult run = prsls::runSimbody(scenario);
    const prsls::Summary summary = prsls::summarize(run);
    std::size_t channel = 0;
    while (channel < run.extensionChannels.size() && run.extensionChannels[channel] != "payload_drag") ++channel;
    if (channel == run.extensionChannels.size()) {
      std::fprintf(stderr, "the run has no payload_drag channel\n");
      return 1;
    }
    // The drag's work, independently: the trapezoid rule on F·v = −c·v²|v| over the history's rows.
    double c = 0;
    for (const auto& element : prsls::loadModelDescription(scenario.modelFile).forces)
      if (element.type == "payload_drag")
        c = 0.5 * scenario.environment.airDensity * std::stod(element.attributes.at("drag_coefficient")) *
            std::stod(element.attributes.at("area"));
    double integral = 0, worstResidual = 0;
    const auto& h = run.history;
    for (std::size_t i = 1; i < h.size(); ++i) {
      const auto power = [c](double v) { return -c * v * v * std::abs(v); };
      integral += 0.5 * (power(h[i - 1].motion.payloadVelocity) + power(h[i].motion.payloadVelocity)) *
                  (h[i].time - h[i - 1].time);
      worstResidual = std::max(worstResidual, std::abs(h[i].energyResidual));
    }
    const double work = h.back().extensionWork[channel];
    const double inchPound = 0.0254 * 4.4482216152605;
    std::printf("%s\n  end %s at %.4f s, least payload speed %.2f in/s\n", scenario.name.c_str(),
                prsls::toString(run.endReason), h.back().time, summary.minPayloadSpeed / 0.0254);
    std::printf("  payload drag work %.4f in-lbf (trapezoid on the rows: %.4f), gas work %.1f in-lbf\n",
                work / inchPound, integral / inchPound, h.back().gasWork / inchPound);
    std::printf("  energy residual (max) %.3g in-lbf\n", worstResidual / inchPound);
    if (!check) return 0;
    const bool integralAgrees = std::abs(work - integral) <= 1e-3 * std::abs(integral);
    const bool ledgerCloses = worstResidual <= 1e-6 * h.back().gasWork;
    const bool dissipates = work < 0;
    std::printf("  check: work = integral of power %s, ledger closes %s, drag dissipates %s\n",
                integralAgrees ? "yes" : "NO", ledgerCloses ? "yes" : "NO", dissipates ? "yes" : "NO");
    return integralAgrees && ledgerCloses && dissipates ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s\n", error.what());
    return 2;
  }
}
