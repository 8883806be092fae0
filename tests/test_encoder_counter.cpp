// SPDX-License-Identifier: MIT
// EncoderCounter: a 16-bit and a 32-bit hardware counter extended without loss over many wraps,
// against the true 64-bit count, from any start.
#include <ptp/axis/encoder_counter.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <random>

namespace {

template <class Raw>
void expect_lossless(std::int64_t start, std::uint32_t max_step, int samples) {
  std::mt19937_64 g(11);
  std::int64_t truth = start;
  ptp::EncoderCounter<Raw> c;
  c.reset(static_cast<Raw>(static_cast<std::uint64_t>(truth)), truth);
  std::int64_t turns_seen = 0;
  const std::int64_t turn = std::int64_t{1} << (8 * sizeof(Raw));
  std::int64_t last_turn = truth / turn;
  // a random walk with a drift: it wraps the register many times, both ways
  for (int k = 0; k < samples; ++k) {
    const auto step =
        static_cast<std::int64_t>(g() % (2u * max_step + 1)) - max_step + (k < samples / 2 ? 3 : -3);
    truth += step;
    const ptp::Position p = c.update(static_cast<Raw>(static_cast<std::uint64_t>(truth)));
    ASSERT_EQ(c.count(), truth) << k;
    ASSERT_EQ(p, ptp::Position::from_counts(truth)) << k;
    if (truth / turn != last_turn) ++turns_seen, last_turn = truth / turn;
  }
  EXPECT_GT(turns_seen, 10);  // the test did cross many wraps
}

TEST(EncoderCounter, SixteenBitsOverManyWraps) {
  expect_lossless<std::uint16_t>(0, 32760, 100000);  // almost half a turn per read
  expect_lossless<std::uint16_t>((std::int64_t{1} << 31) - 100000, 20000, 100000);  // through the int32 wrap
  expect_lossless<std::uint16_t>(-5000000000, 30000, 50000);
}
TEST(EncoderCounter, ThirtyTwoBitsOverManyWraps) {
  expect_lossless<std::uint32_t>(0, 2147483640u, 10000);  // almost half a 32-bit turn per read
  expect_lossless<std::uint32_t>(std::int64_t{1} << 40, 1000000000u, 10000);
}
// Beyond half a turn between two readings the direction is lost: the documented limit.
TEST(EncoderCounter, MoreThanHalfATurnIsReadBackwards) {
  ptp::EncoderCounter<std::uint16_t> c;
  c.reset(0, 0);
  (void)c.update(40000);  // +40000 counts, more than 32768: read as -25536
  EXPECT_EQ(c.count(), 40000 - 65536);
}

}  // namespace
