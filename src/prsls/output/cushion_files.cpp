#include "prsls/output/cushion_files.hpp"

#include "prsls/scenario/output_units.hpp"
#include "prsls/scenario/units.hpp"
#include "prsls/util/detail/atomic_file.hpp"

namespace prsls {
namespace {

nlohmann::ordered_json landingJson(const CushionLanding& l) {
  nlohmann::ordered_json j;
  j["activation_height_ft"] = l.activationHeight ? nlohmann::ordered_json(report_units::feet(*l.activationHeight)) : nullptr;
  j["impact_speed_ft_s"] = report_units::feet(l.contactSpeed);
  j["thickness_in"] = report_units::inches(l.thickness);
  j["pad_stroke_used_in"] = report_units::inches(l.strokeUsed);
  j["landing_peak_load_factor"] = l.peakLoadFactor;
  j["landing_peak_load_factor_filtered"] = l.peakLoadFactorFiltered;
  j["pad_bottomed_out"] = l.bottomedOut;
  return j;
}

}  // namespace

nlohmann::ordered_json cushionJson(const CushionStudy& s) {
  using units::Dimension;
  nlohmann::ordered_json j;
  j["g_limit"] = s.loadFactorLimit;
  j["crush_stress_psi"] = units::fromSI(s.crushStress, "psi", Dimension::Pressure);
  j["pad_area_ft2"] = units::fromSI(s.area, "ft^2", Dimension::Area);
  j["thickness_with_retraction_in"] = report_units::inches(s.withRetraction.thickness);
  j["thickness_without_retraction_in"] = report_units::inches(s.withoutRetraction.thickness);
  j["thickness_saved_in"] = report_units::inches(s.thicknessSaved());
  j["share_saved"] = s.shareSaved();
  j["with_retraction"] = landingJson(s.withRetraction);
  j["without_retraction"] = landingJson(s.withoutRetraction);
  return j;
}

void writeCushionFiles(const std::string& directory, const CushionStudy& study) {
  writeFileAtomically(directory + "/cushion.json", cushionJson(study).dump(2) + "\n");
}

}  // namespace prsls
