#pragma once
/// @file
/// report.html: one self-contained page per run, comparison or activation study — the inputs
/// with units, the results, the warnings, the plots (embedded as data URIs), the program's
/// version and the command that made it. Readable offline and printable.

#include <string>
#include <vector>

#include "prsls/scenario/scenario.hpp"

namespace prsls {

struct ReportTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct ReportContent {
  std::string title;
  std::string command;  ///< as typed
  std::vector<ReportTable> tables;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;   ///< e.g. why there are no plots
  std::vector<std::string> images;  ///< PNG files to embed, in order
};

/// The scenario's inputs in their default units.
ReportTable inputsTable(const Scenario& scenario);
std::string reportHtml(const ReportContent& content);
/// Writes DIR/report.html atomically.
void writeReport(const std::string& directory, const ReportContent& content);

}  // namespace prsls
