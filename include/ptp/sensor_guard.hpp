// SPDX-License-Identifier: MIT
// ptp/sensor_guard.hpp — reject bad position readings before they reach any block's state.
//
// A reading is refused (Status::sensor_fault) when it is NaN or infinite, beyond +-max_abs, or
// more than max_jump per elapsed sample away from the last accepted reading (after an outage of
// n samples the axis may have moved n + 1 times max_jump). A real jump (re-homing, a glitch-free
// step of the encoder offset) is accepted again once `rearm_samples` consecutive readings agree
// with each other within max_jump: the guard re-anchors there. The raw reading is checked in
// double, before conversion to the loop's scalar (a fixed-point conversion would turn NaN into
// 0, which looks like a valid position).
#pragma once

#include "version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <cmath>
#include <cstdint>

#include "params.hpp"
#include "scalar.hpp"
#include "status.hpp"

namespace ptp {

/// Parameters of SensorGuard. Units: pos, the raw reading's position unit.
struct SensorGuardParams {
  double max_jump{0.0};            ///< largest plausible change per sample, pos
  double max_abs{0.0};             ///< largest plausible |position|, pos; 0 = no limit
  std::uint16_t rearm_samples{3};  ///< consistent readings needed to accept a jump

  static constexpr const char* block = "SensorGuard";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("max_jump", &SensorGuardParams::max_jump, "pos/sample", "largest plausible change per sample")
            .greater_than(0)
            .at_most(1e300),
        field("max_abs", &SensorGuardParams::max_abs, "pos", "largest plausible |position|; 0 = no limit")
            .at_least(0)
            .at_most(1e300),
        field("rearm_samples", &SensorGuardParams::rearm_samples, "samples",
              "consistent readings needed to accept a jump")
            .at_least(1)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

/// set_params re-arms the guard: the next finite, in-range reading is accepted.
class SensorGuard {
 public:
  using Params = SensorGuardParams;
  SensorGuard() = default;
  constexpr Status set_params(const Params& p) noexcept {
    const ErrorInfo e = p.check();
    if (is_error(e.status)) return diag_.reject(e);
    p_ = p;
    ready_ = true;
    reset();
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] constexpr const ErrorInfo& last_error() const noexcept { return diag_.last_error(); }
  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  /// Forget the last accepted reading: the next finite, in-range reading is accepted.
  constexpr void reset() noexcept {
    primed_ = false;
    agree_ = 0;
    missed_ = 0;
    faults_ = 0;
  }

  /// ok (accepted; `last()` is the reading) or sensor_fault (refused; nothing changes but the
  /// re-arm bookkeeping). Without parameters every finite reading is accepted.
  [[nodiscard]] Status check(double raw) noexcept {
    if (!std::isfinite(raw) || (p_.max_abs > 0.0 && std::fabs(raw) > p_.max_abs)) return fault(false, raw);
    if (!ready_ || !primed_ || std::fabs(raw - last_) <= p_.max_jump * (1.0 + static_cast<double>(missed_)))
      return accept(raw);
    // a jump: accept it only after rearm_samples readings that agree with each other
    if (agree_ > 0 && std::fabs(raw - candidate_) <= p_.max_jump) {
      if (++agree_ >= p_.rearm_samples) return accept(raw);
    } else {
      agree_ = 1;
    }
    candidate_ = raw;
    return fault(true, raw);
  }
  [[nodiscard]] double last() const noexcept { return last_; }
  [[nodiscard]] std::uint32_t faults() const noexcept { return faults_; }

 private:
  Status accept(double raw) noexcept {
    last_ = raw;
    primed_ = true;
    agree_ = 0;
    missed_ = 0;
    return Status::ok;
  }
  Status fault(bool jump, double) noexcept {
    if (!jump) agree_ = 0;
    if (missed_ < 0xFFFFu) ++missed_;
    ++faults_;
    return report(Status::sensor_fault, "SensorGuard::check");
  }

  Params p_{};
  ParamDiagnostics diag_{};
  double last_{0.0}, candidate_{0.0};
  std::uint32_t faults_{0};
  std::uint16_t agree_{0}, missed_{0};
  bool primed_{false}, ready_{false};
};

}  // namespace ptp
