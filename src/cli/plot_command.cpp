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
  std::string out = "results/plots";
  bool force = false;
  CLI::Option* outOption = nullptr;
};

int plotResults(const PlotOptions& options, const Invocation& io) {
  if (options.outOption->count() > 0 && options.out.empty())
    throw InputError("", 0, "--out", "expected a folder, got an empty path");
  std::vector<RunTable> tables;
  for (const auto& directory : options.directories) tables.push_back(readRunTable(directory));
  OutputFolder folder(options.out, options.force, options.directories);
  ReportContent report;
  report.title = "PRSLS overlay of " + plural(static_cast<long>(tables.size()), "run");
  report.command = io.commandText;
  report.headline.subject = "Runs read from " + plural(static_cast<long>(tables.size()), "result folder");
  ReportTable runs{"Runs overlaid", {"run", "folder"}, {}};
  for (std::size_t i = 0; i < tables.size(); ++i) runs.rows.push_back({tables[i].label, options.directories[i]});
  report.tables = {runs};
  // The plots go to OUT/plots, as every command's do.
  report.figures = drawPlots(runPlots(tables), folder.staging(), folder.path(), report, io);
  publish(folder, report, io, "report.html");
  return kSuccess;
}

}  // namespace

Command plotCommand() {
  return {"plot", "Overlay the runs in result folders (e.g. adiabatic vs isothermal)", [](CLI::App& command) {
            auto o = std::make_shared<PlotOptions>();
            command.add_option("dirs", o->directories, "Result folders of prsls run")->required()->check(CLI::ExistingDirectory);
            o->outOption = command.add_option("--out", o->out, "Where to draw (default results/plots)");
            command.add_flag("--force", o->force, "Replace --out even if it holds files that are not prsls results");
            return Action([o](const Invocation& io) { return plotResults(*o, io); });
          }};
}

}  // namespace prsls::cli
