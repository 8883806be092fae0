// SPDX-License-Identifier: MIT
// ptp/design/fir_fit.hpp — least-squares fit of the look-ahead FIR to a learned ILC signal
// (paper 1, eqs. 14-16), allocation-free so it can run on the MCU after a learning session.
//
//   X_r W = V^      row k: the N regressors of sample k (eq. 14)
//   W = (X_r' X_r)^-1 X_r' V^                                                       (eq. 15)
//   w^_i = w_i - w_i^2 / (sum_k w_k^2) * sum_k w_k      => sum w^ = 0              (eq. 16)
//
// Streaming normal equations: add(row, target) accumulates X'X (N x N) and X'v sample by
// sample, O(N^2) per sample and O(N^2) memory; solve() factors a copy by Cholesky.
// Ill-conditioning: a pivot below 1e-12 of the largest diagonal returns ill_conditioned and
// leaves W untouched. Optional ridge: solve(w, r) adds r * mean(diag(X'X)) to the diagonal
// (Tikhonov), which trades a little bias for conditioning; 0 = the paper's plain fit.
// Work in double: this is a design step, not the per-sample loop.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cmath>
#include <cstddef>

#include "../core/status.hpp"

namespace ptp::design {

template <std::size_t N>
class LeastSquares {
  static_assert(N >= 1, "ptp::design::LeastSquares: at least one regressor");

 public:
  void clear() noexcept {
    xtx_.fill(0.0);
    xtv_.fill(0.0);
    vtv_ = 0.0;
    rows_ = 0;
  }
  /// Accumulate one row of eq. 14. Non-finite rows are refused (not_finite), nothing changes.
  Status add(const std::array<double, N>& row, double target) noexcept {
    for (double x : row)
      if (!std::isfinite(x)) return Status::not_finite;
    if (!std::isfinite(target)) return Status::not_finite;
    for (std::size_t i = 0; i < N; ++i) {
      for (std::size_t j = 0; j <= i; ++j) xtx_[i * N + j] += row[i] * row[j];
      xtv_[i] += row[i] * target;
    }
    vtv_ += target * target;
    ++rows_;
    return Status::ok;
  }
  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }

  /// Solve eq. 15 (with optional relative ridge >= 0) into w.
  Status solve(std::array<double, N>& w, double ridge = 0.0) const noexcept {
    if (!(ridge >= 0.0) || !std::isfinite(ridge)) return Status::invalid_parameter;
    if (rows_ < N) return Status::not_ready;
    std::array<double, N * N> l{};
    double dmax = 0.0, trace = 0.0;
    for (std::size_t i = 0; i < N; ++i) {
      dmax = xtx_[i * N + i] > dmax ? xtx_[i * N + i] : dmax;
      trace += xtx_[i * N + i];
    }
    if (!(dmax > 0.0)) return Status::ill_conditioned;
    const double add = ridge * trace / static_cast<double>(N);
    // Cholesky X'X + add I = L L' (lower triangle of xtx_ holds the matrix)
    for (std::size_t i = 0; i < N; ++i) {
      for (std::size_t j = 0; j <= i; ++j) {
        double s = xtx_[i * N + j] + (i == j ? add : 0.0);
        for (std::size_t k = 0; k < j; ++k) s -= l[i * N + k] * l[j * N + k];
        if (i == j) {
          if (!(s > 1e-12 * (dmax + add))) return Status::ill_conditioned;
          l[i * N + i] = std::sqrt(s);
        } else {
          l[i * N + j] = s / l[j * N + j];
        }
      }
    }
    std::array<double, N> y{};
    for (std::size_t i = 0; i < N; ++i) {  // L y = X'v
      double s = xtv_[i];
      for (std::size_t k = 0; k < i; ++k) s -= l[i * N + k] * y[k];
      y[i] = s / l[i * N + i];
    }
    std::array<double, N> x{};
    for (std::size_t ii = N; ii-- > 0;) {  // L' x = y
      double s = y[ii];
      for (std::size_t k = ii + 1; k < N; ++k) s -= l[k * N + ii] * x[k];
      x[ii] = s / l[ii * N + ii];
    }
    for (double v : x)
      if (!std::isfinite(v)) return Status::ill_conditioned;
    w = x;
    return Status::ok;
  }

  /// Residual sum of squares of w from the normal equations: v'v - 2 w'X'v + w'X'X w.
  /// (Cancellation-prone for a near-perfect fit: replay the data for an exact SSD.)
  [[nodiscard]] double residual(const std::array<double, N>& w) const noexcept {
    double r = vtv_;
    for (std::size_t i = 0; i < N; ++i) {
      r -= 2.0 * w[i] * xtv_[i];
      for (std::size_t j = 0; j < N; ++j) {
        const double a = i >= j ? xtx_[i * N + j] : xtx_[j * N + i];
        r += w[i] * a * w[j];
      }
    }
    return r;
  }

 private:
  std::array<double, N * N> xtx_{};
  std::array<double, N> xtv_{};
  double vtv_{0.0};
  std::size_t rows_{0};
};

/// eq. 16: make the coefficient sum zero, moving each w_i in proportion to w_i^2.
/// invalid_parameter (w unchanged) when all coefficients are zero or any is not finite.
template <std::size_t N>
Status remove_dc_gain(std::array<double, N>& w) noexcept {
  double sum = 0.0, sq = 0.0;
  for (double v : w) {
    if (!std::isfinite(v)) return Status::not_finite;
    sum += v;
    sq += v * v;
  }
  if (!(sq > 0.0)) return Status::invalid_parameter;
  for (double& v : w) v -= v * v / sq * sum;  // eq. 16
  return Status::ok;
}

/// Remark 8 (n2 T >= tau): a FIR that replaces an ILC with look-ahead tau needs n2 >= tau.
[[nodiscard]] constexpr Status check_lookahead(std::size_t n2, std::size_t tau_samples) noexcept {
  return n2 >= tau_samples ? Status::ok : Status::inconsistent;
}

}  // namespace ptp::design
