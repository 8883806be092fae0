// SPDX-License-Identifier: MIT
// ptp/machine/sensor_guard.hpp — reject bad position readings before they reach any block's state.
//
// A reading (a ptp::Position in counts) is refused (Status::sensor_fault) when the sensor flags
// it as invalid (a laser's lost beam, an encoder's error line), when it lies outside the axis'
// travel, or when it is more than max_jump_counts per elapsed sample away from the last accepted
// reading (after an outage of n samples the axis may have moved n + 1 times max_jump_counts). A
// real jump (re-homing, a glitch-free step of the encoder offset) is accepted again once
// `rearm_samples` consecutive readings agree with each other within max_jump_counts: the guard
// re-anchors there. Every check is an exact integer difference, so the guard works the same at
// any place of the travel, across the 2^32 wrap of the count included.
//
// Interrupt: check(), reset(), the accessors. set_params: thread level.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cstdint>

#include "../axis/position.hpp"
#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/status.hpp"

namespace ptp {

/// Parameters of SensorGuard. Units: sensor counts.
struct SensorGuardParams {
  double max_jump_counts{0.0};     ///< largest plausible change per sample, counts
  double travel_min_counts{0.0};   ///< the travel's low end, counts (with travel_span_counts)
  double travel_span_counts{0.0};  ///< the travel's length from travel_min_counts; 0 = no limit
  std::uint16_t rearm_samples{3};  ///< consistent readings needed to accept a jump

  static constexpr const char* block = "SensorGuard";

  static constexpr const char* summary =
      "`ptp/machine/sensor_guard.hpp`: refuses bad position readings before they reach any block's state.";
  static constexpr auto fields() noexcept {
    return std::tuple{field("max_jump_counts", &SensorGuardParams::max_jump_counts, "counts/sample",
                            "largest plausible change per sample")
                          .greater_than(0)
                          .less_than(2147483648.0),
                      field("travel_min_counts", &SensorGuardParams::travel_min_counts, "counts",
                            "low end of the plausible travel (modulo 2^32 counts)")
                          .greater_than(-4.6e18)
                          .less_than(4.6e18),
                      field("travel_span_counts", &SensorGuardParams::travel_span_counts, "counts",
                            "length of the plausible travel; 0 = no travel check")
                          .at_least(0)
                          .less_than(2147483648.0),
                      field("rearm_samples", &SensorGuardParams::rearm_samples, "samples",
                            "consistent readings needed to accept a jump")
                          .at_least(1)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// set_params re-arms the guard: the next valid reading inside the travel is accepted.
class SensorGuard {
 public:
  using Params = SensorGuardParams;
  /// What set_params computes (coefficients.hpp), in counts.
  struct Values {
    std::int64_t max_jump{0};      ///< Q32.32 counts
    Position travel_min{};         ///< the travel's low end
    std::uint64_t travel_span{0};  ///< Q32.32 counts; 0 = no travel check
    std::uint16_t rearm{3};        ///< readings that agree before a jump is accepted
  };
  using Coefficients = CoefficientSet<Values>;
  SensorGuard() = default;
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    const ErrorInfo e = p.check();
    if (is_error(e.status)) return diag_.reject(e);
    jump_ = Displacement::from_double(p.max_jump_counts).raw();
    low_ = Position::from_double(p.travel_min_counts);
    span_ = static_cast<std::uint64_t>(Displacement::from_double(p.travel_span_counts).raw());
    rearm_ = p.rearm_samples;
    ready_ = true;
    reset();
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  /// Forget the last accepted reading: the next valid reading inside the travel is accepted.
  constexpr void reset() noexcept {
    primed_ = false;
    agree_ = 0;
    missed_ = 0;
    faults_ = 0;
  }

  /// This guard's limits, for a live guard's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept {
    return detail::stamp(Values{jump_, low_, span_, rearm_}, ready_);
  }
  /// Switch to the limits `c` between two samples, O(1). Keeps the last accepted reading (unlike
  /// set_params, which forgets it), so the next reading is judged against it with the new
  /// limits. Status::not_ready for a set no configured guard produced (nothing changes).
  /// Interrupt.
  constexpr Status adopt(const Coefficients& c) noexcept {
    if (!c.valid()) return report(Status::not_ready, "SensorGuard::adopt");
    jump_ = c.data().max_jump;
    low_ = c.data().travel_min;
    span_ = c.data().travel_span;
    rearm_ = c.data().rearm;
    ready_ = true;
    return Status::ok;
  }

  /// ok (accepted; last() is the reading) or sensor_fault (refused; nothing changes but the
  /// re-arm bookkeeping). Without parameters every valid reading is accepted.
  [[nodiscard]] constexpr Status check(Position x, bool valid = true) noexcept {
    if (!valid || (span_ != 0 && static_cast<std::uint64_t>((x - low_).raw()) > span_)) return fault(false);
    if (!ready_ || !primed_ || within(x - last_, 1 + static_cast<std::int64_t>(missed_))) return accept(x);
    // a jump: accept it only after rearm_samples readings that agree with each other
    if (agree_ > 0 && within(x - candidate_, 1)) {
      if (++agree_ >= rearm_) return accept(x);
    } else {
      agree_ = 1;
    }
    candidate_ = x;
    return fault(true);
  }
  [[nodiscard]] constexpr Position last() const noexcept { return last_; }
  [[nodiscard]] constexpr std::uint32_t faults() const noexcept { return faults_; }

 private:
  // |d| <= n max_jump in integers. n = 1 (every sample but the first after an outage): one
  // compare. Otherwise in 2^-16 counts, where max_jump (< 2^31 counts) times n (<= 2^16 + 1)
  // stays below 2^64; no division.
  [[nodiscard]] constexpr bool within(Displacement d, std::int64_t n) const noexcept {
    const std::int64_t r = d.raw();
    const std::uint64_t mag = r < 0 ? 0u - static_cast<std::uint64_t>(r) : static_cast<std::uint64_t>(r);
    const auto lim = static_cast<std::uint64_t>(jump_);
    if (n == 1) [[likely]]
      return mag <= lim;
    return (mag >> 16) <= (lim >> 16) * static_cast<std::uint64_t>(n);
  }
  constexpr Status accept(Position x) noexcept {
    last_ = x;
    primed_ = true;
    agree_ = 0;
    missed_ = 0;
    return Status::ok;
  }
  constexpr Status fault(bool jump) noexcept {
    if (!jump) agree_ = 0;
    if (missed_ < 0xFFFFu) ++missed_;
    ++faults_;
    return report(Status::sensor_fault, "SensorGuard::check");
  }

  std::int64_t jump_{0};
  Position low_{};
  std::uint64_t span_{0};
  Position last_{}, candidate_{};
  std::uint32_t faults_{0};
  std::uint16_t rearm_{3}, agree_{0}, missed_{0};
  bool primed_{false}, ready_{false};
  ParamDiagnostics diag_{};
};

}  // namespace ptp
