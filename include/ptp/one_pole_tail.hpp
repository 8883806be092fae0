// ptp/one_pole_tail.hpp — a one-pole feedforward regressor on reference increments.
//
//   q(k) = a q(k-1) + (1 - a) (x_r(k) - x_r(k-1)),   v(k) = c q(k)
//
// Extension beyond paper 1 (docs/design_notes.md): after a move the ideal feedforward keeps a tail while
// the drive's velocity integrator unwinds (time constant 1/kvi), and a FIR falls silent N1
// samples after the move. With a = exp(-kvi T) this regressor carries that tail; fit c together
// with the FIR coefficients (one more column in the least squares). Zero output at rest.
// The (1 - a) normalisation keeps |q| <= max |increment|, so fixed point cannot overflow.
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>

#include "position_loop.hpp"
#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

template <Scalar T>
class OnePoleTail {
 public:
  struct Params {
    double pole{0.0};  ///< a in [0, 1)
    double gain{0.0};  ///< c (finite)
    [[nodiscard]] Status validate() const noexcept {
      if (!(pole >= 0.0 && pole < 1.0)) return Status::invalid_parameter;
      if (!std::isfinite(gain)) return Status::not_finite;
      return Status::ok;
    }
  };
  /// The pole for a corner of `rad_per_s` at sample period `period_s`.
  [[nodiscard]] static double pole_for(double rad_per_s, double period_s) noexcept { return std::exp(-rad_per_s * period_s); }

  OnePoleTail() = default;
  explicit OnePoleTail(const Params& p) noexcept { (void)set_params(p); }
  Status set_params(const Params& p) noexcept {
    const Status s = p.validate();
    if (is_error(s)) return report(s, "OnePoleTail::set_params");
    a_ = from_double<T>(p.pole);
    b_ = from_double<T>(1.0 - p.pole);
    c_ = from_double<T>(p.gain);
    return s;
  }
  void reset() noexcept { q_ = T{}; }

  /// Advance with the increment x_r(k) - x_r(k-1); returns c q(k).
  [[nodiscard]] T step_increment(T dx) noexcept {
    Accumulator<T> acc;
    acc.mac(a_, q_);
    acc.mac(b_, dx);
    q_ = acc.value();
    return c_ * q_;
  }
  template <class Q>
  [[nodiscard]] T step(const Q& q) noexcept {
    return step_increment(q.at(0) - q.at(-1));
  }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) noexcept {
    return step(*in.queue);
  }
  [[nodiscard]] T state() const noexcept { return q_; }

 private:
  T a_{}, b_{}, c_{}, q_{};
};

}  // namespace ptp
