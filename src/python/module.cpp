// prsls for Python: `import prsls`. The library's own functions behind a thin layer: a scenario
// is loaded and validated by the library's loader, runs go through the engines' one dispatcher
// with the GIL released, and every result is what the command line writes (summary.json's
// values, history.csv's columns, activation.json, sweep.csv and sweep.json), in the same units.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "prsls/engines/run_engine.hpp"
#include "prsls/multibody/plugins.hpp"
#include "prsls/output/activation_files.hpp"
#include "prsls/output/output_folder.hpp"
#include "prsls/output/report.hpp"
#include "prsls/output/run_files.hpp"
#include "prsls/output/run_table.hpp"
#include "prsls/output/sweep_files.hpp"
#include "prsls/results/history_columns.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/input_file.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/sweep/case_study.hpp"
#include "prsls/sweep/sweep_plan.hpp"
#include "prsls/sweep/sweep_runner.hpp"
#include "prsls/touchdown/activation_study.hpp"
#include "prsls/touchdown/impact_curve.hpp"
#include "prsls/touchdown/trigger.hpp"
#include "prsls/version.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace prsls::python {
namespace {

/// A scenario as Python holds it: the YAML document as written (so that with_values edits the
/// values a person wrote and the loader checks them again), where it came from, and the
/// validated scenario. Immutable: with_values makes another.
struct PyScenario {
  YAML::Node document;
  std::string file;           ///< as errors name it
  std::string baseDirectory;  ///< what its model path is relative to
  std::shared_ptr<const Scenario> scenario;
};

/// Python's warnings for the scenario's deprecated words, as the command line prints them.
void warnDeprecations(const Scenario& scenario) {
  const py::object warn = py::module_::import("warnings").attr("warn");
  for (const std::string& line : scenario.deprecations) warn(line, py::module_::import("builtins").attr("DeprecationWarning"));
}

PyScenario fromDocument(YAML::Node document, std::string file, std::string baseDirectory) {
  auto scenario = std::make_shared<const Scenario>(scenarioFromYaml(document, file, baseDirectory));
  warnDeprecations(*scenario);
  return {std::move(document), std::move(file), std::move(baseDirectory), std::move(scenario)};
}

PyScenario loadScenario(const std::string& path) {
  const std::string text = readInputFile(path, "scenario", kMaxYamlInputBytes);
  const fs::path parent = fs::path(path).parent_path();
  return fromDocument(parseYamlDocument(text, path, "scenario"), path, parent.empty() ? "." : parent.string());
}

/// A dict of the YAML's structure, through JSON (which YAML reads): the same loader and checks.
PyScenario scenarioFromDict(const py::dict& values, const std::string& baseDirectory, const std::string& name) {
  const std::string text = py::module_::import("json").attr("dumps")(values).cast<std::string>();
  if (text.size() > kMaxYamlInputBytes) throw InputError(name, 0, "", "expected at most 1 MiB of scenario");
  return fromDocument(parseYamlDocument(text, name, "scenario"), name, baseDirectory);
}

/// A value as a person writes it in the YAML: strings as given ("70 lbf"), numbers in their
/// shortest round-trip form, booleans as words.
std::string asYamlText(const py::handle& value, const std::string& key) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value) || py::isinstance<py::str>(value))
    return py::str(value).cast<std::string>();
  throw InputError("", 0, key, "expected a number or a string such as '70 lbf', got a " +
                                   py::str(value.get_type().attr("__name__")).cast<std::string>());
}

PyScenario withValues(const PyScenario& base, const py::dict& values) {
  YAML::Node document = YAML::Clone(base.document);
  for (const auto& [key, value] : values) {
    const std::string dotted = py::str(key).cast<std::string>();
    setDottedKey(document, dotted, asYamlText(value, dotted));
  }
  return fromDocument(document, base.file, base.baseDirectory);
}

/// The command line's run options, as keyword arguments.
struct RunOptions {
  std::string engine = "auto";
  SimulationOverrides simulation;
  std::optional<double> accuracy;
  std::string integrator, solver, outputInterval, targetSpeed;
};

/// The scenario with the options' overrides, the engine they choose and its settings.
struct Prepared {
  Scenario scenario;
  Engine engine;
  SimbodySettings settings;
  double targetSpeed = kDefaultTargetSpeed;
};

Prepared prepare(const PyScenario& s, const RunOptions& options) {
  Prepared p{*s.scenario, Engine::Analytic, {}, kDefaultTargetSpeed};
  std::ostringstream warnings;
  applySimulationOverrides(p.scenario, options.simulation, warnings);
  if (!warnings.str().empty()) py::module_::import("warnings").attr("warn")(warnings.str());
  try {
    p.engine = engineNamed(options.engine, p.scenario);
  } catch (const std::invalid_argument&) {
    throw InputError("", 0, "engine", "expected auto, analytic or simbody, got '" + options.engine + "'");
  }
  if (options.accuracy) {
    if (!(*options.accuracy >= 1e-12 && *options.accuracy <= 1e-2))
      throw InputError("", 0, "accuracy", "expected a number from 1e-12 to 0.01");
    p.settings.accuracy = p.settings.bdfAccuracy = *options.accuracy;
  }
  const auto integrator = integratorNamed(options.integrator);
  if (!integrator) throw InputError("", 0, "integrator", "expected auto, rkf or bdf, got '" + options.integrator + "'");
  p.settings.integrator = *integrator;
  const auto solver = solverNamed(options.solver);
  if (!solver) throw InputError("", 0, "solver", "expected auto, direct or simbody, got '" + options.solver + "'");
  p.settings.solver = *solver;
  if (!options.outputInterval.empty()) p.settings.outputInterval = parseDuration(options.outputInterval, "output_interval");
  boundHistoryRows(p.engine, p.scenario, p.settings, !options.outputInterval.empty());
  if (!options.targetSpeed.empty()) p.targetSpeed = parseSpeed(options.targetSpeed, "target_speed");
  return p;
}

/// A run's result: the run itself (its rows stay in C++), its summary, and Python views of
/// both made when first asked for.
class PyRun {
public:
  PyRun(RunResult run, Summary summary) : run_(std::move(run)), summary_(std::move(summary)) {}

  const RunResult& run() const { return run_; }
  const Summary& summaryValues() const { return summary_; }
  std::string endReason() const { return toString(run_.endReason); }
  std::string engine() const { return run_.engine; }

  /// summary.json's keys and values, through its own JSON (so every float is the file's).
  py::object summary() {
    if (!summaryDict_) summaryDict_ = py::module_::import("json").attr("loads")(summaryJson(summary_).dump());
    return *summaryDict_;
  }

  /// history.csv's columns by name: float64 arrays (the step an int64 array).
  py::dict history() {
    if (!history_) {
      py::dict columns;
      // The file's rows: a sensor's steady descent before valve opening included.
      const RunTable table = tableFromRun(run_, summary_);
      const std::vector<std::string> names = historyColumns(run_);
      const std::vector<double>& stepValues = table.column(names[0]);
      const auto rows = static_cast<py::ssize_t>(stepValues.size());
      py::array_t<long long> step(rows);
      auto steps = step.mutable_unchecked<1>();
      for (py::ssize_t r = 0; r < rows; ++r) steps(r) = static_cast<long long>(stepValues[static_cast<std::size_t>(r)]);
      columns[py::str(names[0])] = step;
      for (std::size_t c = 1; c < names.size(); ++c) {
        const std::vector<double>& values = table.column(names[c]);
        py::array_t<double> column(rows);
        auto cells = column.mutable_unchecked<1>();
        for (py::ssize_t r = 0; r < rows; ++r) cells(r) = values[static_cast<std::size_t>(r)];
        columns[py::str(names[c])] = column;
      }
      history_ = columns;
    }
    return *history_;
  }

private:
  RunResult run_;
  Summary summary_;
  std::optional<py::object> summaryDict_;
  std::optional<py::dict> history_;
};

/// The files `prsls run` writes (history.csv, summary.json, report.html, no plots) into `out`.
void writeRun(const PyRun& result, const PyScenario& s, const std::string& out, bool force) {
  OutputFolder folder(out, force, inputsOf(*s.scenario));
  writeRunFiles(folder.staging(), result.run(), result.summaryValues());
  ReportContent report;
  report.title = "PRSLS run: " + s.scenario->name;
  report.command = "prsls.run (Python)";
  report.headline = runHeadline(result.summaryValues());
  report.tables = {summaryTableOf(result.summaryValues())};
  report.appendix = {inputsTable(*s.scenario)};
  writeReport(folder.staging(), report);
  folder.commit();
}

PyRun run(const PyScenario& s, const RunOptions& options, const std::optional<std::string>& out, bool force) {
  const Prepared p = prepare(s, options);
  RunResult result;
  {
    py::gil_scoped_release released;
    result = runEngine(p.engine, p.scenario, p.settings);
  }
  Summary summary = summarize(result, p.targetSpeed);
  PyRun answer(std::move(result), std::move(summary));
  if (out) writeRun(answer, s, *out, force);
  return answer;
}

/// A height as the command line reads it: a bare number in ft, or a string with its unit.
std::optional<double> heightArgument(const py::object& value, const char* name, bool zero) {
  if (value.is_none()) return std::nullopt;
  return parseQuantity(asYamlText(value, name), name, units::Dimension::Length, "ft", zero ? -1e-300 : 0.0, 1e4);
}

/// activation.json's keys and values, with the grid's heights (ft), impact speeds (ft/s) and
/// times (s) as arrays.
py::dict activation(const PyScenario& s, const RunOptions& options, const py::object& from, const py::object& to,
                    const py::object& step, const py::object& altimeterError, const py::object& cliffMargin,
                    const py::object& altimeterSd, long triggerDraws, const std::optional<std::string>& out, bool force) {
  ActivationOverrides asked;
  asked.fromName = "from_", asked.toName = "to", asked.stepName = "step";
  asked.from = heightArgument(from, "from_", true);
  asked.to = heightArgument(to, "to", false);
  asked.step = heightArgument(step, "step", false);
  asked.altimeterError = heightArgument(altimeterError, "altimeter_error", true);
  asked.cliffMargin = heightArgument(cliffMargin, "cliff_margin", true);
  asked.altimeterSd = heightArgument(altimeterSd, "altimeter_sd", false);
  Prepared p = prepare(s, options);
  if (!options.targetSpeed.empty()) asked.targetSpeed = p.targetSpeed;
  if (triggerDraws > 0 && p.scenario.trigger.sensor != TriggerSensor::Probe &&
      p.scenario.trigger.sensor != TriggerSensor::Altimeter)
    throw InputError(s.file, 0, "trigger_draws", "needs a sensor: expected trigger.sensor probe or altimeter in the scenario");
  ActivationStudy study;
  std::optional<RunResult> past;
  {
    py::gil_scoped_release released;  // one run past any ground serves every height and draw
    past = runEngine(p.engine, pastAnyGround(p.scenario), p.settings);
  }
  const ImpactCurve curve(*past);
  const ActivationRequest request = activationRequest(curve, asked);
  try {
    py::gil_scoped_release released;
    study = studyActivation(curve, request);
  } catch (const std::invalid_argument& error) {
    throw InputError("", 0, "from_", error.what());
  }
  std::optional<TriggerStudy> trigger;
  if (triggerDraws > 0) {
    try {
      py::gil_scoped_release released;
      trigger = studyTrigger(curve, p.scenario, past->terminalVelocity, request.from, request.to, request.step, triggerDraws,
                             request.targetSpeed);
    } catch (const std::invalid_argument& error) {
      throw InputError("", 0, "trigger_draws", error.what());
    }
  }
  const std::string engine = toString(p.engine);
  const std::string formulation = p.engine == Engine::Simbody ? "consistent" : toString(p.scenario.simulation.formulation);
  if (out) {
    OutputFolder folder(*out, force, inputsOf(p.scenario));
    writeActivationFiles(folder.staging(), study, p.scenario.name, engine, formulation, trigger ? &*trigger : nullptr);
    ReportContent report;
    report.title = "PRSLS activation height: " + p.scenario.name;
    report.command = "prsls.activation (Python)";
    report.headline = activationHeadline(study, p.scenario.name, engine, formulation);
    report.tables = {activationResultsTable(study)};
    report.appendix = {inputsTable(p.scenario)};
    writeReport(folder.staging(), report);
    folder.commit();
  }
  nlohmann::ordered_json json = activationJson(study, p.scenario.name, engine, formulation);
  if (trigger) json["trigger"] = triggerJson(*trigger);
  py::dict result = py::module_::import("json").attr("loads")(json.dump());
  if (trigger) {
    // trigger.csv's columns, as arrays.
    const auto m = static_cast<py::ssize_t>(trigger->settings.size());
    py::array_t<double> setting(m), probability(m), low(m), high(m), mean(m), p95(m);
    for (py::ssize_t i = 0; i < m; ++i) {
      const TriggerSetting& t = trigger->settings[static_cast<std::size_t>(i)];
      setting.mutable_at(i) = t.feet();
      probability.mutable_at(i) = t.probability;
      low.mutable_at(i) = t.ciLow;
      high.mutable_at(i) = t.ciHigh;
      mean.mutable_at(i) = report_units::feet(t.meanImpact);
      p95.mutable_at(i) = report_units::feet(t.p95Impact);
    }
    py::dict table;
    table[trigger->sensor == TriggerSensor::Probe ? "length_ft" : "threshold_ft"] = setting;
    table["probability"] = probability;
    table["ci_low"] = low;
    table["ci_high"] = high;
    table["mean_impact_ft_s"] = mean;
    table["p95_impact_ft_s"] = p95;
    result["trigger_settings"] = table;
  }
  const auto n = static_cast<py::ssize_t>(study.grid.size());
  py::array_t<double> heights(n), speeds(n), times(n);
  auto h = heights.mutable_unchecked<1>();
  auto v = speeds.mutable_unchecked<1>();
  auto t = times.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const ImpactPoint& point = study.grid[static_cast<std::size_t>(i)];
    h(i) = report_units::feet(point.activationHeight);
    v(i) = report_units::feet(point.speed);
    t(i) = point.time;
  }
  result["heights_ft"] = heights;
  result["impact_speeds_ft_s"] = speeds;
  result["impact_times_s"] = times;
  return result;
}

/// A sweep run as `prsls sweep` runs it, into `out` (or a temporary folder): sweep.csv's columns
/// as arrays (numbers as float64, words as lists of strings) and sweep.json's statistics.
py::dict sweep(const std::string& file, int threads, const std::optional<std::string>& engine,
               const std::optional<std::string>& formulation, const std::optional<std::string>& scheme,
               const std::optional<std::string>& targetSpeed, const py::object& altimeterError,
               const py::object& cliffMargin, const std::optional<std::string>& out, bool force) {
  SweepOverrides overrides;
  overrides.engine = engine;
  std::ostringstream warnings;
  if (formulation) overrides.formulation = formulationOptionValue(*formulation, warnings);
  if (scheme) {
    Scenario probe;  // a scheme word checked as run() checks it
    applySimulationOverrides(probe, {"", *scheme, ""}, warnings);
    overrides.scheme = probe.simulation.scheme;
  }
  if (targetSpeed) overrides.targetSpeed = parseSpeed(*targetSpeed, "target_speed");
  overrides.altimeterError = heightArgument(altimeterError, "altimeter_error", true);
  overrides.cliffMargin = heightArgument(cliffMargin, "cliff_margin", true);
  if (!warnings.str().empty()) py::module_::import("warnings").attr("warn")(warnings.str());
  const SweepPlan plan = loadSweepPlan(file, overrides);
  const py::object tempfile = py::module_::import("tempfile");
  std::optional<py::object> scratch;
  std::string directory;
  if (out) {
    directory = *out;
  } else {
    scratch = tempfile.attr("TemporaryDirectory")(py::arg("prefix") = "prsls-sweep-");
    directory = (fs::path(scratch->attr("name").cast<std::string>()) / "sweep").string();
  }
  {
    OutputFolder folder(directory, OutputFolder::Options{force, true, false, {file, plan.baseFile, plan.baseScenario->modelFile}});
    SweepOptions options;
    options.directory = folder.staging();
    options.threads = threads > 0 ? threads : 1;
    {
      py::gil_scoped_release released;
      runSweep(plan, options);
      writeSweepResults(folder.staging(), plan, "prsls.sweep (Python)", nullptr, options.threads);
    }
    folder.commit();
  }
  // The files' own values: the columns read back as Python reads a CSV, each float exactly the
  // written one (shortest round trip), and the statistics as JSON.
  const py::object io = py::module_::import("io");
  const py::object csv = py::module_::import("csv");
  const py::object numpy = py::module_::import("numpy");
  py::dict columns;
  {
    const py::object handle = py::module_::import("builtins").attr("open")((fs::path(directory) / "sweep.csv").string(),
                                                                          py::arg("newline") = "");
    const py::list rows = py::list(csv.attr("reader")(handle));
    handle.attr("close")();
    const py::list header = rows[0];
    for (py::ssize_t c = 0; c < static_cast<py::ssize_t>(header.size()); ++c) {
      py::list cells;
      for (py::ssize_t r = 1; r < static_cast<py::ssize_t>(rows.size()); ++r) cells.append(py::list(rows[r])[c]);
      try {
        columns[header[c]] = numpy.attr("array")(cells, py::arg("dtype") = "float64");
      } catch (const py::error_already_set&) {
        columns[header[c]] = cells;  // words: a verdict, a formulation
      }
    }
  }
  py::dict result;
  result["columns"] = columns;
  const py::object handle = py::module_::import("builtins").attr("open")((fs::path(directory) / "sweep.json").string());
  result["statistics"] = py::module_::import("json").attr("load")(handle);
  handle.attr("close")();
  result["directory"] = out ? py::object(py::str(directory)) : py::object(py::none());
  return result;
}

}  // namespace
}  // namespace prsls::python

PYBIND11_MODULE(_core, m) {
  using namespace prsls;
  using namespace prsls::python;
  m.doc() = "prsls: the parachute retraction soft landing simulator (the library behind the prsls program)";
  m.attr("__version__") = PRSLS_VERSION_STRING;

  // prsls.InputError: the command line's one-line message, with the file, line and key it names.
  static py::exception<InputError> inputError(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const InputError& error) {
      py::object instance = py::reinterpret_borrow<py::object>(inputError.ptr())(error.what());
      instance.attr("file") = error.file();
      instance.attr("line") = error.line();
      instance.attr("key") = error.key();
      instance.attr("reason") = error.reason();
      PyErr_SetObject(inputError.ptr(), instance.ptr());
    }
  });

  py::class_<PyScenario>(m, "Scenario", "A validated scenario (immutable); Scenario.load reads a YAML file")
      .def_static("load", &loadScenario, py::arg("path"), "Reads and validates a scenario file (prsls.InputError when bad)")
      .def_static("from_dict", &scenarioFromDict, py::arg("values"), py::arg("base_directory") = ".",
                  py::arg("name") = "<dict>", "A scenario from a dict of the YAML's structure")
      .def("with_values", &withValues, py::arg("values"),
           "A copy with dotted keys set as a person writes them, e.g. {'payload.weight': '70 lbf'}")
      .def_property_readonly("name", [](const PyScenario& s) { return s.scenario->name; })
      .def_property_readonly("file", [](const PyScenario& s) { return s.file; })
      .def_property_readonly("model", [](const PyScenario& s) { return s.scenario->modelFile; })
      .def("to_yaml", [](const PyScenario& s) {
        YAML::Emitter out;
        out << s.document;
        return std::string(out.c_str());
      }, "The scenario's YAML as it stands (with_values' keys included)")
      .def("__repr__", [](const PyScenario& s) { return "<prsls.Scenario '" + s.scenario->name + "' from " + s.file + ">"; });

  py::class_<PyRun>(m, "Run", "A run's result: summary (summary.json), history (history.csv's columns), end_reason")
      .def_property_readonly("summary", &PyRun::summary)
      .def_property_readonly("history", &PyRun::history)
      .def_property_readonly("end_reason", &PyRun::endReason)
      .def_property_readonly("engine", &PyRun::engine)
      .def("__repr__", [](const PyRun& r) { return "<prsls.Run " + r.engine() + ", " + r.endReason() + ">"; });

  const auto options = [](const std::string& engine, const std::optional<std::string>& formulation,
                          const std::optional<std::string>& scheme, const std::optional<std::string>& pistonStep,
                          const std::optional<double>& accuracy, const std::optional<std::string>& integrator,
                          const std::optional<std::string>& solver, const std::optional<std::string>& outputInterval,
                          const std::optional<std::string>& targetSpeed) {
    RunOptions o;
    o.engine = engine;
    o.simulation = {formulation.value_or(""), scheme.value_or(""), pistonStep.value_or("")};
    o.accuracy = accuracy;
    o.integrator = integrator.value_or("");
    o.solver = solver.value_or("");
    o.outputInterval = outputInterval.value_or("");
    o.targetSpeed = targetSpeed.value_or("");
    return o;
  };
  m.def(
      "run",
      [options](const PyScenario& s, const std::string& engine, const std::optional<std::string>& formulation,
                const std::optional<std::string>& scheme, const std::optional<std::string>& pistonStep,
                const std::optional<double>& accuracy, const std::optional<std::string>& integrator,
                const std::optional<std::string>& solver, const std::optional<std::string>& outputInterval,
                const std::optional<std::string>& targetSpeed, const std::optional<std::string>& out, bool force) {
        return run(s, options(engine, formulation, scheme, pistonStep, accuracy, integrator, solver, outputInterval, targetSpeed),
                   out, force);
      },
      py::arg("scenario"), py::kw_only(), py::arg("engine") = "auto", py::arg("formulation") = py::none(),
      py::arg("scheme") = py::none(), py::arg("piston_step") = py::none(), py::arg("accuracy") = py::none(),
      py::arg("integrator") = py::none(), py::arg("solver") = py::none(), py::arg("output_interval") = py::none(),
      py::arg("target_speed") = py::none(), py::arg("out") = py::none(), py::arg("force") = false,
      "Runs a scenario as `prsls run` does (the GIL released); out= writes the same files");
  m.def(
      "activation",
      [options](const PyScenario& s, const py::object& from, const py::object& to, const py::object& step,
                const py::object& altimeterError, const py::object& cliffMargin, const py::object& altimeterSd,
                const std::optional<std::string>& targetSpeed, const std::string& engine,
                const std::optional<std::string>& formulation, const std::optional<std::string>& scheme,
                const std::optional<double>& accuracy, const std::optional<std::string>& integrator,
                const std::optional<std::string>& solver, long triggerDraws, const std::optional<std::string>& out, bool force) {
        if (triggerDraws < 0 || triggerDraws > 1000000)
          throw InputError("", 0, "trigger_draws", "expected a whole number from 0 to 1000000");
        return activation(s,
                          options(engine, formulation, scheme, std::nullopt, accuracy, integrator, solver, std::nullopt, targetSpeed),
                          from, to, step, altimeterError, cliffMargin, altimeterSd, triggerDraws, out, force);
      },
      py::arg("scenario"), py::kw_only(), py::arg("from_") = py::none(), py::arg("to") = py::none(),
      py::arg("step") = py::none(), py::arg("altimeter_error") = py::none(), py::arg("cliff_margin") = py::none(),
      py::arg("altimeter_sd") = py::none(), py::arg("target_speed") = py::none(), py::arg("engine") = "auto",
      py::arg("formulation") = py::none(), py::arg("scheme") = py::none(), py::arg("accuracy") = py::none(),
      py::arg("integrator") = py::none(), py::arg("solver") = py::none(), py::arg("trigger_draws") = 0, py::arg("out") = py::none(),
      py::arg("force") = false,
      "Impact speed against activation height, as `prsls activation`: activation.json's keys and the grid as arrays");
  m.def("sweep", &sweep, py::arg("file"), py::kw_only(), py::arg("threads") = 1, py::arg("engine") = py::none(),
        py::arg("formulation") = py::none(), py::arg("scheme") = py::none(), py::arg("target_speed") = py::none(),
        py::arg("altimeter_error") = py::none(), py::arg("cliff_margin") = py::none(), py::arg("out") = py::none(),
        py::arg("force") = false,
        "A sweep as `prsls sweep` runs it: sweep.csv's columns as arrays and sweep.json's statistics");
  m.def("load_plugin", &loadPlugin, py::arg("path"), "Loads a library of force types, as `prsls --plugin`");
  m.def("loaded_plugins", &loadedPlugins, "The plugin libraries loaded so far");
}
