// SPDX-License-Identifier: MIT
// Robustness: sensor faults, divergence, parameter checks, fixed-point limits (docs/robustness.md).
#include <ptp/axis/reference.hpp>
#include <ptp/design/ilc_design.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/machine/sensor_guard.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/ilc.hpp>
#include <ptp/paper1/one_pole_tail.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/paper2/pid_anti_windup.hpp>
#include <ptp/sim/ball_screw.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <ptp/axis/position_rate.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "../examples/paper1/scenario.hpp"
#include "../examples/paper2/scenario.hpp"
#include "alloc_guard.hpp"
#include "scalar_helpers.hpp"

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using ptp::test::pos;

// --- P + FIR + SMC on the paper 1 stage, faults injected during a move ------------------------
using T = float;
using Q = ptp::LookaheadQueue<T, 11, 8>;
using FirLoop = ptp::PositionLoop<T, Q, ptp::PControl<T>, ptp::FirIncrement<T, 10, 8>, ptp::OnePoleTail<T>,
                                  ptp::SlidingMode<T>>;
using paper1::kCount;
using paper1::kU;

struct FirRun {
  double final_err{0};
  int faults{0};
  bool finite{true};
  bool safe_when_faulted{true};
};

FirRun run_fir(const std::vector<std::pair<int, double>>& faults) {
  FirLoop loop;
  paper1::configure_example_fir_loop(loop);
  auto guard = ptp::test::configured<ptp::SensorGuard>({.max_jump_counts = 1200.0,
                                                        .travel_min_counts = -40000.0,
                                                        .travel_span_counts = 80000.0,
                                                        .rearm_samples = 3});  // 0.6 mm per sample, +-20 mm
  ptp::sim::LinearStage plant;
  const ptp::Poly5Move m{0.02, 0.002, 0.015};
  Q q;
  q.prime(pos(0.0));
  for (int j = 1; j <= 8; ++j) (void)q.push(pos(m.at(j * 1e-3).x / kCount));
  FirRun r;
  for (int k = 0; k < 200; ++k) {
    if (k > 0) (void)q.push(pos(m.at((k + 8) * 1e-3).x / kCount));
    ptp::Position reading = pos(plant.measured() / kCount);
    bool valid = true;
    for (const auto& [at, value] : faults)
      if (at == k) {
        valid = std::isfinite(value);  // a NaN or Inf: what the sensor flags as invalid
        if (valid) reading = pos(value);
      }
    ptp::Status st = ptp::Status::ok;
    const T u = loop.step_guarded(q, reading, guard, &st, T{0}, T{}, valid);
    if (ptp::is_error(st)) {
      ++r.faults;
      r.safe_when_faulted = r.safe_when_faulted && u == 0.0f;
    }
    r.finite = r.finite && std::isfinite(u) && std::isfinite(loop.block<3>().surface()) &&
               std::isfinite(loop.block<2>().state());
    (void)plant.step(static_cast<double>(u) * kU);
  }
  r.final_err = std::fabs(0.002 - plant.position());
  return r;
}

TEST(SensorFaults, FirSmcLoopRefusesBadReadingsAndRecovers) {
  const FirRun clean = run_fir({});
  EXPECT_EQ(clean.faults, 0);
  // NaN burst during the move, +Inf, -Inf and a 10 mm glitch after it
  std::vector<std::pair<int, double>> f;
  for (int k = 25; k < 30; ++k) f.emplace_back(k, kNan);
  f.emplace_back(60, kInf);
  f.emplace_back(61, -kInf);
  f.emplace_back(90, 20000.0);
  const FirRun faulty = run_fir(f);
  EXPECT_EQ(faulty.faults, 8);
  EXPECT_TRUE(faulty.safe_when_faulted);  // the defined safe value: zero velocity command
  EXPECT_TRUE(faulty.finite);             // no NaN reached any state (SMC, tail, output)
  EXPECT_LT(faulty.final_err, 5e-6);      // recovered: back within 5 um at the end
  EXPECT_LT(clean.final_err, 5e-6);
}

// --- ILC: NaN errors and the divergence guard -------------------------------------------------
TEST(IlcRobustness, NonFiniteErrorsNeverEnterTheMemory) {
  auto ilc =
      ptp::test::configured<ptp::Ilc<double, 16, 1>>({.k = 0.5, .tau_samples = 1, .sample_rate_hz = 1000.0});
  for (int t = 0; t < 16; ++t) (void)ilc.step(t == 5 ? kNan : (t == 9 ? -kInf : 1.0));
  EXPECT_EQ(ilc.bad_samples(), 2u);
  ASSERT_EQ(ilc.end_cycle(), ptp::Status::ok);
  for (std::size_t t = 0; t < 16; ++t) EXPECT_TRUE(std::isfinite(ilc.feedforward(t))) << t;
  EXPECT_EQ(ilc.feedforward(4), 0.0);  // e(5) was NaN: recorded as 0, no learning from it
  // a sensor fault advances the cycle without learning
  ilc.begin_cycle();
  ilc.on_sensor_fault();
  EXPECT_EQ(ilc.position(), 1u);
}

TEST(IlcRobustness, DivergenceGuardFreezesLearning) {
  // the violated condition of test_ilc.cpp (k = 6 Kp): the error grows every cycle
  constexpr std::size_t N = 200;
  auto ilc = ptp::test::configured<ptp::Ilc<double, N, 2>>(
      {.k = 300.0, .tau_samples = 2, .sample_rate_hz = 1000.0, .divergence_cycles = 3});
  ptp::Status last = ptp::Status::ok;
  int frozen_at = -1;
  std::vector<double> vh_at_freeze;
  for (int c = 0; c < 12; ++c) {
    ilc.begin_cycle();
    double x = 0, u_prev = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const double tt = static_cast<double>(i) / 100.0;
      const double xr = i < 20 ? 0.0 : (tt > 1.2 ? 1.0 : std::pow(std::sin(1.5707963 * (tt - 0.2)), 2));
      const double e = xr - x;
      const double u = 50.0 * e + ilc.step(e);
      x += 1e-3 * u_prev;
      u_prev = u;
    }
    last = ilc.end_cycle();
    if (last == ptp::Status::diverging && frozen_at < 0) {
      frozen_at = c;
      for (std::size_t t = 0; t < N; ++t) vh_at_freeze.push_back(ilc.feedforward(t));
    }
  }
  ASSERT_GE(frozen_at, 0);
  EXPECT_LE(frozen_at, 5);  // 3 growing cycles after the first
  EXPECT_TRUE(ilc.frozen());
  EXPECT_EQ(last, ptp::Status::diverging);
  for (std::size_t t = 0; t < N; ++t) EXPECT_EQ(ilc.feedforward(t), vh_at_freeze[t]);  // learning stopped
  ilc.unfreeze();
  EXPECT_FALSE(ilc.frozen());
}

TEST(ParameterChecks, Eq10WarningAndLookahead) {
  EXPECT_EQ(ptp::design::check_learning_gain(200, 50, 0.004, 50.0),
            ptp::Status::ok);  // learning_band_model_free = 57.5 Hz
  EXPECT_EQ(ptp::design::check_learning_gain(200, 50, 0.004, 150.0), ptp::Status::warn_convergence_bound);
  EXPECT_EQ(ptp::design::check_learning_gain(200, 500, 0.004, 1.0),
            ptp::Status::warn_convergence_bound);  // k > 2 Kp
  EXPECT_EQ(ptp::design::check_learning_gain(200, -1, 0.004, 1.0), ptp::Status::invalid_parameter);
}

// --- CM-NCTF on the ball screw: bad laser and motor encoder readings ------------------------
// The laser through the loop's guard; the motor encoder (the velocity) through a second guard: a
// reading it refuses makes the sample a fault_step (no block moves, zero current).
TEST(SensorFaults, CmNctfRefusesBadReadingsHoldsItsStateAndRecovers) {
  using Nctf = ptp::NctfController<double, 16>;
  using Q2 = ptp::LookaheadQueue<double, 2, 0, ptp::Units::scaled>;
  ptp::PositionLoop<double, Q2, Nctf> loop;
  ASSERT_EQ(loop.get<Nctf>().set_params(paper2::example_nctf_params<16>(100.0)), ptp::Status::ok);
  ASSERT_EQ(loop.set_params({.rate_scale = 5.0}), ptp::Status::ok);
  const double laser_um = 1.24e-3, motor_um = 2000.0 / 1048576.0;  // um per count
  Q2 q;
  ASSERT_EQ(q.set_params({.units_per_count = laser_um}), ptp::Status::ok);
  q.prime(pos(10.0 / laser_um));  // a 10 um step
  auto guard = ptp::test::configured<ptp::SensorGuard>(
      {.max_jump_counts = 50.0 / laser_um, .travel_min_counts = -3e7, .travel_span_counts = 6e7});
  auto motor_guard = ptp::test::configured<ptp::SensorGuard>({.max_jump_counts = 200.0 / motor_um});
  ptp::PositionRate<double> vel;
  ASSERT_EQ(vel.set_params({.rate_per_count = motor_um / 0.2}), ptp::Status::ok);
  ptp::sim::BallScrew axis;
  int faults = 0;
  for (int k = 0; k < 2500; ++k) {
    ptp::Position x = pos(std::nearbyint(axis.laser() * 1e6 / laser_um));
    ptp::Position motor = pos(std::nearbyint(axis.motor_position_measured() * 1e6 / motor_um));
    const bool valid = !(k >= 300 && k < 305);                                // the beam lost for 5 samples
    if (k == 400) motor = motor + ptp::Displacement::from_counts(100000000);  // an absurd velocity
    if (k == 500) x = pos(1e9);                                               // an absurd position
    const double integral_before = loop.get<Nctf>().pi().integral();
    ptp::Status st = ptp::Status::ok;
    double u = 0.0;
    if (ptp::is_error(motor_guard.check(motor))) {
      st = ptp::Status::sensor_fault;
      u = loop.fault_step(0.0);
    } else {
      u = loop.step_guarded(q, x, guard, &st, 0.0, vel.step(motor), valid);
    }
    if (ptp::is_error(st)) {
      ++faults;
      EXPECT_EQ(u, 0.0);                                             // safe: current off
      EXPECT_EQ(loop.get<Nctf>().pi().integral(), integral_before);  // the integrator did not move
    }
    ASSERT_TRUE(std::isfinite(u));
    ASSERT_TRUE(std::isfinite(loop.get<Nctf>().pi().integral()));
    (void)axis.step(u);
  }
  EXPECT_EQ(faults, 7);
  EXPECT_NEAR(axis.table_position() * 1e6, 10.0, 0.05);  // recovered and settled
}

// --- Fixed point at the range limits: every block saturates, nothing wraps ---------------------
template <class F>
class FixedLimits : public ::testing::Test {};
using FixedTypes = ::testing::Types<ptp::q15, ptp::fixed<std::int32_t, 16>>;
TYPED_TEST_SUITE(FixedLimits, FixedTypes);

template <class F>
F draw_extreme(std::mt19937_64& g) {
  using S = typename F::storage_type;
  std::uniform_int_distribution<int> pick(0, 5);
  std::uniform_int_distribution<long long> any(std::numeric_limits<S>::min(), std::numeric_limits<S>::max());
  switch (pick(g)) {
    case 0:
      return F::max();
    case 1:
      return F::min();
    case 2:
      return F::from_raw(static_cast<S>(std::numeric_limits<S>::max() - 1));
    case 3:
      return F::from_raw(static_cast<S>(std::numeric_limits<S>::min() + 1));
    default:
      return F::from_raw(static_cast<S>(any(g)));
  }
}
template <class F>
double sat(double v) {
  return std::clamp(v, F::min().to_double(), F::max().to_double());
}

TYPED_TEST(FixedLimits, PFirSmcTailAgreeWithTheSaturatedReference) {
  using F = TypeParam;
  const double top = F::max().to_double();
  std::mt19937_64 g(2024);
  ptp::PControl<F> p;
  ASSERT_EQ(p.set_params({.kp = 0.75 * top}), ptp::Status::ok);
  ptp::Fir<F, 2, 2> fir;  // sum w = 0; on the increments c = {-0.5, -0.25, -0.9} top
  ASSERT_EQ(fir.set_params({.w = {0.5 * top, -0.25 * top, 0.65 * top, -0.9 * top}}), ptp::Status::ok);
  ptp::LookaheadQueue<F, 2, 2> q;
  ptp::Position x{};
  ptp::SlidingMode<F> smc;
  // f_max / delta (here 3) must be representable: Q15 (below 1) cannot hold it, and says so
  const bool smc_fits = F::max().to_double() > 1.0;
  ASSERT_EQ(smc.set_params({.lambda_per_sample = 0.5 * top, .delta = 0.25 * top, .f_max = 0.75 * top}),
            smc_fits ? ptp::Status::ok : ptp::Status::out_of_range);
  ptp::OnePoleTail<F> tail;
  ASSERT_EQ(tail.set_params({.pole = 0.5, .gain = 0.8 * top}), ptp::Status::ok);
  const double eps = 4 * F::epsilon().to_double();
  for (int i = 0; i < 20000; ++i) {
    const F a = draw_extreme<F>(g), b = draw_extreme<F>(g);
    // P: sat(kp * e), the product rounded once
    EXPECT_NEAR(p.step(a).to_double(), sat<F>(sat<F>(0.75 * top) * a.to_double()), eps + 1e-12);
    // FIR: the exact sum of products over the increments, saturated once at the end (an increment
    // of min() saturates to -max() and is reported)
    x = x + ptp::Displacement::from_double(a.to_double());
    (void)q.push(x);
    double ref = 0;
    const auto& c = fir.increment_weights();
    for (std::size_t k = 0; k < 3; ++k) ref += c[k].to_double() * q.increments()[k].to_double();
    EXPECT_NEAR(fir.step(q).to_double(), sat<F>(ref), eps);
    // SMC and tail: outputs stay within the limits and the sign of a saturated result is right
    if (smc_fits) {
      const F s = smc.step(a - b);
      EXPECT_LE(std::fabs(s.to_double()), 0.75 * top + eps);
    }
    const F t = tail.step_increment(a);  // c > 0: no wrap means the output keeps the state's sign
    if (tail.state() > F{}) {
      EXPECT_GE(t, F{});
    }
    if (tail.state() < F{}) {
      EXPECT_LE(t, F{});
    }
  }
}

TYPED_TEST(FixedLimits, NctPiNotchIlcStayBoundedWithoutWrapping) {
  using F = TypeParam;
  const double top = F::max().to_double();
  std::mt19937_64 g(7);
  ptp::NctTableParams<8> np;
  np.spacing = top / 8;
  np.alpha = 0.5;
  for (std::size_t i = 1; i < 8; ++i) np.rate[i] = top * 0.1 * static_cast<double>(i);
  ptp::NctTable<F, 8> nct;
  // Q15 cannot hold 1/spacing for more than two grid points: the table refuses it
  const bool nct_fits = F::int_bits >= 4;
  ASSERT_EQ(nct.set_params(np), nct_fits ? ptp::Status::ok : ptp::Status::out_of_range);
  auto pi = ptp::test::configured<ptp::PiFreeze<F>>(
      {.kp = 0.9 * top, .ki_per_s = 0.5 * top, .output_limit = 0.8 * top, .sample_rate_hz = 100.0});
  auto notch = ptp::test::configured<ptp::ConditionalNotch<F>>(  // always on (e = 0 <= d_micro)
      {.freq_hz = 259.0,
       .zeta = 1.0,
       .sample_rate_hz = 5000.0,
       .d_micro = 0.6 * top,
       .hysteresis = 0.5,
       .require_rest = false,
       .rest_rate = 0.0,
       .fade_samples = 16,
       .dwell_samples = 0});
  auto ilc = ptp::test::configured<ptp::Ilc<F, 32, 1>>(
      {.k = 0.5 * top, .tau_samples = 2, .cutoff_hz = 200.0, .sample_rate_hz = 1000.0});
  for (int i = 0; i < 20000; ++i) {
    const F a = draw_extreme<F>(g);
    const double r = nct_fits ? nct.rate(a).to_double() : 0.0;
    EXPECT_LE(std::fabs(r), top);
    // no wrap: the sign always opposes the error
    if (a.to_double() > 0) {
      EXPECT_LE(r, 0.0);
    }
    if (a.to_double() < 0) {
      EXPECT_GE(r, 0.0);
    }
    const F u = pi.step(a);
    EXPECT_LE(std::fabs(u.to_double()), 0.8 * top + 4 * F::epsilon().to_double());
    const F y = notch.step(a, F{}, F{});
    EXPECT_TRUE(y >= F::min() && y <= F::max());
    (void)ilc.step(a);
    if (ilc.position() >= 32) {
      ASSERT_EQ(ilc.end_cycle(), ptp::Status::ok);
    }
  }
  // PI-D: bounded, and a maximal error pushes the output to +limit, never around to negative
  auto pid = ptp::test::configured<ptp::PidAntiWindup<F>>({.kp = 0.9 * top,
                                                           .ki_per_s = 0.5 * top,
                                                           .kd = 0.5 * top,
                                                           .output_limit = 0.8 * top,
                                                           .sample_rate_hz = 100.0});
  for (int i = 0; i < 20000; ++i) {
    const F u = pid.step(draw_extreme<F>(g), draw_extreme<F>(g));
    EXPECT_LE(std::fabs(u.to_double()), 0.8 * top + 4 * F::epsilon().to_double());
  }
  pid.reset();
  for (int i = 0; i < 100; ++i) (void)pid.step(F::max(), F{});
  EXPECT_GT(pid.step(F::max(), F{}), F{});
  // PI with a constant maximal input must sit at +limit (a wrap would flip it negative)
  auto pi2 = ptp::test::configured<ptp::PiFreeze<F>>(
      {.kp = 0.9 * top, .ki_per_s = 0.5 * top, .output_limit = 0.8 * top, .sample_rate_hz = 100.0});
  for (int i = 0; i < 1000; ++i) (void)pi2.step(F::max());
  EXPECT_NEAR(pi2.step(F::max()).to_double(), sat<F>(0.8 * top), 4 * F::epsilon().to_double());
}

TEST(ReferenceJumps, QueueHoldsAndTheFirStaysFinite) {
  // a 20 mm reference jump, the largest difference a Position holds (2^31 - 1 counts) and back:
  // defined, finite outputs
  ptp::FirIncrement<float, 10, 8> fir;
  typename ptp::FirIncrement<float, 10, 8>::Params fp{};
  for (auto& c : fp.c) c = 1e6;  // the largest accepted coefficient
  ASSERT_EQ(fir.set_params(fp), ptp::Status::ok);
  fp.c[0] = 2e6;
  EXPECT_EQ(fir.set_params(fp),
            ptp::Status::invalid_parameter);  // beyond max_coefficient: invalid for every type
  Q q;
  q.prime(pos(0.0));
  for (const double x : {0.0, 40000.0, 2147483647.0, -2147483647.0, 0.0}) {
    (void)q.push(pos(x));
    for (int k = 0; k < 20; ++k) {
      const float v = fir.step(q);
      ASSERT_TRUE(std::isfinite(v)) << x;
      q.hold();  // past the trajectory's end: hold the final value
    }
  }
  EXPECT_EQ(q.current(), pos(0.0));
  EXPECT_EQ(q.saturations(), 0u);  // float holds every increment
}

TEST(SensorFaults, GuardedStepsAllocateNothing) {
  FirLoop loop;
  (void)loop.block<0>().set_params({.kp = 3.2768});
  auto guard = ptp::test::configured<ptp::SensorGuard>({.max_jump_counts = 1200.0, .rearm_samples = 3});
  Q q;
  const auto n = ptp::test::count_allocations([&] {
    for (int k = 0; k < 1000; ++k) {
      ptp::Status st = ptp::Status::ok;
      (void)loop.step_guarded(q, pos(k), guard, &st, T{}, T{}, k % 100 != 0);
    }
  });
  EXPECT_EQ(n, 0u);
}

}  // namespace
