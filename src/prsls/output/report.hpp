#pragma once
/// @file
/// report.html: one self-contained page per run, comparison, activation study, validation or
/// sweep, written to be read and handed on. A headline first (what was run, the verdict, the
/// few numbers that matter with their units, the warnings), a table of contents, the results
/// in tables of labelled values with their units at a sensible precision, the plots as a grid
/// of captioned thumbnails (full size on click), the inputs, and the program's version and the
/// command that made it. Plots are embedded as data URIs: the page works offline, and a print
/// stylesheet gives a clean document from a browser's print-to-PDF.

#include <optional>
#include <string>

#include "prsls/util/number_format.hpp"
#include <vector>

#include "prsls/results/summary.hpp"
#include "prsls/scenario/scenario.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

struct ReportTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// A number that matters, for the headline: "minimum payload speed", "81.33 in/s (6.778 ft/s)".
struct HeadlineNumber {
  std::string label, value;
};

struct Headline {
  std::string subject;  ///< what was run, in words
  std::string verdict;  ///< how it ended, in words
  std::vector<HeadlineNumber> numbers;
};

/// A plot in the report: its PNG and what it shows, in words.
struct ReportFigure {
  std::string image;
  std::string caption;
};

struct ReportContent {
  std::string title;
  std::string command;  ///< as typed
  std::vector<ReportTable> tables;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;  ///< e.g. why there are no plots
  std::vector<ReportFigure> figures;
  Headline headline;
  /// Tables that come after the plots (the inputs, reference material).
  std::vector<ReportTable> appendix;
  /// A sheet for the field (chart.html): its tables in large type, and printed on one landscape
  /// page without the contents, the appendix or the footer.
  bool fieldSheet = false;
};

/// An ordinal number in English: "1st", "2nd", "3rd", "4th", "11th", "12th", "13th", "21st".
std::string ordinal(long n);


/// The scenario's inputs, from the quantity declarations: labels, values in their units.
ReportTable inputsTable(const Scenario& scenario);
/// A run's results as labelled values with units, in the order an engineer reads them; no
/// entry for what the run has not (a stroke time without a full stroke).
ReportTable summaryTableOf(const Summary& summary);
/// The touchdown's tables, each where the run has it: a planar model's drift and swing (speeds,
/// drift, swing, the tip-over margin), then the landing on a pad (its peaks raw and CFC 60, the
/// pad's crush, the rebound, the rest and the energy the pad took).
std::vector<ReportTable> touchdownTablesOf(const Summary& summary);
/// What a run did, in the headline's words and numbers.
Headline runHeadline(const Summary& summary);
/// The verdict of a run in words: "full stroke at 1.468 s", "stalled at 4.56 in", ...
std::string verdictInWords(const Summary& summary);

std::string reportHtml(const ReportContent& content);
/// Writes DIR/report.html atomically.
void writeReport(const std::string& directory, const ReportContent& content);

}  // namespace prsls

PRSLS_PUBLIC_END
