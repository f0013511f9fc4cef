#pragma once
/// @file
/// One case of a trade study: the scenario's own run (its summary) and, from one run that goes
/// on past full stroke, its activation study with the default request (1 ft to 5 ft above the
/// cliff, 1 in steps, ±1 ft altimeter error, 1 ft below the cliff, 10 ft/s) or the study's
/// settings given. Shared by `sweep` and `design`.

#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "prsls/engines/run_engine.hpp"
#include "prsls/results/summary.hpp"
#include "prsls/touchdown/activation_study.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

/// What a case's activation study asks, where it departs from the default request.
struct StudySettings {
  std::optional<double> altimeterError, targetSpeed, cliffMargin, altimeterSd;
};

/// The engine a case runs on: "analytic" or "simbody" as given, or for "auto" the one `prsls
/// run` chooses for the scenario (engines/run_engine.hpp).
Engine caseEngine(const std::string& engine, const Scenario& scenario);

/// Runs a case of `scenario` (the multibody engine with one row per step: what a summary and an
/// impact curve need).
RunResult caseRun(Engine engine, const Scenario& scenario);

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
CaseDescent caseDescent(Engine engine, const Scenario& scenario);

/// A case's runs: its own (what its summary reads) and the descent its activation study reads.
/// On the analytic engine one run serves both: without an activation height the case's run is
/// the run to full stroke; with one, the run to the ground comes from the same pass as the run
/// past it. On the multibody engine the case's own run is forked from the run past the ground
/// (runToGroundAndPast, engines/run_engine.hpp), or run apart where it cannot be (BDF).
struct CaseRuns {
  CaseDescent descent;
  std::optional<RunResult> own;  ///< nullopt: the case's own run is descent.run
  const RunResult& ownRun() const { return own ? *own : descent.run; }
};
CaseRuns caseRuns(Engine engine, const Scenario& scenario);

/// The activation study of a case's descent with the default request (its altimeter error and
/// target speed overridden when given), or nullopt when there is none to make.
std::optional<ActivationStudy> activationStudyOf(const CaseDescent& descent, const StudySettings& settings = {});

/// The activation study of `scenario` with the default request (its altimeter error and target
/// speed overridden when given), or nullopt when there is none to make.
std::optional<ActivationStudy> activationStudyOf(Engine engine, const Scenario& scenario,
                                                 const StudySettings& settings = {});

/// Runs each height asked on its own, fired there by the ideal trigger (touchdown/impact_curve.hpp):
/// where the air depends on where the ground is, the activation study's impacts. The describing
/// run and the cliff come from runs fired high (100 ft, up to 2700 ft without a lock), then at
/// the cliff found, twice. A run apiece, remembered; at most kMostRunsEachHeight of them
/// (InputError naming --step beyond).
PRSLS_INTERNAL ImpactsByRun impactsByRunOf(Engine engine, const Scenario& scenario, SimbodySettings settings = {});
inline constexpr long kMostRunsEachHeight = 20000;
/// The impact curve of those runs (what `prsls activation` reads where the air depends on the
/// ground).
ImpactCurve curveOfRunsAtEachHeight(Engine engine, const Scenario& scenario, SimbodySettings settings = {});

/// Sets a dotted key of a scenario document to `text` (creating mappings on the way).
void setDottedKey(YAML::Node document, const std::string& dotted, const std::string& text);

}  // namespace prsls

PRSLS_PUBLIC_END
