// SPDX-License-Identifier: MIT
// ptp/axis/position_rate.hpp — a measured velocity from a position sensor's counts.
//
//   v(k) = (x(k) - x(k-1)) rate_per_count          (a backward difference, 0 at the first sample)
//
// The difference is formed exactly in integers (ptp::Position, wrap-safe) and converted once:
// the velocity is the same at any place of the travel. Paper 2 takes the velocity from the motor
// encoder this way (its counts of lead / 2^20, in um/ms: rate_per_count = count size in um times
// samples per ms). A difference T cannot hold saturates and is reported (the error hook hears
// out_of_range, saturations() counts it).
//
// Interrupt: step(), reset(), the accessors, coefficients(), adopt(). set_params: thread level.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cstdint>
#include <tuple>

#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "position.hpp"

namespace ptp {

/// Parameters of PositionRate.
struct PositionRateParams {
  double rate_per_count{1.0};  ///< the velocity unit per count per sample (Units::counts: 1)

  static constexpr const char* block = "PositionRate";

  static constexpr const char* summary =
      "`ptp/axis/position_rate.hpp`: a measured velocity from a position sensor's counts.";
  static constexpr auto fields() noexcept {
    return std::tuple{field("rate_per_count", &PositionRateParams::rate_per_count, "vel/(count/sample)",
                            "velocity per count of change in one sample")
                          .greater_than(0)
                          .at_most(max_coefficient)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

template <Scalar T, Units U = Units::scaled>
class PositionRate {
 public:
  using Params = PositionRateParams;
  /// What set_params computes (coefficients.hpp): the count-to-velocity scale.
  struct Values {
    CountScale<T, U> scale{};
  };
  using Coefficients = CoefficientSet<Values>;

  PositionRate() = default;
  /// Keeps the last position (no jump in the next difference).
  /// Thread level only: validation and conversions in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    const ErrorInfo e = p.check();
    if (is_error(e.status)) return diag_.reject(e);
    CountScale<T, U> s;
    const Status ss = s.set_params({.units_per_count = p.rate_per_count});
    if (is_error(ss)) return diag_.reject(field_error<Params>(ss, "rate_per_count"));
    k_.scale = s;
    ready_ = true;
    diag_.accept();
    return Status::ok;
  }
  /// This block's coefficients, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept { return detail::stamp(k_, ready_); }
  /// Switch to `c` between two samples, O(1). Keeps the last position, so the next difference is
  /// this sample's, in the new scale (a velocity has no state to make bumpless). Status::not_ready
  /// for a set no configured block produced (nothing changes).
  constexpr Status adopt(const Coefficients& c) noexcept {
    return detail::adopt_values(k_, ready_, c, "PositionRate::adopt");
  }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  /// The next step's difference is taken as zero.
  constexpr void reset() noexcept { primed_ = false; }

  /// The velocity from this sample's position. Interrupt.
  [[nodiscard]] constexpr T step(Position x) noexcept {
    if (!primed_) [[unlikely]] {
      last_ = x;
      primed_ = true;
    }
    bool sat = false;
    out_ = k_.scale.to_units(x - last_, sat);
    last_ = x;
    if (sat) [[unlikely]] {
      ++saturations_;
      (void)report(ErrorInfo{Status::out_of_range, "PositionRate::step", "rate", -1});
    }
    return out_;
  }
  [[nodiscard]] constexpr T output() const noexcept { return out_; }
  [[nodiscard]] constexpr std::uint32_t saturations() const noexcept { return saturations_; }

 private:
  Values k_{};
  Position last_{};
  T out_{};
  std::uint32_t saturations_{0};
  bool primed_{false}, ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
