#pragma once
/// @file
/// Radau IIA of order 5 (three stages, L-stable, stiffly accurate): the implicit Runge–Kutta
/// method of Hairer and Wanner's RADAU5 (Solving Ordinary Differential Equations II, §IV.8),
/// written again for the direct solver's stiff models on plain arrays. The stage equations are
/// solved by simplified Newton on the method's eigen-decomposition (one real and one complex
/// system of the coupled components, or of their rates' half in the second-order form), the
/// Jacobian by differences and reused while Newton converges fast, the matrices refactored only
/// when the step changes by more than a fifth; the error is the embedded order-3 estimate
/// filtered through the real system (so stiff components do not inflate it), and the step
/// follows Gustafsson's predictive controller. A law with branches (setSwitches) is held to one
/// branch through each step and turned where a switching function changes sign. What it
/// replaces is CPodes' BDF, whose per-step vector arithmetic on SimTK::Vector cost four fifths
/// of an elastic-line run.
///
/// `coupled` leading components are those the rates depend on; the rest (work integrals, the
/// ledger's quadratures) only follow, so the Jacobian has zero columns there and the linear
/// systems are solved on the coupled block, the rest by substitution.

#include <complex>
#include <cstddef>
#include <functional>
#include <vector>

#include "prsls/numerics/detail/dense_lu.hpp"

namespace prsls::numerics {

class RadauIIA {
public:
  /// rate(t, y, ẏ): the system's rates at time t (arrays of the system's size).
  using Rate = std::function<void(double t, const double* y, double* rate)>;

  struct Settings {
    /// Error control per component: |error| ≤ absolute + relative·|y| (the rates' own units).
    double relativeTolerance = 1e-8, absoluteTolerance = 1e-10;
    double maxStep = 0;  ///< s; 0: no cap
    double initialStep = 1e-4;  ///< s
    std::size_t maxSteps = 5'000'000;  ///< steps (accepted and rejected) before it gives up
    /// The coupled components are coordinates and then their rates (ẋ = v exactly, as a slider
    /// model's): the linear systems shrink to the rates' half (RADAU5's second-order form), an
    /// eighth of the factorization's work and a quarter of each solve's.
    bool secondOrder = false;
    /// The quadratures are parts of one sum (a ledger's works): each held to the relative
    /// tolerance of the largest of them, not of its own size (a work still near zero would
    /// otherwise hold the steps to its absolute tolerance).
    bool quadraturesTogether = false;
  };

  /// g(t, y, out): switching functions, each continuous, whose signs choose the branches of the
  /// rates' law (a line taut or slack).
  using Switches = std::function<void(double t, const double* y, double* g)>;

  struct Counts {
    std::size_t accepted = 0, rejected = 0, evaluations = 0, jacobians = 0, factorizations = 0;
    std::size_t turns = 0;  ///< steps that ended turning a branch
    std::size_t partialJacobians = 0;  ///< of the jacobians, those of a turn's columns only
  };

  /// A system of `size` components of which the first `coupled` are those the rates depend on.
  RadauIIA(std::size_t size, std::size_t coupled, Rate rate, const Settings& settings);

  /// Holds the branches of a law with switching functions through each step: the rates are
  /// evaluated on branches() (1 on, 0 off; the caller's rate function reads them), which start
  /// from the functions' signs (on where positive). A step past a sign change is taken again to
  /// the change, located on its collocation polynomial, the branch turned there and the next
  /// step started afresh (a new Jacobian, no stages extrapolated across the kink): no step
  /// straddles a kink or a jump of the rates, where the error control would shrink the step
  /// again and again, and Newton and the Jacobian see one smooth law.
  void setSwitches(std::size_t count, Switches switches);
  /// Which of the coupled components' columns of the Jacobian each switch's branch changes (an
  /// empty list: all), so that a turn re-evaluates those columns only and keeps the rest, as a
  /// step keeps its whole Jacobian while Newton converges fast; a Newton that then fails gets a
  /// whole new one. Without it every turn costs a whole Jacobian.
  void setSwitchColumns(std::vector<std::vector<std::size_t>> columns);
  const std::vector<signed char>& branches() const { return branches_; }
  /// The branches the last step was taken on (those at its end from the left).
  const std::vector<signed char>& stepBranches() const { return stepBranches_; }
  /// Whether the last step ended turning a branch (its end's rates then differ from the left).
  bool turned() const { return turned_; }

  /// Starts (again) at time t from y (size() values) with the initial step and a new Jacobian.
  void initialize(double t, const double* y);
  /// One accepted step, ending at `endTime` if it would pass it; the time reached. Throws
  /// std::runtime_error when the step falls below the time's resolution or maxSteps is spent.
  double step(double endTime);

  double time() const { return time_; }
  const std::vector<double>& state() const { return y_; }
  const Counts& counts() const { return counts_; }
  std::size_t size() const { return n_; }

private:
  void evaluate(double t, const double* y, double* rate);
  void computeJacobian();
  /// A new Jacobian before the next step: all of it, or after a turn (branches_ against
  /// `before`) only the turned switches' columns where setSwitchColumns says which.
  void requestJacobian();
  void requestJacobianAfterTurn(const std::vector<signed char>& before);
  /// False if an iteration matrix is singular to rounding (the step is then halved).
  bool factorize(double h);
  /// Solves (c·I − J)·x = b in place, c real (x, b real) on the coupled block, the rest by
  /// substitution.
  void solveReal(double* b) const;
  void solveComplex(double* real, double* imaginary) const;
  /// The root mean square of v (size() values) in units of each component's tolerance.
  double norm(const double* v) const;
  /// Each component's tolerance at the state now (Settings::quadraturesTogether), into scale_.
  void updateScale();
  /// Where each switching function changes sign against its branch over the step of `h` whose
  /// stages are in z1_..z3_, as a fraction of the step (the bracket's side past the change, 0 if
  /// it had changed at the start already, 2 if not at all), into crossing_; the earliest returned.
  double locateSwitches(double h);

  std::size_t n_, m_;
  std::size_t half_ = 0;  ///< the coordinates' count with Settings::secondOrder (the systems' size), else 0
  Rate rate_;
  Settings settings_;
  double relative_, absolute_, newtonTolerance_;

  double time_ = 0, h_ = 0, hOld_ = 0;  ///< s: now, the next step, the last accepted one
  double hAccepted_ = 0, errorAccepted_ = 1e-2;  ///< Gustafsson's controller's memory
  double theta_ = 0, newtonContraction_ = 1;    ///< Newton's last contraction rate, θ/(1 − θ)
  bool first_ = true, rejected_ = false, haveContinuation_ = false;
  bool needJacobian_ = true, jacobianFresh_ = false, factored_ = false;
  bool turnedColumnsFresh_ = false;  ///< the Jacobian's turned columns are of this step's start, the rest kept
  double factoredStep_ = 0;  ///< s, the step the matrices were factored for
  Counts counts_;

  Switches switches_;
  std::size_t switchCount_ = 0;
  std::vector<signed char> branches_, stepBranches_;
  std::vector<double> switchesNow_, switchesEnd_, switchesAt_, crossing_, polynomial_;
  bool toSwitch_ = false;        ///< the step being taken ends at the switches located
  bool turned_ = false;
  double stepAfterSwitch_ = 0;   ///< s, the step the controller had before the switch
  std::size_t turnsAtStart_ = 0; ///< branches turned where the step starts (a bound on grazing)
  std::vector<std::vector<std::size_t>> switchColumns_;  ///< setSwitchColumns; empty: none given
  std::vector<std::size_t> pendingColumns_;  ///< the next Jacobian's columns; empty: all
  std::vector<char> pendingMark_;            ///< pendingColumns_ as marks by column

  std::vector<double> scale_;  ///< 1 over each component's tolerance at the state now
  std::vector<double> y_, f0_, z1_, z2_, z3_, w1_, w2_, w3_, continuation_, work_, rate1_, rate2_, rate3_;
  std::vector<double> jacobian_;  ///< ∂ẏ/∂y over all rows, the coupled columns (n × m, row-major)
  /// The iteration matrices (m × m, or the second-order form's half × half Schur complements).
  std::vector<double> realMatrix_, complexReal_, complexImaginary_, reducedRe_, reducedIm_;
  DenseLu real_;
  ComplexDenseLu complex_;
  double realShift_ = 0;
  std::complex<double> complexShift_;
};

}  // namespace prsls::numerics
