#include "sweep/sweep_runner.hpp"

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "analytic/linear_acceleration_scheme.hpp"
#include "multibody/simbody_engine.hpp"
#include "output/number_format.hpp"
#include "output/report_units.hpp"
#include "output/run_files.hpp"
#include "results/summary.hpp"
#include "scenario/input_error.hpp"
#include "scenario/scenario_loader.hpp"
#include "sweep/case_study.hpp"
#include "touchdown/activation_study.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

/// summary.json keys that go into the sweep (all but the constant and the nested ones).
const std::vector<std::string>& summaryColumns() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> names;
    const nlohmann::ordered_json json = summaryJson(Summary{});
    for (const auto& [key, value] : json.items())
      if (key != "scenario" && key != "stall" && key != "engine" && key != "iteration_limit") names.push_back(key);
    return names;
  }();
  return keys;
}

const char* kStudyColumns[] = {"optimal_activation_height_in", "min_impact_speed_in_s", "robust_activation_height_in",
                               "robust_worst_impact_speed_in_s", "drop_at_full_stroke_in"};

std::string cell(const nlohmann::ordered_json& value) {
  if (value.is_null()) return "";
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number_integer()) return std::to_string(value.get<long>());
  if (value.is_number()) return formatRoundTrip(value.get<double>(), "sweep value");
  if (value.is_string()) return value.get<std::string>();
  return "";
}

/// A verdict for the last column: no commas or line breaks.
std::string clean(std::string text) {
  for (char& c : text)
    if (c == ',' || c == '\n' || c == '\r' || c == '"') c = ';';
  return text;
}

}  // namespace

std::string sweepHeader(const SweepPlan& plan) {
  std::string header = "case";
  for (const auto& column : plan.columns()) header += "," + column;
  for (const auto& key : summaryColumns()) header += "," + key;
  for (const char* key : kStudyColumns) header += std::string(",") + key;
  return header + ",verdict";
}

std::string sweepRow(const SweepPlan& plan, long index) {
  std::string row = std::to_string(index);
  for (double value : plan.valuesOf(index)) row += "," + formatRoundTrip(value, "varied value");
  const std::size_t blanks = summaryColumns().size() + std::size(kStudyColumns);
  try {
    const Scenario scenario = scenarioFromYaml(plan.documentOf(index), plan.baseFile, plan.baseDirectory);
    const RunResult run = runEngine(plan.engine, scenario);
    const Summary summary = summarize(run);
    const nlohmann::ordered_json json = summaryJson(summary);
    for (const auto& key : summaryColumns()) row += "," + cell(json[key]);
    std::string study(std::size(kStudyColumns), ',');
    if (const auto s = activationStudyOf(plan.engine, scenario)) {
      using report_units::inches;
      study = "," + formatRoundTrip(inches(s->optimal.activationHeight), "optimal") + "," +
              formatRoundTrip(inches(s->optimal.speed), "min impact") + "," +
              formatRoundTrip(inches(s->robust.activationHeight), "robust") + "," +
              formatRoundTrip(inches(s->robust.speed), "robust worst") + "," +
              formatRoundTrip(inches(*s->dropAtFullStroke), "cliff");
    }
    return row + study + "," + toString(summary.endReason);
  } catch (const InputError& error) {
    return row + std::string(blanks, ',') + ",invalid: " + clean(error.what());
  } catch (const std::exception& error) {
    return row + std::string(blanks, ',') + ",failed: " + clean(error.what());
  }
}

SweepOutcome runSweep(const SweepPlan& plan, const SweepOptions& options) {
  fs::create_directories(options.directory);
  const fs::path partial = fs::path(options.directory) / "sweep.csv.partial";
  const fs::path finished = fs::path(options.directory) / "sweep.csv";
  const std::string header = sweepHeader(plan);
  SweepOutcome outcome;
  outcome.cases = plan.caseCount();

  long start = 0;
  if (options.resume && fs::exists(partial)) {
    std::ifstream in(partial, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const auto headerEnd = text.find('\n');
    if (headerEnd == std::string::npos || text.substr(0, headerEnd) != header)
      throw InputError(partial.string(), 1, "", "not the partial result of this sweep (its header differs)");
    const std::size_t complete = text.rfind('\n') + 1;  // drop a row cut short by the interrupt
    start = static_cast<long>(std::count(text.begin() + static_cast<long>(headerEnd) + 1,
                                         text.begin() + static_cast<long>(complete), '\n'));
    fs::resize_file(partial, complete);
  } else if (options.resume && fs::exists(finished)) {
    outcome.resumedFrom = outcome.cases;
    return outcome;  // already complete
  } else {
    std::ofstream(partial, std::ios::binary | std::ios::trunc) << header << '\n';
  }
  outcome.resumedFrom = start;

  std::FILE* out = std::fopen(partial.c_str(), "ab");
  if (!out) throw std::runtime_error("cannot write " + partial.string());
  const long total = outcome.cases;
  const int threads = std::max(1, options.threads);
  const long window = 8L * threads;  // finished rows waiting for their turn, at most
  std::mutex mutex;
  std::condition_variable changed;
  std::map<long, std::string> ready;
  long next = start, written = start;
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t) {
    workers.emplace_back([&] {
      for (;;) {
        long index;
        {
          std::unique_lock<std::mutex> lock(mutex);
          changed.wait(lock, [&] { return next >= total || next < written + window; });
          if (next >= total) return;
          index = next++;
        }
        std::string row = sweepRow(plan, index);
        std::lock_guard<std::mutex> lock(mutex);
        ready.emplace(index, std::move(row));
        changed.notify_all();
      }
    });
  }
  while (written < total) {
    std::string row;
    {
      std::unique_lock<std::mutex> lock(mutex);
      changed.wait(lock, [&] { return ready.count(written) > 0; });
      row = std::move(ready[written]);
      ready.erase(written);
    }
    if (row.find(",invalid: ") != std::string::npos || row.find(",failed: ") != std::string::npos) ++outcome.failed;
    row += '\n';
    std::fwrite(row.data(), 1, row.size(), out);
    std::fflush(out);
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++written;
    }
    changed.notify_all();
    if (options.progress) options.progress(written, total);
  }
  for (auto& worker : workers) worker.join();
  std::fclose(out);
  fs::rename(partial, finished);
  return outcome;
}

}  // namespace prsls
