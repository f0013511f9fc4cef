#pragma once
/// @file
/// Impact speed against activation height from a single run. Until the payload touches the
/// ground nothing depends on where the ground is, so one run that goes on past full stroke
/// (through the lock and the locked descent) answers every activation height: the impact at
/// height H is where that run's payload has dropped H. The locked descent may come as rows of
/// the run (any engine) or in closed form (LockedTail: the analytic engine's, a run that ends
/// at full stroke). SI units.

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "prsls/numerics/dense_output.hpp"
#include "prsls/physics/locked_descent.hpp"
#include "prsls/results/run_result.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

struct ImpactPoint {
  double activationHeight = 0;
  double speed = 0;  ///< payload speed at ground contact, positive
  double time = 0;   ///< from valve opening
  ImpactPhase phase = ImpactPhase::Retracting;
  /// A hover (results/outcome.hpp): under 1 ft/s after more than 0.5 s in the last foot under
  /// 1 ft/s; set by the activation study, which never calls one a soft landing.
  bool hover = false;
};

/// Impacts where no run stands for another: air that depends on where the ground is (a sheared
/// or turbulent wind, the density read at altitude), so that each activation height is a run
/// of its own, fired there. Built above the engines (sweep/case_study.hpp: impactsByRunOf).
struct ImpactsByRun {
  /// The impact of the run fired at a height (m), nullopt when it does not reach the ground;
  /// its `hover` from that run's own last foot. Called from several threads at once.
  std::function<std::optional<ImpactPoint>(double height)> impactAt;
  /// A run fired from high enough to show the retraction whole (its lock or its stall): what a
  /// study says of the retraction, and its descent plots.
  RunResult describing;
  std::optional<double> dropAtFullStroke;  ///< m: the cliff, where the run fired there locks as it lands
  double reach = 0;                        ///< m: the highest height asked of it
};

class ImpactCurve {
public:
  /// Heights each a run of its own (ImpactsByRun). Batches of heights (grids) run on the
  /// machine's cores, each height once. (Programs: sweep/case_study.hpp's curveOfRunsAtEachHeight.)
  PRSLS_INTERNAL explicit ImpactCurve(ImpactsByRun runs);
  /// `run` must not have stopped at the ground (its activation height, if any, is ignored).
  /// With `tail`, the run ends at full stroke and heights beyond its drop there land on the
  /// closed-form locked descent.
  explicit ImpactCurve(const RunResult& run, std::optional<LockedTail> tail = std::nullopt);
  /// The curve reads the run it is made from, which must outlive it: not a temporary.
  explicit ImpactCurve(RunResult&& run, std::optional<LockedTail> tail = std::nullopt) = delete;

  /// The impact for activation height `height`, or nullopt if the run ended before the
  /// payload had dropped that far. The payload's path between rows is the quintic through
  /// their position, velocity and acceleration.
  std::optional<ImpactPoint> at(double height) const;

  /// The impacts at heights from + k·step, k = 0 … count − 1 (increasing), in one walk along
  /// the run (nullopt where it does not reach): what a grid needs, two Newton steps a height.
  std::vector<std::optional<ImpactPoint>> pointsOnGrid(double from, double step, long count) const;

  /// The impact speeds at heights from + k·step, k = 0 … count − 1 (increasing), in one walk
  /// along the run: +infinity where the run does not reach. What a fine grid needs, at the cost
  /// of two Newton steps per height.
  std::vector<double> speedsOnGrid(double from, double step, long count) const;

  /// The impact speeds at `heights` (increasing), as speedsOnGrid.
  std::vector<double> speedsAt(const std::vector<double>& heights) const;

  /// The largest height the run covers.
  double reach() const { return reach_; }
  /// Payload drop at full stroke (the cliff), if the piston got there.
  std::optional<double> dropAtFullStroke() const { return dropAtLock_; }
  /// The run the curve comes from (runs each height: the describing one).
  const RunResult& run() const { return run_; }
  /// Each height a run of its own: a landing's hover is that run's (ImpactPoint::hover), not
  /// read off the heights below it.
  PRSLS_INTERNAL bool runsEachHeight() const { return byRun_ != nullptr; }

private:
  /// The impacts at `heights`, each height's run once, on the machine's cores.
  PRSLS_INTERNAL std::vector<std::optional<ImpactPoint>> runEach(const std::vector<double>& heights) const;

  /// Walks increasing heights heightAt(0 … count − 1), handing each impact (or nullopt) to `emit`; the
  /// locked descent's times only when `times` (its speeds need none).
  template <typename HeightAt, typename Emit>
  void walk(long count, HeightAt heightAt, bool times, Emit emit) const;
  /// The first segment (index into segments_) whose end reaches `height`, from `hint` on.
  std::size_t segmentReaching(double height, std::size_t hint) const;
  /// The impact on `segment` (its time only when `time`).
  ImpactPoint onSegment(std::size_t segment, double height, bool time) const;

  std::shared_ptr<const ImpactsByRun> byRun_;  // before run_, which may refer to its run
  const RunResult& run_;
  std::optional<LockedTail> tail_;
  /// The payload's drop between consecutive rows that move forward in time (a locked row at
  /// the lock's instant is skipped, so a height equal to the drop at full stroke lands just
  /// before the lock).
  struct Segment {
    numerics::QuinticSegment drop;
    double highest;  ///< running maximum of the drop at the segment's end
    bool locked;     ///< its end row has the piston locked
  };
  std::vector<Segment> segments_;
  double reach_ = 0;
  /// The highest drop of the rows: a light payload can drop further while retracting than
  /// where the piston locks, and every height up to here is first reached on the rows.
  double rowsReach_ = 0;
  std::optional<double> dropAtLock_;
};

}  // namespace prsls

PRSLS_PUBLIC_END
