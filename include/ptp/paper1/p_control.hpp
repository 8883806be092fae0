// SPDX-License-Identifier: MIT
// ptp/paper1/p_control.hpp — proportional position controller: v = Kp e (paper 1, eq. 3, feedback part).
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cstdint>

#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../loop/loop_input.hpp"

namespace ptp {

/// Parameters of PControl. Units: positions in the loop's position unit (pos), commands in its
/// command unit (cmd); paper 1 uses encoder counts and U = 2^-15 m/s.
struct PControlParams {
  double kp{0.0};            ///< Kp, cmd per pos
  double output_limit{0.0};  ///< |v| limit in cmd; 0 = the scalar's full range

  static constexpr const char* block = "PControl";

  static constexpr const char* summary =
      "`ptp/paper1/p_control.hpp`: proportional position control, v = Kp e (paper 1, eq. 3, its feedback "
      "part).";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("kp", &PControlParams::kp, "cmd/pos", "position gain Kp (eq. 3)")
            .greater_than(0)
            .at_most(max_coefficient),
        field("output_limit", &PControlParams::output_limit, "cmd", "|v| limit; 0 = the scalar's full range")
            .at_least(0)
            .at_most(max_signal)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// Whether PControl limits its output. Paper 1's P (eq. 3) has no limit: `none` takes the compare
/// out of every step.
enum class PLimit : std::uint8_t {
  by_params,  ///< |v| <= output_limit (0: the scalar's range); one compare per step
  none,       ///< v = Kp e as the scalar computes it: fixed point saturates in the product; float
              ///< cannot overflow (an error is a difference of positions, below 2^31 counts, and
              ///< a gain at most 1e6).
              ///< set_params refuses an output_limit other than 0 (invalid_parameter)
};

/// v = Kp e, saturated. set_params changes only the gains (the block has no state).
/// Interrupt: step(), reset(), output(), coefficients(), adopt(). Thread level: set_params().
template <Scalar T, PLimit Limit = PLimit::by_params>
class PControl {
 public:
  using Params = PControlParams;
  /// What set_params computes (coefficients.hpp).
  struct Values {
    T kp{};     ///< Kp, cmd per pos
    T limit{};  ///< |v| limit, cmd
  };
  using Coefficients = CoefficientSet<Values>;

  PControl() = default;
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status))
      e = check_representable<T, Params>(
          std::array<Converted, 2>{{{"kp", p.kp}, {"output_limit", p.output_limit}}});
    if (is_error(e.status)) return diag_.reject(e);
    if constexpr (Limit == PLimit::none)
      if (p.output_limit != 0.0)
        return diag_.reject(field_error<Params>(Status::invalid_parameter, "output_limit"));
    k_.kp = from_double<T>(p.kp);
    k_.limit = p.output_limit > 0.0 ? from_double<T>(p.output_limit) : scalar_traits<T>::max();
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  constexpr void reset() noexcept { out_ = T{}; }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }

  /// This block's coefficients, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept { return detail::stamp(k_, ready_); }
  /// Switch to `c` between two samples, O(1). Not bumpless: P has no state to absorb the change,
  /// so the next command moves by (Kp' - Kp) e. Status::not_ready for a set no configured block
  /// produced (nothing changes).
  constexpr Status adopt(const Coefficients& c) noexcept {
    return detail::adopt_values(k_, ready_, c, "PControl::adopt");
  }

  [[nodiscard]] T step(T e) noexcept {
    if constexpr (Limit == PLimit::none)
      out_ = k_.kp * e;  // eq. 3
    else
      out_ = saturate(k_.kp * e, k_.limit);  // eq. 3, limited
    return out_;
  }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) noexcept {
    return step(in.error);
  }
  /// The output of the last step (for logging a block's share of the command).
  [[nodiscard]] T output() const noexcept { return out_; }

 private:
  Values k_{};
  T out_{};
  bool ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
