#pragma once
/// @file
/// The plain form of a force element: its force and its power evaluated on the bodies' motion
/// given as numbers (time, each slider's coordinate and rates, each body's origin in Ground and
/// its rates), without a Simbody State. The multibody engine's direct solver
/// (multibody/detail/slider_equations.hpp) integrates a model whose every force element has
/// this form without realizing a Simbody state: a slider model's mass matrix and couplings are
/// constant, so its equations are assembled once and solved directly. A model with an element
/// that lacks it (a plugin's own Force::Custom, say) runs on Simbody's integrators, as always.
///
/// An element writes its physics once, as a template over a motion (SliderMotion, or the
/// engine's view of a realized Simbody State), and both its Simbody calcForce and this form
/// call it: the two cannot drift apart, and a test holds them equal to rounding.
/// SI units; Ground is URDF's frame (z up).

#include <Simbody.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls::multibody {

class SliderSwitches;

/// Body records by their handles' implementations (&MobilizedBody::getImpl()), a hash without
/// collisions: an element's look-up of its bodies, done at every evaluation, is one multiply
/// and one compare (a linear search over the records had been a tenth of an elastic-line run,
/// and Simbody's own index is a call into its library).
class SliderBodyLookup {
public:
  SliderBodyLookup() = default;
  /// `implementations[r]`: the implementation of the body with record r.
  explicit SliderBodyLookup(const std::vector<const void*>& implementations) {
    // The smallest table of at least twice the records' count in which no two collide; the
    // bound stops at 2^16 slots, past which the look-up says "not found" for the colliding
    // ones (the caller then goes by Simbody's index).
    unsigned bits = 1;
    while ((std::size_t{1} << bits) < 2 * implementations.size()) ++bits;
    for (; bits <= 16; ++bits) {
      shift_ = 64 - bits;
      keys_.assign(std::size_t{1} << bits, nullptr), records_.assign(keys_.size(), 0);
      bool collided = false;
      for (std::size_t r = 0; r < implementations.size() && !collided; ++r) {
        const std::size_t slot = slotOf(implementations[r]);
        collided = keys_[slot] != nullptr;
        keys_[slot] = implementations[r], records_[slot] = r;
      }
      if (!collided) return;
    }
    keys_.clear(), records_.clear();
  }
  /// The record of the body whose handle's implementation this is; false if not among them.
  bool find(const void* implementation, std::size_t& record) const {
    if (keys_.empty()) return false;
    const std::size_t slot = slotOf(implementation);
    if (keys_[slot] != implementation) return false;
    record = records_[slot];
    return true;
  }

private:
  std::size_t slotOf(const void* implementation) const {
    return static_cast<std::size_t>((reinterpret_cast<std::uintptr_t>(implementation) * std::uint64_t{0x9E3779B97F4A7C15}) >> shift_);
  }
  unsigned shift_ = 63;
  std::vector<const void*> keys_;
  std::vector<std::size_t> records_;
};

/// The motion of every body of a slider model at one instant. Bodies are addressed by their
/// Simbody handles, as the elements hold them; the solver fills the arrays by body record.
class SliderMotion {
public:
  /// `recordOf[i]`: the record of the body with MobilizedBodyIndex i (−1: not a slider's).
  SliderMotion(const std::vector<int>& recordOf, std::size_t bodies)
      : q(bodies), u(bodies), udot(bodies), origin(bodies), velocity(bodies), acceleration(bodies),
        recordOf_(recordOf) {}

  double time = 0;  ///< s
  /// By body record: the slider's coordinate (m), its rate (m/s) and acceleration (m/s²); the
  /// body's origin in Ground (m), its velocity and acceleration. Accelerations are known only
  /// where an element is asked for a power rate.
  std::vector<double> q, u, udot;
  std::vector<SimTK::Vec3> origin, velocity, acceleration;

  /// The accessors an element's physics template reads, by its body handle.
  double getTime() const { return time; }
  double sliderCoordinate(const SimTK::MobilizedBody& body) const { return q[record(body)]; }
  double sliderRate(const SimTK::MobilizedBody& body) const { return u[record(body)]; }
  double sliderAcceleration(const SimTK::MobilizedBody& body) const { return udot[record(body)]; }
  const SimTK::Vec3& originLocation(const SimTK::MobilizedBody& body) const { return origin[record(body)]; }
  const SimTK::Vec3& originVelocity(const SimTK::MobilizedBody& body) const { return velocity[record(body)]; }
  const SimTK::Vec3& originAcceleration(const SimTK::MobilizedBody& body) const { return acceleration[record(body)]; }
  std::size_t record(const SimTK::MobilizedBody& body) const {
    std::size_t found = 0;
    if (lookup_ && lookup_->find(&body.getImpl(), found)) return found;
    return static_cast<std::size_t>(recordOf_[static_cast<std::size_t>(static_cast<int>(body.getMobilizedBodyIndex()))]);
  }
  /// The solver's look-up of the records by the bodies' handles, for record().
  void findBodiesBy(const SliderBodyLookup& lookup) { lookup_ = &lookup; }

  /// The branches of a switching element's force law the integrator holds through a step
  /// (SliderSwitches), one a switching function (1 on, 0 off), or null where none are held (the
  /// law then goes by the signs of its switching functions, as its Simbody form always does).
  inline const signed char* heldBranches(const SliderSwitches& element) const;
  /// The branches held (null: none), by switching function in the solver's order
  /// (SliderSwitches::firstSwitch()).
  const signed char* held = nullptr;

private:
  const std::vector<int>& recordOf_;
  const SliderBodyLookup* lookup_ = nullptr;
};

/// What a plain force adds: a force on each body's origin, in Ground (N), and a force along each
/// slider (N), the two ways a Simbody calcForce applies them; by body record.
struct SliderLoads {
  std::vector<SimTK::Vec3> onBody;
  std::vector<double> alongSlider;
  explicit SliderLoads(std::size_t bodies) : onBody(bodies, SimTK::Vec3(0)), alongSlider(bodies, 0.0) {}
};

/// A force element's plain form.
class SliderForce {
public:
  virtual ~SliderForce() = default;
  /// Whether this element can evaluate plainly (one that follows another's force may not).
  virtual bool hasPlainForm() const { return true; }
  /// Adds the element's forces at `motion` (positions and velocities; no accelerations) to `loads`.
  virtual void addLoads(const SliderMotion& motion, SliderLoads& loads) const = 0;
  /// Called once, as the solver's equations are assembled and before they are evaluated, with a
  /// motion of the system: a body's record (SliderMotion::record) is the same in every motion
  /// the solver passes, so an element may keep its bodies' records instead of finding them at
  /// each evaluation (its forces and its powers alike).
  virtual void placeBodies(const SliderMotion& /*motion*/) const {}
};

/// A plain force whose law has branches (a line taut or slack): its force is smooth in the motion
/// on each branch, and each switching function, continuous, is positive exactly where its branch
/// is on. The direct solver's stiff integrator holds the branches through a step (its Newton
/// iterations and its Jacobian see one smooth law), ends a step where a function changes sign
/// and turns the branch there: no step straddles a kink or a jump of the force, where the error
/// control would otherwise shrink the step tenfold, again and again. An element with this form
/// reads the held branches with SliderMotion::heldBranches(*this) in its plain
/// forms (forces and powers alike), and goes by the signs where none is held.
class SliderSwitches {
public:
  virtual ~SliderSwitches() = default;
  virtual std::size_t switchCount() const = 0;
  /// The switching functions at `motion` (positions and velocities), switchCount() of them.
  virtual void switches(const SliderMotion& motion, double* out) const = 0;
  /// The bodies whose motion the element's law reads (its forces and its powers), where it can
  /// say (true): when one of its branches turns, the stiff integrator re-evaluates only those
  /// bodies' columns of its Jacobian (their sliders' and their parents'), not all of them.
  virtual bool bodiesRead(std::vector<SimTK::MobilizedBody>& /*bodies*/) const { return false; }
  /// Where this element's functions start among all of a model's (set by the direct solver's
  /// equations, once, as they are assembled).
  std::size_t firstSwitch() const { return firstSwitch_; }
  void placeSwitches(std::size_t first) const { firstSwitch_ = first; }

private:
  mutable std::size_t firstSwitch_ = 0;  // the same for every assembly of one system
};

const signed char* SliderMotion::heldBranches(const SliderSwitches& element) const {
  return held ? held + element.firstSwitch() : nullptr;
}

/// A power source's plain form (PowerSource's, force_elements.hpp).
class SliderPower {
public:
  virtual ~SliderPower() = default;
  virtual bool hasPlainForm() const { return true; }
  /// W, at positions and velocities.
  virtual double power(const SliderMotion& motion) const = 0;
  /// W/s, with the accelerations known too.
  virtual double powerRate(const SliderMotion& motion) const = 0;
};

}  // namespace prsls::multibody

PRSLS_PUBLIC_END
