// SPDX-License-Identifier: MIT
// Fir: against hand-computed values, for float, double and Q15.16.
#include <ptp/fir.hpp>
#include <ptp/fir_increment.hpp>
#include <ptp/ilc.hpp>
#include <ptp/lookahead_queue.hpp>
#include <ptp/one_pole_tail.hpp>
#include <ptp/p_control.hpp>
#include <ptp/position_loop.hpp>
#include <ptp/sliding_mode.hpp>
#include <ptp/zero_phase_lowpass.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_guard.hpp"
#include "scalar_helpers.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class FirTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(FirTest, Types);

using ptp::test::d;
using ptp::test::t;
using ptp::test::tol;

TYPED_TEST(FirTest, FirEq13HandComputed) {
  using T = TypeParam;
  ptp::Fir<T, 3, 2> fir;
  ASSERT_EQ(fir.set_params({.w = {1.0, -2.0, 0.5, 3.0, -1.5}}), ptp::Status::ok);
  ptp::LookaheadQueue<T, 3, 2> q;
  q.prime(T{});
  for (double x : {1.0, 2.0, 4.0, 8.0, 16.0}) q.push(t<T>(x));
  // w1 x(k-2) + w2 x(k-1) + w3 x(k) + w4 x(k+1) + w5 x(k+2) = 1 - 4 + 2 + 24 - 24 = -1
  EXPECT_NEAR(d(fir.step(q)), -1.0, tol<T>());
  // at rest at x0 the output is x0 * sum(w) (eq. 16 removes it)
  q.prime(t<T>(100.0));
  EXPECT_NEAR(d(fir.step(q)), 100.0 * 1.0, tol<T>(100));
  const ptp::FirParams<5> bad{.w = {1.0, std::nan(""), 0, 0, 0}};
  EXPECT_EQ(fir.set_params(bad), ptp::Status::not_finite);
  EXPECT_NEAR(d(fir.coefficients()[1]), -2.0, tol<T>());  // unchanged
  if constexpr (ptp::scalar_traits<T>::is_fixed) {
    EXPECT_EQ(fir.set_params({.w = {1e6, 0, 0, 0, 0}}), ptp::Status::out_of_range);  // beyond Q15.16
  }
}

// FirSum::narrow: the narrow register without a test per step. Weights that prove it exact give
// the by_weights block's outputs bit for bit; weights that do not are refused (out_of_range on
// "w") and leave the block as it was. Floating point has one register: the choice changes nothing.
template <class T>
void expect_narrow_policy() {
  using Q = ptp::LookaheadQueue<T, 3, 4>;
  ptp::Fir<T, 3, 4> chosen;
  ptp::Fir<T, 3, 4, ptp::FirSum::narrow> narrow;
  const ptp::FirParams<7> light{.w = {0.05, -0.2, 0.6, 0.3, -0.25, 0.1, 0.2}};  // sum |w| = 1.7
  // beyond the narrow bound: Q15 sum |w| >= 2 (int32), Q15.16 sum |w| >= 2^16 (int64)
  const double h = sizeof(T) == 2 ? 0.95 : 15000.0;
  const ptp::FirParams<7> heavy{.w = {h, -h, h, -h, h, -h, h}};
  ASSERT_EQ(chosen.set_params(light), ptp::Status::ok);
  ASSERT_EQ(narrow.set_params(light), ptp::Status::ok);
  Q qc, qn;
  std::uint32_t seed = 99u;
  for (int k = 0; k < 300; ++k) {
    seed = seed * 1664525u + 1013904223u;
    const double x = static_cast<double>(static_cast<std::int32_t>(seed)) / 2147483648.0;  // [-1, 1)
    qc.push(ptp::from_double<T>(x));
    qn.push(ptp::from_double<T>(x));
    ASSERT_EQ(chosen.step(qc), narrow.step(qn)) << "sample " << k;
  }
  const auto before = narrow.coefficients();
  if constexpr (ptp::scalar_traits<T>::is_fixed) {
    EXPECT_EQ(narrow.set_params(heavy), ptp::Status::out_of_range);
    EXPECT_STREQ(narrow.last_error().field, "w");
    EXPECT_EQ(narrow.coefficients(), before);
    EXPECT_EQ(chosen.set_params(heavy), ptp::Status::ok);  // by_weights takes the wide register
  } else {
    EXPECT_EQ(narrow.set_params(heavy), ptp::Status::ok);
    EXPECT_NE(narrow.coefficients(), before);
  }
}
TEST(FirSum, NarrowEqualsByWeightsAndRefusesHeavyWeights) {
  expect_narrow_policy<ptp::q15>();
  expect_narrow_policy<Q16>();
  expect_narrow_policy<float>();
  expect_narrow_policy<double>();
}

}  // namespace
