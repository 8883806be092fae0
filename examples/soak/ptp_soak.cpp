// SPDX-License-Identifier: MIT
// ptp_soak — long runs of both composed controllers on their plants: no drift, no state
// growth, no NaN, no denormal slowdown (docs/robustness.md).
//
//   ptp_soak [--steps N]      (default 1e8 per controller; ctest runs 1e6)
//
// P + FIR + SMC (float) on the paper 1 stage repeats 0 -> 2 mm -> 0 moves (200 ms each);
// CM-NCTF (float) on the X ball screw repeats +-0.5 mm triangle strokes. Per million steps it
// records the time, the end-of-stroke error and the largest |state|; it fails (exit 1) when the
// last errors drift from the first or any state is not finite or grows. It prints the ratio of
// the last million steps' time to the first's (a slowdown is the signature of denormals) but
// does not fail on it: wall-clock time is not a test.
#include "../paper1/scenario.hpp"
#include "../paper2/scenario.hpp"

#include <ptp/axis/reference.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/one_pole_tail.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/sim/ball_screw.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>
#include "../common/checked.hpp"

namespace {

struct Block {
  double seconds{0}, err{0}, state{0};
};

/// Per million steps: the time, the end-of-stroke error and the largest |state|.
struct Recorder {
  std::vector<Block> blocks;
  Block cur;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  void state(double v) { cur.state = std::max(cur.state, std::fabs(v)); }
  void step_done(long long k) {
    if ((k + 1) % 1000000 != 0) return;
    const auto t1 = std::chrono::steady_clock::now();
    cur.seconds = std::chrono::duration<double>(t1 - t0).count();
    blocks.push_back(cur);
    cur = Block{};
    t0 = t1;
  }
};

bool judge(const char* name, const std::vector<Block>& b, double err_tol) {
  if (b.size() < 2) return true;
  const Block &f = b.front(), &l = b.back();
  double max_state = 0, first_state = 0;
  bool finite = true;
  for (const auto& x : b) {
    finite = finite && std::isfinite(x.err) && std::isfinite(x.state);
    max_state = std::max(max_state, x.state);
  }
  first_state = b.front().state;
  const double slow = l.seconds / f.seconds;
  const bool drift = std::fabs(l.err - f.err) > err_tol;
  const bool grows = max_state > 2.0 * first_state + 1e-9;
  std::printf(
      "%s: %zu x 1e6 steps; end-of-stroke error first %.3g, last %.3g (tolerance %.3g); max |state| %.4g "
      "(first %.4g);\n"
      "  time per 1e6 steps first %.3f s, last %.3f s (ratio %.2f)\n",
      name, b.size(), f.err, l.err, err_tol, max_state, first_state, f.seconds, l.seconds, slow);
  // the time ratio is reported, not asserted: wall-clock time on a shared machine is noise (a
  // ctest run in parallel with others once read 1.5); the deterministic checks decide
  const bool ok = finite && !drift && !grows;
  std::printf("  %s%s%s%s\n", ok ? "OK" : "FAIL:", finite ? "" : " not finite", drift ? " drift" : "",
              grows ? " state growth" : "");
  if (slow >= 1.5)
    std::printf("  note: the last 1e6 steps took %.2fx the first (wall clock, not a failure)\n", slow);
  return ok;
}

bool soak_fir(long long steps) {
  using T = float;
  using Q = ptp::LookaheadQueue<T, 11, 8>;
  using paper1::kCount;
  using paper1::kU;
  ptp::PositionLoop<T, Q, ptp::PControl<T>, ptp::FirIncrement<T, 10, 8>, ptp::OnePoleTail<T>,
                    ptp::SlidingMode<T>>
      loop;
  paper1::configure_example_fir_loop(loop);
  ptp::sim::LinearStageParams pp;
  pp.disturbance.random_std = 0.3;
  ptp::sim::LinearStage plant;
  ptp_examples::require(plant.set_params(pp), "plant");
  Q q;
  const auto ref = [](long long k) {  // 0 -> 2 mm at 20 ms, back at 220 ms; period 400 ms
    const double t = static_cast<double>(k % 400) * 1e-3;
    return ptp::Poly5Move{0.02, 0.002, 0.015}.at(t).x + ptp::Poly5Move{0.22, -0.002, 0.015}.at(t).x;
  };
  const auto counts = [](double m) { return ptp::Position::from_double(m / kCount); };
  Recorder rec;
  for (long long k = 0; k < steps; ++k) {
    (void)q.push(counts(ref(k + 8)));
    const T u = loop.step(q, counts(plant.measured()));
    (void)plant.step(static_cast<double>(u) * kU);
    rec.state(static_cast<double>(loop.block<2>().state()));
    rec.state(static_cast<double>(u));
    if (k % 400 == 199) rec.cur.err = std::fabs(plant.position() - ref(k));  // settled at 2 mm
    rec.step_done(k);
  }
  return judge("P + FIR + SMC on the paper 1 stage", rec.blocks, 10e-6);
}

bool soak_nctf(long long steps) {
  using T = float;
  const auto p = paper2::example_nctf_params<64>(20.0);
  ptp::NctfController<T, 64> ctl;
  ptp_examples::configure(ctl, p);
  auto bp = ptp::sim::BallScrewParams::x_axis();
  bp.current_limit = 6.0;
  ptp::sim::BallScrew axis;
  ptp_examples::require(axis.set_params(bp), "axis");
  const ptp::Triangle tri{500.0, 2000.0, 0.25, 0.0};  // um, ms: +-0.5 mm strokes, 2 s period
  Recorder rec;
  double prev_enc = axis.motor_position_measured() * 1e6, prev_ref = tri.at(0).x;
  for (long long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k % 10000) * 0.2;  // exact period: 10000 samples
    const double xr = tri.at(t).x;
    const double enc = axis.motor_position_measured() * 1e6;
    const T u = ctl.step(static_cast<T>(xr - axis.laser() * 1e6), static_cast<T>((xr - prev_ref) / 0.2),
                         static_cast<T>((enc - prev_enc) / 0.2));
    prev_enc = enc;
    prev_ref = xr;
    (void)axis.step(static_cast<double>(u));
    rec.state(static_cast<double>(ctl.pi().integral()));
    if (k % 10000 == 4999) rec.cur.err = std::fabs(xr - axis.laser() * 1e6);  // at the turning point
    rec.step_done(k);
  }
  return judge("CM-NCTF on the X ball screw", rec.blocks, 0.5);
}

}  // namespace

int main(int argc, char** argv) {
  long long steps = 100000000;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--steps" && i + 1 < argc)
      steps = std::atoll(argv[++i]);
    else {
      std::fprintf(stderr, "usage: ptp_soak [--steps N]\n");
      return 2;
    }
  }
  if (steps < 2000000) steps = 2000000;
  const bool a = soak_fir(steps), b = soak_nctf(steps);
  return a && b ? 0 : 1;
}
