// SPDX-License-Identifier: MIT
// Firmware example 6: controllers configured at compile time. The parameters are constants
// (static_params.hpp, as ptp_tune writes them); `constinit` blocks built by
// ptp::make_configured hold the scalar-typed coefficients in .data, and the image contains no
// set_params and no design math: on M0+/M3 not one soft-float double routine (ctest
// firmware.static_config.<core> checks nm for __aeabi_d* and the flash over the empty image).
//   -DPTP_STATIC_NCTF: CM-NCTF with the conditional notch (NCT 64, PI, notch)
//   -DPTP_STATIC_FIR:  P + Fir<3,4> + SMC in a PositionLoop
//   -DPTP_STATIC_OURS: P + FirIncrement<10,8> + tail + SMC in a PositionLoop (the M0+'s
//                      size-lean figure: tests/firmware/lean.cmake)
//   neither:           the empty image (the same startup, loop and output)
// The loop steps the controller on inputs made from integers (as an encoder and a DAC give them),
// so nothing at run time converts from double either: the FIR loop takes ptp::Position counts.
#include <ptp/core/compile_time.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>

#include <cstdint>
#include <tuple>
#include <utility>

#include "support/platform.hpp"
#include "support/static_params.hpp"

namespace {

using T = fw::Scalar;
volatile std::int32_t g_source = 1;  // stands for the sensors: not foldable
volatile std::int32_t g_sink = 0;

#if defined(PTP_STATIC_NCTF) || defined(PTP_STATIC_FIR) || defined(PTP_STATIC_OURS)
// a count of 1/1024 of the unit, in T without any double
template <class S>
S from_counts(std::int32_t c) noexcept {
  if constexpr (ptp::scalar_traits<S>::is_fixed)
    return S::from_raw(c * (1 << (S::frac_bits - 10)));
  else
    return static_cast<S>(c) * (1.0f / 1024.0f);
}
template <class S>
std::int32_t to_counts(S v) noexcept {
  if constexpr (ptp::scalar_traits<S>::is_fixed)
    return v.raw() / (1 << (S::frac_bits - 10));
  else
    return static_cast<std::int32_t>(v * 1024.0f);
}
#endif

#if defined(PTP_STATIC_NCTF)
using Ctl = ptp::NctfController<T, fw::tuned::kNctPoints, ptp::nctf::ContinuousMotion>;
constinit Ctl g_ctl = ptp::make_configured<Ctl>(fw::tuned::kNctf);
std::int32_t step(std::int32_t k, std::int32_t noise) noexcept {
  const std::int32_t ref = (k & 1023) < 512 ? 1024 : 0;  // a 1 um square wave, in counts
  const std::int32_t x = ref - 40 + noise;               // the measured position
  return to_counts<T>(g_ctl.step(from_counts<T>(ref - x), T{}, from_counts<T>(noise)));
}
#elif defined(PTP_STATIC_FIR) || defined(PTP_STATIC_OURS)
#if defined(PTP_STATIC_FIR)
using Queue = ptp::LookaheadQueue<T, 3, 4>;
using Loop = ptp::PositionLoop<T, Queue, ptp::PControl<T>, ptp::Fir<T, 3, 4>, ptp::SlidingMode<T> >;
#define PTP_STATIC_LOOP_PARAMS fw::tuned::kP, fw::tuned::kFir, fw::tuned::kSmc
#else
using Queue = ptp::LookaheadQueue<T, 11, 8>;
using Loop = ptp::PositionLoop<T, Queue, ptp::PControl<T>, ptp::FirIncrement<T, 10, 8>, ptp::OnePoleTail<T>,
                               ptp::SlidingMode<T> >;
#define PTP_STATIC_LOOP_PARAMS fw::tuned::kP, fw::tuned::kFirInc, fw::tuned::kTail, fw::tuned::kSmc
#endif
// block I of the loop from the I-th parameter set, at compile time (an invalid one does not compile)
template <class Tuple, std::size_t... I>
consteval Loop make_loop_from(const Tuple& p, std::index_sequence<I...>) {
  Loop l;
  (ptp::require_configured(l.template block<I>().set_params(std::get<I>(p))), ...);
  return l;
}
template <class... P>
consteval Loop make_loop(const P&... p) {
  return make_loop_from(std::tuple<P...>(p...), std::index_sequence_for<P...>{});
}
constinit Loop g_loop = make_loop(PTP_STATIC_LOOP_PARAMS);
constinit Queue g_queue{};
std::int32_t step(std::int32_t k, std::int32_t noise) noexcept {
  (void)g_queue.push(ptp::Position::from_counts((k & 1023) < 512 ? std::int32_t{4} : std::int32_t{0}));
  return to_counts<T>(g_loop.step(g_queue, ptp::Position::from_counts(noise / 4)));
}
#else
std::int32_t step(std::int32_t k, std::int32_t noise) noexcept { return k + noise; }
#endif

}  // namespace

int main() {
  std::int32_t sum = 0;
  for (std::int32_t k = 0; k < 5000; ++k) sum += step(k, g_source & 7);
  g_sink = sum;
  fw::metric("checksum", sum);
  return 0;
}
