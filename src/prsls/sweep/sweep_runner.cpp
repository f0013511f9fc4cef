#include "prsls/sweep/sweep_runner.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <malloc.h>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "prsls/analytic/linear_acceleration_scheme.hpp"
#include "prsls/multibody/simbody_engine.hpp"
#include "prsls/util/number_format.hpp"
#include "prsls/scenario/output_units.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/scenario/input_error.hpp"
#include "prsls/scenario/scenario_loader.hpp"
#include "prsls/sweep/case_study.hpp"
#include "prsls/sweep/detail/sweep_csv.hpp"
#include "prsls/touchdown/activation_study.hpp"
#include "prsls/touchdown/detail/ground_dependence.hpp"

namespace prsls {
namespace {

namespace fs = std::filesystem;

/// summary.json's flat keys that go into the sweep (all but the scenario's name and the
/// engine, which every row shares).
bool inSweep(const std::string& key) { return key != "scenario" && key != "engine"; }

const std::vector<std::string>& summaryColumns() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> names;
    for (const SummaryField& field : summaryFields(Summary{}))
      if (inSweep(field.key)) names.push_back(field.key);
    return names;
  }();
  return keys;
}

const char* kStudyColumns[] = {"optimal_activation_height_in", "min_impact_speed_in_s", "robust_activation_height_in",
                               "robust_worst_impact_speed_in_s", "drop_at_full_stroke_in", "speed_margin_ft_s",
                               "cliff_margin_ft"};

/// A landing on a pad's columns, after the study's, where the plan's base has a pad.
const char* kLandingColumns[] = {"landing_peak_load_factor", "landing_peak_load_factor_filtered", "landing_peak_deceleration_g",
                                 "landing_mean_deceleration_g", "pad_stroke_used_in", "rebound_height_in",
                                 "landing_time_to_rest_s", "landing_energy_absorbed_ftlbf", "pad_bottomed_out", "over_g"};

/// A planar model's touchdown (summary.json's drift keys), after the landing's, where the plan's
/// cases may drift; `tips_over` where the tip-over margin is negative.
const char* kDriftColumns[] = {"impact_vertical_speed_ft_s", "impact_horizontal_speed_ft_s", "impact_resultant_speed_ft_s",
                               "swing_angle_at_impact_deg", "swing_rate_at_impact_deg_s", "drift_ft",
                               "tip_over_margin_ftlbf", "tips_over"};

/// The drift's cells of a case, in kDriftColumns' order (empty without a touchdown on a planar model).
std::string driftCells(const Summary& summary) {
  if (!summary.drift) return std::string(std::size(kDriftColumns), ',');
  const RunResult::Drift& d = *summary.drift;
  using report_units::feet;
  const double degree = 180 / M_PI, footPound = report_units::fromFeet(1) * report_units::factors().poundForce;
  const auto number = [](double value) { return "," + formatRoundTrip(value, "drift value"); };
  return number(feet(d.verticalSpeed)) + number(feet(d.horizontalSpeed)) + number(feet(std::hypot(d.verticalSpeed, d.horizontalSpeed))) +
         number(d.swingAngle * degree) + number(d.swingRate * degree) + number(feet(d.distance)) +
         (d.tipOverMargin ? number(*d.tipOverMargin / footPound) + (*d.tipOverMargin < 0 ? ",true" : ",false") : std::string(",,"));
}


/// The landing's cells of a case (its own run followed onto the pad), in kLandingColumns' order.
std::string landingCells(Engine engine, const Scenario& scenario, double loadFactorLimit) {
  SimbodySettings settings;
  settings.outputInterval = 0;
  const RunResult run = runEngine(engine, scenario, settings);
  if (!run.landing) return std::string(std::size(kLandingColumns), ',');
  using report_units::gees;
  using report_units::inches;
  const RunResult::Landing& l = *run.landing;
  const double footPound = report_units::fromFeet(1) * report_units::factors().poundForce;
  const auto number = [](double value) { return "," + formatRoundTrip(value, "landing value"); };
  return number(l.peakLoadFactor) + number(l.peakLoadFactorFiltered) + number(gees(l.peakDeceleration)) +
         number(gees(l.meanDeceleration)) + number(inches(l.strokeUsed)) + number(inches(l.reboundHeight)) +
         (l.timeToRest ? number(*l.timeToRest) : ",") + number(l.energyAbsorbed / footPound) +
         (l.bottomedOut ? ",true" : ",false") + (l.peakLoadFactor > loadFactorLimit ? ",true" : ",false");
}

/// A case's landing in one word: its own run's where it meets the ground (an activation height),
/// else the activation study's at its robust height (the optimum's hover where no height is
/// robust), or the run's failure (a stall, the payload thrown upward).
Outcome caseOutcome(const Summary& summary, const std::optional<ActivationStudy>& study, double targetSpeed) {
  if (summary.impact || summary.outcome == Outcome::Stalled || summary.outcome == Outcome::ThrownUp || !study)
    return summary.outcome;
  if (study->robustFound) return study->robust.speed <= targetSpeed ? Outcome::Soft : Outcome::Hard;
  return study->optimal.hover ? Outcome::Hover : Outcome::Hard;
}

/// A summary field as a sweep.csv cell: empty where absent, round-trip decimals.
std::string cell(const SummaryField& field) {
  struct Cell {
    std::string operator()(std::monostate) const { return ""; }
    std::string operator()(double value) const { return formatRoundTrip(value, "sweep value"); }
    std::string operator()(long value) const { return std::to_string(value); }
    std::string operator()(bool value) const { return value ? "true" : "false"; }
    std::string operator()(const std::string& value) const { return value; }
  };
  return std::visit(Cell{}, field.value);
}

/// A verdict for the last column: no commas or line breaks.
std::string clean(std::string text) {
  for (char& c : text)
    if (c == ',' || c == '\n' || c == '\r' || c == '"') c = ';';
  return text;
}

/// Every case allocates and frees about the same memory (a run's history, the study's grids).
/// glibc would hand the freed top of the heap back to the kernel after each case and fault it
/// in again for the next (a quarter of a sweep's time went to brk and TLB flushes), so freed
/// memory up to 32 MB stays in the process for the next case; the peak stays what one case
/// per thread needs.
bool keepFreedMemoryForTheNextCase() {
  mallopt(M_TRIM_THRESHOLD, 32 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  return true;
}

}  // namespace

void releaseFreedMemory() { malloc_trim(0); }

bool isFailedRow(const std::string& row) {
  return row.find(",invalid: ") != std::string::npos || row.find(",failed: ") != std::string::npos;
}

std::string sweepHeader(const SweepPlan& plan) {
  std::string header = "case";
  for (const auto& column : plan.columns()) header += "," + column;
  for (const auto& key : summaryColumns()) header += "," + key;
  for (const char* key : kStudyColumns) header += std::string(",") + key;
  if (plan.landingColumns)
    for (const char* key : kLandingColumns) header += std::string(",") + key;
  if (plan.driftColumns)
    for (const char* key : kDriftColumns) header += std::string(",") + key;
  return header + ",verdict";
}

std::string sweepRow(const SweepPlan& plan, long index) {
  static const bool tuned = keepFreedMemoryForTheNextCase();
  (void)tuned;
  std::string row = std::to_string(index);
  for (const std::string& value : plan.valueTexts(index)) row += "," + value;
  // A row the case never got to: its outcome says why, every other result is empty.
  const auto failedRow = [&](Outcome outcome, const std::string& verdict) {
    std::string cells;
    for (const std::string& key : summaryColumns()) cells += "," + (key == "outcome" ? std::string(toString(outcome)) : "");
    return row + cells + std::string(std::size(kStudyColumns), ',') +
           (plan.landingColumns ? std::string(std::size(kLandingColumns), ',') : std::string()) +
           (plan.driftColumns ? std::string(std::size(kDriftColumns), ',') : std::string()) + "," + verdict;
  };
  try {
    const Scenario scenario = plan.scenarioOf(index);
    const CaseSettings& settings = plan.settings;
    const CaseRuns runs = caseRuns(caseEngine(settings.engine, scenario), scenario);
    const CaseDescent& descent = runs.descent;
    const Summary summary = summarize(runs.ownRun(), settings.targetSpeed);
    // Where the wind depends on the ground, the case's run stands for its own activation height
    // only: no study of other heights is read off it (its columns stay empty).
    const auto s = airDependsOnGround(scenario)
                       ? std::nullopt
                       : activationStudyOf(descent, {settings.altimeterError, settings.targetSpeed, settings.cliffMargin, {}});
    const Outcome outcome = caseOutcome(summary, s, settings.targetSpeed);
    for (const SummaryField& field : summaryFields(summary))
      if (inSweep(field.key)) row += "," + (field.key == "outcome" ? std::string(toString(outcome)) : cell(field));
    std::string study(std::size(kStudyColumns), ',');
    if (s) {
      using report_units::feet;
      using report_units::inches;
      const auto robust = [&](double value, const char* what) {
        return s->robustFound ? formatRoundTrip(value, what) : std::string();
      };
      study = "," + formatRoundTrip(inches(s->optimal.activationHeight), "optimal") + "," +
              formatRoundTrip(inches(s->optimal.speed), "min impact") + "," +
              robust(inches(s->robust.activationHeight), "robust") + "," + robust(inches(s->robust.speed), "robust worst") +
              "," + formatRoundTrip(inches(*s->dropAtFullStroke), "cliff") + "," +
              robust(feet(s->speedMargin), "speed margin") + "," +
              (s->cliffMargin ? formatRoundTrip(feet(*s->cliffMargin), "cliff margin") : std::string());
    }
    const std::string landing =
        scenario.landing.followed() ? landingCells(caseEngine(settings.engine, scenario), scenario, settings.loadFactorLimit) : "";
    const std::string drift = plan.driftColumns ? driftCells(summary) : "";
    return row + study + landing + drift + "," + toString(summary.endReason);
  } catch (const InputError& error) {
    return failedRow(Outcome::Invalid, "invalid: " + clean(error.what()));
  } catch (const std::exception& error) {
    return failedRow(Outcome::Invalid, "failed: " + clean(error.what()));
  }
}

SweepOutcome runSweep(const SweepPlan& plan, const SweepOptions& options) {
  SweepCsv csv(options.directory, plan, sweepHeader(plan), options.resume);
  SweepOutcome outcome;
  outcome.cases = plan.caseCount();
  outcome.resumedFrom = csv.kept();
  if (csv.finished()) return outcome;  // this plan's sweep.csv is already whole

  const long total = outcome.cases;
  const int threads = std::max(1, options.threads);
  // Workers take consecutive cases a block at a time and hand their rows over together: one
  // wake-up of the writer a block instead of a row (small sweeps take single cases, so every
  // thread gets work).
  const long block = std::clamp((total - csv.kept()) / (64L * threads), 1L, 16L);
  const long window = 8L * threads * block;  // finished rows waiting for their turn, at most
  std::mutex mutex;
  std::condition_variable changed;
  std::map<long, std::string> ready;
  long next = csv.kept(), written = csv.kept();
  bool stop = false;  // a failed write stops the workers
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t) {
    workers.emplace_back([&] {
      std::vector<std::string> rows;
      for (;;) {
        long first, last;
        {
          std::unique_lock<std::mutex> lock(mutex);
          changed.wait(lock, [&] { return stop || next >= total || next < written + window; });
          if (stop || next >= total) return;
          first = next;
          last = std::min(total, next + block);
          next = last;
        }
        rows.clear();
        for (long index = first; index < last; ++index) rows.push_back(sweepRow(plan, index));
        std::lock_guard<std::mutex> lock(mutex);
        for (long index = first; index < last; ++index) ready.emplace(index, std::move(rows[static_cast<std::size_t>(index - first)]));
        changed.notify_all();
      }
    });
  }
  const auto stopWorkers = [&] {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    changed.notify_all();
    for (auto& worker : workers) worker.join();
  };
  try {
    std::vector<std::string> rows;  // the next rows in case order, taken together
    while (written < total) {
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return ready.count(written) > 0; });
        rows.clear();
        for (auto found = ready.find(written); found != ready.end() && found->first == written + static_cast<long>(rows.size());
             found = ready.erase(found))
          rows.push_back(std::move(found->second));
      }
      for (const std::string& row : rows)
        if (isFailedRow(row)) ++outcome.failed;
      csv.append(rows);
      {
        std::lock_guard<std::mutex> lock(mutex);
        written += static_cast<long>(rows.size());
      }
      changed.notify_all();
      if (options.progress) options.progress(written, total);
    }
  } catch (...) {
    stopWorkers();
    throw;
  }
  stopWorkers();
  csv.finish();
  releaseFreedMemory();  // what the cases kept for each other, before the statistics need theirs
  return outcome;
}

}  // namespace prsls
