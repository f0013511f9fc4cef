#pragma once
/// @file
/// A realized Simbody State read as a motion (slider_form.hpp's accessors): what the physics
/// templates of the force elements and the declared columns read, so that their Simbody forms
/// and their plain forms are one computation.

#include <Simbody.h>

namespace prsls::multibody {

class StateMotion {
public:
  explicit StateMotion(const SimTK::State& state) : state_(state) {}
  double getTime() const { return state_.getTime(); }
  double sliderCoordinate(const SimTK::MobilizedBody& body) const {
    return body.getOneQ(state_, SimTK::MobilizerQIndex(0));
  }
  double sliderRate(const SimTK::MobilizedBody& body) const { return body.getOneU(state_, SimTK::MobilizerUIndex(0)); }
  double sliderAcceleration(const SimTK::MobilizedBody& body) const {
    return body.getOneUDot(state_, SimTK::MobilizerUIndex(0));
  }
  const SimTK::Vec3& originLocation(const SimTK::MobilizedBody& body) const { return body.getBodyOriginLocation(state_); }
  const SimTK::Vec3& originVelocity(const SimTK::MobilizedBody& body) const { return body.getBodyOriginVelocity(state_); }
  const SimTK::Vec3& originAcceleration(const SimTK::MobilizedBody& body) const {
    return body.getBodyOriginAcceleration(state_);
  }

private:
  const SimTK::State& state_;
};

}  // namespace prsls::multibody
