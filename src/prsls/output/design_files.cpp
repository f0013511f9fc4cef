#include "prsls/output/design_files.hpp"

#include <cmath>
#include <sstream>

#include "prsls/util/detail/atomic_file.hpp"
#include "prsls/util/number_format.hpp"
#include "prsls/scenario/output_units.hpp"

namespace prsls {

using report_units::feet;
using report_units::inches;

nlohmann::ordered_json designJson(const DesignAnswer& answer, const DesignRequest& request) {
  const auto number = [](double value) { return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr); };
  nlohmann::ordered_json j;
  j["key"] = answer.key;
  j["value"] = answer.value ? nlohmann::ordered_json(*answer.value) : nullptr;
  j["unit"] = answer.unit;
  j["found"] = answer.value.has_value();
  j["criterion"] = toString(answer.criterion);
  j["why"] = answer.value ? nlohmann::ordered_json(answer.why) : nlohmann::ordered_json(nullptr);
  j["range"] = {answer.low, answer.high};
  j["resolution"] = answer.resolution;
  j["discrete"] = answer.discrete;
  j["engine"] = request.engine;
  j["formulation"] = answer.formulation.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(answer.formulation);
  j["target_speed_in_s"] = report_units::asEntered(inches(request.targetSpeed));
  j["altimeter_error_in"] = inches(request.altimeterError);
  j["cliff_margin_required_ft"] = feet(request.cliffMargin);
  nlohmann::ordered_json bands = nlohmann::ordered_json::array();
  for (const auto& [from, to] : answer.bands) bands.push_back({{"from", from}, {"to", to}});
  j["bands"] = bands;
  const auto& study = answer.study;
  const auto maybe = [&](auto value) { return study ? number(value) : nlohmann::ordered_json(nullptr); };
  j["min_impact_speed_in_s"] = maybe(study ? inches(study->optimal.speed) : 0.0);
  j["optimal_activation_height_in"] = maybe(study ? inches(study->optimal.activationHeight) : 0.0);
  j["robust_activation_height_in"] = maybe(study && study->robustFound ? inches(study->robust.activationHeight) : NAN);
  j["robust_worst_impact_speed_in_s"] = maybe(study && study->robustFound ? inches(study->robust.speed) : NAN);
  j["speed_margin_ft_s"] = maybe(study && study->robustFound ? feet(study->speedMargin) : NAN);
  j["cliff_margin_ft"] = maybe(study && study->cliffMargin ? feet(*study->cliffMargin) : NAN);
  j["drop_at_full_stroke_in"] = maybe(study && study->dropAtFullStroke ? inches(*study->dropAtFullStroke) : NAN);
  const auto triggerJson = [&](const std::optional<TriggerSetting>& t) {
    if (!t) return nlohmann::ordered_json(nullptr);
    return nlohmann::ordered_json{{"setting_ft", t->feet()}, {"draws", t->draws},      {"soft", t->soft},
                                  {"probability", t->probability}, {"ci_low", t->ciLow}, {"ci_high", t->ciHigh}};
  };
  if (request.minProbability) {
    j["min_probability"] = *request.minProbability;
    j["trigger"] = triggerJson(answer.trigger);
  }
  if (answer.nearest) {
    j["nearest"] = {{"value", answer.nearest->value},
                    {"robust_worst_impact_speed_in_s", number(inches(answer.nearest->worstImpact))},
                    {"verdict", answer.nearest->verdict}};
    if (request.minProbability) j["nearest"]["trigger"] = triggerJson(answer.nearest->trigger);
  }
  j["evaluations"] = answer.tried.size();
  nlohmann::ordered_json tried = nlohmann::ordered_json::array();
  for (const DesignEvaluation& e : answer.tried) {
    tried.push_back({{"value", e.value},
                     {"lands", e.lands},
                     {"robust_worst_impact_speed_in_s", number(inches(e.worstImpact))},
                     {"verdict", e.verdict}});
    if (request.minProbability) tried.back()["probability"] = e.trigger ? nlohmann::ordered_json(e.trigger->probability) : nullptr;
  }
  j["tried"] = tried;
  return j;
}

std::string designYaml(const DesignAnswer& answer, const DesignRequest& request, const std::string& modelFile) {
  YAML::Node document = YAML::Clone(answer.scenario);
  if (!modelFile.empty()) document["model"] = modelFile;
  YAML::Emitter emitter;
  emitter << document;
  std::ostringstream text;
  text << "# Designed by prsls design: " << answer.key << " = " << formatForPeople(*answer.value, 8) << " "
       << answer.unit << ", " << answer.why << ", landing at or under " << speedForPeople(request.targetSpeed);
  if (request.altimeterError > 0)
    text << " within +/-" << formatForPeople(feet(request.altimeterError), 3) << " ft of altimeter error";
  if (answer.trigger)
    text << ", its sensor set below (" << formatForPeople(100 * answer.trigger->probability, 3) << " % of "
         << answer.trigger->draws << " draws soft).\n";
  else
    text << ", fired at the activation height below.\n";
  text << emitter.c_str() << "\n";
  return text.str();
}

void writeDesignFiles(const std::string& directory, const DesignAnswer& answer, const DesignRequest& request,
                      const std::string& modelFile) {
  const std::string json = designJson(answer, request).dump(2) + "\n";
  writeFileAtomically(directory + "/design.json", json);
  if (answer.value) writeFileAtomically(directory + "/design.yaml", designYaml(answer, request, modelFile));
}

}  // namespace prsls
