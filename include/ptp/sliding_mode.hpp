// ptp/sliding_mode.hpp — saturated sliding-mode term of paper 1, eqs. 17-18.
//
//   p   = de + lambda e                                                             (eq. 17)
//   v_s = f_max sat(p / delta),  sat(y) = sign(y) min(|y|, 1)                       (eq. 18)
//
// Per-sample reading (docs/design_notes.md): e in position units, de = e(k) - e(k-1) in position units
// per sample, lambda per sample (paper: 1), delta in position units (paper: 4 um = 8 counts).
// The reference rate is differenced exactly like the measurement (de = dx_r - dx, both
// backward differences): the analytic dx_r is skewed by a T / 2 and keeps the SMC saturated.
// Inside the boundary layer the term is a PD with gains f_max lambda / delta and
// f_max / delta (App. B, eq. B-7); keep f_max lambda / delta moderate (~200 1/s in SI) or
// the lightly damped mode, the one-sample delay and stick-slip make it limit-cycle.
// 1/delta is computed once in set_params: step() has no division.
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>

#include "position_loop.hpp"
#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

template <Scalar T>
class SlidingMode {
 public:
  struct Params {
    double lambda{1.0};  ///< lambda > 0, per sample
    double delta{8.0};   ///< boundary layer delta > 0, position units
    double f_max{0.0};   ///< f_max >= 0, command units
    [[nodiscard]] Status validate() const noexcept {
      if (!(lambda > 0.0) || !std::isfinite(lambda)) return Status::invalid_parameter;
      if (!(delta > 0.0) || !std::isfinite(delta)) return Status::invalid_parameter;
      if (!(f_max >= 0.0) || !std::isfinite(f_max)) return Status::invalid_parameter;
      return Status::ok;
    }
  };

  SlidingMode() = default;
  explicit SlidingMode(const Params& p) noexcept { (void)set_params(p); }
  Status set_params(const Params& p) noexcept {
    Status s = p.validate();
    if (is_error(s)) return report(s, "SlidingMode::set_params");
    const double inv = 1.0 / p.delta;
    if (scalar_traits<T>::is_fixed && to_double(from_double<T>(inv)) == 0.0) return report(Status::out_of_range, "SlidingMode::set_params");
    lambda_ = from_double<T>(p.lambda);
    inv_delta_ = from_double<T>(inv);
    f_max_ = from_double<T>(p.f_max);
    return s;
  }
  /// Forget the previous sample: the next step's difference is taken as zero.
  void reset() noexcept { primed_ = false; }
  /// After a sensor outage: restart the difference (PositionLoop::step_guarded calls this).
  void resync() noexcept { primed_ = false; }

  /// One sample from the reference and the measurement.
  [[nodiscard]] T step(T x_ref, T x_meas) noexcept {
    const T e = x_ref - x_meas;
    const T de = primed_ ? (x_ref - x_ref_prev_) - (x_meas - x_meas_prev_) : T{};
    x_ref_prev_ = x_ref;
    x_meas_prev_ = x_meas;
    primed_ = true;
    surface_ = de + lambda_ * e;                     // eq. 17
    out_ = f_max_ * sat_unit(surface_ * inv_delta_);  // eq. 18
    return out_;
  }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) noexcept {
    return step(in.x_ref, in.x_meas);
  }
  [[nodiscard]] T surface() const noexcept { return surface_; }
  [[nodiscard]] T last_output() const noexcept { return out_; }

 private:
  T lambda_{};
  T inv_delta_{};
  T f_max_{};
  T x_ref_prev_{}, x_meas_prev_{}, surface_{}, out_{};
  bool primed_{false};
};

}  // namespace ptp
