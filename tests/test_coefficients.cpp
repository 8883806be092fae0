// SPDX-License-Identifier: MIT
// The run-time retune of every block and of a whole PositionLoop (coefficients.hpp): adopt() of a
// staged set equals set_params on the live block where set_params keeps the state, keeps the state
// where set_params would lose it, is bumpless where the block allows, and refuses a set no
// configured block produced. For float, double and Q15.16.
#include <ptp/axis/position_rate.hpp>
#include <ptp/core/coefficients.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/machine/sensor_guard.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/friction_feedforward.hpp>
#include <ptp/paper1/ilc.hpp>
#include <ptp/paper1/one_pole_tail.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/ripple_feedforward.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/paper2/conditional_notch.hpp>
#include <ptp/paper2/jump_gate.hpp>
#include <ptp/paper2/nct_table.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/runtime/mailbox.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "scalar_helpers.hpp"

namespace {

using ptp::test::configured;
using ptp::test::d;
using ptp::test::t;
using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class RetuneTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(RetuneTest, Types);

// A move far from the origin (positions in counts) and an error signal, the same every run.
ptp::Position reference(int k) {
  return ptp::Position::from_double(3.0e9 + 800.0 * (1.0 - std::cos(k / 40.0)));
}
double error_at(int k) { return 5.0 * std::sin(k / 7.0) + 0.5 * std::sin(k / 3.0); }

// Three copies of a block run the same samples: `a` gets set_params(p2) at sample `at`, `b` adopts
// a staged block's coefficients for p2, `c` is offered an invalid set. b must then equal a bit
// for bit (set_params keeps these blocks' state), and c must equal a block that never changed.
template <class B, class T, class Step>
void expect_adopt_is_set_params(const typename B::Params& p1, const typename B::Params& p2, Step step,
                                int at = 60, int n = 160, int min_changed = 50) {
  using Q = ptp::LookaheadQueue<T, 5, 5>;
  Q q;
  q.prime(reference(0));
  auto a = configured<B>(p1);
  B b = a, c = a, same = a;
  const B staged = configured<B>(p2);
  int changed = 0;
  for (int k = 0; k < n; ++k) {
    (void)q.push(reference(k + 5));
    if (k == at) {
      ASSERT_TRUE(is_ok(a.set_params(p2)));
      ASSERT_EQ(b.adopt(staged.coefficients()), ptp::Status::ok);
      ASSERT_EQ(c.adopt(typename B::Coefficients{}), ptp::Status::not_ready);
      ASSERT_EQ(c.adopt(B{}.coefficients()), ptp::Status::not_ready);  // an unconfigured block's
    }
    const double ua = step(a, k, q), ub = step(b, k, q), uc = step(c, k, q), us = step(same, k, q);
    ASSERT_EQ(ub, ua) << "sample " << k;
    ASSERT_EQ(uc, us) << "sample " << k;
    changed += ua != us ? 1 : 0;
  }
  EXPECT_GE(changed, min_changed) << "the second set must change the output (the test would see nothing)";
}

template <class T>
T e_of(int k) {
  return t<T>(error_at(k));
}

TYPED_TEST(RetuneTest, PControl) {
  using T = TypeParam;
  expect_adopt_is_set_params<ptp::PControl<T>, T>(
      {.kp = 2.0, .output_limit = 100.0}, {.kp = 3.0, .output_limit = 8.0},
      [](auto& b, int k, const auto&) { return d(b.step(e_of<T>(k))); });
}

// The previous sample is kept: a staged block copied in would difference from nothing (de = 0)
TYPED_TEST(RetuneTest, SlidingModeKeepsItsPreviousSample) {
  using T = TypeParam;
  using B = ptp::SlidingMode<T>;
  const ptp::SlidingModeParams p1{.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 2.0};
  const ptp::SlidingModeParams p2{.lambda_per_sample = 0.5, .delta = 4.0, .f_max = 3.0};
  expect_adopt_is_set_params<B, T>(p1, p2, [](auto& b, int k, const auto&) { return d(b.step(e_of<T>(k))); });
  auto live = configured<B>(p1);
  for (int k = 0; k < 10; ++k) (void)live.step(e_of<T>(k));
  B copied = configured<B>(p2);  // the copy a Mailbox of whole blocks would hand over
  B adopted = live;
  ASSERT_EQ(adopted.adopt(copied.coefficients()), ptp::Status::ok);
  const T e = e_of<T>(10);
  B twin = configured<B>(p2);  // p2 from the start, the same errors: the same previous sample
  for (int k = 0; k < 10; ++k) (void)twin.step(e_of<T>(k));
  EXPECT_EQ(d(adopted.step(e)), d(twin.step(e)));
  EXPECT_NE(d(copied.step(e)), d(adopted.output())) << "copying the staged block would have lost de";
}

TYPED_TEST(RetuneTest, Fir) {
  using T = TypeParam;
  const ptp::FirParams<7> p1{.w = {0.1, -0.2, 0.3, 0.1, -0.1, -0.15, -0.05}};  // sum w = 0 (eq. 16)
  const ptp::FirParams<7> p2{.w = {0.05, -0.3, 0.2, 0.25, -0.05, -0.1, -0.05}};
  expect_adopt_is_set_params<ptp::Fir<T, 3, 4>, T>(p1, p2,
                                                   [](auto& b, int, const auto& q) { return d(b.step(q)); });
}

TYPED_TEST(RetuneTest, FirIncrement) {
  using T = TypeParam;
  expect_adopt_is_set_params<ptp::FirIncrement<T, 3, 2>, T>(
      {.c = {0.1, 0.2, 0.3, 0.2, 0.1}}, {.c = {0.05, 0.1, 0.6, 0.1, -0.1}},
      [](auto& b, int, const auto& q) { return d(b.step(q)); });
}

TYPED_TEST(RetuneTest, OnePoleTailKeepsItsState) {
  using T = TypeParam;
  expect_adopt_is_set_params<ptp::OnePoleTail<T>, T>(
      {.pole = 0.9, .gain = 0.5}, {.pole = 0.8, .gain = 0.7},
      [](auto& b, int, const auto& q) { return d(b.step(q)); });
}

TYPED_TEST(RetuneTest, FrictionFeedforwardKeepsItsState) {
  using T = TypeParam;
  expect_adopt_is_set_params<ptp::FrictionFeedforward<T, 1>, T>(
      {.pole = 0.99, .gain = 0.2, .rate_band = 5.0}, {.pole = 0.95, .gain = 0.3, .rate_band = 8.0},
      [](auto& b, int, const auto& q) { return d(b.step(q)); });
}

TYPED_TEST(RetuneTest, JumpGate) {
  using T = TypeParam;
  // rate 0, 3, 3, 0, 3, 3, ...: with rest 0 every first 3 is dropped, with rest 4 none is
  expect_adopt_is_set_params<ptp::JumpGate<T>, T>(
      {.rest_rate = 0.0}, {.rest_rate = 4.0},
      [](auto& b, int k, const auto&) { return d(b.step(t<T>(k % 3 == 0 ? 0.0 : 3.0))); }, 60, 160, 30);
}

TYPED_TEST(RetuneTest, NctTable) {
  using T = TypeParam;
  const ptp::NctTableParams<8> p1{.spacing = 1.0, .rate = {0, 1, 2, 3, 3.5, 4, 4.2, 4.3}, .alpha = 1.0};
  const ptp::NctTableParams<8> p2{.spacing = 0.8, .rate = {0, 2, 3, 3.5, 4, 4.5, 5, 5.2}, .alpha = 2.0};
  expect_adopt_is_set_params<ptp::NctTable<T, 8>, T>(
      p1, p2, [](auto& b, int k, const auto&) { return d(b.rate(e_of<T>(k))); });
}

// Same pitch and origin: the phase is kept; a new origin: taken again, as set_params does
TYPED_TEST(RetuneTest, RippleFeedforward) {
  using T = TypeParam;
  using B = ptp::RippleFeedforward<T, 8, 1>;
  typename B::Params p1{.pitch_counts = 2000.0, .origin_counts = 100.0, .accel_gain = {}, .rate_gain = {}};
  for (std::size_t i = 0; i < 8; ++i) {
    p1.accel_gain[i] = 0.1 * std::sin(0.8 * static_cast<double>(i));
    p1.rate_gain[i] = 0.01 * std::cos(0.8 * static_cast<double>(i));
  }
  auto p2 = p1;
  for (auto& g : p2.rate_gain) g *= -3.0;
  const auto step = [](auto& b, int, const auto& q) { return d(b.step(q)); };
  expect_adopt_is_set_params<B, T>(p1, p2, step);
  p2.origin_counts = 1300.0;
  expect_adopt_is_set_params<B, T>(p1, p2, step);
}

// The memory is kept: v^ learned with the first law goes on being learned with the second
TYPED_TEST(RetuneTest, IlcKeepsItsMemory) {
  using T = TypeParam;
  using B = ptp::Ilc<T, 40, 1>;
  const ptp::IlcParams p1{
      .k = 0.5, .tau_samples = 2, .cycle_samples = 40, .cutoff_hz = 100.0, .sample_rate_hz = 1000.0};
  ptp::IlcParams p2 = p1;
  p2.k = 0.3;
  p2.tau_samples = 4;
  p2.cutoff_hz = 60.0;
  expect_adopt_is_set_params<B, T>(
      p1, p2,
      [](auto& b, int k, const auto&) {
        const double v = d(b.step(e_of<T>(k)));
        if (k % 40 == 39) (void)b.end_cycle();
        return v;
      },
      100, 240, 70);
}

// The last position is kept: the first difference after the change is this sample's (a staged
// block copied in would start from its own last position, zero, and command a huge rate)
TYPED_TEST(RetuneTest, PositionRateKeepsTheLastPosition) {
  using T = TypeParam;
  using B = ptp::PositionRate<T>;
  expect_adopt_is_set_params<B, T>({.rate_per_count = 0.01}, {.rate_per_count = 0.025},
                                   [](auto& b, int k, const auto&) { return d(b.step(reference(k))); });
}

TYPED_TEST(RetuneTest, SensorGuardKeepsTheLastReading) {
  using T = TypeParam;
  (void)sizeof(T);
  ptp::SensorGuard g = configured<ptp::SensorGuard>({.max_jump_counts = 50.0});
  ASSERT_EQ(g.check(reference(0)), ptp::Status::ok);
  const auto staged = configured<ptp::SensorGuard>({.max_jump_counts = 20.0});
  ASSERT_EQ(g.adopt(staged.coefficients()), ptp::Status::ok);
  // 30 counts from the last reading: within the old limit, a jump for the new one
  EXPECT_EQ(g.check(reference(0) + ptp::Displacement::from_double(30.0)), ptp::Status::sensor_fault);
  ptp::SensorGuard fresh = g;
  ASSERT_TRUE(is_ok(fresh.set_params({.max_jump_counts = 20.0})));  // forgets the last reading
  EXPECT_EQ(fresh.check(reference(0) + ptp::Displacement::from_double(30.0)), ptp::Status::ok);
  EXPECT_EQ(g.adopt(ptp::SensorGuard::Coefficients{}), ptp::Status::not_ready);
}

// Active at the change: the next step switches the old filter off exactly as its conditions ending
// would (a twin whose error leaves the range at that sample: the same outputs, bit for bit, through
// the fade), and the new filter comes on after the fade and its dwell.
TYPED_TEST(RetuneTest, ConditionalNotchFadesOutBumplessly) {
  using T = TypeParam;
  using B = ptp::ConditionalNotch<T>;
  ptp::ConditionalNotchParams p1{.freq_hz = 250.0, .zeta = 1.0, .sample_rate_hz = 5000.0, .d_micro = 10.0};
  p1.fade_samples = 16;
  p1.dwell_samples = 16;
  ptp::ConditionalNotchParams p2 = p1;
  p2.freq_hz = 180.0;
  auto live = configured<B>(p1);
  const auto x_at = [](int k) {
    return t<T>(1.0 + 0.3 * std::sin(2.0 * 3.14159265358979 * 250.0 * k / 5000.0));
  };
  for (int k = 0; k < 403; ++k) (void)live.step(x_at(k), t<T>(1.0), T{});
  ASSERT_TRUE(live.active());
  B twin = live;
  ASSERT_EQ(live.adopt(configured<B>(p2).coefficients()), ptp::Status::ok);
  ASSERT_EQ(live.coefficients().data().b0, configured<B>(p2).coefficients().data().b0);
  double corr = 0.0;
  for (int k = 403; k < 418; ++k) {
    const T e = t<T>(k == 403 ? 100.0 : 1.0);  // the twin's conditions end here
    const double y = d(live.step(x_at(k), t<T>(1.0), T{}));
    ASSERT_EQ(y, d(twin.step(x_at(k), e, T{}))) << "sample " << k;
    if (k == 403) corr = y - d(x_at(k));
    EXPECT_FALSE(live.active());
  }
  EXPECT_GT(std::fabs(corr), 0.05) << "the notch was correcting: a hard switch would have jumped";
  for (int k = 418; k < 443; ++k) (void)live.step(x_at(k), t<T>(1.0), T{});
  EXPECT_TRUE(live.active()) << "back on with the new filter after the fade and its dwell";
  live.reset();  // a reset while the change waits for the fade's end: the new filter at once
  B fresh = configured<B>(p2);
  for (int k = 0; k < 40; ++k)
    ASSERT_EQ(d(live.step(x_at(k), t<T>(1.0), T{})), d(fresh.step(x_at(k), t<T>(1.0), T{})));
}

// A set with the same filter (another block of the loop retuned) leaves a running filter alone
TYPED_TEST(RetuneTest, ConditionalNotchKeepsRunningForTheSameFilter) {
  using T = TypeParam;
  using B = ptp::ConditionalNotch<T>;
  ptp::ConditionalNotchParams p1{.freq_hz = 250.0, .zeta = 1.0, .sample_rate_hz = 5000.0, .d_micro = 10.0};
  ptp::ConditionalNotchParams p2 = p1;
  p2.dwell_samples = 4;
  auto live = configured<B>(p1);
  const auto x_at = [](int k) { return t<T>(1.0 + 0.3 * std::sin(0.3 * k)); };
  for (int k = 0; k < 100; ++k) (void)live.step(x_at(k), t<T>(1.0), T{});
  ASSERT_TRUE(live.active());
  B twin = live;
  ASSERT_EQ(live.adopt(configured<B>(p2).coefficients()), ptp::Status::ok);
  for (int k = 100; k < 150; ++k)
    ASSERT_EQ(d(live.step(x_at(k), t<T>(1.0), T{})), d(twin.step(x_at(k), t<T>(1.0), T{})));
  EXPECT_TRUE(live.active());
}

// At the target (e = 0) against a steady velocity: the PI's input is u_p = -v, and adopt() keeps
// the command (its integral is preloaded); set_params would move it by (KP' - KP) u_p. The table's
// change moves u_p by the change of the table at e, zero at the target.
TYPED_TEST(RetuneTest, NctfControllerIsBumpless) {
  using T = TypeParam;
  using B = ptp::NctfController<T, 8>;
  typename B::Params p1{};
  p1.nct = {.spacing = 1.0, .rate = {0, 1, 2, 3, 3.5, 4, 4.2, 4.3}, .alpha = 1.0};
  p1.pi = {.kp = 0.05, .ki_per_s = 20.0, .output_limit = 5.0, .sample_rate_hz = 5000.0};
  auto p2 = p1;
  p2.pi.kp = 0.2;
  p2.pi.ki_per_s = 60.0;
  p2.nct.rate = {0, 2, 3, 3.5, 4, 4.5, 5, 5.2};
  const T v = t<T>(0.1);
  for (const bool bumpless : {true, false}) {
    auto live = configured<B>(p1);
    double before = 0.0;
    for (int k = 0; k < 2000; ++k) before = d(live.step(T{}, T{}, v));
    if (bumpless)
      ASSERT_EQ(live.adopt(configured<B>(p2).coefficients()), ptp::Status::ok);
    else
      ASSERT_TRUE(is_ok(live.set_params(p2)));
    const double jump = std::fabs(d(live.step(T{}, T{}, v)) - before);
    if (bumpless)
      EXPECT_LT(jump, 2e-3) << "one sample's integration only (KI T u_p)";
    else
      EXPECT_GT(jump, 0.01) << "set_params moves it by (KP' - KP) u_p = 0.015: the test can see a bump";
    EXPECT_EQ(live.adopt(typename B::Coefficients{}), ptp::Status::not_ready);
  }
}

// Paper 1's loop as we ship it: P + FirIncrement<10,8> + tail + SMC
template <class T>
struct Paper1Loop {
  using Q = ptp::LookaheadQueue<T, 11, 8>;
  using Loop = ptp::PositionLoop<T, Q, ptp::PControl<T>, ptp::FirIncrement<T, 10, 8>, ptp::OnePoleTail<T>,
                                 ptp::SlidingMode<T>>;
  static ptp::FirIncrementParams<18> fir(double scale) {
    ptp::FirIncrementParams<18> p;
    for (std::size_t i = 0; i < 18; ++i)
      p.c[i] = scale * 0.05 * std::exp(-0.2 * std::fabs(static_cast<double>(i) - 10.0));
    return p;
  }
  static void configure(Loop& l, double s) {
    ASSERT_EQ(l.template block<0>().set_params({.kp = 0.5 * s, .output_limit = 1000.0}), ptp::Status::ok);
    ASSERT_EQ(l.template block<1>().set_params(fir(s)), ptp::Status::ok);
    ASSERT_EQ(l.template block<2>().set_params({.pole = 0.9, .gain = 0.3 * s}), ptp::Status::ok);
    ASSERT_EQ(l.template block<3>().set_params({.lambda_per_sample = 1.0, .delta = 8.0 * s, .f_max = 2.0}),
              ptp::Status::ok);
  }
};

TYPED_TEST(RetuneTest, PositionLoopReadyOnlyWhenEveryBlockIs) {
  using T = TypeParam;
  using P = Paper1Loop<T>;
  typename P::Loop l;
  EXPECT_FALSE(l.ready());
  EXPECT_FALSE(l.coefficients().valid());
  P::configure(l, 1.0);
  EXPECT_TRUE(l.ready());
  typename P::Loop partly = l;
  partly.template block<2>() = ptp::OnePoleTail<T>{};  // one block left unconfigured
  EXPECT_FALSE(partly.ready());
  EXPECT_EQ(l.adopt(partly.coefficients()), ptp::Status::not_ready);  // refused whole
}

// adopt() of a whole loop's set at one sample equals set_params on every live block at that
// sample, bit for bit (every block here keeps its state through set_params)
TYPED_TEST(RetuneTest, PositionLoopAdoptsEveryBlockAtOnce) {
  using T = TypeParam;
  using P = Paper1Loop<T>;
  typename P::Loop a, staged;
  P::configure(a, 1.0);
  P::configure(staged, 1.6);
  typename P::Loop b = a, same = a;
  typename P::Q q;
  q.prime(reference(0));
  int changed = 0;
  for (int k = 0; k < 300; ++k) {
    (void)q.push(reference(k + 8));
    const ptp::Position x = reference(k) - ptp::Displacement::from_double(error_at(k));
    if (k == 120) {
      P::configure(a, 1.6);
      ASSERT_EQ(b.adopt(staged.coefficients()), ptp::Status::ok);
    }
    const double ua = d(a.step(q, x)), ub = d(b.step(q, x)), us = d(same.step(q, x));
    ASSERT_EQ(ub, ua) << "sample " << k;
    changed += ua != us ? 1 : 0;
  }
  EXPECT_GT(changed, 100);
}

// ilc::Background learns in the main loop: the interrupt's loop.adopt() leaves its law alone, and
// the main loop adopts the ILC's part of the same set
TYPED_TEST(RetuneTest, PositionLoopLeavesABackgroundIlcToTheMainLoop) {
  using T = TypeParam;
  using Q = ptp::LookaheadQueue<T, 2, 0>;
  using I = ptp::Ilc<T, 40, 1, ptp::ilc::Background>;
  using Loop = ptp::PositionLoop<T, Q, ptp::PControl<T>, I>;
  const auto make = [](double kp, double k) {
    Loop l;
    l.template block<0>() = configured<ptp::PControl<T>>({.kp = kp});
    l.template block<1>() = configured<I>({.k = k, .cycle_samples = 40, .sample_rate_hz = 1000.0});
    return l;
  };
  Loop live = make(1.0, 0.5);
  const auto set = make(2.0, 0.25).coefficients();
  ASSERT_EQ(live.adopt(set), ptp::Status::ok);
  EXPECT_EQ(d(live.template block<0>().coefficients().data().kp), 2.0);
  EXPECT_EQ(d(live.template block<1>().coefficients().data().k), 0.5) << "not from the interrupt";
  ASSERT_EQ(live.template block<1>().adopt(set.data().blocks.template get<1>()), ptp::Status::ok);
  EXPECT_EQ(d(live.template block<1>().coefficients().data().k), 0.25);
}

// The interleaving test of tests/test_mailbox.cpp for whole loops (paper 1's and CM-NCTF's): the
// writer stages a set 4 bytes at a time and the interrupt takes between any two of them. Every
// set adopted must be one published, complete, in order, and the newest at once.
// fields from every block of a set: a set mixed from two would disagree with both
template <class C>
std::vector<double> key(const C& c) {
  std::vector<double> k{d(c.data().rate_scale)};
  c.data().blocks.for_each([&](const auto& set) {
    k.push_back(set.valid() ? 1.0 : 0.0);
    const auto& v = set.data();
    using V = std::decay_t<decltype(v)>;
    if constexpr (requires { v.kp; }) k.push_back(d(v.kp));
    if constexpr (requires { v.c[5]; }) k.push_back(d(v.c[5]));
    if constexpr (requires { v.delta; }) k.push_back(d(v.delta));
    if constexpr (requires { v.pi; }) {
      k.push_back(d(v.pi.data().kp));
      k.push_back(d(v.nct.data().f[63]));
      k.push_back(v.use_notch ? 1.0 : 0.0);
      k.push_back(v.notch.valid() ? d(v.notch.data().b0) : 0.0);
    }
    (void)sizeof(V);
  });
  return k;
}

template <class Loop>
void interleave(const std::vector<typename Loop::Coefficients>& sets) {
  using C = typename Loop::Coefficients;
  ptp::Mailbox<C> box;
  std::size_t adopted = 0;  // 1 + the index of the last set taken; 0: none
  const auto reader = [&](std::size_t published) {
    C c;
    if (!box.take(c)) return;
    bool found = false;
    for (std::size_t i = adopted; i < published && !found; ++i)
      if (key(c) == key(sets[i])) {
        found = true;
        adopted = i + 1;
      }
    ASSERT_TRUE(found) << "a set that was not published whole";
    Loop live;
    ASSERT_EQ(live.adopt(c), ptp::Status::ok);
  };
  for (std::size_t s = 0; s < sets.size(); ++s) {
    auto* dst = reinterpret_cast<unsigned char*>(&box.stage());
    const auto* src = reinterpret_cast<const unsigned char*>(&sets[s]);
    for (std::size_t i = 0; i < sizeof(C); i += 4) {
      std::memcpy(dst + i, src + i, std::min<std::size_t>(4, sizeof(C) - i));
      if ((i / 4) % 7 == 0) reader(s);  // every 7th word: the writer is interrupted here
    }
    box.publish();
    reader(s + 1);
    ASSERT_EQ(adopted, s + 1) << "the newest set at the next sample";
  }
}

TYPED_TEST(RetuneTest, WholeLoopsThroughTheMailbox) {
  using T = TypeParam;
  using P = Paper1Loop<T>;
  std::vector<typename P::Loop::Coefficients> p1;
  for (int s = 0; s < 6; ++s) {
    typename P::Loop l;
    P::configure(l, 1.0 + 0.1 * s);
    p1.push_back(l.coefficients());
  }
  interleave<typename P::Loop>(p1);

  using Q = ptp::LookaheadQueue<T, 2, 0>;
  using Nctf = ptp::NctfController<T, 64>;
  using Cm = ptp::PositionLoop<T, Q, Nctf>;
  std::vector<typename Cm::Coefficients> cm;
  for (int s = 0; s < 4; ++s) {
    typename Nctf::Params p{};
    p.nct.spacing = 0.5;
    p.nct.alpha = 1.0;
    for (std::size_t i = 0; i < 64; ++i) p.nct.rate[i] = (1.0 + 0.2 * s) * std::sqrt(static_cast<double>(i));
    p.pi = {.kp = 0.05 + 0.01 * s, .ki_per_s = 20.0, .output_limit = 5.0, .sample_rate_hz = 5000.0};
    p.use_notch = s % 2 == 1;
    p.notch = {.freq_hz = 250.0 + 10.0 * s, .zeta = 1.0, .sample_rate_hz = 5000.0, .d_micro = 1.0};
    Cm l;
    l.template block<0>() = configured<Nctf>(p);
    cm.push_back(l.coefficients());
  }
  interleave<Cm>(cm);
}

}  // namespace
