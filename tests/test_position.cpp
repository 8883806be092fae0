// SPDX-License-Identifier: MIT
// Position, Displacement and CountScale: wrap-safe differences, the conversions from double, and
// every scalar's conversion of a displacement into the loop's unit (exact where it can be, the
// saturation reported where it cannot), against hand values and a double reference.
#include <ptp/axis/position.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;
using ptp::Displacement;
using ptp::Position;

TEST(Position, CountsFractionsAndTheWrap) {
  const Position a = Position::from_double(12.25);
  EXPECT_EQ(a.counts(), 12);
  EXPECT_EQ(a.fraction(), 1u << 30);
  EXPECT_EQ(Position::from_double(-0.5).counts(), -1);  // floor
  EXPECT_EQ(Position::from_double(-0.5).fraction(), 1u << 31);
  EXPECT_DOUBLE_EQ(Position::from_double(-1234.75).to_double(), -1234.75);
  // modulo 2^32 counts: 2^32 + 5 is 5, and a difference across the wrap is the true one
  EXPECT_EQ(Position::from_double(4294967296.0 + 5.0), Position::from_counts(5));
  const Position below = Position::from_counts(std::int32_t{2147483647} - 2);  // 2^31 - 3
  const Position above = below + Displacement::from_counts(10);                // past 2^31: wraps
  EXPECT_LT(above.counts(), 0);
  EXPECT_EQ((above - below).raw(), Displacement::from_counts(10).raw());
  EXPECT_EQ((below - above).raw(), Displacement::from_counts(-10).raw());
  EXPECT_EQ(Position::from_counts(std::int64_t{5} + (std::int64_t{1} << 40)), Position::from_counts(5));
  // NaN, Inf and absurd values: a defined 0, never undefined behaviour
  EXPECT_EQ(Position::from_double(std::nan("")), Position{});
  EXPECT_EQ(Position::from_double(std::numeric_limits<double>::infinity()), Position{});
  EXPECT_EQ(Position::from_double(1e300), Position{});
  // rounding to the nearest 2^-32, with the carry into the count
  EXPECT_EQ(Position::from_double(7.0 - 0x1p-34), Position::from_counts(7));
}

TEST(Displacement, FromDoubleSaturatesAndRounds) {
  EXPECT_EQ(Displacement::from_double(1.5).raw(), std::int64_t{3} << 31);
  EXPECT_EQ(Displacement::from_double(-1.5).raw(), -(std::int64_t{3} << 31));
  EXPECT_EQ(Displacement::from_double(0x1p-33).raw(), 1);  // a half of 2^-32 rounds away from zero
  EXPECT_EQ(Displacement::from_double(3e9).raw(), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(Displacement::from_double(-3e9).raw(), -std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(Displacement::from_double(std::nan("")).raw(), 0);
  EXPECT_EQ((Displacement::from_counts(3) - Displacement::from_counts(5)).counts(), -2);
  EXPECT_EQ((-Displacement::from_counts(4)).counts(), -4);
}

// Every scalar against the double value of the displacement, on random displacements of every
// size up to 2^31 counts (the sign, the fraction and the wrap of the count included).
template <class T, ptp::Units U>
void expect_conversion(double units_per_count, double tol_units, double tol_relative) {
  ptp::CountScale<T, U> s;
  ASSERT_EQ(s.set_params({.units_per_count = units_per_count}), ptp::Status::ok);
  std::mt19937_64 g(5);
  const double top = ptp::to_double(ptp::scalar_traits<T>::max());
  for (int i = 0; i < 20000; ++i) {
    const auto raw = static_cast<std::int64_t>(g()) >> (g() % 62);  // every magnitude
    const Displacement d = Displacement::from_raw(raw);
    const double want = d.to_double() * units_per_count;
    bool sat = false;
    const double got = ptp::to_double(s.to_units(d, sat));
    if (std::fabs(want) < top * (1 - 1e-9)) {
      ASSERT_FALSE(sat) << raw;
      ASSERT_NEAR(got, want, tol_units + tol_relative * std::fabs(want)) << raw;
    } else if (std::fabs(want) > top * (1 + 1e-9)) {
      ASSERT_TRUE(sat) << raw;
      ASSERT_EQ(got, want > 0 ? top : -top) << raw;  // symmetric: never min()
    }
  }
}
TEST(CountScale, EveryScalarAgainstTheDoubleValue) {
  expect_conversion<double, ptp::Units::counts>(1.0, 1e-9, 1e-15);
  expect_conversion<float, ptp::Units::counts>(1.0, 2e-5, 1.2e-7);
  expect_conversion<Q16, ptp::Units::counts>(1.0, 0x1p-16, 0.0);  // rounded down to 2^-16
  expect_conversion<ptp::q15, ptp::Units::counts>(1.0, 0x1p-15, 0.0);
  expect_conversion<double, ptp::Units::scaled>(0.00124, 1e-12, 1e-15);
  expect_conversion<float, ptp::Units::scaled>(0.00124, 1e-7, 2.5e-7);
  expect_conversion<Q16, ptp::Units::scaled>(0.00124, 0x1p-15, 1e-9);  // two roundings down, M to 2^-30
  expect_conversion<ptp::q15, ptp::Units::scaled>(1.0 / 8192.0, 0x1p-14, 1e-9);
}

// Exact where the value is: Q15.16 of whole counts and of the fraction's top 16 bits.
TEST(CountScale, FixedPointIsExactWhereTheValueIs) {
  ptp::CountScale<Q16, ptp::Units::counts> s;
  bool sat = false;
  EXPECT_EQ(s.to_units(Displacement::from_double(-1234.5), sat), ptp::from_double<Q16>(-1234.5));
  EXPECT_EQ(s.to_units(Displacement::from_double(32767.75), sat), ptp::from_double<Q16>(32767.75));
  EXPECT_FALSE(sat);
  EXPECT_EQ(s.to_units(Displacement::from_double(-32768.0), sat), -Q16::max());  // min(): beyond -max()
  EXPECT_TRUE(sat);
  // the scale refuses what it cannot apply: a count of 2^15 units in Q15.16, a count below 2^-48 of
  // a unit (its value would vanish), and a non-unit scale for Units::counts
  ptp::CountScale<Q16, ptp::Units::scaled> q;
  EXPECT_EQ(q.set_params({.units_per_count = 40000.0}), ptp::Status::out_of_range);
  EXPECT_STREQ(q.last_error().field, "units_per_count");
  EXPECT_EQ(q.set_params({.units_per_count = 1e-16}), ptp::Status::out_of_range);
  EXPECT_EQ(s.set_params({.units_per_count = 0.5}), ptp::Status::invalid_parameter);
  EXPECT_EQ(q.set_params({.units_per_count = std::nan("")}), ptp::Status::not_finite);
}

}  // namespace
