#pragma once
/// @file
/// LU factorization with partial pivoting of the small dense systems the stiff integrator
/// solves (radau_iia.hpp: a slider model's dozen to a few dozen coupled components), real and
/// complex. At these sizes a general library's blocking, its complex kernels' calls per entry
/// (pivots by hypot, divisions through __divdc3) cost more than the arithmetic: a third of an
/// elastic-line run went to Eigen's PartialPivLU. Row-major; the complex one keeps real and
/// imaginary parts apart and pivots by |re| + |im|.

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace prsls::numerics {

/// A = P·L·U of a real n × n matrix.
class DenseLu {
public:
  /// Factors `matrix` (row-major, n × n); false if a pivot is zero (singular to rounding).
  bool factor(std::size_t n, const std::vector<double>& matrix) {
    n_ = n;
    lu_ = matrix;
    pivots_.resize(n);
    inverseDiagonal_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      std::size_t pivot = k;
      for (std::size_t i = k + 1; i < n; ++i)
        if (std::abs(lu_[i * n + k]) > std::abs(lu_[pivot * n + k])) pivot = i;
      pivots_[k] = pivot;
      if (pivot != k)
        for (std::size_t j = 0; j < n; ++j) std::swap(lu_[k * n + j], lu_[pivot * n + j]);
      const double diagonal = lu_[k * n + k];
      if (diagonal == 0 || !std::isfinite(diagonal)) return false;
      const double inverse = 1.0 / diagonal;
      inverseDiagonal_[k] = inverse;
      for (std::size_t i = k + 1; i < n; ++i) {
        const double factor = lu_[i * n + k] *= inverse;
        if (factor == 0) continue;
        for (std::size_t j = k + 1; j < n; ++j) lu_[i * n + j] -= factor * lu_[k * n + j];
      }
    }
    return true;
  }

  /// Solves A·x = b in place (n values).
  void solve(double* b) const {
    const std::size_t n = n_;
    for (std::size_t k = 0; k < n; ++k) std::swap(b[k], b[pivots_[k]]);
    for (std::size_t i = 1; i < n; ++i) {
      double sum = b[i];
      for (std::size_t j = 0; j < i; ++j) sum -= lu_[i * n + j] * b[j];
      b[i] = sum;
    }
    for (std::size_t i = n; i-- > 0;) {
      double sum = b[i];
      for (std::size_t j = i + 1; j < n; ++j) sum -= lu_[i * n + j] * b[j];
      b[i] = sum * inverseDiagonal_[i];
    }
  }

private:
  std::size_t n_ = 0;
  std::vector<double> lu_, inverseDiagonal_;
  std::vector<std::size_t> pivots_;
};

/// A = P·L·U of a complex n × n matrix given as real and imaginary parts.
class ComplexDenseLu {
public:
  /// Factors re + i·im (row-major, n × n each); false if a pivot is zero.
  bool factor(std::size_t n, const std::vector<double>& real, const std::vector<double>& imaginary) {
    n_ = n;
    re_ = real, im_ = imaginary;
    pivots_.resize(n);
    inverseRe_.resize(n), inverseIm_.resize(n);
    const auto magnitude = [this](std::size_t at) { return std::abs(re_[at]) + std::abs(im_[at]); };
    for (std::size_t k = 0; k < n; ++k) {
      std::size_t pivot = k;
      for (std::size_t i = k + 1; i < n; ++i)
        if (magnitude(i * n + k) > magnitude(pivot * n + k)) pivot = i;
      pivots_[k] = pivot;
      if (pivot != k)
        for (std::size_t j = 0; j < n; ++j) std::swap(re_[k * n + j], re_[pivot * n + j]), std::swap(im_[k * n + j], im_[pivot * n + j]);
      const double a = re_[k * n + k], b = im_[k * n + k], norm = a * a + b * b;
      if (norm == 0 || !std::isfinite(norm)) return false;
      const double ir = a / norm, ii = -b / norm;  // 1 / (a + ib)
      inverseRe_[k] = ir, inverseIm_[k] = ii;
      for (std::size_t i = k + 1; i < n; ++i) {
        const double xr = re_[i * n + k], xi = im_[i * n + k];
        const double fr = xr * ir - xi * ii, fi = xr * ii + xi * ir;
        re_[i * n + k] = fr, im_[i * n + k] = fi;
        if (fr == 0 && fi == 0) continue;
        for (std::size_t j = k + 1; j < n; ++j) {
          const double ur = re_[k * n + j], ui = im_[k * n + j];
          re_[i * n + j] -= fr * ur - fi * ui;
          im_[i * n + j] -= fr * ui + fi * ur;
        }
      }
    }
    return true;
  }

  /// Solves A·x = b in place, b = re + i·im (n values each).
  void solve(double* re, double* im) const {
    const std::size_t n = n_;
    for (std::size_t k = 0; k < n; ++k) std::swap(re[k], re[pivots_[k]]), std::swap(im[k], im[pivots_[k]]);
    for (std::size_t i = 1; i < n; ++i) {
      double sr = re[i], si = im[i];
      for (std::size_t j = 0; j < i; ++j) {
        const double lr = re_[i * n + j], li = im_[i * n + j];
        sr -= lr * re[j] - li * im[j];
        si -= lr * im[j] + li * re[j];
      }
      re[i] = sr, im[i] = si;
    }
    for (std::size_t i = n; i-- > 0;) {
      double sr = re[i], si = im[i];
      for (std::size_t j = i + 1; j < n; ++j) {
        const double ur = re_[i * n + j], ui = im_[i * n + j];
        sr -= ur * re[j] - ui * im[j];
        si -= ur * im[j] + ui * re[j];
      }
      re[i] = sr * inverseRe_[i] - si * inverseIm_[i];
      im[i] = sr * inverseIm_[i] + si * inverseRe_[i];
    }
  }

private:
  std::size_t n_ = 0;
  std::vector<double> re_, im_, inverseRe_, inverseIm_;
  std::vector<std::size_t> pivots_;
};

}  // namespace prsls::numerics
