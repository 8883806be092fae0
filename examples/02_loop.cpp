// SPDX-License-Identifier: MIT
// 02: blocks composed into one position loop. PositionLoop sums its blocks' shares of the command
// in one step(), with no virtual calls. The reference is a 2 mm fifth-order move generated per
// sample in integer counts (PathGenerator), and the plant is the tiny simulated linear stage of
// paper 1 (ptp::sim, for host tests). Positions stay integer counts: the loop sees only errors.
// expect: configured: ok, ready: yes.*2 mm in 15 ms at 200 m: max error
#include <ptp/axis/path_generator.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

int main() {
  constexpr double kCount = 0.5e-6;   // m per encoder count
  constexpr double kU = 1.0 / 32768;  // m/s per command unit (the stage's velocity command)
  using T = float;
  using Queue = ptp::LookaheadQueue<T, 1, 0>;  // this loop needs only x_r(k)
  ptp::PositionLoop<T, Queue, ptp::PControl<T>, ptp::SlidingMode<T>> loop;
  ptp::Status s = loop.get<ptp::PControl<T>>().set_params({.kp = 3.2768});  // 200 1/s in U per count
  s = ptp::worst(s, loop.get<ptp::SlidingMode<T>>().set_params({.delta = 8.0, .f_max = 25.0}));
  std::printf("configured: %s, ready: %s\n", ptp::to_string(s), loop.ready() ? "yes" : "no");

  const ptp::Position start = ptp::Position::from_counts(400'000'000);  // 200 m along the travel
  ptp::PathGenerator<3> path;
  s = path.plan(ptp::Poly5Move{.start_time = 0.01, .distance = 0.002, .duration = 0.015}, start,
                {.counts_per_unit = 1.0 / kCount, .period = 1e-3});
  if (!ptp::is_ok(s) || !loop.ready()) return 1;
  Queue queue;
  queue.prime(start);
  ptp::sim::LinearStage stage;  // paper 1's stage, at its zero
  stage.reset(0.0);
  double worst_um = 0.0, final_um = 0.0;
  for (int k = 0; k < 120; ++k) {
    (void)queue.push(path.step());
    const ptp::Position x = start + ptp::Displacement::from_double(std::nearbyint(stage.measured() / kCount));
    const T u = loop.step(queue, x);  // e = x_r - x, exact in counts, then T
    stage.step(static_cast<double>(u) * kU);
    const double e_um = static_cast<double>((queue.position(0) - x).to_double()) * kCount * 1e6;
    worst_um = std::max(worst_um, std::fabs(e_um));
    final_um = e_um;
  }
  std::printf("2 mm in 15 ms at 200 m: max error %.0f um, after 120 ms %.1f um\n", worst_um, final_um);
  return final_um < 10.0 && final_um > -10.0 ? 0 : 1;
}
