// SPDX-License-Identifier: MIT
// ptp/core/compile_time.hpp — configure blocks at compile time, so that a firmware image carries
// only their scalar-typed coefficients and none of the design math (no soft-float double code
// on a core without a double FPU).
//
//   inline constexpr ptp::PiFreezeParams kPi{.kp = 4.6, .ki_per_s = 3278, .output_limit = 6,
//                                           .sample_rate_hz = 5000};
//   constinit ptp::PiFreeze<float> g_pi = ptp::make_configured<ptp::PiFreeze<float>>(kPi);
//
// Every block's set_params is constexpr (the checks and designs use ptp/detail/cx_math.hpp), so the
// compiler runs it and stores the result; `constinit` guarantees that nothing of it runs at
// start-up. A set the block rejects is a compile error ("call to non-constexpr function
// parameters_rejected_at_compile_time"), never a silently unconfigured block. Several blocks (a
// PositionLoop) are configured in one consteval function with require_configured():
//
//   consteval Loop make_loop() {
//     Loop l;
//     ptp::require_configured(l.block<0>().set_params(kP));
//     ptp::require_configured(l.block<1>().set_params(kFir));
//     return l;
//   }
//   constinit Loop g_loop = make_loop();
//
// At compile time the few transcendental functions (the notch's and the band filter's pre-warp
// tan) are series (detail/cx_math.hpp): the stored coefficients can differ from a run-time set_params
// by an ulp of double before the conversion to the block's scalar type.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include "status.hpp"

namespace ptp {

namespace detail {
// Deliberately not constexpr: reaching it during constant evaluation is the compile error.
inline void parameters_rejected_at_compile_time() noexcept {}
}  // namespace detail

/// A set_params status that must be usable (ok or a warning) in a compile-time configuration.
consteval void require_configured(Status s) noexcept {
  if (!is_usable(s)) detail::parameters_rejected_at_compile_time();
}

/// Block B configured from `p` at compile time (see above).
template <class B>
consteval B make_configured(const typename B::Params& p) noexcept {
  B b;
  require_configured(b.set_params(p));
  return b;
}

}  // namespace ptp
