// SPDX-License-Identifier: MIT
// 04: a loop configured at compile time. Every set_params is constexpr, so the compiler runs the
// checks and the design math and stores only the block's coefficients in T: a firmware image
// then carries none of the double code. `constinit` guarantees nothing of it runs at start-up,
// and a set the block rejects is a compile error, never an unconfigured block.
// expect: configured at compile time: ready.*the same commands as set_params at run time: yes
#include <ptp/core/compile_time.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>

#include <cstdio>

using T = float;
using Queue = ptp::LookaheadQueue<T, 3, 2>;  // FirIncrement<2, 2> reads d(k-1) ... d(k+2)
using Loop = ptp::PositionLoop<T, Queue, ptp::PControl<T>, ptp::FirIncrement<T, 2, 2>, ptp::SlidingMode<T>>;

inline constexpr ptp::PControlParams kP{.kp = 3.2768};
inline constexpr ptp::FirIncrementParams<4> kFir{.c = {0.5, 2.0, 1.0, 0.25}};  // c_-1 ... c_2, U per count
inline constexpr ptp::SlidingModeParams kSmc{.delta = 8.0, .f_max = 25.0};

consteval Loop make_loop() {
  Loop l;
  ptp::require_configured(l.block<0>().set_params(kP));  // a rejected set stops the build here
  ptp::require_configured(l.block<1>().set_params(kFir));
  ptp::require_configured(l.block<2>().set_params(kSmc));
  return l;
}
constinit Loop g_loop = make_loop();  // in .data: no constructor, no design math at start-up

int main() {
  std::printf("configured at compile time: %s\n", g_loop.ready() ? "ready" : "NOT ready");
  Loop at_run_time;  // the same sets, at thread level (double math allowed there)
  (void)at_run_time.block<0>().set_params(kP);
  (void)at_run_time.block<1>().set_params(kFir);
  (void)at_run_time.block<2>().set_params(kSmc);

  Queue q;
  q.prime(ptp::Position::from_counts(0));
  bool same = true;
  for (int k = 0; k < 50; ++k) {
    (void)q.push(ptp::Position::from_counts(k * k));  // a reference accelerating from rest
    const ptp::Position x = ptp::Position::from_counts(k * k - 3 * k);
    const T a = g_loop.step(q, x), b = at_run_time.step(q, x);
    same = same && a == b;
  }
  std::printf("the same commands as set_params at run time: %s\n", same ? "yes" : "no");
  return same ? 0 : 1;
}
