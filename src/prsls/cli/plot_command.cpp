// prsls plot DIR [DIR ...]: the runs in result folders, overlaid (adiabatic against isothermal,
// one engine against another).

#include <memory>
#include <ostream>

#include "prsls/cli/command.hpp"
#include "prsls/cli/options.hpp"
#include "prsls/output/output_folder.hpp"
#include "prsls/output/report.hpp"
#include "prsls/output/run_table.hpp"
#include "prsls/scenario/input_error.hpp"

namespace prsls::cli {

namespace {

struct PlotOptions {
  std::vector<std::string> directories;
  std::string out = "results/overlay";
  bool force = false;
  CLI::Option* outOption = nullptr;
};

int plotResults(const PlotOptions& options, const Invocation& io) {
  if (options.outOption->count() > 0 && options.out.empty())
    throw InputError("", 0, "--out", "expected a folder, got an empty path");
  // Run folders overlay their histories; activation folders their curves.
  std::vector<RunTable> tables;
  std::vector<ActivationTable> studies;
  for (const auto& directory : options.directories) {
    if (isActivationFolder(directory))
      studies.push_back(readActivationTable(directory));
    else
      tables.push_back(readRunTable(directory));
  }
  OutputFolder folder(options.out, options.force, options.directories);
  ReportContent report;
  const long count = static_cast<long>(options.directories.size());
  report.title = "PRSLS overlay of " + plural(count, "result folder");
  report.command = io.commandText;
  report.headline.subject = "Results read from " + plural(count, "result folder");
  ReportTable runs{"Results overlaid", {"result", "folder"}, {}};
  std::size_t run = 0, study = 0;
  for (const auto& directory : options.directories)
    runs.rows.push_back({isActivationFolder(directory) ? studies[study++].label + " (activation study)" : tables[run++].label, directory});
  report.tables = {runs};
  // The plots go to OUT/plots, as every command's do.
  std::vector<PlotSpec> plots;
  if (!studies.empty()) plots.push_back(activationOverlay(studies));
  if (!tables.empty())
    for (PlotSpec& plot : runPlots(tables)) plots.push_back(std::move(plot));
  report.figures = drawPlots(plots, folder.staging(), folder.path(), report, io);
  publish(folder, report, io, "report.html");
  return kSuccess;
}

}  // namespace

Command plotCommand() {
  return {"plot", "Overlay the runs (or activation studies) in result folders (e.g. adiabatic vs isothermal)", [](CLI::App& command) {
            auto o = std::make_shared<PlotOptions>();
            command.add_option("dirs", o->directories, "Result folders of prsls run (or of prsls activation: their curves)")
                ->required()
                ->check(CLI::ExistingDirectory);
            o->outOption = command.add_option("--out", o->out, "Where to draw (default results/overlay; the plots go to its plots/)");
            command.add_flag("--force", o->force, "Replace --out even if it holds files that are not prsls results");
            return Action([o](const Invocation& io) { return plotResults(*o, io); });
          }};
}

}  // namespace prsls::cli
