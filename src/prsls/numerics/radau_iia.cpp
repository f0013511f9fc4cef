#include "prsls/numerics/detail/radau_iia.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace prsls::numerics {

namespace {
// The method's constants (Hairer and Wanner, RADAU5): the nodes c₁, c₂ (c₃ = 1); A⁻¹'s
// eigenvalues γ (real) and α ± iβ; T and T⁻¹ with T⁻¹·A⁻¹·T = [[γ,0,0],[0,α,−β],[0,β,α]] (the
// order test, tests/test_radau_iia.cpp, fails with one of them off in its third digit); the error
// estimate's weights.
const double kSqrt6 = std::sqrt(6.0);
const double kC1 = (4.0 - kSqrt6) / 10.0, kC2 = (4.0 + kSqrt6) / 10.0;
const double kC1m1 = kC1 - 1.0, kC2m1 = kC2 - 1.0, kC1mC2 = kC1 - kC2;
const double kDd1 = -(13.0 + 7.0 * kSqrt6) / 3.0, kDd2 = (-13.0 + 7.0 * kSqrt6) / 3.0, kDd3 = -1.0 / 3.0;
const double kCube81 = std::cbrt(81.0), kCube9 = std::cbrt(9.0);
const double kGammaRaw = (6.0 + kCube81 - kCube9) / 30.0;
const double kAlphaRaw = (12.0 - kCube81 + kCube9) / 60.0;
const double kBetaRaw = (kCube81 + kCube9) * std::sqrt(3.0) / 60.0;
const double kNormSquared = kAlphaRaw * kAlphaRaw + kBetaRaw * kBetaRaw;
const double kGamma = 1.0 / kGammaRaw, kAlpha = kAlphaRaw / kNormSquared, kBeta = kBetaRaw / kNormSquared;
constexpr double kT11 = 9.1232394870892942792e-02, kT12 = -0.14125529502095420843, kT13 = -3.0029194105147424492e-02;
constexpr double kT21 = 0.24171793270710701896, kT22 = 0.20412935229379993199, kT23 = 0.38294211275726193779;
constexpr double kT31 = 0.96604818261509293619;  // T₃₂ = 1, T₃₃ = 0
constexpr double kTi11 = 4.3255798900631553510, kTi12 = 0.33919925181580986954, kTi13 = 0.54177053993587487119;
constexpr double kTi21 = -4.1787185915519047273, kTi22 = -0.32768282076106238708, kTi23 = 0.47662355450055045196;
constexpr double kTi31 = -0.50287263494578687595, kTi32 = 2.5719269498556054292, kTi33 = -0.59603920482822492497;

// Newton and the step's control, RADAU5's defaults but one: at most 7 iterations; the matrices
// kept while the step grows by at most a fifth; steps from a fifth to 8 times the last; safety
// 0.9. The Jacobian is kept while Newton contracts by 30 or more an iteration (RADAU5: 1000;
// Hairer and Wanner advise more where a Jacobian is dear, as one by differences of m rates is):
// on the elastic lines' runs a third of the Jacobians of 1e-3 and a third less time at 16 segments.
constexpr int kNewtonIterations = 7;
constexpr double kKeepJacobian = 0.03, kKeepStepLow = 1.0, kKeepStepHigh = 1.2;
constexpr double kSmallest = 0.2, kLargest = 8.0, kSafety = 0.9;
constexpr double kRound = std::numeric_limits<double>::epsilon();
}  // namespace

RadauIIA::RadauIIA(std::size_t size, std::size_t coupled, Rate rate, const Settings& settings)
    : n_(size), m_(std::min(coupled, size)), rate_(std::move(rate)), settings_(settings) {
  if (!(settings.relativeTolerance > 0) || !(settings.absoluteTolerance > 0))
    throw std::invalid_argument("Radau IIA: tolerances must be positive");
  if (settings.secondOrder) {
    if (m_ % 2 != 0) throw std::invalid_argument("Radau IIA: a second-order system has as many rates as coordinates");
    half_ = m_ / 2;
  }
  // RADAU5's tolerances: its error estimate is of order 3 for a method of order 5, so the
  // tolerance asked is mapped to the one its controller needs to deliver it.
  relative_ = 0.1 * std::pow(settings.relativeTolerance, 2.0 / 3.0);
  absolute_ = relative_ * settings.absoluteTolerance / settings.relativeTolerance;
  newtonTolerance_ = std::max(10 * kRound / relative_, std::min(0.03, std::sqrt(relative_)));
  for (auto* v : {&y_, &f0_, &scale_, &z1_, &z2_, &z3_, &w1_, &w2_, &w3_, &work_, &rate1_, &rate2_, &rate3_}) v->assign(n_, 0.0);
  continuation_.assign(3 * n_, 0.0);
  jacobian_.assign(n_ * m_, 0.0);
}

void RadauIIA::evaluate(double t, const double* y, double* rate) {
  ++counts_.evaluations;
  rate_(t, y, rate);
}

void RadauIIA::setSwitches(std::size_t count, Switches switches) {
  switchCount_ = switches ? count : 0;
  switches_ = std::move(switches);
  branches_.assign(switchCount_, 0), stepBranches_.assign(switchCount_, 0);
  for (auto* v : {&switchesNow_, &switchesEnd_, &switchesAt_, &crossing_}) v->assign(switchCount_, 0.0);
  polynomial_.assign(3 * n_, 0.0);
}

void RadauIIA::setSwitchColumns(std::vector<std::vector<std::size_t>> columns) {
  if (columns.size() != switchCount_) throw std::invalid_argument("Radau IIA: one column list a switch");
  for (const auto& list : columns)
    for (std::size_t column : list)
      if (column >= m_) throw std::invalid_argument("Radau IIA: a switch's column is not a coupled component");
  switchColumns_ = std::move(columns);
}

void RadauIIA::requestJacobian() {
  needJacobian_ = true;
  pendingColumns_.clear();
}

void RadauIIA::requestJacobianAfterTurn(const std::vector<signed char>& before) {
  // Columns only onto a Jacobian that served: one Newton found wanting, or none yet, is redone.
  if (needJacobian_ || switchColumns_.empty() || counts_.jacobians == 0 || theta_ > kKeepJacobian) {
    requestJacobian();
    return;
  }
  pendingMark_.assign(m_, 0);
  for (std::size_t k = 0; k < switchCount_; ++k) {
    if (branches_[k] == before[k]) continue;
    if (switchColumns_[k].empty()) {
      requestJacobian();
      return;
    }
    for (std::size_t column : switchColumns_[k]) pendingMark_[column] = 1;
  }
  needJacobian_ = true;
  pendingColumns_.clear();
  for (std::size_t j = 0; j < m_; ++j)
    if (pendingMark_[j]) pendingColumns_.push_back(j);
  if (pendingColumns_.empty()) needJacobian_ = false;  // nothing turned that the Jacobian reads
}

void RadauIIA::initialize(double t, const double* y) {
  time_ = t;
  std::copy(y, y + n_, y_.begin());
  if (switchCount_ > 0) {
    switches_(time_, y_.data(), switchesNow_.data());
    for (std::size_t k = 0; k < switchCount_; ++k) branches_[k] = switchesNow_[k] > 0 ? 1 : 0;
    stepBranches_ = branches_;
  }
  toSwitch_ = turned_ = false;
  turnsAtStart_ = 0;
  evaluate(time_, y_.data(), f0_.data());
  updateScale();
  h_ = settings_.maxStep > 0 ? std::min(settings_.initialStep, settings_.maxStep) : settings_.initialStep;
  first_ = true, rejected_ = false, haveContinuation_ = false, jacobianFresh_ = false, factored_ = false;
  turnedColumnsFresh_ = false;
  newtonContraction_ = 1.0;
  theta_ = kKeepJacobian;
  hAccepted_ = 0, errorAccepted_ = 1e-2;
  requestJacobian();
}

void RadauIIA::updateScale() {
  // Kept as reciprocals: the norm is taken a few times a Newton iteration, a division each.
  for (std::size_t i = 0; i < n_; ++i) scale_[i] = 1.0 / (absolute_ + relative_ * std::abs(y_[i]));
  if (!settings_.quadraturesTogether || m_ == n_) return;
  double largest = 0;
  for (std::size_t i = m_; i < n_; ++i) largest = std::max(largest, std::abs(y_[i]));
  for (std::size_t i = m_; i < n_; ++i) scale_[i] = 1.0 / (absolute_ + relative_ * largest);
}

void RadauIIA::computeJacobian() {
  ++counts_.jacobians;
  const bool partial = !pendingColumns_.empty();
  const auto column = [this](std::size_t j) {
    const double saved = y_[j];
    const double delta = std::sqrt(kRound * std::max(1e-5, std::abs(saved)));
    y_[j] = saved + delta;
    evaluate(time_, y_.data(), work_.data());
    y_[j] = saved;
    for (std::size_t i = 0; i < n_; ++i)
      jacobian_[i * m_ + j] = (work_[i] - f0_[i]) / delta;
  };
  if (partial) {
    ++counts_.partialJacobians;
    for (std::size_t j : pendingColumns_) column(j);
  } else {
    for (std::size_t j = 0; j < m_; ++j) column(j);
  }
  pendingColumns_.clear();
  jacobianFresh_ = !partial;  // the columns kept are of an earlier state
  turnedColumnsFresh_ = partial;
  needJacobian_ = false;
  factored_ = false;  // the matrices are of the Jacobian
}

bool RadauIIA::factorize(double h) {
  ++counts_.factorizations;
  realShift_ = kGamma / h;
  complexShift_ = std::complex<double>(kAlpha / h, kBeta / h);
  const double cr = complexShift_.real(), ci = complexShift_.imag(), cn = cr * cr + ci * ci;
  if (half_ > 0) {
    // c·I − J with J = [[0, I], [Aq, Av]]: eliminating the coordinates leaves the rates'
    // S(c) = c·I − Av − Aq/c (complex for the complex shift).
    const std::size_t k = half_;
    const double inverse = 1.0 / realShift_, ir = cr / cn, ii = -ci / cn;  // 1/c, real and complex
    realMatrix_.resize(k * k), complexReal_.resize(k * k), complexImaginary_.resize(k * k);
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = 0; j < k; ++j) {
        const double diagonal = i == j ? 1.0 : 0.0;
        const double aq = jacobian_[(k + i) * m_ + j], av = jacobian_[(k + i) * m_ + k + j];
        realMatrix_[i * k + j] = realShift_ * diagonal - av - aq * inverse;
        complexReal_[i * k + j] = cr * diagonal - av - aq * ir;
        complexImaginary_[i * k + j] = ci * diagonal - aq * ii;
      }
    factored_ = real_.factor(k, realMatrix_) && complex_.factor(k, complexReal_, complexImaginary_);
    factoredStep_ = h;
    return factored_;
  }
  realMatrix_.resize(m_ * m_), complexReal_.resize(m_ * m_), complexImaginary_.assign(m_ * m_, 0.0);
  for (std::size_t i = 0; i < m_; ++i)
    for (std::size_t j = 0; j < m_; ++j) {
      const double diagonal = i == j ? 1.0 : 0.0;
      realMatrix_[i * m_ + j] = realShift_ * diagonal - jacobian_[i * m_ + j];
      complexReal_[i * m_ + j] = cr * diagonal - jacobian_[i * m_ + j];
      complexImaginary_[i * m_ + j] = ci * diagonal;
    }
  factored_ = real_.factor(m_, realMatrix_) && complex_.factor(m_, complexReal_, complexImaginary_);
  factoredStep_ = h;
  return factored_;
}

void RadauIIA::solveReal(double* b) const {
  const double inverse = 1.0 / realShift_;
  if (half_ > 0) {  // S·xv = bv + Aq·bq/c, then xq = (bq + xv)/c
    const std::size_t k = half_;
    double* rates = b + k;
    for (std::size_t i = 0; i < k; ++i) {
      const double* row = &jacobian_[(k + i) * m_];
      double sum = 0;
      for (std::size_t j = 0; j < k; ++j) sum += row[j] * b[j];
      rates[i] += sum * inverse;
    }
    real_.solve(rates);
    for (std::size_t i = 0; i < k; ++i) b[i] = (b[i] + rates[i]) * inverse;
  } else {
    real_.solve(b);
  }
  for (std::size_t i = m_; i < n_; ++i) {
    double sum = b[i];
    const double* row = &jacobian_[i * m_];
    for (std::size_t j = 0; j < m_; ++j) sum += row[j] * b[j];
    b[i] = sum * inverse;
  }
}

void RadauIIA::solveComplex(double* real, double* imaginary) const {
  // Dividing by the shift a + ib is multiplying by (a − ib)/(a² + b²).
  const double a = complexShift_.real(), b = complexShift_.imag(), norm = a * a + b * b;
  const double ir = a / norm, ii = -b / norm;
  if (half_ > 0) {
    const std::size_t k = half_;
    double *re = real + k, *im = imaginary + k;
    for (std::size_t i = 0; i < k; ++i) {
      const double* row = &jacobian_[(k + i) * m_];
      double sr = 0, si = 0;
      for (std::size_t j = 0; j < k; ++j) sr += row[j] * real[j], si += row[j] * imaginary[j];
      re[i] += sr * ir - si * ii, im[i] += sr * ii + si * ir;
    }
    complex_.solve(re, im);
    for (std::size_t i = 0; i < k; ++i) {
      const double sr = real[i] + re[i], si = imaginary[i] + im[i];
      real[i] = sr * ir - si * ii, imaginary[i] = sr * ii + si * ir;
    }
  } else {
    complex_.solve(real, imaginary);
  }
  for (std::size_t i = m_; i < n_; ++i) {
    double sr = real[i], si = imaginary[i];
    const double* row = &jacobian_[i * m_];
    for (std::size_t j = 0; j < m_; ++j) sr += row[j] * real[j], si += row[j] * imaginary[j];
    real[i] = sr * ir - si * ii, imaginary[i] = sr * ii + si * ir;
  }
}

double RadauIIA::norm(const double* v) const {
  double sum = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    const double x = v[i] * scale_[i];
    sum += x * x;
  }
  return std::sqrt(sum / static_cast<double>(n_));
}

double RadauIIA::locateSwitches(double h) {
  for (std::size_t i = 0; i < n_; ++i) work_[i] = y_[i] + z3_[i];
  switches_(time_ + h, work_.data(), switchesEnd_.data());
  const auto on = [this](std::size_t k) { return branches_[k] == 1; };
  bool any = false;
  for (std::size_t k = 0; k < switchCount_; ++k) any = any || (switchesEnd_[k] > 0) != on(k);
  std::fill(crossing_.begin(), crossing_.end(), 2.0);
  if (!any) return 2;
  // The step's collocation polynomial, y(σ) = y₁ + s·(d₁ + (s − c₂ + 1)·(d₂ + (s − c₁ + 1)·d₃)),
  // s = σ − 1 (the continuation the step would leave).
  for (std::size_t i = 0; i < n_; ++i) {
    const double slope = (z1_[i] - z2_[i]) / kC1mC2;
    const double d1 = (z2_[i] - z3_[i]) / kC2m1;
    const double d2 = (slope - d1) / kC1m1;
    polynomial_[i] = d1, polynomial_[n_ + i] = d2, polynomial_[2 * n_ + i] = d2 - (slope - z1_[i] / kC1) / kC2;
  }
  const auto switchAt = [&](double sigma, std::size_t k) {
    const double s = sigma - 1;
    for (std::size_t i = 0; i < n_; ++i)
      work_[i] = y_[i] + z3_[i] +
                 s * (polynomial_[i] + (s - kC2m1) * (polynomial_[n_ + i] + (s - kC1m1) * polynomial_[2 * n_ + i]));
    switches_(time_ + sigma * h, work_.data(), switchesAt_.data());
    return switchesAt_[k];
  };
  double earliest = 2;
  for (std::size_t k = 0; k < switchCount_; ++k) {
    if ((switchesEnd_[k] > 0) == on(k)) continue;
    if ((switchesNow_[k] > 0) != on(k)) {  // past it at the start already (a step that ended short of it)
      crossing_[k] = 0;
      earliest = 0;
      continue;
    }
    // Illinois' regula falsi on [0, 1], bounded; the bracket's far side is past the change.
    double a = 0, b = 1, ga = switchesNow_[k], gb = switchesEnd_[k];
    int kept = 0;
    for (int iteration = 0; iteration < 60 && b - a > 1e-12; ++iteration) {
      double x = gb != ga ? (a * gb - b * ga) / (gb - ga) : 0.5 * (a + b);
      if (!(x > a && x < b)) x = 0.5 * (a + b);
      const double gx = switchAt(x, k);
      if ((gx > 0) == on(k)) {
        a = x, ga = gx;
        if (kept == -1) gb *= 0.5;
        kept = -1;
      } else {
        b = x, gb = gx;
        if (kept == 1) ga *= 0.5;
        kept = 1;
      }
    }
    crossing_[k] = b;
    earliest = std::min(earliest, b);
  }
  return earliest;
}

double RadauIIA::step(double endTime) {
  if (!(endTime > time_)) throw std::invalid_argument("Radau IIA: the end time must lie ahead");
  turned_ = false;
  for (;;) {
    if (counts_.accepted + counts_.rejected >= settings_.maxSteps)
      throw std::runtime_error("Radau IIA: " + std::to_string(settings_.maxSteps) + " steps without reaching the end");
    if (needJacobian_) computeJacobian();
    if (time_ + h_ * 1.0001 >= endTime) h_ = endTime - time_;
    if (h_ <= 10 * kRound * std::max(1.0, std::abs(time_)))
      throw std::runtime_error("Radau IIA: the step fell below the time's resolution at t = " + std::to_string(time_) + " s: the model is too stiff or too fast for it");
    if ((!factored_ || factoredStep_ != h_) && !factorize(h_)) {  // singular: a shorter step
      ++counts_.rejected;
      toSwitch_ = false;
      h_ *= 0.5;
      continue;
    }
    const double h = h_;

    // Starting values: the last step's collocation polynomial carried on, else zero.
    if (first_ || !haveContinuation_) {
      std::fill(z1_.begin(), z1_.end(), 0.0), std::fill(z2_.begin(), z2_.end(), 0.0), std::fill(z3_.begin(), z3_.end(), 0.0);
      std::fill(w1_.begin(), w1_.end(), 0.0), std::fill(w2_.begin(), w2_.end(), 0.0), std::fill(w3_.begin(), w3_.end(), 0.0);
    } else {
      const double c3q = h / hOld_, c1q = kC1 * c3q, c2q = kC2 * c3q;
      for (std::size_t i = 0; i < n_; ++i) {
        const double a1 = continuation_[i], a2 = continuation_[n_ + i], a3 = continuation_[2 * n_ + i];
        z1_[i] = c1q * (a1 + (c1q - kC2m1) * (a2 + (c1q - kC1m1) * a3));
        z2_[i] = c2q * (a1 + (c2q - kC2m1) * (a2 + (c2q - kC1m1) * a3));
        z3_[i] = c3q * (a1 + (c3q - kC2m1) * (a2 + (c3q - kC1m1) * a3));
        w1_[i] = kTi11 * z1_[i] + kTi12 * z2_[i] + kTi13 * z3_[i];
        w2_[i] = kTi21 * z1_[i] + kTi22 * z2_[i] + kTi23 * z3_[i];
        w3_[i] = kTi31 * z1_[i] + kTi32 * z2_[i] + kTi33 * z3_[i];
      }
    }

    // Simplified Newton on the transformed stages W = T⁻¹·Z.
    newtonContraction_ = std::pow(std::max(newtonContraction_, kRound), 0.8);
    theta_ = kKeepJacobian;
    double previous = 0, rateOld = 0;
    int iterations = 0;
    double retryFactor = 0;  // > 0: Newton failed, the step retried that much shorter
    for (;;) {
      if (iterations >= kNewtonIterations) {
        retryFactor = 0.5;
        break;
      }
      for (std::size_t i = 0; i < n_; ++i) work_[i] = y_[i] + z1_[i];
      evaluate(time_ + kC1 * h, work_.data(), rate1_.data());
      for (std::size_t i = 0; i < n_; ++i) work_[i] = y_[i] + z2_[i];
      evaluate(time_ + kC2 * h, work_.data(), rate2_.data());
      for (std::size_t i = 0; i < n_; ++i) work_[i] = y_[i] + z3_[i];
      evaluate(time_ + h, work_.data(), rate3_.data());
      // The residuals T⁻¹·F − (Λ/h)·W into z (z then holds the corrections).
      for (std::size_t i = 0; i < n_; ++i) {
        const double g1 = kTi11 * rate1_[i] + kTi12 * rate2_[i] + kTi13 * rate3_[i];
        const double g2 = kTi21 * rate1_[i] + kTi22 * rate2_[i] + kTi23 * rate3_[i];
        const double g3 = kTi31 * rate1_[i] + kTi32 * rate2_[i] + kTi33 * rate3_[i];
        z1_[i] = g1 - realShift_ * w1_[i];
        z2_[i] = g2 - complexShift_.real() * w2_[i] + complexShift_.imag() * w3_[i];
        z3_[i] = g3 - complexShift_.real() * w3_[i] - complexShift_.imag() * w2_[i];
      }
      solveReal(z1_.data());
      solveComplex(z2_.data(), z3_.data());
      ++iterations;
      const double n1 = norm(z1_.data()), n2 = norm(z2_.data()), n3 = norm(z3_.data());
      const double size = std::sqrt((n1 * n1 + n2 * n2 + n3 * n3) / 3.0);
      if (iterations > 1 && iterations < kNewtonIterations) {
        const double ratio = size / previous;
        theta_ = iterations == 2 ? ratio : std::sqrt(ratio * rateOld);
        rateOld = ratio;
        if (theta_ < 0.99) {
          newtonContraction_ = theta_ / (1.0 - theta_);
          const double predicted =
              newtonContraction_ * size * std::pow(theta_, kNewtonIterations - 1 - iterations) / newtonTolerance_;
          if (predicted >= 1.0) {  // it will not converge in the iterations left: a shorter step
            const double q = std::clamp(predicted, 1e-4, 20.0);
            retryFactor = 0.8 * std::pow(q, -1.0 / (4.0 + kNewtonIterations - 1 - iterations));
            break;
          }
        } else {
          retryFactor = 0.5;
          break;
        }
      }
      previous = std::max(size, kRound);
      for (std::size_t i = 0; i < n_; ++i) {
        w1_[i] += z1_[i], w2_[i] += z2_[i], w3_[i] += z3_[i];
        z1_[i] = kT11 * w1_[i] + kT12 * w2_[i] + kT13 * w3_[i];
        z2_[i] = kT21 * w1_[i] + kT22 * w2_[i] + kT23 * w3_[i];
        z3_[i] = kT31 * w1_[i] + w2_[i];
      }
      if (newtonContraction_ * size <= newtonTolerance_) break;
    }
    if (retryFactor > 0) {
      ++counts_.rejected;
      toSwitch_ = false;
      h_ = h * retryFactor;
      rejected_ = true;
      if (!jacobianFresh_) requestJacobian();
      continue;
    }

    // The embedded error, through the real system: (γ/h − J)⁻¹·(f₀ + Σ dᵢ·zᵢ/h).
    std::vector<double>& error = rate1_;
    std::vector<double>& combination = rate2_;
    for (std::size_t i = 0; i < n_; ++i) {
      combination[i] = (kDd1 * z1_[i] + kDd2 * z2_[i] + kDd3 * z3_[i]) / h;
      error[i] = combination[i] + f0_[i];
    }
    solveReal(error.data());
    double err = std::max(norm(error.data()), 1e-10);
    if (err >= 1.0 && (first_ || rejected_)) {  // a second look, through the rates at y + error
      for (std::size_t i = 0; i < n_; ++i) work_[i] = y_[i] + error[i];
      evaluate(time_, work_.data(), rate3_.data());
      for (std::size_t i = 0; i < n_; ++i) error[i] = rate3_[i] + combination[i];
      solveReal(error.data());
      err = std::max(norm(error.data()), 1e-10);
    }

    // The next step: smaller when Newton took many iterations, Gustafsson's prediction.
    const double safety = std::min(kSafety, kSafety * (1 + 2 * kNewtonIterations) / (iterations + 2 * kNewtonIterations));
    double quotient = std::clamp(std::pow(err, 0.25) / safety, 1.0 / kLargest, 1.0 / kSmallest);
    double next = h / quotient;
    if (err >= 1.0) {
      ++counts_.rejected;
      toSwitch_ = false;
      if (first_) {
        h_ = 0.1 * h;
      } else {
        h_ = next;
      }
      rejected_ = true;
      // An error too large asks for a new Jacobian unless this one is of the step's start; a
      // turn's fresh columns are (the rest is of a law that did not change), so the shorter step
      // is enough, and a Newton that fails on them asks for all of it.
      if (!jacobianFresh_ && !turnedColumnsFresh_) requestJacobian();
      continue;
    }

    // A switching function past its branch: the step is taken again to the change (or, at the
    // start, the branch turned there and the step taken again on it).
    bool turning = toSwitch_;
    if (switchCount_ > 0 && !toSwitch_) {
      constexpr double kAtEnds = 1e-9;  // of the step
      const double earliest = locateSwitches(h);
      if (earliest <= kAtEnds && turnsAtStart_ < 2 * switchCount_) {  // bounded: a graze may turn back
        const std::vector<signed char> before = branches_;
        for (std::size_t k = 0; k < switchCount_; ++k)
          if (crossing_[k] <= kAtEnds) branches_[k] = static_cast<signed char>(1 - branches_[k]), ++turnsAtStart_;
        evaluate(time_, y_.data(), f0_.data());
        requestJacobianAfterTurn(before);
        haveContinuation_ = false;
        continue;
      }
      if (earliest > kAtEnds && earliest <= 1) {
        for (std::size_t k = 0; k < switchCount_; ++k) crossing_[k] = crossing_[k] <= earliest + kAtEnds ? 1.0 : 2.0;
        stepAfterSwitch_ = h;
        if (earliest < 1 - kAtEnds) {
          toSwitch_ = true;
          h_ = earliest * h;
          continue;
        }
        turning = true;
      }
    }

    ++counts_.accepted;
    if (hAccepted_ > 0) {
      const double predicted =
          std::clamp((hAccepted_ / h) * std::pow(err * err / errorAccepted_, 0.25) / kSafety, 1.0 / kLargest, 1.0 / kSmallest);
      quotient = std::max(quotient, predicted);
      next = h / quotient;
    }
    hAccepted_ = h;
    errorAccepted_ = std::max(1e-2, err);
    first_ = false;
    hOld_ = h;
    time_ += h;
    for (std::size_t i = 0; i < n_; ++i) {
      const double z1 = z1_[i], z2 = z2_[i], z3 = z3_[i];
      y_[i] += z3;
      const double slope = (z1 - z2) / kC1mC2;
      const double d1 = (z2 - z3) / kC2m1;
      const double d2 = (slope - d1) / kC1m1;
      const double d3 = d2 - (slope - z1 / kC1) / kC2;
      continuation_[i] = d1, continuation_[n_ + i] = d2, continuation_[2 * n_ + i] = d3;
    }
    updateScale();
    haveContinuation_ = true;
    turnsAtStart_ = 0;
    if (switchCount_ > 0) {
      stepBranches_ = branches_;
      if (turning)
        for (std::size_t k = 0; k < switchCount_; ++k)
          if (crossing_[k] <= 1) branches_[k] = static_cast<signed char>(1 - branches_[k]);
      switches_(time_, y_.data(), switchesNow_.data());
    }
    evaluate(time_, y_.data(), f0_.data());
    if (turning) {  // past a kink: the Jacobian and the polynomial of the branch left are stale
      ++counts_.turns;
      turned_ = true;
      toSwitch_ = false;
      rejected_ = false;
      jacobianFresh_ = turnedColumnsFresh_ = false;
      haveContinuation_ = false;
      requestJacobianAfterTurn(stepBranches_);
      hAccepted_ = 0;
      h_ = settings_.maxStep > 0 ? std::min(stepAfterSwitch_, settings_.maxStep) : stepAfterSwitch_;
      return time_;
    }
    if (settings_.maxStep > 0) next = std::min(next, settings_.maxStep);
    if (rejected_) next = std::min(next, h);
    rejected_ = false;
    jacobianFresh_ = turnedColumnsFresh_ = false;
    const double growth = next / h;
    if (!(theta_ <= kKeepJacobian && growth >= kKeepStepLow && growth <= kKeepStepHigh)) {
      h_ = next;
      if (theta_ > kKeepJacobian) requestJacobian();
    }
    return time_;
  }
}

}  // namespace prsls::numerics
