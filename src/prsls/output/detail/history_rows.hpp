#pragma once
/// @file
/// The rows history.csv holds, in order: a sensor's steady descent before valve opening, then
/// the run's own (internal: the writer and the run table share them).

#include <vector>

#include "prsls/results/run_result.hpp"

namespace prsls {

/// s between the rows of the steady descent before valve opening: its motion is uniform.
inline constexpr double kDescentRowInterval = 0.05;

/// A sensor's run starts in steady descent above the valve's opening: its rows there, from the
/// run's start every kDescentRowInterval to just before time zero (valve opening), at negative
/// times and steps. Each is the opening row moved back along its steady velocities: the piston
/// on its bottom stop with the valve shut (no gas force), the line carrying the canopy's drag,
/// nothing accelerating, the ledger not yet begun (it counts from valve opening). None for the
/// ideal trigger, whose runs start at valve opening.
std::vector<Station> descentBeforeOpening(const RunResult& run);

/// Calls `row` with every row of history.csv: descentBeforeOpening's, then the run's (its first
/// row's time step then the time since the descent's last row).
template <typename Row>
void forEachHistoryRow(const RunResult& run, Row row) {
  const std::vector<Station> before = descentBeforeOpening(run);
  for (const Station& station : before) row(station);
  for (std::size_t i = 0; i < run.history.size(); ++i) {
    if (i == 0 && !before.empty()) {
      Station opening = run.history.front();
      opening.timeStep = opening.time - before.back().time;
      row(opening);
      continue;
    }
    row(run.history[i]);
  }
}

}  // namespace prsls
