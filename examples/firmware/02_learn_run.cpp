// SPDX-License-Identifier: MIT
// Firmware example 2: learn, then run — all on the target. P + look-ahead ILC learns the base
// move on the simulated stage for 8 cycles; the look-ahead FIR (increments, n1 10, n2 8, plus
// the one-pole tail) is fitted to the learned signal with the allocation-free streaming least
// squares; then P + FIR + SMC runs moves it was never trained on. float with an FPU, Q15.16 without.
#include <ptp/axis/path_generator.hpp>
#include <ptp/axis/reference.hpp>
#include <ptp/design/fir_fit.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/ilc.hpp>
#include <ptp/paper1/one_pole_tail.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <array>
#include <cmath>
#include <cstdint>

#include "support/fir_moves.hpp"
#include "support/loop_metrics.hpp"
#include "support/platform.hpp"

namespace {

using T = fw::Scalar;

constexpr double kCount = 0.5e-6, kU = 1.0 / 32768.0, kT = 1e-3, kKp = 200.0 * kCount / kU;
constexpr std::size_t kCycle = 160, kPre = 20, kN1 = 10, kN2 = 8, kTaps = kN1 + kN2 + 1;
constexpr int kCycles = 8;
// the live retune of the whole learning loop (coefficients.hpp): from cycle 5 on the P gain is
// 1.25 times the design's and the ILC keeps its memory; fw_board_ilc hands the same set to its
// interrupt through a Mailbox, and its cycles must equal these
constexpr int kRetuneCycle = 5;
constexpr double kRetuneGain = 1.25;

using IlcQueue = ptp::LookaheadQueue<T, 1, 0>;
using IlcLoop = ptp::PositionLoop<T, IlcQueue, ptp::PControl<T>, ptp::Ilc<T, kCycle, 1>>;
using FirQueue = ptp::LookaheadQueue<T, kN1 + 1, kN2>;
using FirLoop = ptp::PositionLoop<T, FirQueue, ptp::PControl<T>, ptp::FirIncrement<T, kN1, kN2>,
                                  ptp::OnePoleTail<T>, ptp::SlidingMode<T>>;

ptp::sim::LinearStage g_plant;
IlcLoop g_ilc;
FirLoop g_fir;
ptp::design::LeastSquares<kTaps> g_ls;
const double kTail = ptp::OnePoleTail<double>::pole_for(50.0, kT);

double base_ref(std::size_t k) {
  return ptp::Poly5Move{kPre * kT, 0.002, 0.015}.at(static_cast<double>(k) * kT).x;
}

void learn() {
  ptp::PathGenerator<3> gen;  // the base move in counts, stepped on the target
  fw::require(gen.plan(ptp::Poly5Move{kPre * kT, 0.002, 0.015}, ptp::Position{},
                       {.counts_per_unit = 1.0 / kCount, .period = kT}),
              "the move's generator");
  for (int c = 1; c <= kCycles; ++c) {
    g_plant.reset(0.0);
    auto& ilc = g_ilc.block<1>();
    ilc.begin_cycle();
    if (c == kRetuneCycle) {  // the retuned loop, designed in a staging copy, adopted whole
      IlcLoop staging = g_ilc;
      fw::require(staging.block<0>().set_params({.kp = kKp * kRetuneGain}), "the retuned P");
      fw::require(g_ilc.adopt(staging.coefficients()), "the retune");
      fw::metric("retuned_at_cycle", c);
    }
    gen.restart();
    IlcQueue q;
    // the metrics from the positions in counts, as fw_board_ilc keeps them in its interrupt
    fw::CountMetrics mm{gen.final_position() - ptp::Displacement::from_counts(4000), gen.final_position(),
                        static_cast<std::int32_t>(kPre + 15), 5e-6 / kCount};
    for (std::size_t k = 0; k < kCycle; ++k) {
      const ptp::Position xr = gen.step();
      (void)q.push(xr);
      const auto x = ptp::Position::from_counts(std::llround(g_plant.measured() / kCount));  // the encoder
      mm.sample(static_cast<std::int32_t>(k), xr, x);
      const T u = g_ilc.step(q, x);
      (void)g_plant.step(fw::rounded(u) * kU);  // the drive's integer code, as fw_board_ilc writes it
    }
    (void)ilc.end_cycle();  // deliberately not checked: a diverging ILC shows in the cycle metrics
    if (c == 1 || c == 4 || c == kCycles) {
      char name[] = "ilc_cycle0";
      name[9] = static_cast<char>('0' + c);
      mm.print(name, kCount);
    }
  }
}

/// Fit on the learned v^ (in U) against x_r in counts: increments j = -(n1-1)..n2 and the tail.
ptp::Status fit(std::array<double, kTaps>& c) {
  const auto xr = [](long k) {
    if (k < 0) k = 0;
    if (k >= static_cast<long>(kCycle)) k = kCycle - 1;
    return base_ref(static_cast<std::size_t>(k)) / kCount;
  };
  double q = 0;
  for (long k = 0; k < static_cast<long>(kCycle); ++k) {
    std::array<double, kTaps> row{};
    for (std::size_t i = 0; i < kN1 + kN2; ++i) {
      const long j = k - static_cast<long>(kN1) + 1 + static_cast<long>(i);
      row[i] = xr(j) - xr(j - 1);
    }
    if (k > 0) q = kTail * q + (1 - kTail) * (xr(k) - xr(k - 1));
    row[kTaps - 1] = q;
    fw::require(g_ls.add(row, ptp::to_double(g_ilc.block<1>().feedforward(static_cast<std::size_t>(k)))),
                "fit row");
  }
  return g_ls.solve(c, 1e-6);
}

}  // namespace

int main() {
  ptp::sim::LinearStageParams pp;
  pp.disturbance = ptp::sim::DisturbanceParams{};  // libm-free plant: host and target comparable
  ptp::Status s = g_plant.set_params(pp);
  s = ptp::worst(s, g_ilc.block<0>().set_params({.kp = kKp}));
  s = ptp::worst(s, g_ilc.block<1>().set_params(
                        {.k = kKp, .tau_samples = 5, .cutoff_hz = 150.0, .sample_rate_hz = 1000.0}));
  if (ptp::is_error(s)) return 1;
  fw::write("fw_learn_run: ILC on the target, FIR fitted on the target, then non-repetitive moves\n");
  learn();
  std::array<double, kTaps> c{};
  const ptp::Status fs = fit(c);
  fw::metric("fit.status", static_cast<std::int64_t>(fs));
  if (ptp::is_error(fs)) return 2;
  typename ptp::FirIncrement<T, kN1, kN2>::Params fp{};
  for (std::size_t i = 0; i < kN1 + kN2; ++i) fp.c[i] = c[i];
  s = ptp::worst(g_fir.block<0>().set_params({.kp = kKp}), g_fir.block<1>().set_params(fp));
  s = ptp::worst(s, g_fir.block<2>().set_params({.pole = kTail, .gain = c[kTaps - 1]}));
  s = ptp::worst(s, g_fir.block<3>().set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0}));
  if (ptp::is_error(s)) return 3;
  FirQueue q;
  fw::run_move<T>("fir_base", g_fir, q, g_plant, 0.0, 0.002, 0.015, 200, kCount, kU);
  fw::run_move<T>("fir_case1", g_fir, q, g_plant, 0.0, 0.008, 0.025, 250, kCount, kU);
  fw::run_move<T>("fir_back", g_fir, q, g_plant, 0.002, -0.004, 0.020, 250, kCount, kU);
  return 0;
}
