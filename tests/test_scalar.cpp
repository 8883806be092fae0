// SPDX-License-Identifier: MIT
#include <ptp/core/dot.hpp>
#include <ptp/core/scalar.hpp>

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;

template <class T>
class ScalarTraits : public ::testing::Test {};
using Types = ::testing::Types<float, double, Q16, ptp::q15, ptp::q31>;
TYPED_TEST_SUITE(ScalarTraits, Types);

static_assert(ptp::Scalar<float> && ptp::Scalar<double> && ptp::Scalar<Q16> && ptp::Scalar<ptp::q15>);
static_assert(!ptp::Scalar<int>, "plain integers are not ptp scalars (no defined scaling)");

TYPED_TEST(ScalarTraits, HelpersBehaveAlike) {
  using T = TypeParam;
  const T a = ptp::from_double<T>(0.25), b = ptp::from_double<T>(-0.5);
  EXPECT_NEAR(ptp::to_double(a), 0.25, 1e-9);
  EXPECT_EQ(ptp::abs(b), ptp::from_double<T>(0.5));
  EXPECT_EQ(ptp::min(a, b), b);
  EXPECT_EQ(ptp::max(a, b), a);
  EXPECT_EQ(ptp::clamp(ptp::from_double<T>(0.9), b, a), a);
  EXPECT_EQ(ptp::clamp(ptp::from_double<T>(-0.9), b, a), b);
  EXPECT_EQ(ptp::saturate(ptp::from_double<T>(-0.9), a), -a);
  EXPECT_EQ(ptp::sat_unit(ptp::from_double<T>(0.3)), ptp::from_double<T>(0.3));
  EXPECT_TRUE(ptp::is_finite(a));
  EXPECT_EQ(ptp::zero<T>(), ptp::from_double<T>(0.0));
  // Accumulator: sum of products, then one conversion
  ptp::Accumulator<T> acc;
  acc.mac(a, b);
  acc.mac(a, a);
  EXPECT_NEAR(ptp::to_double(acc.value()), -0.125 + 0.0625, 1e-6);
}

TEST(ScalarTraitsFloat, NonFiniteDetectedAndClampedSafely) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(ptp::is_finite(nan));
  EXPECT_FALSE(ptp::is_finite(inf));
  EXPECT_FALSE(ptp::is_finite(-inf));
  EXPECT_FALSE(ptp::is_finite(static_cast<float>(inf)));
  EXPECT_EQ(ptp::clamp(nan, -1.0, 1.0), -1.0);  // NaN cannot slip through a limit
  EXPECT_EQ(ptp::safe_input(nan), 0.0);         // a signal that is not a number counts as absent
  EXPECT_EQ(ptp::safe_input(-inf), -ptp::safe_limit<double>());
  EXPECT_EQ(ptp::from_double<float>(1e300), std::numeric_limits<float>::max());
  EXPECT_EQ(ptp::from_double<float>(-1e300), std::numeric_limits<float>::lowest());
}

TEST(ScalarTraitsFloat, BitPatternTestsAgreeWithTheFloatCompare) {
  // safe_input and abs_below_one compare float bit patterns as integers: they must give exactly
  // what |v| <= 2^40 and |v| < 1 give, NaN and both zeros included.
  const float lim = ptp::safe_limit<float>();
  ASSERT_EQ(lim, std::ldexp(1.0f, 40));
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> probes{0.0f,
                            -0.0f,
                            1.0f,
                            -1.0f,
                            std::nextafter(1.0f, 0.0f),
                            std::nextafter(1.0f, 2.0f),
                            lim,
                            -lim,
                            std::nextafter(lim, 0.0f),
                            std::nextafter(lim, inf),
                            inf,
                            -inf,
                            nan,
                            -nan,
                            std::numeric_limits<float>::denorm_min(),
                            std::numeric_limits<float>::max()};
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::uint32_t> bits;
  for (int i = 0; i < 200000; ++i) probes.push_back(std::bit_cast<float>(bits(rng)));
  for (const float v : probes) {
    const float want = std::fabs(v) <= lim ? v : (v > 0.0f ? lim : (v < 0.0f ? -lim : 0.0f));
    ASSERT_EQ(std::bit_cast<std::uint32_t>(ptp::safe_input(v)), std::bit_cast<std::uint32_t>(want)) << v;
    ASSERT_EQ(ptp::abs_below_one(v), std::fabs(v) < 1.0f) << v;
    ASSERT_EQ(ptp::abs_below_one(static_cast<double>(v)), std::fabs(v) < 1.0f) << v;
  }
}

TEST(ScalarTraitsFixed, OneOfPureFractionSaturates) {
  EXPECT_EQ(ptp::one<ptp::q15>(), ptp::q15::max());
  EXPECT_EQ(ptp::one<Q16>().raw(), 65536);
  EXPECT_EQ(ptp::abs(ptp::q15::min()), ptp::q15::max());
}

}  // namespace

// The NCT lookup's two helpers: the split of a non-negative value and the product with a
// fraction (|frac| < 1, also the SMC's), which for Q15.16 takes two 32-bit multiplies instead of a 64-bit
// product; both must give the plain arithmetic's bits for every d (the extremes too) and every fraction.
template <class F>
void expect_fraction_products_exact(std::uint64_t seed) {
  using S = typename F::storage_type;
  using Tr = ptp::scalar_traits<F>;
  std::mt19937_64 g(seed);
  std::uniform_int_distribution<long long> any(std::numeric_limits<S>::min(), std::numeric_limits<S>::max());
  std::uniform_int_distribution<long long> fraction(-(1LL << F::frac_bits) + 1, (1LL << F::frac_bits) - 1);
  const std::array<long long, 6> corners{
      std::numeric_limits<S>::min(), std::numeric_limits<S>::min() + 1, -1, 0, 1,
      std::numeric_limits<S>::max()};
  const std::array<long long, 6> frac_corners{
      0, 1, (1LL << F::frac_bits) - 1, -1, -(1LL << F::frac_bits) + 1, -(1LL << (F::frac_bits - 1))};
  auto check = [](long long d, long long f) {
    const F a = F::from_raw(static_cast<S>(d)), b = F::from_raw(static_cast<S>(f));
    ASSERT_EQ(Tr::mul_fraction(a, b).raw(), (a * b).raw()) << "d " << d << " frac " << f;
  };
  for (long long d : corners)
    for (long long f : frac_corners) check(d, f);
  for (int n = 0; n < 200000; ++n) check(any(g), fraction(g));
  std::uniform_int_distribution<long long> non_negative(0, std::numeric_limits<S>::max());
  for (int n = 0; n < 10000; ++n) {
    const F v = F::from_raw(static_cast<S>(non_negative(g)));
    const ptp::index_split<F> s = Tr::split_nonneg(v);
    ASSERT_EQ(s.index, static_cast<std::int32_t>(v.raw() >> F::frac_bits));
    ASSERT_GE(s.frac.raw(), 0);
    ASSERT_EQ((Tr::from_int(s.index) + s.frac).raw(), v.raw());
  }
}
TEST(ScalarTraitsFixed, FractionProductAndSplitAreExact) {
  expect_fraction_products_exact<Q16>(1);
  expect_fraction_products_exact<ptp::fixed<std::int32_t, 12>>(2);
  expect_fraction_products_exact<ptp::fixed<std::int32_t, 24>>(3);  // the plain product
  expect_fraction_products_exact<ptp::q15>(4);
}
TEST(ScalarTraitsFloat, SplitGivesFloorAndFraction) {
  for (float v : {0.0f, 0.25f, 1.0f, 254.999f, 255.0f}) {
    const auto s = ptp::scalar_traits<float>::split_nonneg(v);
    EXPECT_EQ(s.index, static_cast<std::int32_t>(std::floor(v)));
    EXPECT_EQ(s.frac, v - std::floor(v));
  }
}

// The ARMv6-M narrow dot product (three sums of 16 x 16 products, combined modulo 2^64) against
// the narrow register's plain sum of 64-bit products: random Q15.16 taps and inputs with the
// extremes mixed in, for short sums and for sums cut into groups (more than halves_group taps);
// unrolled (-O2) and looped (-Os), odd and even tap counts.
struct RawSum {  // the register's sum before rounding
  std::int64_t raw{0};
  [[nodiscard]] constexpr std::int64_t value() const { return raw; }
};
template <std::size_t N>
void expect_halves_equal_the_plain_sum(std::mt19937& rng) {
  using Q = ptp::fixed<std::int32_t, 16>;
  using Narrow = ptp::scalar_traits<Q>::narrow_accumulator;
  std::uniform_int_distribution<std::int32_t> any(std::numeric_limits<std::int32_t>::min(),
                                                  std::numeric_limits<std::int32_t>::max());
  std::uniform_int_distribution<std::int32_t> weight(-(64 << 16), 64 << 16);  // |w| <= 64: fits
  std::uniform_int_distribution<int> pick(0, 7);
  for (int trial = 0; trial < 2000; ++trial) {
    std::array<Q, N> w{}, x{};
    for (std::size_t i = 0; i < N; ++i) {
      const int p = pick(rng);
      w[i] = Q::from_raw(p == 0 ? -(64 << 16) : weight(rng));
      x[i] = Q::from_raw(p == 1   ? std::numeric_limits<std::int32_t>::min()
                         : p == 2 ? std::numeric_limits<std::int32_t>::max()
                                  : any(rng));
    }
    ASSERT_TRUE(ptp::narrow_fits<Q>(ptp::raw_l1(w)));
    std::int64_t exact = 0;  // |sum| <= 64 taps * 2^22 * 2^31 = 2^59
    for (std::size_t i = 0; i < N; ++i) exact += std::int64_t{w[i].raw()} * x[i].raw();
    ASSERT_EQ(ptp::detail::dot_halves<RawSum>(w.data(), x.data(), std::make_index_sequence<N>{}), exact)
        << "taps " << N << ", trial " << trial;
    const Q plain = ptp::detail::dot_in<Narrow>(w.data(), x.data(), std::make_index_sequence<N>{});
    const Q halves = ptp::detail::dot_halves<Narrow>(w.data(), x.data(), std::make_index_sequence<N>{});
    ASSERT_EQ(halves.raw(), plain.raw()) << "taps " << N << ", trial " << trial;
    // the size-lean build's loop (-Os): the same sums
    ASSERT_EQ((ptp::detail::dot_halves_looped<RawSum, N>(w.data(), x.data())), exact) << "taps " << N;
    ASSERT_EQ((ptp::detail::dot_halves_looped<Narrow, N>(w.data(), x.data())).raw(), plain.raw())
        << "taps " << N;
    using Wide = ptp::Accumulator<Q>;  // and the wide register's loop: the unrolled sum's result
    ASSERT_EQ((ptp::detail::dot_looped<Wide, N>(w.data(), x.data())).raw(),
              (ptp::detail::dot_in<Wide>(w.data(), x.data(), std::make_index_sequence<N>{})).raw())
        << "taps " << N;
  }
}
TEST(ScalarDot, HalvesEqualThePlainSum) {
  std::mt19937 rng(11);
  expect_halves_equal_the_plain_sum<1>(rng);
  expect_halves_equal_the_plain_sum<7>(rng);
  expect_halves_equal_the_plain_sum<ptp::detail::halves_group>(rng);
  expect_halves_equal_the_plain_sum<ptp::detail::halves_group + 1>(rng);
  expect_halves_equal_the_plain_sum<19>(rng);
  expect_halves_equal_the_plain_sum<64>(rng);
  // constant evaluation takes the same arithmetic (no asm): -1.5 * 2 + 0.25 * -4 = -4
  using Q = ptp::fixed<std::int32_t, 16>;
  using Narrow = ptp::scalar_traits<Q>::narrow_accumulator;
  constexpr std::array<Q, 9> w{Q::from_raw(-3 << 15), Q::from_raw(1 << 14)};
  constexpr std::array<Q, 9> x{Q::from_raw(2 << 16), Q::from_raw(-4 << 16)};
  static_assert(ptp::detail::dot_halves<Narrow>(w.data(), x.data(), std::make_index_sequence<9>{}).raw() ==
                (-4 << 16));
  static_assert(ptp::detail::dot_halves_looped<Narrow, 9>(w.data(), x.data()).raw() == (-4 << 16));
}
