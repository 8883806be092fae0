// SPDX-License-Identifier: MIT
// FirIncrement: against hand-computed values, for float, double and Q15.16.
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
class FirIncrementTest : public ::testing::Test {};
using Types = ::testing::Types<double, float, Q16>;
TYPED_TEST_SUITE(FirIncrementTest, Types);

using ptp::test::d;
using ptp::test::t;
using ptp::test::tol;

TYPED_TEST(FirIncrementTest, FirIncrementZeroAtRestAndEquivalentToPositionForm) {
  using T = TypeParam;
  const std::array<double, 4> c{0.5, -1.0, 2.0, 0.25};  // N1 = 2, N2 = 2
  ptp::FirIncrement<T, 2, 2> inc;
  ASSERT_EQ(inc.set_params({.c = c}), ptp::Status::ok);
  // position form with N1 + 1 = 3 past taps: w_i = c_i - c_{i+1} (c_0 = c_5 = 0 at the ends)
  ptp::Fir<T, 3, 2> pos;
  ASSERT_EQ(pos.set_params({.w = {-c[0], c[0] - c[1], c[1] - c[2], c[2] - c[3], c[3]}}), ptp::Status::ok);
  ptp::LookaheadQueue<T, 3, 2> q;
  q.prime(t<T>(7.0));
  EXPECT_NEAR(d(inc.step(q)), 0.0, tol<T>());  // zero DC gain by construction
  const double xs[] = {7.0, 9.0, 12.0, 11.0, 20.0, 20.0, 20.0};
  for (double x : xs) {
    q.push(t<T>(x));
    EXPECT_NEAR(d(inc.step(q)), d(pos.step(q)), tol<T>(100));
  }
  // hand value for the last window x(k-2..k+2) = 12, 11, 20, 20, 20: increments at k-1..k+2 are
  // -1, 9, 0, 0 -> 0.5 * (-1) + (-1.0) * 9 = -9.5
  EXPECT_NEAR(d(inc.step(q)), -9.5, tol<T>(10));
}

}  // namespace

namespace {
// The step runs the filter on positions (w_0 = -c_0, w_i = c_{i-1} - c_i, w_N = c_{N-1}); it
// must give the increment form's sum: exactly in Q15.16 (exact products, one rounding), to
// rounding in floating point.
template <class T>
void position_form_matches_increments() {
  ptp::FirIncrement<T, 3, 2> f;
  const ptp::FirIncrementParams<5> p{.c = {0.75, -1.5, 2.25, 0.5, -0.125}};
  ASSERT_TRUE(ptp::is_ok(f.set_params(p)));
  ptp::LookaheadQueue<T, 4, 2> q;
  std::uint32_t s = 12345;
  for (int k = 0; k < 200; ++k) {
    s = s * 1664525u + 1013904223u;
    q.push(ptp::from_double<T>(static_cast<double>(s >> 8) / 65536.0 - 128.0));
    const T y = f.step(q);
    ptp::Accumulator<T> ref;
    for (int j = -2; j <= 2; ++j)
      ref.mac(ptp::from_double<T>(p.c[static_cast<std::size_t>(j + 2)]), q.at(j) - q.at(j - 1));
    if constexpr (ptp::scalar_traits<T>::is_fixed)
      ASSERT_EQ(y.raw(), ref.value().raw()) << k;
    else
      ASSERT_NEAR(static_cast<double>(y), static_cast<double>(ref.value()), sizeof(T) == 4 ? 1e-3 : 1e-10)
          << k;
  }
}
}  // namespace

TEST(FirIncrementPositionForm, SameSumAsTheIncrements) {
  position_form_matches_increments<double>();
  position_form_matches_increments<float>();
  position_form_matches_increments<Q16>();
}
