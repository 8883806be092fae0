// SPDX-License-Identifier: MIT
#include <ptp/core/ring_buffer.hpp>
#include <ptp/detail/mirrored_ring.hpp>
#include <ptp/detail/shift_line.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "alloc_guard.hpp"

namespace {

TEST(RingBuffer, EmptyAndFull) {
  ptp::RingBuffer<int, 3> rb;
  EXPECT_TRUE(rb.empty());
  EXPECT_FALSE(rb.full());
  EXPECT_EQ(rb.capacity(), 3u);
  EXPECT_EQ(rb.newest(), 0);  // empty reads give T{}
  EXPECT_EQ(rb.from_oldest(5), 0);
  int out = -1;
  EXPECT_FALSE(rb.pop(out));
  EXPECT_EQ(out, -1);
  EXPECT_TRUE(rb.push(1));
  EXPECT_TRUE(rb.push(2));
  EXPECT_TRUE(rb.push(3));
  EXPECT_TRUE(rb.full());
  EXPECT_FALSE(rb.push(4));  // refused, unchanged
  EXPECT_EQ(rb.newest(), 3);
  EXPECT_EQ(rb.oldest(), 1);
}

TEST(RingBuffer, WrapAroundKeepsOrder) {
  ptp::RingBuffer<int, 4> rb;
  for (int i = 0; i < 11; ++i) rb.push_overwrite(i);  // wraps twice and a bit
  ASSERT_EQ(rb.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(rb.from_oldest(i), 7 + static_cast<int>(i));
    EXPECT_EQ(rb.from_newest(i), 10 - static_cast<int>(i));
  }
  int out = 0;
  ASSERT_TRUE(rb.pop(out));
  EXPECT_EQ(out, 7);
  ASSERT_TRUE(rb.push(11));  // room again, appended after 10
  EXPECT_EQ(rb.newest(), 11);
  EXPECT_EQ(rb.oldest(), 8);
  // FIFO through many wraps
  ptp::RingBuffer<int, 3> q;
  int next_in = 0, next_out = 0;
  for (int step = 0; step < 100; ++step) {
    while (q.push(next_in)) ++next_in;
    int v = 0;
    ASSERT_TRUE(q.pop(v));
    EXPECT_EQ(v, next_out++);
  }
}

TEST(RingBuffer, OutOfRangeIndexClampsAndIsReported) {
  ptp::RingBuffer<int, 5> rb;
  rb.push(10);
  rb.push(20);
  rb.push(30);
  EXPECT_TRUE(rb.valid_index(2));
  EXPECT_FALSE(rb.valid_index(3));
  EXPECT_EQ(rb.from_oldest(99), 30);  // holds the last valid element
  EXPECT_EQ(rb.from_newest(99), 10);
  rb.ref_from_oldest(1) = 21;
  EXPECT_EQ(rb.from_oldest(1), 21);
  rb.clear();
  rb.ref_from_oldest(0) = 5;  // scratch: not part of the contents
  EXPECT_TRUE(rb.empty());
  EXPECT_EQ(rb.newest(), 0);
}

TEST(RingBuffer, FillMakesDelayLineAtRest) {
  ptp::RingBuffer<double, 7> rb;
  rb.fill(2.5);
  EXPECT_TRUE(rb.full());
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(rb.from_newest(i), 2.5);
  rb.push_overwrite(1.0);
  EXPECT_EQ(rb.newest(), 1.0);
  EXPECT_EQ(rb.from_newest(6), 2.5);
}

TEST(RingBuffer, NoAllocation) {
  ptp::RingBuffer<float, 64> rb;
  const auto n = ptp::test::count_allocations([&] {
    for (int i = 0; i < 1000; ++i) rb.push_overwrite(static_cast<float>(i));
    float v = 0;
    while (rb.pop(v)) {
    }
  });
  EXPECT_EQ(n, 0u);
}

TEST(MirroredRing, WindowsAreContiguousThroughWraps) {
  ptp::MirroredRing<int, 4> r;
  r.fill(0);
  for (int i = 1; i <= 11; ++i) {
    r.push(i);
    const int* w = r.window();  // oldest first, contiguous: no wrap inside a window
    for (int k = 0; k < 4; ++k) EXPECT_EQ(w[k], std::max(0, i - 3 + k)) << i;
    EXPECT_EQ(r.newest(), i);
    EXPECT_EQ(r.from_oldest(99), i);  // clamped to the newest
  }
}

// The two delay lines LookaheadQueue chooses between are interchangeable: the same window,
// newest and clamped reads after every push, at every capacity tried (1 has no moves at all).
// int16_t elements take the ShiftLine's word-move path (an odd count of halfwords leaves one to
// move alone), int the element-wise one.
template <class E, std::size_t N>
void expect_lines_agree() {
  ptp::MirroredRing<E, N> ring;
  ptp::ShiftLine<E, N> line;
  ring.fill(E{-1});
  line.fill(E{-1});
  for (int k = 1; k <= 3 * static_cast<int>(N) + 2; ++k) {
    const auto i = static_cast<E>(k * 1000 + 7);
    ring.push(i);
    line.push(i);
    for (std::size_t j = 0; j < N; ++j) ASSERT_EQ(line.window()[j], ring.window()[j]) << N << " " << i;
    EXPECT_EQ(line.newest(), i);
    EXPECT_EQ(line.from_oldest(N + 5), ring.from_oldest(N + 5));
  }
}
TEST(ShiftLine, MatchesTheMirroredRingAfterEveryPush) {
  expect_lines_agree<int, 1>();
  expect_lines_agree<int, 2>();
  expect_lines_agree<int, 7>();
  expect_lines_agree<int, 18>();
  expect_lines_agree<std::int16_t, 1>();
  expect_lines_agree<std::int16_t, 2>();
  expect_lines_agree<std::int16_t, 3>();
  expect_lines_agree<std::int16_t, 7>();
  expect_lines_agree<std::int16_t, 8>();
}

static_assert(
    [] {
      ptp::RingBuffer<int, 2> rb;
      rb.push_overwrite(1);
      rb.push_overwrite(2);
      rb.push_overwrite(3);
      return rb.oldest() == 2 && rb.newest() == 3;
    }(),
    "RingBuffer is usable in constant expressions");

}  // namespace
