#pragma once
/// @file
/// A slider model's equations of motion assembled once and solved directly, for the multibody
/// engine's direct solver.
///
/// No body of a slider model rotates and every joint's axis is fixed in Ground, so each body's
/// velocity is its slider chain's Σ aₖ·uₖ and the mass matrix is constant,
/// M_kl = Σᵢ mᵢ·(aₖ·a_l) over the bodies i whose chain holds both k and l; the couplings are
/// linear, G·u = 0 with G constant. With the piston free or locked (its row then gone), the
/// accelerations and the couplings' multipliers are linear in the generalized forces Q (a
/// line's coupling, the planar model's, is not linear: its row G(q) and its bias Ġ·u are formed
/// at each evaluation, with M⁻¹ still constant):
///   M·u̇ = Q − Gᵀλ,  G·u̇ = 0   ⇒   λ = S⁻¹·G·M⁻¹·Q,  u̇ = M⁻¹·(Q − Gᵀλ),  S = G·M⁻¹·Gᵀ,
/// (λ signed as Simbody's multipliers), so both matrices are computed once per lock. Q comes
/// from the force elements' plain forms (slider_form.hpp): forces on the bodies' origins,
/// Qₖ = Σᵢ aₖ·Fᵢ over the bodies whose chain holds k, and forces along the sliders. Each
/// evaluation is then some dozens of flops and the elements' physics, where a Simbody
/// realization of the same three bodies costs about 15 µs.
///
/// Simbody's realization of the same system is the reference: a test holds the accelerations,
/// the line tension, every channel's power and its rate equal to Simbody's at seeded states.

#include <cstddef>
#include <string>
#include <vector>

#include "prsls/multibody/detail/assembled_system.hpp"
#include "prsls/multibody/detail/sampling.hpp"
#include "prsls/multibody/slider_form.hpp"

namespace prsls::multibody {

class SliderEquations {
public:
  /// Why the system needs Simbody's integrators ("" when its equations can be solved directly):
  /// a force element without a plain form, a line's nonlinear coupling, phantom bodies of air,
  /// elements' own states, declared columns, a landing pad, stiff elements.
  static std::string whyNotDirect(const AssembledSystem& system);

  /// The system must pass whyNotDirect.
  explicit SliderEquations(const AssembledSystem& system);

  std::size_t bodies() const { return bodies_; }
  std::size_t channels() const { return channels_; }
  /// The elements' switching functions (slider_form.hpp's SliderSwitches), all of them.
  std::size_t switches() const { return switchCount_; }
  /// For each switch, the state's columns its branch's law reads (the coordinates, then the
  /// rates, of its element's bodies and their parents), or an empty list where the element does
  /// not say (SliderSwitches::bodiesRead).
  std::vector<std::vector<std::size_t>> switchColumns() const;

  /// Scratch for one run's evaluations (the equations are shared between threads).
  struct Workspace {
    explicit Workspace(const SliderEquations& equations);
    SliderMotion motion;
    SliderLoads loads;
    std::vector<double> forces, multipliers;
    /// With a line: G (couplings × n, row-major), M⁻¹·Q, M⁻¹·Gᵀ (n × couplings), S and the bias
    /// Ġ·u, and a line's own coordinates.
    std::vector<double> rows, free, weighted, schur, bias, lineQ, lineU, lineZero, pistonColumn;
  };

  /// The accelerations (m/s² along each slider) at time t, coordinates q and rates u (by body
  /// record; a locked piston's rate is zero), and the multipliers, in `w`; then `w.motion` holds
  /// the whole motion (accelerations included).
  void accelerations(double t, const double* q, const double* u, bool pistonLocked, Workspace& w) const;
  /// The force a locked piston's stop exerts on it along its travel at the instant in `w` (after
  /// accelerations() with the piston locked), N, positive pushing it toward retraction: what its
  /// row of M·u̇ = Q − Gᵀλ + R leaves (piston_stops.hpp's stopReaction, without a realization).
  double stopReaction(const Workspace& w) const;
  /// The switching functions at time t, coordinates q and rates u, into `out` (switches() of
  /// them); `w.motion` then holds the positions and velocities. The branches the laws hold are
  /// `w.motion.held` (null: by the signs), one a function.
  void switchesAt(double t, const double* q, const double* u, Workspace& w, double* out) const;
  /// Each ledger channel's power (W) at the motion in `w` (after accelerations()).
  void powers(const Workspace& w, double* power) const;
  /// The snapshot of the instant in `w` (after accelerations()), with the works done `works`.
  void snapshot(const Workspace& w, const double* works, bool pistonLocked, Snapshot& snap) const;
  /// An interpolated snapshot's line tension and its declared columns without rates, from the
  /// instant in `w` (after accelerations() at the snapshot's own coordinates and rates).
  void completeRow(const Workspace& w, Snapshot& snap) const;

private:
  /// A line's coupling (line_coupling.hpp): its row among the couplings and its sliders' records.
  struct LineRow {
    std::size_t row;
    const LineLengthCoupling* coupling;
    std::vector<std::size_t> records;
  };
  void fillMotion(double t, const double* q, const double* u, SliderMotion& motion) const;
  /// y = matrix·x for a row-major matrix of y.size() × bodies().
  void multiply(const std::vector<double>& matrix, const std::vector<double>& x, std::vector<double>& y) const;
  void solveWithLines(bool pistonLocked, Workspace& w) const;
  double lineTension(const Workspace& w) const;

  const AssembledSystem& system_;
  std::size_t bodies_ = 0, couplings_ = 0, channels_ = 0;
  std::vector<int> recordOf_;  ///< MobilizedBodyIndex → body record
  SliderBodyLookup lookup_;  ///< body record by its handle's implementation
  std::vector<std::vector<std::size_t>> chains_;  ///< each body's slider chain, itself first
  std::vector<const SliderForce*> forces_;
  std::vector<const SliderSwitches*> switching_;
  std::size_t switchCount_ = 0;
  std::vector<const SliderPower*> channelPowers_;  ///< null where a channel is not metered
  /// Per lock (0 free, 1 piston locked), row-major: u̇ = A·Q (n × n), λ = L·Q (couplings × n).
  std::vector<double> accelerationOf_[2], multiplierOf_[2];
  std::vector<double> inverseMassOf_[2];  ///< M⁻¹ per lock (a locked piston's row and column zero)
  std::vector<double> mass_;              ///< M, row-major
  std::vector<double> linearRows_;        ///< G's constant rows (a line's left zero), row-major
  std::vector<LineRow> lines_;
};

}  // namespace prsls::multibody
