// SPDX-License-Identifier: MIT
// Firmware example 1: a P + FIR + SMC position loop (paper 1) closed around the simulated
// linear-motor stage, both running on the target. float on cores with an FPU (M4F, M7),
// Q15.16 fixed point on M0+ and M3. The FIR coefficients come from a host tuning session
// (ILC on the simulated stage, then the least-squares fit: docs/firmware.md).
#include <ptp/axis/reference.hpp>
#include <ptp/core/compile_time.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/one_pole_tail.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <array>
#include <cstdint>

#include "support/fir_moves.hpp"
#include "support/platform.hpp"

namespace {

using T = fw::Scalar;

constexpr double kCount = 0.5e-6, kU = 1.0 / 32768.0;
constexpr std::size_t kN1 = 10, kN2 = 8;
using Queue = ptp::LookaheadQueue<T, kN1 + 1, kN2>;
using Fir = ptp::FirIncrement<T, kN1, kN2>;
using Loop = ptp::PositionLoop<T, Queue, ptp::PControl<T>, Fir, ptp::OnePoleTail<T>, ptp::SlidingMode<T>>;

// ptp_paper1's fit: the FirIncrement<10, 8> coefficients, then the one-pole tail (pole e^{-50 T})
// and its gain; P and SMC as in the paper. Configured at compile time (ptp/core/compile_time.hpp):
// the image holds the scalar-typed coefficients only.
constexpr ptp::PControlParams kP{.kp = 200.0 * kCount / kU};
constexpr Fir::Params kFir{.c = {1.46565749, -3.86086062, 4.26638687, -2.23833202, 0.37266089, 1.24651061,
                                 1.61557256, 1.00284788, 0.104384479, -0.867667901, -1.11577567, 0.628527239,
                                 4.76075397, 7.40463644, 4.99419201, -1.14458629, -6.75939576, 3.57470145}};
constexpr ptp::OnePoleTailParams kTail{.pole = 0.95122942450071402, .gain = 1.07042664};
constexpr ptp::SlidingModeParams kSmc{.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0};
consteval Loop make_loop() {
  Loop l;
  ptp::require_configured(l.block<0>().set_params(kP));
  ptp::require_configured(l.block<1>().set_params(kFir));
  ptp::require_configured(l.block<2>().set_params(kTail));
  ptp::require_configured(l.block<3>().set_params(kSmc));
  return l;
}

// The plant: deterministic subset (no cogging, ripple or random force: libm-free, so host and
// target runs are comparable sample by sample); Karnopp friction and the encoder stay.
ptp::sim::LinearStageParams plant_params() {
  ptp::sim::LinearStageParams p;
  p.disturbance = ptp::sim::DisturbanceParams{};
  return p;
}

constinit Loop g_loop = make_loop();
Queue g_queue;
ptp::sim::LinearStage g_plant;

int configure() { return ptp::is_error(g_plant.set_params(plant_params())) ? 1 : 0; }

}  // namespace

int main() {
  if (configure() != 0) {
    fw::write("configuration rejected\n");
    return 1;
  }
  fw::write("fw_fir_smc: P + FIR + SMC on the simulated paper 1 stage\n");
  fw::run_move<T>("base", g_loop, g_queue, g_plant, 0.0, 0.002, 0.015, 200, kCount, kU);
  fw::run_move<T>("case1", g_loop, g_queue, g_plant, 0.0, 0.008, 0.025, 250, kCount, kU);
  fw::run_move<T>("back", g_loop, g_queue, g_plant, 0.002, -0.004, 0.020, 250, kCount, kU);
  return 0;
}
