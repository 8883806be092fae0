// SPDX-License-Identifier: MIT
// Fir: eq. 13 against hand-computed values, for float, double and Q15.16; the window relative
// to the current reference (the same output at any place of the travel); what a FIR without
// eq. 16 does; the narrow register.
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/paper1/fir.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class FirTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(FirTest, Types);

using ptp::test::d;
using ptp::test::pos;
using ptp::test::tol;

TYPED_TEST(FirTest, FirEq13HandComputed) {
  using T = TypeParam;
  ptp::Fir<T, 3, 2> fir;
  ASSERT_EQ(fir.set_params({.w = {1.0, -2.0, 0.5, 3.0, -2.5}}), ptp::Status::ok);  // sum w = 0 (eq. 16)
  ptp::LookaheadQueue<T, 3, 2> q;
  for (double base : {0.0, 1.5e9, 4294967296.0 - 7.0}) {  // at the origin, far away, across the wrap
    q.prime(pos(base));
    for (double x : {1.0, 2.0, 4.0, 8.0, 16.0}) (void)q.push(pos(base + x));
    // w1 x(k-2) + w2 x(k-1) + w3 x(k) + w4 x(k+1) + w5 x(k+2) = 1 - 4 + 2 + 24 - 40 = -17
    EXPECT_NEAR(d(fir.step(q)), -17.0, tol<T>(17)) << base;
    q.prime(pos(base + 100.0));  // at rest the output vanishes wherever the axis is
    EXPECT_EQ(fir.step(q), T{});
  }
  const ptp::FirParams<5> bad{.w = {1.0, std::nan(""), 0, 0, 0}};
  EXPECT_EQ(fir.set_params(bad), ptp::Status::not_finite);
  EXPECT_NEAR(d(fir.increment_weights()[0]), -1.0, tol<T>());  // unchanged: c_1 = -w_1
  if constexpr (ptp::scalar_traits<T>::is_fixed) {
    EXPECT_EQ(fir.set_params({.w = {1e6, 0, 0, 0, -1e6}}), ptp::Status::out_of_range);  // beyond Q15.16
  }
}

// A FIR without eq. 16 (sum w = 1 here) would command x_r(k) sum w at rest, a value that
// depends on where the axis is. The block drops that term, as if the current tap's weight were
// w_3 - sum w, and says so with a warning.
TYPED_TEST(FirTest, WithoutEq16TheDcTermIsDroppedAndReported) {
  using T = TypeParam;
  ptp::Fir<T, 3, 2> fir;
  ASSERT_EQ(fir.set_params({.w = {1.0, -2.0, 0.5, 3.0, -1.5}}), ptp::Status::warn_dc_removed);
  ptp::Fir<T, 3, 2> moved;
  ASSERT_EQ(moved.set_params({.w = {1.0, -2.0, 0.5 - 1.0, 3.0, -1.5}}), ptp::Status::ok);
  ptp::LookaheadQueue<T, 3, 2> q;
  q.prime(pos(0.0));
  for (double x : {1.0, 2.0, 4.0, 8.0, 16.0}) (void)q.push(pos(x));
  // eq. 13: 1 - 4 + 2 + 24 - 24 = -1; without x_r(k) sum w = 4: -5
  EXPECT_NEAR(d(fir.step(q)), -5.0, tol<T>(5));
  EXPECT_NEAR(d(fir.step(q)), d(moved.step(q)), tol<T>(5));
  q.prime(pos(250.0));
  EXPECT_EQ(fir.step(q), T{});
}

// FirSum::narrow: the narrow register without a test per step. Weights that prove it exact give
// the by_weights block's outputs bit for bit; weights that do not are refused (out_of_range on
// "w") and leave the block as it was. Floating point has one register: the choice changes nothing.
template <class T>
void expect_narrow_policy() {
  using Q = ptp::LookaheadQueue<T, 3, 4>;
  ptp::Fir<T, 3, 4> chosen;
  ptp::Fir<T, 3, 4, ptp::FirSum::narrow> narrow;
  // on the increments: c = {-0.05, 0.15, 0.35, 0.05, 0.3, 0.2}, sum |c| = 1.1
  const ptp::FirParams<7> light{.w = {0.05, -0.2, -0.2, 0.3, -0.25, 0.1, 0.2}};
  // beyond the narrow bound: Q15 sum |c| >= 2 (int32), Q15.16 sum |c| >= 2^16 (int64)
  const double h = sizeof(T) == 2 ? 0.95 : 30000.0;
  const ptp::FirParams<7> heavy{.w = {h, -h, h, -h, h, -h, 0.0}};  // c = {-h, 0, 0, h, 0, h}
  ASSERT_TRUE(ptp::is_usable(chosen.set_params(light)));
  ASSERT_TRUE(ptp::is_usable(narrow.set_params(light)));
  Q qc, qn;
  std::uint32_t seed = 99u;
  double x = 0.0;
  for (int k = 0; k < 300; ++k) {
    seed = seed * 1664525u + 1013904223u;
    x += 0.8 * static_cast<double>(static_cast<std::int32_t>(seed)) / 2147483648.0;  // steps in [-0.8, 0.8)
    (void)qc.push(pos(x));
    (void)qn.push(pos(x));
    ASSERT_EQ(chosen.step(qc), narrow.step(qn)) << "sample " << k;
  }
  const auto before = narrow.increment_weights();
  if constexpr (ptp::scalar_traits<T>::is_fixed) {
    EXPECT_EQ(narrow.set_params(heavy), ptp::Status::out_of_range);
    EXPECT_STREQ(narrow.last_error().field, "w");
    EXPECT_EQ(narrow.increment_weights(), before);
    EXPECT_EQ(chosen.set_params(heavy), ptp::Status::ok);  // by_weights takes the wide register
  } else {
    EXPECT_EQ(narrow.set_params(heavy), ptp::Status::ok);
    EXPECT_NE(narrow.increment_weights(), before);
  }
}
TEST(FirSum, NarrowEqualsByWeightsAndRefusesHeavyWeights) {
  expect_narrow_policy<ptp::q15>();
  expect_narrow_policy<Q16>();
  expect_narrow_policy<float>();
  expect_narrow_policy<double>();
}

}  // namespace
