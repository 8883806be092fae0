// SPDX-License-Identifier: MIT
// One composer for both papers: PositionLoop builds CM-NCTF and PI-D as it builds P + FIR + SMC,
// and a block the user writes (here a disturbance observer) composes with them at no extra cost.
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/paper2/pid_anti_windup.hpp>
#include <ptp/sim/ball_screw.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "../examples/paper2/scenario.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

/// A user-defined block: a first-order disturbance observer on the motor side. From the last
/// command and the measured acceleration it estimates the load current d = u - a * dv (the part of
/// the command that did not accelerate the axis) and adds it to the command: d^(k) = d^(k-1) + g (u(k-1) - a
/// (v(k) - v(k-1)) - d^(k-1)). Units: a in cmd per (vel per sample), g per sample.
struct DisturbanceObserverParams {
  double inertia{0.0};  ///< a: command per change of velocity per sample
  double gain{0.0};     ///< g: observer bandwidth per sample, (0, 1]

  static constexpr const char* block = "DisturbanceObserver";
  static constexpr auto fields() noexcept {
    return std::tuple{
        ptp::field("inertia", &DisturbanceObserverParams::inertia, "cmd/(vel/sample)", "nominal inertia a")
            .at_least(0)
            .at_most(ptp::max_coefficient),
        ptp::field("gain", &DisturbanceObserverParams::gain, "1/sample", "observer gain g")
            .greater_than(0)
            .at_most(1)};
  }
  [[nodiscard]] constexpr ptp::ErrorInfo check() const noexcept { return ptp::check_fields(*this); }
};

template <ptp::Scalar T>
class DisturbanceObserver {
 public:
  using Params = DisturbanceObserverParams;
  ptp::Status set_params(const Params& p) noexcept {
    const ptp::ErrorInfo e = p.check();
    if (ptp::is_error(e.status)) return diag_.reject(e);
    a_ = ptp::from_double<T>(p.inertia);
    g_ = ptp::from_double<T>(p.gain);
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] bool ready() const noexcept { return ready_; }
  [[nodiscard]] ptp::ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  void reset() noexcept { d_ = v_prev_ = out_ = T{}, primed_ = false; }

  template <class Q>
  [[nodiscard]] T step(const ptp::LoopInput<T, Q>& in) noexcept {
    const T dv = primed_ ? in.velocity - v_prev_ : T{};
    v_prev_ = in.velocity;
    primed_ = true;
    u_prev_seen_ = in.u_prev;
    d_ = d_ + g_ * (in.u_prev - a_ * dv - d_);
    out_ = d_;
    return out_;
  }
  [[nodiscard]] T output() const noexcept { return out_; }
  [[nodiscard]] T estimate() const noexcept { return d_; }
  [[nodiscard]] T u_prev_seen() const noexcept { return u_prev_seen_; }

 private:
  T a_{}, g_{}, d_{}, v_prev_{}, out_{}, u_prev_seen_{};
  bool primed_{false}, ready_{false};
  ptp::ParamDiagnostics diag_{};
};

static_assert(ptp::LoopBlock<DisturbanceObserver<double>, double, ptp::LookaheadQueue<double, 2, 0>>);

constexpr std::size_t kM = 64;
using ptp::test::configured;

template <class T>
class CompositionAllTypes : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(CompositionAllTypes, Types);

// The composed CM-NCTF is the hand-wired one, sample for sample (same arithmetic, same order).
TYPED_TEST(CompositionAllTypes, ComposedNctfEqualsTheHandWiredController) {
  using T = TypeParam;
  using Q = ptp::LookaheadQueue<T, 2, 0>;
  const auto p = paper2::example_nctf_params<kM>(0.5);
  ptp::PositionLoop<T, Q, ptp::NctfController<T, kM>> loop;
  ASSERT_EQ(loop.set_params({.rate_scale = 1.0 / paper2::kT}), ptp::Status::ok);
  ptp::test::configure(loop.template get<ptp::NctfController<T, kM>>(), p);
  auto hand = configured<ptp::NctfController<T, kM>>(p);
  Q q;
  q.prime(ptp::Position{});
  const T scale = ptp::from_double<T>(1.0 / paper2::kT);
  for (int k = 0; k < 2000; ++k) {
    const auto xr = ptp::Position::from_double(5.0 * std::sin(0.003 * k));
    const auto x = ptp::Position::from_double(5.0 * std::sin(0.003 * k - 0.01) + 0.001 * (k % 7));
    const T v = ptp::from_double<T>(0.015 * std::cos(0.003 * k));
    if (k > 0) (void)q.push(xr);
    const T u = loop.step(q, x, v);
    bool sat = false;
    const T want = hand.step(q.error(x, sat), q.increment(0) * scale, v);
    ASSERT_EQ(u, want) << k;
    ASSERT_EQ(loop.output(), u);
  }
}

// PI-D as a composed block: the loop's input carries the velocity it needs.
TEST(Composition, PidIsABlockToo) {
  using Q = ptp::LookaheadQueue<double, 2, 0>;
  ptp::PositionLoop<double, Q, ptp::PidAntiWindup<double>> loop;
  ptp::test::configure(loop.get<ptp::PidAntiWindup<double>>(),
                       {.kp = 2.0, .ki_per_s = 1.0, .kd = 0.5, .output_limit = 10.0, .sample_rate_hz = 10.0});
  Q q;
  q.prime(ptp::test::pos(1.0));
  EXPECT_DOUBLE_EQ(loop.step(q, ptp::test::pos(0.0), 2.0), 2.0 * 1.0 - 0.5 * 2.0);  // KP e - KD v, integral 0
  EXPECT_DOUBLE_EQ(loop.output(), 1.0);
}

// The previous command reaches the blocks: the observer sees the loop's last output.
TEST(Composition, BlocksSeeThePreviousCommand) {
  using Q = ptp::LookaheadQueue<double, 2, 0>;
  ptp::PositionLoop<double, Q, ptp::PControl<double>, DisturbanceObserver<double>> loop;
  ptp::test::configure(loop.get<ptp::PControl<double>>(), {.kp = 2.0});
  ptp::test::configure(loop.get<DisturbanceObserver<double>>(), {.inertia = 0.0, .gain = 0.5});
  Q q;
  q.prime(ptp::test::pos(1.0));
  const double u0 = loop.step(q, ptp::test::pos(0.0));
  EXPECT_DOUBLE_EQ(loop.get<DisturbanceObserver<double>>().u_prev_seen(), 0.0);  // after reset: 0
  (void)loop.step(q, ptp::test::pos(0.0));
  EXPECT_DOUBLE_EQ(loop.get<DisturbanceObserver<double>>().u_prev_seen(), u0);
  loop.reset();
  (void)loop.step(q, ptp::test::pos(0.0));
  EXPECT_DOUBLE_EQ(loop.get<DisturbanceObserver<double>>().u_prev_seen(), 0.0);
}

// A user block composed with CM-NCTF: a 1.5 A load step on the X ball screw (an 810 N table force).
// Without its integrator (KI = 0) CM-NCTF holds the load with a steady error; the disturbance
// observer, composed beside it in the same PositionLoop, takes the load over and removes it.
template <bool WithDob>
double error_under_load() {
  using T = double;
  using Q = ptp::LookaheadQueue<T, 2, 0, ptp::Units::scaled>;  // um from the laser's 1.24 nm counts
  using Nctf = ptp::NctfController<T, kM>;
  using Dob = DisturbanceObserver<T>;
  using Loop = std::conditional_t<WithDob, ptp::PositionLoop<T, Q, Nctf, Dob>, ptp::PositionLoop<T, Q, Nctf>>;
  Loop loop;
  EXPECT_EQ(loop.set_params({.rate_scale = 1.0 / paper2::kT}), ptp::Status::ok);
  auto np = paper2::example_nctf_params<kM>(0.5);
  np.pi.ki_per_s = 0.0;  // no integrator: the load leaves a steady error that only the DOB removes
  ptp::test::configure(loop.template get<Nctf>(), np);
  if constexpr (WithDob) {
    // a = J_eq (2 pi / lead) / (Km T): current per (um/ms) of velocity change in one 0.2 ms sample
    const double j_eq = 1.81e-4 + 17.5 * std::pow(0.002 / 6.283185307179586, 2);
    const double a = j_eq * (6.283185307179586 / 0.002) / 0.172 / paper2::kT;
    ptp::test::configure(loop.template get<Dob>(), {.inertia = a, .gain = 0.05});
  }
  auto bp = paper2::axis_params(true, paper2::Friction::lugre);
  bp.disturbance.impulse_time = 0.05;  // s: a held table force from 50 ms on
  bp.disturbance.impulse_force = -810.0;
  bp.disturbance.impulse_duration = 1.0;
  ptp::sim::BallScrew axis;
  EXPECT_EQ(axis.set_params(bp), ptp::Status::ok);
  paper2::EncoderVelocity enc;
  Q q;
  EXPECT_EQ(q.set_params({.units_per_count = 1.24e-3}), ptp::Status::ok);
  q.prime(ptp::Position{});
  double peak = 0;
  for (int k = 0; k < 1500; ++k) {  // 300 ms at rest at 0: only the load acts
    const double v = enc.step(paper2::um(axis.motor_position_measured()));
    const auto x =
        ptp::Position::from_counts(static_cast<std::int64_t>(std::llround(axis.laser() / 1.24e-9)));
    const double u = loop.step(q, x, v);
    if (k >= 1000) peak = std::max(peak, std::fabs(paper2::um(axis.laser())));  // the last 100 ms
    (void)axis.step(u);
  }
  return peak;
}

TEST(Composition, UserDisturbanceObserverComposesWithCmNctf) {
  const double without = error_under_load<false>();
  const double with = error_under_load<true>();
  EXPECT_GT(without, 0.05);  // the load does hold the table off target (um)
  EXPECT_LT(with, 0.2 * without) << "with DOB " << with << " um, without " << without << " um";
}

}  // namespace
