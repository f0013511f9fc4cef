#pragma once
/// @file
/// The headline numbers of a run, computed the same way for every engine from its history.
/// SI units; speeds and drops are positive magnitudes.

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "prsls/results/outcome.hpp"
#include "prsls/results/run_result.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

struct Summary {
  std::string scenario, engine, formulation, gasProcess;
  double terminalVelocity = 0;
  double airDensity = 0;  ///< kg/m³, at the drop zone
  std::optional<TriggerFiring> trigger;  ///< the sensor's firing, when a sensor opened the valve
  std::optional<RunResult::Landing> landing;  ///< the landing on a pad, when followed
  std::optional<RunResult::Drift> drift;      ///< a planar model's drift and swing at first contact
  double initialLineTension = 0, peakLineTension = 0, finalLineTension = 0;
  double peakSuspensionTension = 0;  ///< the suspension lines' largest load (Station::suspensionLoad)
  double minPayloadSpeed = 0, timeOfMinPayloadSpeed = 0, payloadDropAtMinSpeed = 0;
  std::optional<double> strokeTime;  ///< set when the piston reached full stroke
  bool fullStroke = false;
  EndReason endReason = EndReason::FullStroke;
  std::optional<RunResult::Stall> stall;
  std::optional<RunResult::IterationLimit> iterationLimit;
  double payloadSpeedAtEnd = 0;
  double endTime = 0;
  double finalPistonDisplacement = 0;
  double maxPistonDisplacement = 0;  ///< how far the piston got
  bool payloadThrownUpward = false;  ///< the payload moved upward at some point
  double maxEnergyResidual = 0;      ///< largest |residual| over the run
  /// maxEnergyResidual over the ledger's largest term (a work or the kinetic energy's change):
  /// what share of the energy the bookkeeping cannot account for (0 when nothing moved).
  double energyResidualShare = 0;
  double finalGasWork = 0;
  int steps = 0;
  std::string integrator;  ///< RunResult::integrator
  std::optional<RunResult::Lock> lock;
  std::optional<RunResult::Impact> impact;
  double peakPayloadDeceleration = 0;  ///< m/s², the payload's largest upward acceleration
  std::optional<double> impactEnergy;  ///< J, the suspended mass's kinetic energy at ground contact
  /// s: how long the payload was within a foot of the ground under 1 ft/s before it touched
  /// down (the hover rule's measure, results/outcome.hpp); 0 without an impact.
  double slowTimeInLastFoot = 0;
  double targetSpeed = 0;  ///< m/s, the soft-landing goal the outcome is judged against
  Outcome outcome = Outcome::NotLanded;
};

/// A ledger whose residual exceeds this share of its largest term is flagged (summary.json's
/// warnings, the report): the consistent formulation closes to 1e-6 and less, the seed's defect
/// shows a few tenths of a per cent, and an input beyond the physics shows as much as it is.
constexpr double kLedgerWarningShare = 0.01;

/// The soft-landing goal unless one is given: the Army programme's 10 ft/s, m/s.
constexpr double kDefaultTargetSpeed = 3.048;

Summary summarize(const RunResult& run, double targetSpeed = kDefaultTargetSpeed);

/// A summary.json entry: its key and its value in the outputs' units, or none (null).
struct SummaryField {
  std::string key;
  std::variant<std::monostate, double, long, bool, std::string> value;
  const double* number() const { return std::get_if<double>(&value); }
};
/// The summary's entries in summary.json's order and units (inch, pound-force, second; the
/// nested stall and iteration limit excepted): what summary.json, a sweep's columns and the
/// comparisons read, declared once.
std::vector<SummaryField> summaryFields(const Summary& summary);
/// The keys of summary.json whose values are numbers (when the run has them), in its order.
std::vector<std::string> numericSummaryKeys();
/// A summary.json key in words, with its unit: "minimum payload speed (in/s)".
std::string summaryLabel(const std::string& key);

}  // namespace prsls

PRSLS_PUBLIC_END
