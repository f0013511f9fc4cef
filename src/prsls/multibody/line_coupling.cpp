#include "prsls/multibody/detail/line_coupling.hpp"

namespace prsls::multibody {

using namespace SimTK;

LineLengthCoupling::LineLengthCoupling(SimbodyMatterSubsystem& matter, std::vector<Slider> sliders, Vec3 separation,
                                       double length)
    : Implementation(matter, 1, 0, 0), sliders_(std::move(sliders)), separation0_(separation), length0_(length) {
  for (const Slider& slider : sliders_) addConstrainedMobilizer(slider.body);
}

Vec3 LineLengthCoupling::separation(const std::vector<double>& q) const {
  Vec3 r = separation0_;
  for (std::size_t k = 0; k < sliders_.size(); ++k)
    if (!sliders_[k].term) r += sliders_[k].coefficient * q[k] * sliders_[k].axis;
  return r;
}

Vec3 LineLengthCoupling::separationRate(const std::vector<double>& u) const {
  Vec3 v(0);
  for (std::size_t k = 0; k < sliders_.size(); ++k)
    if (!sliders_[k].term) v += sliders_[k].coefficient * u[k] * sliders_[k].axis;
  return v;
}

double LineLengthCoupling::violation(const std::vector<double>& q) const {
  double shortening = 0;
  for (std::size_t k = 0; k < sliders_.size(); ++k)
    if (sliders_[k].term) shortening += sliders_[k].coefficient * q[k];
  return separation(q).norm() - length0_ + shortening;
}

std::vector<double> LineLengthCoupling::velocityRow(const std::vector<double>& q) const {
  const Vec3 r = separation(q);
  const Vec3 e = r / r.norm();
  std::vector<double> row(sliders_.size());
  for (std::size_t k = 0; k < sliders_.size(); ++k)
    row[k] = sliders_[k].term ? sliders_[k].coefficient : sliders_[k].coefficient * dot(e, sliders_[k].axis);
  return row;
}

double LineLengthCoupling::violationAcceleration(const std::vector<double>& q, const std::vector<double>& u,
                                                 const std::vector<double>& udot) const {
  const Vec3 r = separation(q), v = separationRate(u);
  const double length = r.norm();
  const Vec3 e = r / length;
  const double along = dot(e, v);
  double value = (v.normSqr() - along * along) / length;
  const std::vector<double> row = velocityRow(q);
  for (std::size_t k = 0; k < sliders_.size(); ++k) value += row[k] * udot[k];
  return value;
}

namespace {
template <typename Read>
std::vector<double> readEach(std::size_t n, Read read) {
  std::vector<double> values(n);
  for (std::size_t k = 0; k < n; ++k) values[k] = read(ConstrainedMobilizerIndex(static_cast<int>(k)));
  return values;
}
}  // namespace

std::vector<double> LineLengthCoupling::coordinates(const State& state) const {
  std::vector<double> q(sliders_.size());
  for (std::size_t k = 0; k < sliders_.size(); ++k) q[k] = sliders_[k].body.getOneQ(state, MobilizerQIndex(0));
  return q;
}

std::vector<double> LineLengthCoupling::rates(const State& state) const {
  std::vector<double> u(sliders_.size());
  for (std::size_t k = 0; k < sliders_.size(); ++k) u[k] = sliders_[k].body.getOneU(state, MobilizerUIndex(0));
  return u;
}

std::vector<double> LineLengthCoupling::accelerations(const State& state) const {
  std::vector<double> a(sliders_.size());
  for (std::size_t k = 0; k < sliders_.size(); ++k) a[k] = sliders_[k].body.getOneUDot(state, MobilizerUIndex(0));
  return a;
}

void LineLengthCoupling::calcPositionErrors(const State& state, const Array_<Transform, ConstrainedBodyIndex>&,
                                            const Array_<Real, ConstrainedQIndex>& constrainedQ, Array_<Real>& perr) const {
  perr[0] = violation(readEach(sliders_.size(), [&](ConstrainedMobilizerIndex m) {
    return getOneQ(state, constrainedQ, m, MobilizerQIndex(0));
  }));
}

void LineLengthCoupling::calcPositionDotErrors(const State& state, const Array_<SpatialVec, ConstrainedBodyIndex>&,
                                               const Array_<Real, ConstrainedQIndex>& constrainedQDot,
                                               Array_<Real>& pverr) const {
  const std::vector<double> q =
      readEach(sliders_.size(), [&](ConstrainedMobilizerIndex m) { return getOneQFromState(state, m, MobilizerQIndex(0)); });
  const std::vector<double> row = velocityRow(q);
  double value = 0;
  for (std::size_t k = 0; k < sliders_.size(); ++k)
    value += row[k] * getOneQDot(state, constrainedQDot, ConstrainedMobilizerIndex(static_cast<int>(k)), MobilizerQIndex(0));
  pverr[0] = value;
}

void LineLengthCoupling::calcPositionDotDotErrors(const State& state, const Array_<SpatialVec, ConstrainedBodyIndex>&,
                                                  const Array_<Real, ConstrainedQIndex>& constrainedQDotDot,
                                                  Array_<Real>& paerr) const {
  const std::size_t n = sliders_.size();
  const std::vector<double> q = readEach(n, [&](ConstrainedMobilizerIndex m) { return getOneQFromState(state, m, MobilizerQIndex(0)); });
  const std::vector<double> u =
      readEach(n, [&](ConstrainedMobilizerIndex m) { return getOneQDotFromState(state, m, MobilizerQIndex(0)); });
  const std::vector<double> udot =
      readEach(n, [&](ConstrainedMobilizerIndex m) { return getOneQDotDot(state, constrainedQDotDot, m, MobilizerQIndex(0)); });
  paerr[0] = violationAcceleration(q, u, udot);
}

void LineLengthCoupling::addInPositionConstraintForces(const State& state, const Array_<Real>& multipliers,
                                                       Array_<SpatialVec, ConstrainedBodyIndex>&,
                                                       Array_<Real, ConstrainedQIndex>& qForces) const {
  const std::vector<double> q =
      readEach(sliders_.size(), [&](ConstrainedMobilizerIndex m) { return getOneQFromState(state, m, MobilizerQIndex(0)); });
  const std::vector<double> row = velocityRow(q);
  for (std::size_t k = 0; k < sliders_.size(); ++k)
    addInOneQForce(state, ConstrainedMobilizerIndex(static_cast<int>(k)), MobilizerQIndex(0), row[k] * multipliers[0], qForces);
}

}  // namespace prsls::multibody
