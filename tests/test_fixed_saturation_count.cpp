// SPDX-License-Identifier: MIT
// ptp::fixed with PTP_FIXED_COUNT_SATURATION (this test binary defines it for every source): each
// operation that saturates, or meets a NaN, counts once; exact operations do not.
#include <ptp/core/fixed.hpp>
#include <ptp/core/scalar.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace {

using ptp::q15;
using Q16 = ptp::fixed<std::int32_t, 16>;

TEST(FixedSaturationCount, CountsEverySaturatingOperation) {
  static_assert(ptp::fixed_saturation_counting);
  ptp::reset_fixed_saturation_count();
  volatile double big = 5.0, nan = std::nan("");
  const q15 a = q15::from_double(0.25), b = q15::from_double(0.5);
  (void)(a + b);
  (void)(a * b);
  (void)(a / b);
  (void)ptp::fixed_cast<ptp::q31>(a);
  EXPECT_EQ(ptp::fixed_saturation_count(), 0u) << "exact and in-range operations";
  (void)(q15::max() + b);                // 1
  (void)(q15::min() - b);                // 2
  (void)(q15::min() * q15::min());       // 3
  (void)(a / q15{});                     // 4: division by zero
  (void)q15(static_cast<double>(big));   // 5
  (void)q15(static_cast<double>(nan));   // 6
  (void)-q15::min();                     // 7
  (void)ptp::fixed_cast<q15>(Q16(3.0));  // 8 (Q16(3.0) itself is in range)
  ptp::fixed_accumulator<std::int16_t, 15> acc;
  for (int i = 0; i < 4; ++i) acc.mac(q15::max(), q15::max());
  (void)acc.value();  // 9: the sum is exact, its rounding back to Q15 saturates
  EXPECT_EQ(ptp::fixed_saturation_count(), 9u);
  ptp::reset_fixed_saturation_count();
  EXPECT_EQ(ptp::fixed_saturation_count(), 0u);
}

// Counting changes no result: the same values as the documented saturation.
TEST(FixedSaturationCount, ResultsAreUnchanged) {
  EXPECT_EQ(q15::max() + q15::max(), q15::max());
  EXPECT_EQ(q15::min() * q15::min(), q15::max());
  EXPECT_EQ(q15::from_double(std::nan("")).raw(), 0);
  constexpr q15 c = q15::max() + q15::max();  // constant evaluation: saturates, counts nothing
  static_assert(c == q15::max());
}

}  // namespace
