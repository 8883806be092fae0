// SPDX-License-Identifier: MIT
// 05: retuning a running loop. The main loop prepares the new gains on a staging copy (design
// math allowed there) and publishes the loop's coefficient set through a Mailbox; the control
// interrupt takes it at a sample boundary and adopts it whole, in O(size) with no double math.
// The blocks' state is kept: here the sliding-mode term's previous error, so the command does not jump.
// expect: an unconfigured set: not_ready.*adopted at sample 60: kp 3.28 -> 4.10 U/count.*final error
#include <ptp/axis/path_generator.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/runtime/mailbox.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <cmath>
#include <cstdio>

using T = float;
using Queue = ptp::LookaheadQueue<T, 1, 0>;
using Loop = ptp::PositionLoop<T, Queue, ptp::PControl<T>, ptp::SlidingMode<T>>;
constexpr double kCount = 0.5e-6, kU = 1.0 / 32768;

ptp::Mailbox<Loop::Coefficients> g_gains;  // main loop -> interrupt

int main() {
  Loop live;  // the interrupt's
  (void)live.get<ptp::PControl<T>>().set_params({.kp = 3.2768});
  (void)live.get<ptp::SlidingMode<T>>().set_params({.delta = 8.0, .f_max = 25.0});
  Loop staging = live;  // the main loop's copy

  Loop::Coefficients none = Loop{}.coefficients();  // a loop with no block configured
  std::printf("an unconfigured set: %s\n", ptp::to_string(Loop{live}.adopt(none)));

  const ptp::Position start = ptp::Position::from_counts(0);
  ptp::PathGenerator<3> path;
  (void)path.plan(ptp::Poly5Move{.start_time = 0.01, .distance = 0.002, .duration = 0.015}, start,
                  {.counts_per_unit = 1.0 / kCount, .period = 1e-3});
  Queue q;
  q.prime(start);
  ptp::sim::LinearStage stage;
  double e_um = 0.0;
  for (int k = 0; k < 120; ++k) {
    if (k == 40) {  // main loop: raise Kp by a quarter on the staging copy, then publish it
      (void)staging.get<ptp::PControl<T>>().set_params({.kp = 1.25 * 3.2768});
      g_gains.publish(staging.coefficients());
    }
    // --- the control interrupt: take a published set at the sample boundary, then step ---
    Loop::Coefficients c;
    if (k == 60 && g_gains.take(c)) {  // the interrupt looks at sample 60 (any sample would do)
      const double before = static_cast<double>(live.get<ptp::PControl<T>>().coefficients().data().kp);
      const ptp::Status s = live.adopt(c);
      std::printf("adopted at sample %d: kp %.2f -> %.2f U/count (%s)\n", k, before,
                  static_cast<double>(live.get<ptp::PControl<T>>().coefficients().data().kp),
                  ptp::to_string(s));
    }
    (void)q.push(path.step());
    const ptp::Position x = start + ptp::Displacement::from_double(std::nearbyint(stage.measured() / kCount));
    stage.step(static_cast<double>(live.step(q, x)) * kU);
    e_um = (q.position(0) - x).to_double() * kCount * 1e6;
  }
  std::printf("final error %.1f um\n", e_um);
  return std::fabs(e_um) < 10.0 ? 0 : 1;
}
