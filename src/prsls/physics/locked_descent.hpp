#pragma once
/// @file
/// The system after the piston locks at full stroke: the line has a fixed length, so payload,
/// piston and canopy move as one body of mass M (the canopy's apparent mass included) under
/// its weight W and the canopy's drag: M·du/dt = W − C1·u·|u|, u = s + w the descent speed
/// through the air (positive down), s over the ground, w a steady updraft (positive up). Solved
/// in closed form (tanh / coth / tan branches), so the analytic engine's touchdown after the
/// stroke needs no integration; in moving air the ground's distances are the air's less w·t,
/// and a distance's time is found by bisection on them. SI units; t from the lock.

#include "prsls/export.hpp"

namespace prsls {
/// LockedDescent's closed forms through the air (locked_descent.cpp), declared before the
/// public region so that the library keeps them to itself.
struct ThroughTheAir;
}  // namespace prsls

PRSLS_PUBLIC_BEGIN

namespace prsls {

class LockedDescent {
public:
  /// `initialDescentSpeed` over the ground; `verticalWind` below the terminal velocity.
  LockedDescent(double mass, double weight, double dragConstant, double initialDescentSpeed, double verticalWind = 0);

  /// The descent speed over the ground.
  double speed(double t) const;
  /// ds/dt.
  double acceleration(double t) const;
  /// Distance fallen over the ground since the lock (negative while the system still rises).
  double drop(double t) const;
  /// The first time the drop reaches `distance` on the way down: the highest point's time for
  /// a distance at or above it (the highest point's drop is ≤ 0).
  double timeToDrop(double distance) const;

  /// The descent speed over the ground once the drop is `distance`: 0 at and above the highest
  /// point of a rising start. In still air without the time (one exponential).
  double speedAtDrop(double distance) const;

  /// Through the air.
  double terminalVelocity() const { return terminal_; }

private:
  friend struct ThroughTheAir;

  double mass_, weight_, drag_, wind_;
  double terminal_;  ///< √(W/C1)
  double rate_;      ///< κ = W/(M·VT), 1/s
  double length_;    ///< M/C1, m
  double initial_;   ///< u0, through the air
  // Rising start (initial speed < 0): the time and drop of the highest point.
  double apexTime_ = 0, apexDrop_ = 0, apexAngle_ = 0;
  double phase_ = 0;  ///< atanh(s0/VT) or atanh(VT/s0), the falling branch's offset
  /// ln cosh φ (slower than terminal) or ln sinh φ (faster): the drop's offset, formed once.
  double logPhase_ = 0;
};

/// What follows full stroke where the piston locks: the locked body's descent, from the lock's
/// instant and the payload's drop there, as far as the run's end time. SI units.
struct LockedTail {
  double lockTime = 0;    ///< s from valve opening
  double dropAtLock = 0;  ///< payload drop, m
  double endTime = 0;     ///< s, the run's max_time
  LockedDescent descent;
};

}  // namespace prsls

PRSLS_PUBLIC_END
