// SPDX-License-Identifier: MIT
// 08: from a learned cycle to a feedforward for any move (paper 1, eqs. 14-15). P + ILC learns the
// base move on the stage; the learned signal v^ is fitted by least squares to a FIR on the
// reference's increments d(k + j) (a FIR on increments is independent of where the axis is, the
// role eq. 16 plays for a FIR on positions); P + that FIR then runs the move with no learning.
// expect: P only: max error [0-9]+ um.*P \+ ILC, cycle 15: max error [0-9.]+ um.*P \+ FIR: max error [0-9.]+
// um
#include <ptp/axis/path_generator.hpp>
#include <ptp/design/fir_fit.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/ilc.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using T = double;
using Queue = ptp::LookaheadQueue<T, 3, 4>;  // d(k-2) ... d(k+4): FirIncrement<2, 4>
constexpr double kCount = 0.5e-6, kU = 1.0 / 32768;
constexpr std::size_t kCycle = 120;

template <class Loop>  // one cycle of the base move from rest: the max error (um), the reference and block
                       // 1's share
double cycle(Loop& loop, std::vector<double>& xr, std::vector<double>& share) {
  ptp::PathGenerator<3> path;
  (void)path.plan(ptp::Poly5Move{.start_time = 0.02, .distance = 0.002, .duration = 0.015}, ptp::Position{},
                  {.counts_per_unit = 1.0 / kCount, .period = 1e-3});
  Queue q;
  q.prime(ptp::Position{});
  ptp::sim::LinearStage stage;
  double worst = 0.0;
  xr.clear();
  share.clear();
  for (std::size_t k = 0; k < kCycle; ++k) {
    (void)q.push(path.step());  // x_r(k + 4)
    const auto x =
        ptp::Position{} + ptp::Displacement::from_double(std::nearbyint(stage.measured() / kCount));
    stage.step(loop.step(q, x) * kU);
    worst = std::max(worst, std::fabs((q.position(0) - x).to_double()) * kCount * 1e6);
    xr.push_back(q.position(0).to_double());
    share.push_back(loop.template block<1>().output());
  }
  return worst;
}

int main() {
  ptp::PositionLoop<T, Queue, ptp::PControl<T>, ptp::Ilc<T, kCycle, 1>> learn;
  (void)learn.block<0>().set_params({.kp = 3.2768});
  (void)learn.block<1>().set_params({.k = 3.2768, .tau_samples = 5, .cutoff_hz = 150.0});
  std::vector<double> xr, vhat;
  double e = 0.0, p_only = 0.0;
  for (int c = 1; c <= 15; ++c) {
    learn.block<1>().begin_cycle();
    e = cycle(learn, xr, vhat);
    (void)learn.block<1>().end_cycle();
    if (c == 1) std::printf("P only: max error %.0f um\n", p_only = e);
  }
  std::printf("P + ILC, cycle 15: max error %.1f um\n", e);

  ptp::design::LeastSquares<6> ls;  // eq. 14: row k = d(k-1) ... d(k+4), target v^(k)
  for (std::size_t k = 20; k + 5 < kCycle; ++k) {
    std::array<double, 6> row{};
    for (std::size_t j = 0; j < 6; ++j) row[j] = xr[k + j - 1] - xr[k + j - 2];  // d(k - 1 + j)
    (void)ls.add(row, vhat[k]);
  }
  ptp::FirIncrementParams<6> fir{};
  const ptp::Status solved = ls.solve(fir.c, 1e-6);  // eq. 15, with a small relative ridge
  ptp::PositionLoop<T, Queue, ptp::PControl<T>, ptp::FirIncrement<T, 2, 4>> ff;
  (void)ff.block<0>().set_params({.kp = 3.2768});
  const ptp::Status set = ff.block<1>().set_params(fir);
  std::vector<double> unused;
  const double e_ff = cycle(ff, xr, unused);
  std::printf("fit: %s, FIR set: %s; P + FIR: max error %.1f um, no learning\n", ptp::to_string(solved),
              ptp::to_string(set), e_ff);
  return ptp::is_ok(solved) && ptp::is_ok(set) && e_ff < 0.1 * p_only ? 0 : 1;  // a tenth of P only
}
