#pragma once
/// @file
/// One case of a trade study: the scenario's own run (its summary) and, from one run that goes
/// on past full stroke, its activation study with the default request (1 ft to 5 ft above the
/// cliff, 1 in steps, ±1 ft altimeter error, 10 ft/s). Shared by `sweep` and `design`.

#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "prsls/results/summary.hpp"
#include "prsls/touchdown/activation_study.hpp"

namespace prsls {

/// Runs a case of `scenario` on "analytic" or "simbody" (the latter with one row per step: what
/// a summary and an impact curve need).
RunResult caseRun(const std::string& engine, const Scenario& scenario);

/// The default activation request for a curve (see above); nullopt if the run never reaches
/// full stroke (no cliff to place the range by).
std::optional<ActivationRequest> defaultActivationRequest(const ImpactCurve& curve);

/// The run an activation study reads, never meeting the ground: on the analytic engine the
/// run to full stroke (the scenario's own run when it has no activation height) with the
/// lock and locked descent in closed form; on the multibody engine a run on to max_time.
struct CaseDescent {
  RunResult run;
  std::optional<LockedTail> tail;
};
CaseDescent caseDescent(const std::string& engine, const Scenario& scenario);

/// A case's runs: its own (what its summary reads) and the descent its activation study reads.
/// On the analytic engine one run serves both: without an activation height the case's run is
/// the run to full stroke; with one, the run to the ground comes from the same pass as the run
/// past it (runAdaptiveToGroundAndPast, runStationsToGroundAndPast). On the multibody engine the
/// case's own run is a second run.
struct CaseRuns {
  CaseDescent descent;
  std::optional<RunResult> own;  ///< nullopt: the case's own run is descent.run
  const RunResult& ownRun() const { return own ? *own : descent.run; }
};
CaseRuns caseRuns(const std::string& engine, const Scenario& scenario);

/// The activation study of a case's descent with the default request (its altimeter error and
/// target speed overridden when given), or nullopt when there is none to make.
std::optional<ActivationStudy> activationStudyOf(const CaseDescent& descent,
                                                 std::optional<double> altimeterError = std::nullopt,
                                                 std::optional<double> targetSpeed = std::nullopt);

/// The activation study of `scenario` with the default request (its altimeter error and target
/// speed overridden when given), or nullopt when there is none to make.
std::optional<ActivationStudy> activationStudyOf(const std::string& engine, const Scenario& scenario,
                                                 std::optional<double> altimeterError = std::nullopt,
                                                 std::optional<double> targetSpeed = std::nullopt);

/// Sets a dotted key of a scenario document to `text` (creating mappings on the way).
void setDottedKey(YAML::Node document, const std::string& dotted, const std::string& text);

}  // namespace prsls
