#include "prsls/output/design_files.hpp"

#include <sstream>

#include "prsls/output/atomic_file.hpp"
#include "prsls/output/number_format.hpp"
#include "prsls/scenario/output_units.hpp"

namespace prsls {

using report_units::inches;

nlohmann::ordered_json designJson(const DesignAnswer& answer, const DesignRequest& request) {
  nlohmann::ordered_json j;
  j["key"] = answer.key;
  j["value"] = answer.value ? nlohmann::ordered_json(*answer.value) : nullptr;
  j["unit"] = answer.unit;
  j["found"] = answer.value.has_value();
  j["range"] = {answer.low, answer.high};
  j["discrete"] = answer.discrete;
  j["target_speed_in_s"] = report_units::asEntered(inches(request.targetSpeed));
  j["altimeter_error_in"] = inches(request.altimeterError);
  j["criterion"] = request.altimeterError > 0 ? "robust: the worst impact within the altimeter error"
                                              : "optimal: the impact at the best activation height";
  const auto& study = answer.study;
  const auto maybe = [&](auto value) { return study ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr); };
  j["min_impact_speed_in_s"] = maybe(study ? inches(study->optimal.speed) : 0.0);
  j["optimal_activation_height_in"] = maybe(study ? inches(study->optimal.activationHeight) : 0.0);
  j["robust_activation_height_in"] = maybe(study ? inches(study->robust.activationHeight) : 0.0);
  j["robust_worst_impact_speed_in_s"] = maybe(study ? inches(study->robust.speed) : 0.0);
  j["evaluations"] = answer.tried.size();
  nlohmann::ordered_json tried = nlohmann::ordered_json::array();
  for (const auto& [value, speed] : answer.tried)
    tried.push_back({{"value", value},
                     {"impact_speed_in_s", std::isfinite(speed) ? nlohmann::ordered_json(inches(speed)) : nullptr}});
  j["tried"] = tried;
  return j;
}

std::string designYaml(const DesignAnswer& answer, const DesignRequest& request, const std::string& modelFile) {
  YAML::Node document = YAML::Clone(answer.scenario);
  document["model"] = modelFile;
  YAML::Emitter emitter;
  emitter << document;
  std::ostringstream text;
  text << "# Designed by prsls design: " << answer.key << " = " << formatRoundTrip(*answer.value, "value") << " "
       << answer.unit << " is the smallest that lands at or under " << formatFixed(inches(request.targetSpeed), 1)
       << " in/s";
  if (request.altimeterError > 0)
    text << " within +/-" << formatFixed(inches(request.altimeterError), 1) << " in of altimeter error";
  text << ", fired at the activation height below.\n" << emitter.c_str() << "\n";
  return text.str();
}

void writeDesignFiles(const std::string& directory, const DesignAnswer& answer, const DesignRequest& request,
                      const std::string& modelFile) {
  const std::string json = designJson(answer, request).dump(2) + "\n";
  writeFileAtomically(directory + "/design.json", json);
  if (answer.value) writeFileAtomically(directory + "/design.yaml", designYaml(answer, request, modelFile));
}

}  // namespace prsls
