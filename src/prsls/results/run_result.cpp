#include "prsls/results/run_result.hpp"

#include <algorithm>

namespace prsls {

const char* toString(EndReason reason) {
  switch (reason) {
    case EndReason::FullStroke: return "full_stroke";
    case EndReason::MaxTime: return "max_time";
    case EndReason::Stalled: return "stalled";
    case EndReason::Touchdown: return "touchdown";
    case EndReason::IterationLimit: return "iteration_limit";
  }
  return "";
}

const char* toString(ImpactPhase phase) { return phase == ImpactPhase::Retracting ? "retracting" : "after_stroke"; }

std::size_t flightRowCount(const RunResult& run) {
  if (!run.landing) return run.history.size();
  // The contact row is the flight's last; the landing's first row, at the same instant, is not.
  std::size_t rows = 0;
  while (rows < run.history.size() && run.history[rows].time < run.landing->contactTime) ++rows;
  return std::min(rows + 1, run.history.size());
}

double totalWork(const Station& s) {
  double extensions = 0;
  for (double work : s.extensionWork) extensions += work;
  return s.gasWork + s.gravityWork + s.dragWork + s.elasticWork + s.dampingWork + s.frictionWork + s.impactWork +
         extensions;
}

}  // namespace prsls
