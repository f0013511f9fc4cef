#pragma once
/// @file
/// A linear spring and dashpot between two bodies along the vertical (a coil-spring mount,
/// a shock cord kept taut): tension T = k·s + c·ṡ, which may push. The worked example of
/// the README's "Adding a body"; registered as `spring_damper` (force_registry.cpp).

#include "prsls/multibody/force_elements.hpp"
#include "prsls/export.hpp"

PRSLS_PUBLIC_BEGIN

namespace prsls::multibody {

class SpringDamper : public SimTK::Force::Custom::Implementation, public SliderForce {
public:
  struct Properties {
    double stiffness = 0;       ///< k, N/m
    double damping = 0;         ///< c, N·s/m
    double initialStretch = 0;  ///< s at valve opening, m (its static deflection)
  };
  SpringDamper(VerticalSpan span, Properties properties, double initialLength)
      : span_(span), properties_(properties), initialLength_(initialLength) {}
  SpringDamper(const SpringDamper&) = delete;  // its power views refer to it

  /// Its physics, once, on the span's length (m), rate (m/s) and acceleration (m/s²).
  double stretchAt(double length) const { return properties_.initialStretch + length - initialLength_; }
  /// N, positive pulling the bodies together.
  double tensionAt(double length, double rate) const {
    return properties_.stiffness * stretchAt(length) + properties_.damping * rate;
  }
  double springPowerAt(double length, double rate) const { return -properties_.stiffness * stretchAt(length) * rate; }
  double springPowerRateAt(double length, double rate, double acceleration) const {
    return -properties_.stiffness * (rate * rate + stretchAt(length) * acceleration);
  }
  double dashpotPowerAt(double rate) const { return -properties_.damping * rate * rate; }
  double dashpotPowerRateAt(double rate, double acceleration) const { return -2 * properties_.damping * rate * acceleration; }

  double stretch(const SimTK::State& state) const { return stretchAt(span_.length(state)); }
  double tension(const SimTK::State& state) const { return tensionAt(span_.length(state), span_.rate(state)); }
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    const double t = tension(state);
    span_.lower.applyForceToBodyPoint(state, SimTK::Vec3(0), SimTK::Vec3(0, 0, t), bodyForces);
    span_.upper.applyForceToBodyPoint(state, SimTK::Vec3(0), SimTK::Vec3(0, 0, -t), bodyForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override {
    return 0.5 * properties_.stiffness * stretch(state) * stretch(state);
  }

  /// The spring's power −k·s·ṡ and the dashpot's −c·ṡ², each with its rate.
  const PowerSource& elasticPower() const { return elastic_; }
  const PowerSource& dampingPower() const { return damping_; }
  double springPower(const SimTK::State& state) const { return springPowerAt(span_.length(state), span_.rate(state)); }
  double springPowerRate(const SimTK::State& state) const {
    return springPowerRateAt(span_.length(state), span_.rate(state), span_.acceleration(state));
  }
  double dashpotPower(const SimTK::State& state) const { return dashpotPowerAt(span_.rate(state)); }
  double dashpotPowerRate(const SimTK::State& state) const {
    return dashpotPowerRateAt(span_.rate(state), span_.acceleration(state));
  }
  /// Its plain form (slider_form.hpp): the same physics on a plain motion, so that the multibody
  /// engine's direct solver can run a model with it.
  void addLoads(const SliderMotion& motion, SliderLoads& loads) const override {
    const double t = tensionAt(span_.length(motion), span_.rate(motion));
    loads.onBody[motion.record(span_.lower)][2] += t;
    loads.onBody[motion.record(span_.upper)][2] -= t;
  }
  double plainSpringPower(const SliderMotion& motion) const { return springPowerAt(span_.length(motion), span_.rate(motion)); }
  double plainSpringPowerRate(const SliderMotion& motion) const {
    return springPowerRateAt(span_.length(motion), span_.rate(motion), span_.acceleration(motion));
  }
  double plainDashpotPower(const SliderMotion& motion) const { return dashpotPowerAt(span_.rate(motion)); }
  double plainDashpotPowerRate(const SliderMotion& motion) const {
    return dashpotPowerRateAt(span_.rate(motion), span_.acceleration(motion));
  }

private:
  VerticalSpan span_;
  Properties properties_;
  double initialLength_;  ///< the span at valve opening, m
  PowerOf<SpringDamper> elastic_{*this, &SpringDamper::springPower, &SpringDamper::springPowerRate,
                                 &SpringDamper::plainSpringPower, &SpringDamper::plainSpringPowerRate};
  PowerOf<SpringDamper> damping_{*this, &SpringDamper::dashpotPower, &SpringDamper::dashpotPowerRate,
                                 &SpringDamper::plainDashpotPower, &SpringDamper::plainDashpotPowerRate};
};

}  // namespace prsls::multibody

PRSLS_PUBLIC_END
