#pragma once
/// @file
/// A sweep file: a base scenario and the scalar keys to vary, over a grid, as Monte Carlo
/// draws, or both (every grid point gets the draws). Each case is the base scenario with the
/// varied keys set to "<number> <unit>" text, checked exactly as the scenario loader checks a
/// file (scenarioOf). Draws are a pure function of (seed, case), so
/// any case can be computed alone: results do not depend on threads, ranks or resuming.
///
///   base: ../scenarios/tustin-1994-04-20.yaml      # relative to the sweep file
///   engine: auto                                   # the default; or analytic, simbody
///   grid:
///     retractor.initial_pressure: [180 psi, 220 psi, 260 psi]
///     payload.weight: {from: 40 lbf, to: 80 lbf, steps: 5}
///   monte_carlo:
///     samples: 1000
///     seed: 1
///     vary:
///       parachute.drag_coefficient: {normal: [0.75, 0.0375]}
///       simulation.activation_height: {uniform: [13 ft, 15 ft]}

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "prsls/scenario/quantities.hpp"
#include "prsls/scenario/scenario.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls {

struct GridAxis {
  std::string key;   ///< dotted scenario key
  std::string unit;  ///< "" for a plain number (and for words)
  std::vector<double> values;  ///< the values, or 0, 1, … indices into `words`
  /// A key whose values are words (simulation.formulation: [consistent, seed]): its values.
  std::vector<std::string> words;
};

/// Keys a grid may give words for, and the words each takes.
const std::vector<std::pair<std::string, std::vector<std::string>>>& wordKeys();

/// How every case runs and is judged: the sweep file's engine and what the command line asks.
struct CaseSettings {
  /// auto (each case on the engine `prsls run` would choose for it), analytic or simbody.
  std::string engine = "auto";
  std::optional<Formulation> formulation;  ///< overrides the base's simulation.formulation
  std::optional<Scheme> scheme;            ///< overrides the base's simulation.scheme
  double targetSpeed = 3.048;              ///< m/s, the soft-landing goal (10 ft/s)
  double altimeterError = 0.3048;          ///< m, ± of the activation study's robust height (1 ft)
  double cliffMargin = 0.3048;             ///< m, below the cliff for the robust band (1 ft)
  /// g: a landing whose peak load factor exceeds it is over_g (the Army's 10 g for airbags).
  double loadFactorLimit = 10;
  /// What the rows depend on, in words (part of the plan's fingerprint).
  std::string describe() const;
};

/// What the command line sets of a sweep (each unset leaves the sweep file's or the default).
struct SweepOverrides {
  std::optional<std::string> engine;
  std::optional<Formulation> formulation;
  std::optional<Scheme> scheme;
  std::optional<double> targetSpeed, altimeterError, cliffMargin, loadFactorLimit;
};

/// A key drawn at random. Laws and their parameters (in the axis's unit):
///   normal [mean, sd], lognormal [median, sd of the logarithm], uniform [low, high],
///   triangular [low, mode, high];
/// normal and lognormal may be truncated to [min, max]: a draw outside is drawn again, so draws
/// inside are those of the untruncated law, while at least one draw in a thousand lands inside;
/// a narrower truncation is drawn by the inverse of its CDF (and the plan says so).
/// A plan is refused when a law can draw a value its key does not accept: a normal draw
/// reaches 8.65 standard deviations at most (the generator's resolution), so 0.75 ± 0.0375 for
/// a drag coefficient needs no truncation and 60 ± 15 lbf for a weight does.
struct RandomAxis {
  enum class Law { Normal, Uniform, Lognormal, Triangular } law = Law::Normal;
  std::string key, unit;
  double a = 0, b = 0, c = 0;  ///< the law's parameters, as above
  std::optional<double> min, max;  ///< truncation
  /// The share of the untruncated law inside [min, max]; below 1e-3 the truncated law is drawn
  /// by the inverse of its CDF instead of by rejection (which would draw a thousand times a case).
  double acceptance = 1;
  bool inverseCdf = false;
};
/// The law in words: "normal, mean 0.75, sd 0.0375, truncated to [0.5, 1]".
std::string describeLaw(const RandomAxis& axis);

struct SweepPlan {
  std::string file;
  CaseSettings settings;
  YAML::Node base;  ///< the base scenario's document
  std::string baseFile, baseDirectory;
  std::vector<GridAxis> grid;
  std::vector<RandomAxis> random;
  long samples = 1;  ///< draws per grid point (1 without monte_carlo)
  std::uint64_t seed = 0;
  /// Identifies what the rows depend on: the sweep file, the base scenario and its model (their
  /// bytes), the engine and the program's version (FNV-1a, hexadecimal). A partial sweep.csv is
  /// resumed only by a plan with the same fingerprint.
  std::string fingerprint;

  long caseCount() const;
  /// The varied keys' values of case `index` (grid axes first, then random), in their units
  /// (a word axis's: the word's index).
  std::vector<double> valuesOf(long index) const;
  /// The same as sweep.csv writes them: shortest round-trip numbers, words as words.
  std::vector<std::string> valueTexts(long index) const;
  /// The columns of word axes ("simulation.formulation [-]"): not numbers.
  std::vector<std::string> wordColumns() const;
  /// Column names: "<dotted key> [<unit>]".
  std::vector<std::string> columns() const;
  /// The case's scenario document (a deep copy of the base with the values set).
  YAML::Node documentOf(long index) const;
  /// The case's scenario: the scenario of documentOf(index), as the loader reads it (or its
  /// InputError). Where every varied key is a declared quantity the base gives (or the
  /// activation height), the values are set straight into the base scenario read once, each
  /// checked by the loader's own conversion from the text documentOf would write, and the
  /// loader's checks across keys run again; any refusal is left to the loader itself, on
  /// documentOf, for its message.
  Scenario scenarioOf(long index) const;

  /// The base scenario, read once (set by loadSweepPlan).
  std::shared_ptr<const Scenario> baseScenario;
  /// Each varied key's declaration (grid axes first, then random) when scenarioOf may set it
  /// straight into baseScenario; empty when some key must go through the loader.
  std::vector<const QuantityDeclaration*> directKeys;
  bool basePistonStepGiven = false;  ///< else a varied stroke changes the default piston step
  /// Each varied key's line in the sweep file and its place there ("grid.payload.weight"): a
  /// case the loader refuses is blamed there.
  std::map<std::string, std::pair<int, std::string>> variedAt;
  /// The rows' optional column groups, settled once by loadSweepPlan (every case asks): the
  /// landing's, when the cases land on a pad (the base's: no grid varies a word of it), and the
  /// drift's, when the base or a varied key asks for what only a planar model moves.
  bool landingColumns = false, driftColumns = false;
};

/// The plan in words: "retractor.initial_pressure over 8 values from 160 to 300 psi; ...".
std::string describePlan(const SweepPlan& plan);
/// Each varied key and how it varies, in words, one per key.
std::vector<std::pair<std::string, std::string>> describeAxes(const SweepPlan& plan);

/// Reads and checks a sweep file, with what the command line sets; throws InputError naming
/// file, line and key.
SweepPlan loadSweepPlan(const std::string& path, const SweepOverrides& overrides = {});

}  // namespace prsls

PRSLS_PUBLIC_END
