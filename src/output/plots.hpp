#pragma once
/// @file
/// Plots drawn by gnuplot (Debian's gnuplot-nox: no display needed), each as PNG and SVG with
/// title, axis labels with units, a legend and a grid. The catalogue holds the 20 plots of the
/// report's Appendix B (its MATLAB menu) and more: gas state, the energy ledger, the
/// activation curve. Files are named after titles in kebab case.

#include <optional>
#include <string>
#include <vector>

#include "prsls/output/run_table.hpp"
#include "prsls/touchdown/activation_study.hpp"
#include "prsls/validation/validation.hpp"

namespace prsls {

struct Series {
  std::string label;
  std::vector<double> x, y;
  bool points = false;  ///< markers instead of a line
};

struct PlotSpec {
  std::string title, xLabel, yLabel;
  std::vector<Series> series;
};

/// "Line tension vs time" → "line-tension-vs-time".
std::string kebabCase(const std::string& title);

/// The Appendix B plots and the extra run plots, one series per run.
std::vector<PlotSpec> runPlots(const std::vector<RunTable>& runs);
/// Impact speed against activation height, with the target, the optimum and the robust height.
PlotSpec activationPlot(const ActivationStudy& study);

/// Each model's deviation from each measured point in units of the point's uncertainty
/// (points 1, 2, … in the reference's order), with the ±1 band: inside it, the model agrees
/// with the measurement as well as the measurement can say. `runs` label the models.
PlotSpec validationPlot(const std::vector<std::vector<PointComparison>>& models, const std::vector<RunTable>& runs);

/// The PNG width and height, px.
constexpr int kPlotWidth = 1000, kPlotHeight = 650;

/// Draws every plot into `directory` as <kebab title>.png and .svg (each written to a temporary
/// name and renamed). Returns the file stems drawn, or, if gnuplot cannot be run, nullopt
/// and `*problem` says why in one line.
std::optional<std::vector<std::string>> renderPlots(const std::vector<PlotSpec>& plots, const std::string& directory,
                                                    std::string* problem);

}  // namespace prsls
