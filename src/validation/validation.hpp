#pragma once
/// @file
/// Model against measurement: a reference file lists measured values of summary metrics, each
/// with its source and an honest uncertainty; a run's summary is compared point by point.
///
///   name: ...
///   points:
///     - quantity: peak_line_tension_lbf     # a numeric summary.json key (output units)
///       value: 100
///       uncertainty: 5                      # same unit, > 0
///       source: "report, Figure 3: ..."

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace prsls {

struct MeasuredPoint {
  std::string quantity, source;
  double value = 0, uncertainty = 0;
};

struct Reference {
  std::string name, file;
  std::vector<MeasuredPoint> points;
};

struct PointComparison {
  MeasuredPoint measured;
  double model = 0;
  double deviation = 0;  ///< model − measured
  bool withinUncertainty = false;
};

/// Reads a reference file; throws InputError naming the file, line and key.
Reference loadReference(const std::string& path);

/// Compares a summary (summary.json content) with the reference. Throws InputError when a
/// quantity is not a numeric summary key.
std::vector<PointComparison> comparePoints(const Reference& reference, const nlohmann::ordered_json& summary);

}  // namespace prsls
