// SPDX-License-Identifier: MIT
// 03: the loop of 02 in Q15.16 fixed point, written once for every scalar type. The blocks take
// the same parameter structs in double and convert them once; a value the type cannot hold is
// refused when set (here a gain beyond Q15.16's range), and arithmetic saturates, never wraps.
// Because the loop sees only errors in counts, it gives the same numbers at the origin and 200 m
// along the travel.
// expect: Q15.16 kp = 1e6: out_of_range \(PControl.kp\).*float +at 0 m: max error [0-9]+ um.*Q15.16 at 200 m:
// the same as at 0 m
#include <ptp/axis/path_generator.hpp>
#include <ptp/core/fixed.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

constexpr double kCount = 0.5e-6, kU = 1.0 / 32768;  // m per count, m/s per command unit

template <class T>
std::vector<double> run(std::int64_t start_counts) {  // the error per sample, in um
  using Queue = ptp::LookaheadQueue<T, 1, 0>;
  ptp::PositionLoop<T, Queue, ptp::PControl<T>, ptp::SlidingMode<T>> loop;
  (void)loop.template get<ptp::PControl<T>>().set_params({.kp = 3.2768});
  (void)loop.template get<ptp::SlidingMode<T>>().set_params({.delta = 8.0, .f_max = 25.0});
  const ptp::Position start = ptp::Position::from_counts(start_counts);
  ptp::PathGenerator<3> path;
  (void)path.plan(ptp::Poly5Move{.start_time = 0.01, .distance = 0.002, .duration = 0.015}, start,
                  {.counts_per_unit = 1.0 / kCount, .period = 1e-3});
  Queue queue;
  queue.prime(start);
  ptp::sim::LinearStage stage;
  std::vector<double> e_um;
  for (int k = 0; k < 120; ++k) {
    (void)queue.push(path.step());
    const ptp::Position x = start + ptp::Displacement::from_double(std::nearbyint(stage.measured() / kCount));
    stage.step(ptp::to_double(loop.step(queue, x)) * kU);
    e_um.push_back((queue.position(0) - x).to_double() * kCount * 1e6);
  }
  return e_um;
}

int main() {
  using Q16 = ptp::fixed<std::int32_t, 16>;  // 16 integer bits, 16 fraction bits
  ptp::PControl<Q16> p;
  const ptp::Status refused = p.set_params({.kp = 1e6});  // beyond 32767: refused, not wrapped
  std::printf("Q15.16 kp = 1e6: %s (%s.%s)\n", ptp::to_string(refused), p.last_error().where,
              p.last_error().field);

  const auto peak = [](const std::vector<double>& e) {
    double m = 0.0;
    for (const double v : e) m = std::max(m, std::fabs(v));
    return m;
  };
  const auto f = run<float>(0), q = run<Q16>(0), q_far = run<Q16>(400'000'000);
  double diff = 0.0;
  for (std::size_t k = 0; k < f.size(); ++k) diff = std::max(diff, std::fabs(f[k] - q[k]));
  std::printf("float  at 0 m: max error %.0f um, final %.1f um\n", peak(f), f.back());
  std::printf("Q15.16 at 0 m: max error %.0f um, final %.1f um (at most %.1f um from float)\n", peak(q),
              q.back(), diff);
  std::printf("Q15.16 at 200 m: %s\n", q_far == q ? "the same as at 0 m, sample for sample" : "DIFFERENT");
  return q_far == q && diff < 5.0 ? 0 : 1;
}
