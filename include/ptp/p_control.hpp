// ptp/p_control.hpp — proportional position controller: v = Kp e (eq. 3, feedback part).
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include "position_loop.hpp"
#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

template <Scalar T>
class PControl {
 public:
  struct Params {
    double kp{0.0};                ///< Kp > 0, command units per position unit
    double output_limit{0.0};      ///< |v| limit (> 0), 0 = the scalar's full range
    [[nodiscard]] Status validate() const noexcept {
      if (!(kp > 0.0) || !(kp < 1e12)) return Status::invalid_parameter;
      if (!(output_limit >= 0.0) || !(output_limit < 1e30)) return Status::invalid_parameter;
      return Status::ok;
    }
  };

  PControl() = default;
  explicit PControl(const Params& p) noexcept { (void)set_params(p); }
  Status set_params(const Params& p) noexcept {
    const Status s = p.validate();
    if (is_error(s)) return report(s, "PControl::set_params");
    kp_ = from_double<T>(p.kp);
    limit_ = p.output_limit > 0.0 ? from_double<T>(p.output_limit) : scalar_traits<T>::max();
    ready_ = true;
    return s;
  }
  void reset() noexcept {}
  [[nodiscard]] bool ready() const noexcept { return ready_; }

  [[nodiscard]] T step(T e) const noexcept { return saturate(kp_ * e, limit_); }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) const noexcept {
    return step(in.error);
  }

 private:
  T kp_{};
  T limit_{};
  bool ready_{false};
};

}  // namespace ptp
