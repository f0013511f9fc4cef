#pragma once
/// @file
/// cushion.json: the honeycomb the load factor limit asks for with and without retraction
/// (sweep/cushion.hpp), in the outputs' units (in, ft², psi, ft/s).

#include <string>

#include <nlohmann/json.hpp>

#include "prsls/sweep/cushion.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

nlohmann::ordered_json cushionJson(const CushionStudy& study);
/// Writes `directory`/cushion.json.
void writeCushionFiles(const std::string& directory, const CushionStudy& study);

}  // namespace prsls

PRSLS_PUBLIC_END
