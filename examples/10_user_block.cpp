// SPDX-License-Identifier: MIT
// 10: a block of your own in a PositionLoop. A loop block is any type with `T step(const
// LoopInput<T, Q>&)` and `reset()` (the LoopBlock concept): it sees the error, the reference's rate,
// the measured velocity and the last command, never an absolute position. Here a velocity
// and acceleration feedforward, u = k_v d(k) + k_a (d(k) - d(k-1)) on the reference's increments,
// added to P on the stage of 02 (2 mm in 100 ms, within the drive's force): most of P's lag goes.
// expect: P only: max error [0-9]+ um.*P \+ RateFeedforward: max error [0-9.]+ um
#include <ptp/axis/path_generator.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

template <ptp::Scalar T>
class RateFeedforward {
 public:
  RateFeedforward(double k_v_cmd_per_count, double k_a_cmd_per_count)  // per sample, per sample^2
      : kv_(ptp::from_double<T>(k_v_cmd_per_count)), ka_(ptp::from_double<T>(k_a_cmd_per_count)) {}
  template <class Q>
  [[nodiscard]] T step(const ptp::LoopInput<T, Q>& in) noexcept {          // the interrupt: T only
    const T d = in.queue->increment(0), d_prev = in.queue->increment(-1);  // d(k), d(k-1): exact counts
    out_ = kv_ * d + ka_ * (d - d_prev);
    return out_;
  }
  void reset() noexcept { out_ = T{}; }
  [[nodiscard]] T output() const noexcept { return out_; }

 private:
  T kv_{}, ka_{}, out_{};
};

constexpr double kCount = 0.5e-6, kU = 1.0 / 32768, kT = 1e-3;

template <class Loop>
double max_error_um(Loop& loop) {
  using Queue = ptp::LookaheadQueue<float, 3, 0>;  // Past 3: d(k) and d(k-1)
  ptp::PathGenerator<3> path;
  (void)path.plan(ptp::Poly5Move{.start_time = 0.01, .distance = 0.002, .duration = 0.1}, ptp::Position{},
                  {.counts_per_unit = 1.0 / kCount, .period = kT});
  Queue q;
  q.prime(ptp::Position{});
  ptp::sim::LinearStage stage;
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    (void)q.push(path.step());
    const auto x =
        ptp::Position{} + ptp::Displacement::from_double(std::nearbyint(stage.measured() / kCount));
    stage.step(static_cast<double>(loop.step(q, x)) * kU);
    worst = std::max(worst, std::fabs((q.position(0) - x).to_double()) * kCount * 1e6);
  }
  return worst;
}

int main() {
  using Queue = ptp::LookaheadQueue<float, 3, 0>;  // Past 3: d(k) and d(k-1)
  static_assert(ptp::LoopBlock<RateFeedforward<float>, float, Queue>);
  ptp::PositionLoop<float, Queue, ptp::PControl<float>> p_only;
  (void)p_only.block<0>().set_params({.kp = 3.2768});
  // counts per sample -> U (the stage's velocity command); the drive's lag, about 2 ms, for k_a
  const double k_v = kCount / kT / kU, k_a = k_v * 0.002 / kT;
  ptp::PositionLoop<float, Queue, ptp::PControl<float>, RateFeedforward<float>> with_ff(
      ptp::PControl<float>{}, RateFeedforward<float>{k_v, k_a});
  (void)with_ff.block<0>().set_params({.kp = 3.2768});
  const double a = max_error_um(p_only), b = max_error_um(with_ff);
  std::printf("P only: max error %.0f um\n", a);
  std::printf("P + RateFeedforward: max error %.1f um (k_v %.2f, k_a %.1f)\n", b, k_v, k_a);
  return b < 0.2 * a ? 0 : 1;
}
