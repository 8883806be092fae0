// SPDX-License-Identifier: MIT
// Excitation (excitation.hpp): each signal's defining property (the PRBS's maximal period and
// balance, the multisine's flat lines and empty other bins, the chirp's exponential frequency and
// its waveform against the double evaluation), the amplitude that is never exceeded, repeats,
// stop() and the refused parameters. For float, double and Q15.16.
#include <ptp/machine/excitation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <vector>

#include "scalar_helpers.hpp"

namespace {

using ptp::test::configured;
using ptp::test::d;
using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class ExcitationTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(ExcitationTest, Types);

// Every order's register runs through all 2^n - 1 nonzero states before it repeats: the
// masks are primitive. One period holds 2^(n-1) ones and 2^(n-1) - 1 zeros.
TEST(ExcitationPrbs, EveryOrderHasTheMaximalPeriod) {
  for (std::uint16_t n = 2; n <= 24; ++n) {
    ptp::Excitation<float, ptp::excite::Prbs> x;
    ASSERT_EQ(x.set_params({.amplitude = 1.0, .prbs_order = n, .repeats = 0}), ptp::Status::ok);
    const std::uint32_t period = (std::uint32_t{1} << n) - 1u;
    ASSERT_EQ(x.period_samples(), period);
    std::uint32_t ones = 0;
    std::vector<float> first(64);
    for (std::uint32_t k = 0; k < period; ++k) {
      const float v = x.step();
      if (k < first.size()) first[k] = v;
      ones += v > 0.0f ? 1u : 0u;
    }
    EXPECT_EQ(ones, std::uint32_t{1} << (n - 1)) << "order " << n;
    for (std::size_t k = 0; k < first.size() && k < period; ++k)  // then it repeats
      ASSERT_EQ(x.step(), first[k]) << "order " << n << ", sample " << k;
  }
}

TYPED_TEST(ExcitationTest, PrbsHoldsEachBitAndStopsAfterItsRepeats) {
  using T = TypeParam;
  auto x = configured<ptp::Excitation<T, ptp::excite::Prbs>>(
      {.amplitude = 0.75, .prbs_order = 5, .prbs_hold_samples = 3, .repeats = 2});
  ASSERT_EQ(x.period_samples(), 93u);
  std::vector<double> out;
  for (int k = 0; k < 2 * 93; ++k) out.push_back(d(x.step()));
  for (std::size_t k = 0; k < out.size(); ++k) {
    ASSERT_EQ(std::abs(out[k]), d(ptp::from_double<T>(0.75))) << k;
    ASSERT_EQ(out[k], out[k - k % 3]) << "held for 3 samples, " << k;
    ASSERT_EQ(out[k], out[k % 93]) << "periodic, " << k;
  }
  EXPECT_FALSE(x.done());
  EXPECT_EQ(d(x.step()), 0.0);
  EXPECT_TRUE(x.done());
  x.reset();
  EXPECT_EQ(d(x.step()), out[0]);
  x.stop();  // a fault: silent from the next sample on
  for (int k = 0; k < 10; ++k) EXPECT_EQ(d(x.step()), 0.0);
}

// One period's DFT: the lines k0..k1 have equal magnitude, every other bin (DC included) none;
// the peak is the amplitude, and Schroeder's phases keep the crest factor low.
TYPED_TEST(ExcitationTest, MultisineExcitesItsLinesAlone) {
  using T = TypeParam;
  constexpr std::size_t L = 200;
  // fs / L = 5 Hz: lines 2 .. 40 (10 Hz to 200 Hz)
  auto x = configured<ptp::Excitation<T, ptp::excite::Multisine<L>>>(
      {.amplitude = 2.0, .sample_rate_hz = 1000.0, .f_min_hz = 8.0, .f_max_hz = 200.0, .repeats = 0});
  ASSERT_EQ(x.first_line(), 2u);
  ASSERT_EQ(x.lines(), 39u);
  std::vector<double> y(L);
  double peak = 0.0, power = 0.0;
  for (std::size_t n = 0; n < L; ++n) {
    y[n] = d(x.step());
    peak = std::max(peak, std::abs(y[n]));
    power += y[n] * y[n] / static_cast<double>(L);
  }
  EXPECT_LE(peak, 2.0);
  EXPECT_NEAR(peak, 2.0, ptp::test::tol<T>(2.0));
  EXPECT_LT(peak / std::sqrt(power), 2.0) << "crest factor";
  const double q = ptp::scalar_traits<T>::is_fixed ? 1e-3 : 1e-5;  // the table's rounding
  double line = 0.0;
  for (std::size_t k = 0; k <= L / 2; ++k) {
    std::complex<double> s{};
    for (std::size_t n = 0; n < L; ++n)
      s += y[n] *
           std::polar(1.0, -2.0 * std::numbers::pi * static_cast<double>(k * n) / static_cast<double>(L));
    const double m = std::abs(s) / static_cast<double>(L);
    if (k >= 2 && k <= 40) {
      if (line == 0.0) line = m;
      EXPECT_NEAR(m, line, q * line * 10) << "line " << k;
    } else {
      EXPECT_LT(m, q) << "bin " << k;
    }
  }
  EXPECT_GT(line, 0.1);
  for (std::size_t n = 0; n < L; ++n) ASSERT_EQ(d(x.step()), y[n]) << "periodic, " << n;
}

// The chirp's frequency rises by the same ratio every sample: f_min at the start, the geometric
// mean halfway, f_max at the end; its waveform is the double evaluation's within 0.1 % of the
// amplitude, and never beyond it.
TYPED_TEST(ExcitationTest, LogChirpSweepsExponentiallyWithinItsAmplitude) {
  using T = TypeParam;
  const double fs = 1000.0, f0 = 1.0, f1 = 400.0, a = 1.5;
  const std::uint32_t n_sweep = 20000;
  auto x = configured<ptp::Excitation<T, ptp::excite::LogChirp<256>>>({.amplitude = a,
                                                                       .sample_rate_hz = fs,
                                                                       .f_min_hz = f0,
                                                                       .f_max_hz = f1,
                                                                       .sweep_samples = n_sweep,
                                                                       .repeats = 1});
  const double turn = 4294967296.0;
  const double r = std::pow(f1 / f0, 1.0 / n_sweep);
  double worst = 0.0;
  for (std::uint32_t n = 0; n < n_sweep; ++n) {
    const double f_now = x.phase_increment() / turn * fs;
    if (n == 0) {
      EXPECT_NEAR(f_now, f0, 1e-6);
    } else if (n == n_sweep / 2) {
      EXPECT_NEAR(f_now, std::sqrt(f0 * f1), 1e-3 * std::sqrt(f0 * f1));
    } else if (n == n_sweep - 1) {
      EXPECT_NEAR(f_now, f1 / r, 1e-3 * f1);
    }
    const double v = d(x.step());
    ASSERT_LE(std::abs(v), a) << n;
    const double phase = 2.0 * std::numbers::pi * f0 / fs * (std::pow(r, n) - 1.0) / (r - 1.0);
    worst = std::max(worst, std::abs(v - a * std::sin(phase)));
  }
  EXPECT_LT(worst, 1e-3 * a);
  EXPECT_EQ(d(x.step()), 0.0) << "one sweep, then silence";
  EXPECT_TRUE(x.done());
}

TYPED_TEST(ExcitationTest, RefusesWhatItCannotPlayAndChangesNothing) {
  using T = TypeParam;
  using C = ptp::Excitation<T, ptp::excite::LogChirp<256>>;
  C c;
  EXPECT_EQ(d(c.step()), 0.0) << "unconfigured: silent";
  const ptp::ExcitationParams good{.amplitude = 1.0, .f_min_hz = 1.0, .f_max_hz = 100.0};
  ASSERT_EQ(c.set_params(good), ptp::Status::ok);
  const auto before = c.coefficients();
  auto bad = good;
  bad.f_max_hz = 500.0;  // at fs / 2
  EXPECT_EQ(c.set_params(bad), ptp::Status::inconsistent);
  bad = good;
  bad.amplitude = std::nan("");
  EXPECT_EQ(c.set_params(bad), ptp::Status::not_finite);
  bad = good;
  bad.f_min_hz = 200.0;  // above f_max
  EXPECT_EQ(c.set_params(bad), ptp::Status::inconsistent);
  EXPECT_EQ(c.coefficients().data().inc0, before.data().inc0);
  EXPECT_EQ(c.adopt(typename C::Coefficients{}), ptp::Status::not_ready);

  ptp::Excitation<T, ptp::excite::Multisine<100>> m;
  // fs / L = 10 Hz: no line between 12 and 18 Hz
  EXPECT_EQ(m.set_params({.amplitude = 1.0, .f_min_hz = 12.0, .f_max_hz = 18.0}), ptp::Status::inconsistent);
  EXPECT_FALSE(m.ready());
  ptp::Excitation<T, ptp::excite::Prbs> p;
  EXPECT_EQ(p.set_params({.amplitude = 1.0, .prbs_order = 25}), ptp::Status::invalid_parameter);
  EXPECT_EQ(p.set_params({.amplitude = 0.0}), ptp::Status::invalid_parameter);
}

// The slow motion: a constant step per sample, exact in integers (a million samples add up to the
// double product within one 2^-32 count per sample), positive or negative, zero once stopped or
// played out; a step of 2^30 counts per sample or more is refused.
TYPED_TEST(ExcitationTest, SlowMotionStepsTheReferenceUntilTheExcitationStops) {
  using T = TypeParam;
  auto x = configured<ptp::Excitation<T, ptp::excite::Prbs>>(
      {.amplitude = 0.5,
       .sample_rate_hz = 5000.0,
       .prbs_order = 4,
       .repeats = 0,
       .motion_counts_per_s = -1612.9});                       // 2 mm/s in 1.24 nm counts
  ptp::Position ref = ptp::Position::from_counts(2147483000);  // through the int32 wrap
  const ptp::Position start = ref;
  const int n = 1000000;
  for (int k = 0; k < n; ++k) {
    (void)x.step();
    ref = ref + x.motion();
  }
  const double moved = (ref - start).to_double(), want = -1612.9 / 5000.0 * n;
  EXPECT_NEAR(moved, want, n * 0x1p-32);
  EXPECT_NE(moved, 0.0);
  x.stop();
  EXPECT_EQ(x.motion(), ptp::Displacement{});
  auto once = configured<ptp::Excitation<T, ptp::excite::Prbs>>(
      {.amplitude = 0.5, .prbs_order = 3, .repeats = 1, .motion_counts_per_s = 100.0});
  EXPECT_EQ(once.motion(), ptp::Displacement::from_double(0.1));
  for (int k = 0; k < 8; ++k) (void)once.step();  // 7 samples, then played out
  EXPECT_TRUE(once.done());
  EXPECT_EQ(once.motion(), ptp::Displacement{});
  ptp::Excitation<T, ptp::excite::Prbs> bad;
  EXPECT_EQ(bad.set_params({.amplitude = 0.5, .sample_rate_hz = 1.0, .motion_counts_per_s = 2e9}),
            ptp::Status::invalid_parameter);  // beyond the field's range
  EXPECT_EQ(bad.set_params({.amplitude = 0.5, .sample_rate_hz = 0.5, .motion_counts_per_s = 6e8}),
            ptp::Status::inconsistent);  // 1.2e9 counts per sample
  EXPECT_FALSE(bad.ready());
}

// adopt() switches to another signal between two samples and starts it from its beginning.
TYPED_TEST(ExcitationTest, AdoptStartsTheNewSignal) {
  using T = TypeParam;
  using X = ptp::Excitation<T, ptp::excite::Multisine<50>>;
  auto live = configured<X>({.amplitude = 1.0, .f_min_hz = 20.0, .f_max_hz = 100.0, .repeats = 0});
  for (int k = 0; k < 17; ++k) (void)live.step();
  auto staged = configured<X>({.amplitude = 0.5, .f_min_hz = 40.0, .f_max_hz = 200.0, .repeats = 0});
  ASSERT_EQ(live.adopt(staged.coefficients()), ptp::Status::ok);
  for (int k = 0; k < 60; ++k) ASSERT_EQ(d(live.step()), d(staged.step())) << k;
}

}  // namespace
