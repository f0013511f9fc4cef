#pragma once
/// @file
/// The files of `prsls design`: design.json (the answer and every value tried) and
/// design.yaml, the designed scenario, ready for `prsls run`.

#include <string>

#include <nlohmann/json.hpp>

#include "prsls/sweep/design.hpp"

namespace prsls {

nlohmann::ordered_json designJson(const DesignAnswer& answer, const DesignRequest& request);
/// The designed scenario as YAML, its model path absolute (`modelFile`) so that it runs from the
/// result folder; a comment says how it was designed.
std::string designYaml(const DesignAnswer& answer, const DesignRequest& request, const std::string& modelFile);
/// DIR/design.json and, when a value was found, DIR/design.yaml, each atomically.
void writeDesignFiles(const std::string& directory, const DesignAnswer& answer, const DesignRequest& request,
                      const std::string& modelFile);

}  // namespace prsls
