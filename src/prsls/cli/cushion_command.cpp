// prsls cushion SCENARIO --g-limit N: the honeycomb that keeps the landing under N g without
// bottoming out, with the retractor fired at its best height and without it (sweep/cushion.hpp).

#include <filesystem>
#include <memory>
#include <ostream>

#include "prsls/cli/command.hpp"
#include "prsls/cli/options.hpp"
#include "prsls/output/cushion_files.hpp"
#include "prsls/output/output_folder.hpp"
#include "prsls/output/plots.hpp"
#include "prsls/output/report.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/scenario/units.hpp"
#include "prsls/sweep/case_study.hpp"
#include "prsls/sweep/cushion.hpp"
#include "prsls/util/number_format.hpp"

namespace prsls::cli {

namespace {

namespace fs = std::filesystem;
using units::Dimension;

struct CushionOptions {
  std::string scenario, pad = "honeycomb", engine = "auto", out;
  double gLimit = 10;
  bool force = false, noPlots = false;
};

std::string inches(double meters) { return formatForPeople(report_units::inches(meters), 4); }

int sizeCushion(const CushionOptions& options, const Invocation& io) {
  if (options.pad != "honeycomb")
    throw InputError("", 0, "--pad", "expected honeycomb (the pad whose area sets its load), got '" + options.pad + "'");
  const double limit = options.gLimit;
  const Scenario scenario = loadScenarioFile(options.scenario);
  warnDeprecations(scenario, io.err);
  const std::string directory =
      options.out.empty() ? (fs::path("results") / (fs::path(options.scenario).stem().string() + "-cushion")).string() : options.out;
  OutputFolder folder(directory, options.force, inputsOf(scenario));
  const CushionStudy study = studyCushion(scenario, limit, caseEngine(options.engine, scenario));
  writeCushionFiles(folder.staging(), study);

  const auto row = [&](const char* what, const CushionLanding& l) {
    return std::vector<std::string>{what, l.activationHeight ? formatForPeople(report_units::feet(*l.activationHeight), 4) : "—",
                                    formatForPeople(report_units::feet(l.contactSpeed), 4), inches(l.thickness),
                                    formatForPeople(l.peakLoadFactor, 4), formatForPeople(l.peakLoadFactorFiltered, 4)};
  };
  ReportTable table;
  table.caption = "The honeycomb under the load factor limit, with and without retraction";
  table.header = {"drop", "fired at (ft)", "impact (ft/s)", "thickness (in)", "peak load factor", "CFC 60 (g)"};
  table.rows = {row("with retraction", study.withRetraction), row("without retraction", study.withoutRetraction)};
  const std::string area = formatForPeople(units::fromSI(study.area, "ft^2", Dimension::Area), 4);
  ReportContent report;
  report.title = "PRSLS cushion: " + scenario.name;
  report.command = io.commandText;
  report.headline.subject = "Honeycomb of " + formatForPeople(units::fromSI(study.crushStress, "psi", Dimension::Pressure), 4) +
                            " psi crush stress, " + area + " ft² for " + formatForPeople(limit, 4) + " g";
  report.headline.verdict = "the retractor saves " + inches(study.thicknessSaved()) + " in of honeycomb (" +
                            formatForPeople(100 * study.shareSaved(), 3) + " %): " + inches(study.withRetraction.thickness) +
                            " in with it, " + inches(study.withoutRetraction.thickness) + " in without";
  report.tables = {table};
  report.appendix = {inputsTable(scenario)};
  if (!options.noPlots) {
    PlotSpec plot{"Load factor vs time after contact", "time after contact (s)", "load factor (g)", {}};
    plot.series.push_back({"with retraction", study.withRetraction.timeAfterContact, study.withRetraction.loadFactor});
    plot.series.push_back({"without retraction", study.withoutRetraction.timeAfterContact, study.withoutRetraction.loadFactor});
    plot.caption = "What an accelerometer on the cargo reads (unfiltered) on the honeycomb each drop needs, from contact "
                   "until the payload stops on it: the plateau is the " + formatForPeople(limit, 4) +
                   " g limit; a piston still retracting at contact pulls the payload down until it locks.";
    report.figures = drawPlots({plot}, folder.staging(), folder.path(), report, io);
  }
  writeReport(folder.staging(), report);
  folder.commit();
  io.out << "  " << report.headline.subject << ": " << report.headline.verdict << "\n";
  for (const auto& r : table.rows)
    io.out << "  " << r[0] << ": impact " << r[2] << " ft/s, " << r[3] << " in, peak " << r[4] << " g (CFC 60: " << r[5] << ")\n";
  io.out << "  wrote " << folder.path() << "/cushion.json, report.html\n";
  return kSuccess;
}

}  // namespace

Command cushionCommand() {
  return {"cushion", "The honeycomb a load factor limit asks for, with the retractor and without it",
          [](CLI::App& command) {
            auto o = std::make_shared<CushionOptions>();
            command.add_option("scenario", o->scenario, "Scenario YAML file with a honeycomb landing (its crush stress)")->required();
            command.add_option("--pad", o->pad, "The pad to size (honeycomb)");
            command.add_option("--g-limit", o->gLimit, "Peak load factor allowed, in g (default 10)")->check(finiteNumberIn(1, 1000));
            command.add_option("--engine", o->engine, "auto (default) or analytic")->check(CLI::IsMember({"auto", "analytic"}));
            command.add_option("--out", o->out, "Output folder (default results/<scenario>-cushion)");
            command.add_flag("--force", o->force, "Replace an earlier result in --out");
            command.add_flag("--no-plots", o->noPlots, "Leave out the plot");
            return Action([o](const Invocation& io) { return sizeCushion(*o, io); });
          }};
}

}  // namespace prsls::cli
