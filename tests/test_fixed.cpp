// SPDX-License-Identifier: MIT
// ptp::fixed against an independent wide-integer reference (__int128 on the host).
//
// The reference implements each documented rule from its mathematical definition
// (floor division of exact rationals), not by re-running the implementation's shifts.
#include <ptp/core/fixed.hpp>
#include <ptp/core/scalar.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace {

__extension__ typedef __int128 i128;

i128 floor_div(i128 n, i128 d) {  // d != 0
  i128 q = n / d;
  if ((n % d != 0) && ((n < 0) != (d < 0))) --q;
  return q;
}
// nearest, ties toward +inf: floor(n/d + 1/2) = floor((2n + d) / 2d) for d > 0
i128 round_half_up(i128 n, i128 d) {
  if (d < 0) {
    n = -n;
    d = -d;
  }
  return floor_div(2 * n + d, 2 * d);
}
// nearest, ties away from zero
i128 round_half_away(i128 n, i128 d) {
  const bool neg = (n < 0) != (d < 0);
  const i128 an = n < 0 ? -n : n;
  const i128 ad = d < 0 ? -d : d;
  const i128 r = floor_div(2 * an + ad, 2 * ad);
  return neg ? -r : r;
}

template <class Fx>
struct Ref {
  using S = typename Fx::storage_type;
  static constexpr int F = Fx::frac_bits;
  static constexpr i128 lo = std::numeric_limits<S>::min();
  static constexpr i128 hi = std::numeric_limits<S>::max();
  static i128 sat(i128 v) { return v < lo ? lo : (v > hi ? hi : v); }
  static i128 add(i128 a, i128 b) { return sat(a + b); }
  static i128 sub(i128 a, i128 b) { return sat(a - b); }
  static i128 mul(i128 a, i128 b) { return sat(round_half_up(a * b, i128{1} << F)); }
  static i128 div(i128 a, i128 b) {
    if (b == 0) return a > 0 ? hi : (a < 0 ? lo : 0);
    return sat(round_half_away(a * (i128{1} << F), b));
  }
  static i128 from_double(double x) {
    if (std::isnan(x)) return 0;
    const long double s = std::ldexp(static_cast<long double>(x), F);
    if (s >= static_cast<long double>(hi)) return hi;
    if (s <= static_cast<long double>(lo)) return lo;
    return static_cast<i128>(std::roundl(s));  // roundl: ties away from zero
  }
};

// Dense sweep of the second operand: every 257th value plus all the corners.
std::vector<std::int32_t> q15_sweep() {
  std::vector<std::int32_t> v;
  for (std::int32_t b = -32768; b <= 32767; b += 257) v.push_back(b);
  for (std::int32_t b : {-32768, -32767, -16384, -2, -1, 0, 1, 2, 16384, 32766, 32767}) v.push_back(b);
  return v;
}

using ptp::q15;

template <class Op, class RefOp>
void exhaustive_q15(Op op, RefOp ref, const char* name) {
  std::size_t bad = 0;
  for (std::int32_t a = -32768; a <= 32767; ++a) {
    for (std::int32_t b : q15_sweep()) {
      const auto got =
          op(q15::from_raw(static_cast<std::int16_t>(a)), q15::from_raw(static_cast<std::int16_t>(b))).raw();
      const auto want = ref(a, b);
      if (i128{got} != want && ++bad <= 5) {
        ADD_FAILURE() << name << " a=" << a << " b=" << b << " got " << got << " want "
                      << static_cast<long long>(want);
      }
    }
  }
  EXPECT_EQ(bad, 0u) << name;
}

TEST(FixedQ15, AddExhaustive) {
  exhaustive_q15([](q15 a, q15 b) { return a + b; }, [](i128 a, i128 b) { return Ref<q15>::add(a, b); },
                 "add");
}
TEST(FixedQ15, SubExhaustive) {
  exhaustive_q15([](q15 a, q15 b) { return a - b; }, [](i128 a, i128 b) { return Ref<q15>::sub(a, b); },
                 "sub");
}
TEST(FixedQ15, MulExhaustive) {
  exhaustive_q15([](q15 a, q15 b) { return a * b; }, [](i128 a, i128 b) { return Ref<q15>::mul(a, b); },
                 "mul");
}
TEST(FixedQ15, DivExhaustive) {
  exhaustive_q15([](q15 a, q15 b) { return a / b; }, [](i128 a, i128 b) { return Ref<q15>::div(a, b); },
                 "div");
}

TEST(FixedQ15, ConvertExhaustive) {
  for (std::int32_t r = -32768; r <= 32767; ++r) {
    const double x = static_cast<double>(r) / 32768.0;
    // Every representable value round-trips exactly.
    ASSERT_EQ(q15(x).raw(), r);
    ASSERT_EQ(q15::from_raw(static_cast<std::int16_t>(r)).to_double(), x);
    // Midpoints (exact ties) round away from zero; just inside a tie rounds to the nearer side.
    const double mid = (static_cast<double>(r) + 0.5) / 32768.0;
    ASSERT_EQ(i128{q15(mid).raw()}, Ref<q15>::from_double(mid)) << r;
    ASSERT_EQ(i128{q15(std::nextafter(mid, -10.0)).raw()}, Ref<q15>::from_double(std::nextafter(mid, -10.0)))
        << r;
    ASSERT_EQ(i128{q15(-mid).raw()}, Ref<q15>::from_double(-mid)) << r;
  }
  EXPECT_EQ(q15(0.5 / 32768.0).raw(), 1);    // tie away from zero
  EXPECT_EQ(q15(-0.5 / 32768.0).raw(), -1);  // tie away from zero
  EXPECT_EQ(q15(1.0).raw(), 32767);          // 1.0 is not representable: saturates
  EXPECT_EQ(q15(-1.0).raw(), -32768);
  EXPECT_EQ(q15(1e300).raw(), 32767);
  EXPECT_EQ(q15(-1e300).raw(), -32768);
  EXPECT_EQ(q15(std::numeric_limits<double>::infinity()).raw(), 32767);
  EXPECT_EQ(q15(-std::numeric_limits<double>::infinity()).raw(), -32768);
  EXPECT_EQ(q15(std::numeric_limits<double>::quiet_NaN()).raw(), 0);
  EXPECT_EQ(q15(0.25f).raw(), 8192);
}

TEST(FixedQ15, NegateAndCorners) {
  EXPECT_EQ((-q15::min()).raw(), 32767);  // -(-1) saturates
  EXPECT_EQ((q15::min() * q15::min()).raw(), 32767);
  EXPECT_EQ((q15::max() + q15::epsilon()).raw(), 32767);
  EXPECT_EQ((q15::min() - q15::epsilon()).raw(), -32768);
  EXPECT_EQ((q15::min() / q15::min()).raw(), 32767);  // min / -1 = +1 saturates
  EXPECT_EQ((q15(0.5) / q15()).raw(), 32767);
  EXPECT_EQ((q15(-0.5) / q15()).raw(), -32768);
  EXPECT_EQ((q15() / q15()).raw(), 0);
}

// ---------------------------------------------------------------------------------------------
// 32-bit (and other) formats: seeded random against the same reference, biased to the limits.
template <class Fx>
class FixedRandom : public ::testing::Test {};
using Formats = ::testing::Types<ptp::q31, ptp::fixed<std::int32_t, 16>, ptp::fixed<std::int32_t, 0>,
                                 ptp::fixed<std::int16_t, 8>, ptp::fixed<std::int32_t, 24>>;
TYPED_TEST_SUITE(FixedRandom, Formats);

template <class Fx>
typename Fx::storage_type draw(std::mt19937_64& g) {
  using S = typename Fx::storage_type;
  constexpr auto lo = std::numeric_limits<S>::min();
  constexpr auto hi = std::numeric_limits<S>::max();
  std::uniform_int_distribution<int> pick(0, 9);
  std::uniform_int_distribution<long long> any(lo, hi);
  std::uniform_int_distribution<long long> small(-1000, 1000);
  switch (pick(g)) {
    case 0:
      return lo;
    case 1:
      return hi;
    case 2:
      return static_cast<S>(lo + std::uniform_int_distribution<int>(0, 3)(g));
    case 3:
      return static_cast<S>(hi - std::uniform_int_distribution<int>(0, 3)(g));
    case 4:
      return static_cast<S>(small(g));
    default:
      return static_cast<S>(any(g));
  }
}

TYPED_TEST(FixedRandom, ArithmeticMatchesReference) {
  using Fx = TypeParam;
  using S = typename Fx::storage_type;
  std::mt19937_64 g(12345);
  std::size_t bad = 0;
  for (int i = 0; i < 400000; ++i) {
    const S a = draw<Fx>(g);
    const S b = draw<Fx>(g);
    const Fx fa = Fx::from_raw(a), fb = Fx::from_raw(b);
    const i128 ra = a, rb = b;
    bad += i128{(fa + fb).raw()} != Ref<Fx>::add(ra, rb);
    bad += i128{(fa - fb).raw()} != Ref<Fx>::sub(ra, rb);
    bad += i128{(fa * fb).raw()} != Ref<Fx>::mul(ra, rb);
    bad += i128{(fa / fb).raw()} != Ref<Fx>::div(ra, rb);
    if (bad != 0) {
      FAIL() << "mismatch at a=" << static_cast<long long>(a) << " b=" << static_cast<long long>(b);
    }
  }
}

TYPED_TEST(FixedRandom, ConversionMatchesReference) {
  using Fx = TypeParam;
  std::mt19937_64 g(777);
  const double range = std::ldexp(1.0, Fx::int_bits);
  std::uniform_real_distribution<double> d(-1.5 * range, 1.5 * range);
  for (int i = 0; i < 200000; ++i) {
    const double x = d(g);
    ASSERT_EQ(i128{Fx(x).raw()}, Ref<Fx>::from_double(x)) << x;
  }
}

TYPED_TEST(FixedRandom, SaturationCorners) {
  using Fx = TypeParam;
  EXPECT_EQ(Fx::max() + Fx::epsilon(), Fx::max());
  EXPECT_EQ(Fx::min() - Fx::epsilon(), Fx::min());
  EXPECT_EQ(-Fx::min(), Fx::max());
  EXPECT_EQ(Fx::max() / Fx(), Fx::max());
  EXPECT_EQ(Fx::min() / Fx(), Fx::min());
  EXPECT_EQ(Fx() / Fx(), Fx());
  // min * min is +2^(2*int_bits) in value: beyond range for every format with int_bits <= digits/2
  EXPECT_EQ(i128{(Fx::min() * Fx::min()).raw()}, Ref<Fx>::mul(i128{Fx::min().raw()}, i128{Fx::min().raw()}));
  // min / -1 (where -1 is representable): +2^int_bits saturates to max
  if constexpr (Fx::int_bits >= 0) {
    const Fx minus_one(-1.0);
    if (minus_one.to_double() == -1.0) {
      EXPECT_EQ(Fx::min() / minus_one, Fx::max());
    }
  }
}

TEST(FixedQ31, Corners) {
  using ptp::q31;
  EXPECT_EQ((q31::min() * q31::min()).raw(), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ((q31::min() / q31(-1.0)).raw(), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ((q31(0.5) * q31(0.5)).raw(), 1 << 29);
  EXPECT_EQ((q31(0.25) / q31(0.5)).raw(), 1 << 30);
  EXPECT_EQ(q31(-1.0).raw(), std::numeric_limits<std::int32_t>::min());
}

TEST(FixedConstexpr, UsableAtCompileTime) {
  using Q16 = ptp::fixed<std::int32_t, 16>;
  constexpr Q16 a(1.5), b(-2.25);
  static_assert((a * b).raw() == static_cast<std::int32_t>(-3.375 * 65536));
  static_assert((a + b).to_double() == -0.75);
  static_assert((b / a).to_double() == -1.5);
  static_assert(a > b);
  SUCCEED();
}

// ---------------------------------------------------------------------------------------------
TEST(FixedAccumulator, ExactSumThenOneRounding) {
  using Q16 = ptp::fixed<std::int32_t, 16>;
  std::mt19937_64 g(99);
  std::uniform_int_distribution<std::int32_t> d(-(1 << 20), 1 << 20);
  for (int trial = 0; trial < 2000; ++trial) {
    ptp::fixed_accumulator<std::int32_t, 16> acc;
    i128 exact = 0;
    for (int k = 0; k < 16; ++k) {
      const auto a = d(g), b = d(g);
      acc.mac(Q16::from_raw(a), Q16::from_raw(b));
      exact += i128{a} * b;
    }
    ASSERT_EQ(i128{acc.value().raw()}, Ref<Q16>::sat(round_half_up(exact, i128{1} << 16)));
  }
}

TEST(FixedAccumulator, Q15SumOfFullScaleProductsIsExact) {
  ptp::fixed_accumulator<std::int16_t, 15> acc;
  for (int k = 0; k < 1000; ++k) acc.mac(q15::min(), q15::min());  // 1000 * (+1.0)
  EXPECT_EQ(acc.value(), q15::max());                              // saturates once, at the end
  for (int k = 0; k < 1000; ++k) acc.mac(q15::min(), q15::max());  // back to ~ +0.03
  EXPECT_EQ(i128{acc.value().raw()},
            round_half_up(i128{1000} * 32768 * 32768 - i128{1000} * 32768 * 32767, 32768));
}

TEST(FixedAccumulator, SaturatesInsteadOfWrapping) {
  ptp::fixed_accumulator<std::int32_t, 31> acc;
  for (int k = 0; k < 10; ++k) acc.mac(ptp::q31::min(), ptp::q31::min());  // each +2^62
  EXPECT_EQ(acc.raw, std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(acc.value(), ptp::q31::max());
  ptp::fixed_accumulator<std::int32_t, 31> neg;
  for (int k = 0; k < 10; ++k) neg.mac(ptp::q31::min(), ptp::q31::max());
  EXPECT_EQ(neg.raw, std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(neg.value(), ptp::q31::min());
  neg.add(ptp::q31::min());  // still saturated, no wrap
  EXPECT_EQ(neg.raw, std::numeric_limits<std::int64_t>::min());
}

}  // namespace

// The narrow register (int32 for Q15, unchecked int64 for Q15.16) gives the wide register's
// result exactly whenever fits(sum |w.raw|) holds, and fits() is tight: one more unit of l1
// would allow an overflow with full-scale inputs.
namespace {
template <class T, std::size_t N>
void expect_narrow_equals_wide(const std::array<T, N>& w, const std::array<T, N>& x) {
  typename ptp::scalar_traits<T>::narrow_accumulator n;
  ptp::Accumulator<T> a;
  for (std::size_t i = 0; i < N; ++i) {
    n.mac(w[i], x[i]);
    a.mac(w[i], x[i]);
  }
  EXPECT_EQ(n.value().raw(), a.value().raw());
}
}  // namespace

TEST(FixedNarrowAccumulator, FitsIsTheExactBound) {
  using N15 = ptp::fixed_narrow_accumulator<std::int16_t, 15>;
  // l1 * 2^15 + 2^14 <= 2^31 - 1  <=>  l1 <= 65535
  EXPECT_TRUE(N15::fits(65535));
  EXPECT_FALSE(N15::fits(65536));
  using N16 = ptp::fixed_narrow_accumulator<std::int32_t, 16>;
  EXPECT_TRUE(N16::fits((std::uint64_t{1} << 32) - 1));
  EXPECT_FALSE(N16::fits(std::uint64_t{1} << 32));
}

TEST(FixedNarrowAccumulator, SameResultAsTheWideOneAtTheBound) {
  using Q15 = ptp::q15;
  // two taps with sum |raw| = 65535 (the bound) against the worst inputs, both signs
  const std::array<Q15, 2> w{Q15::from_raw(32767), Q15::from_raw(32767)};        // sum |raw| = 65534
  const std::array<Q15, 2> w_edge{Q15::from_raw(32767), Q15::from_raw(-32768)};  // sum |raw| = 65535
  ASSERT_TRUE(ptp::narrow_fits<Q15>(ptp::raw_l1(w_edge)));
  for (std::int16_t xr : {std::int16_t{-32768}, std::int16_t{32767}, std::int16_t{-1}, std::int16_t{1}}) {
    const std::array<Q15, 2> x{Q15::from_raw(xr), Q15::from_raw(static_cast<std::int16_t>(-xr - 1))};
    expect_narrow_equals_wide(w, x);
    expect_narrow_equals_wide(w_edge, x);
    const std::array<Q15, 2> same{Q15::from_raw(xr), Q15::from_raw(xr)};
    expect_narrow_equals_wide(w_edge, same);
  }
  using Q16 = ptp::fixed<std::int32_t, 16>;
  const std::array<Q16, 3> w16{Q16::from_raw(std::numeric_limits<std::int32_t>::max()),
                               Q16::from_raw(std::numeric_limits<std::int32_t>::min() + 20000),
                               Q16::from_raw(12345)};
  ASSERT_TRUE(ptp::narrow_fits<Q16>(ptp::raw_l1(w16)));
  const std::array<Q16, 3> x16{Q16::from_raw(std::numeric_limits<std::int32_t>::min()),
                               Q16::from_raw(std::numeric_limits<std::int32_t>::max()), Q16::from_raw(-7)};
  expect_narrow_equals_wide(w16, x16);
}

TEST(FixedNarrowAccumulator, FirFallsBackToTheWideSumWhenTheBoundFails) {
  // sum |c| = 3.5 > 2 in Q15: the int32 sum could wrap; the FIR must saturate instead
  using Q15 = ptp::q15;
  ptp::FirIncrement<Q15, 4, 0> fir;
  ASSERT_TRUE(ptp::is_ok(fir.set_params({.c = {0.9, 0.9, 0.9, 0.8}})));
  ptp::LookaheadQueue<Q15, 5, 0> q;
  double x = 0.0;
  for (int i = 0; i < 4; ++i) (void)q.push(ptp::Position::from_double(x += 0.999));  // increments 0.999
  EXPECT_EQ(fir.step(q).raw(), Q15::max().raw());  // 3.5 saturates to max, no wrap to a negative
  for (int i = 0; i < 4; ++i) (void)q.push(ptp::Position::from_double(x -= 0.999));
  EXPECT_EQ(fir.step(q).raw(), Q15::min().raw());
}

// The ARMv6-M multiply (four 16 x 16 products) against the 64-bit product, corners and random.
TEST(FixedMulWide, HalvesEqualTheLongMultiply) {
  const std::int32_t lo = std::numeric_limits<std::int32_t>::min(),
                     hi = std::numeric_limits<std::int32_t>::max();
  const std::int32_t corners[] = {lo, lo + 1, lo + 65535, -65537, -65536,     -65535, -1, 0,
                                  1,  65535,  65536,      65537,  hi - 65535, hi - 1, hi};
  for (std::int32_t a : corners)
    for (std::int32_t b : corners)
      ASSERT_EQ(ptp::detail::mul_wide_halves(a, b), std::int64_t{a} * b) << a << " " << b;
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::int32_t> u(lo, hi);
  for (int i = 0; i < 200000; ++i) {
    const std::int32_t a = u(rng), b = u(rng);
    ASSERT_EQ(ptp::detail::mul_wide_halves(a, b), std::int64_t{a} * b) << a << " " << b;
  }
  static_assert(ptp::detail::mul_wide_halves(-3, 5) == -15);
}

// --- interoperation ----------------------------------------------------------------------------
namespace interop {

using Q16 = ptp::fixed<std::int32_t, 16>;
using ptp::q31;

TEST(FixedLimits, DescribeTheFormat) {
  using L = std::numeric_limits<q15>;
  static_assert(L::is_specialized && L::is_signed && L::is_exact && L::is_bounded);
  static_assert(!L::is_integer && !L::is_modulo && !L::has_infinity && !L::has_quiet_NaN);
  static_assert(L::radix == 2 && L::digits == 15);
  EXPECT_EQ(L::max(), q15::max());
  EXPECT_EQ(L::min(), q15::min());
  EXPECT_EQ(L::lowest(), q15::min());
  EXPECT_EQ(L::epsilon().raw(), 1);
  EXPECT_EQ(std::numeric_limits<Q16>::max().to_double(), 32768.0 - 1.0 / 65536.0);
  EXPECT_EQ(std::numeric_limits<Q16>::digits, 31);
}

// Against the reference: exact when gaining fractional bits (every Q15 value), rounded to
// nearest with ties toward +inf when losing them (1.3 M Q15.16 raw values over the whole range;
// every odd one is a tie when one fractional bit goes), saturated to the target's range.
TEST(FixedCast, Q15ToQ31AndBackIsExactForEveryValue) {
  for (std::int32_t a = -32768; a <= 32767; ++a) {
    const q15 x = q15::from_raw(static_cast<std::int16_t>(a));
    const q31 y = ptp::fixed_cast<q31>(x);
    ASSERT_EQ(std::int64_t{y.raw()}, std::int64_t{a} * 65536) << a;
    ASSERT_EQ(ptp::fixed_cast<q15>(y), x) << a;
  }
}
TEST(FixedCast, NarrowingRoundsTiesUpAndSaturates) {
  std::size_t bad = 0;
  for (std::int64_t r = -(std::int64_t{1} << 31); r < (std::int64_t{1} << 31); r += 9973) {
    for (std::int64_t d : {0, 1, 2}) {  // 2 lands next to a tie for most steps
      const std::int64_t raw = std::clamp<std::int64_t>(r + d, INT32_MIN, INT32_MAX);
      const Q16 x = Q16::from_raw(static_cast<std::int32_t>(raw));
      const auto got = ptp::fixed_cast<q15>(x).raw();  // 16 -> 15 fractional bits: shift by 1
      const i128 want = Ref<q15>::sat(round_half_up(raw, 2));
      if (i128{got} != want && ++bad <= 5) ADD_FAILURE() << raw << ": " << got;
    }
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(ptp::fixed_cast<q15>(Q16::from_raw(1)).raw(), 1);   // +0.5 LSB -> up
  EXPECT_EQ(ptp::fixed_cast<q15>(Q16::from_raw(-1)).raw(), 0);  // -0.5 LSB -> up (toward +inf)
  EXPECT_EQ(ptp::fixed_cast<q15>(Q16(3.0)), q15::max());        // beyond [-1, 1): saturates
  EXPECT_EQ(ptp::fixed_cast<q15>(Q16(-3.0)), q15::min());
  EXPECT_EQ(ptp::fixed_cast<Q16>(q31::from_raw(INT32_MIN)).to_double(), -1.0);  // Q31 -> Q15.16
  EXPECT_EQ(ptp::fixed_cast<q31>(Q16(0.75)).to_double(), 0.75);
  static_assert(ptp::fixed_cast<q31>(q15(0.5)).raw() == (1 << 30));  // constexpr
}

// A CMSIS-style q15_t buffer (int16_t) read and written through the view: no copy, the raw
// integers themselves change.
TEST(FixedSpan, ReadsAndWritesARawBuffer) {
  std::array<std::int16_t, 4> q15_t_buffer{16384, -16384, 0, 32767};
  const ptp::fixed_span<q15> v{std::span<std::int16_t>(q15_t_buffer)};
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(static_cast<q15>(v[0]).to_double(), 0.5);
  EXPECT_EQ(static_cast<q15>(v[1]).to_double(), -0.5);
  v[2] = static_cast<q15>(v[0]) * static_cast<q15>(v[1]);  // -0.25
  EXPECT_EQ(q15_t_buffer[2], -8192);
  v[0] = v[3];
  EXPECT_EQ(q15_t_buffer[0], 32767);
  EXPECT_EQ(v.raw().data(), q15_t_buffer.data());
  const std::array<std::int32_t, 2> q31_t_buffer{INT32_MIN, 1 << 30};
  const ptp::fixed_span<q31, const std::int32_t> r{std::span<const std::int32_t>(q31_t_buffer)};
  EXPECT_EQ(static_cast<q31>(r[0]).to_double(), -1.0);
  EXPECT_EQ(static_cast<q31>(r[1]).to_double(), 0.5);
  static_assert(!std::is_assignable_v<decltype(r[0]), q31>);  // a const view cannot write
}

// Without PTP_FIXED_COUNT_SATURATION (this binary): nothing is counted
// (tests/test_fixed_saturation_count.cpp is built with it).
TEST(FixedSaturationCount, OffByDefault) {
  static_assert(!ptp::fixed_saturation_counting);
  const q15 x = q15::max() + q15::max();
  EXPECT_EQ(x, q15::max());
  EXPECT_EQ(ptp::fixed_saturation_count(), 0u);
}

}  // namespace interop
