// SPDX-License-Identifier: MIT
// The log recorder (ptp/runtime/log_ring.hpp), the frames (ptp/runtime/log_frame.hpp) and the host decoder
// (examples/tune/log_decode.hpp): records in, the same records out, and a lost, flipped or merged
// byte costs exactly the frames it touched.
#include <ptp/runtime/log_frame.hpp>
#include <ptp/runtime/log_ring.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "../examples/tune/log_decode.hpp"

namespace {

TEST(LogFrame, Crc16CcittFalse) {
  constexpr std::array<std::uint8_t, 9> check{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  static_assert(ptp::log::crc16(check.data(), check.size()) == 0x29B1u);
  EXPECT_EQ(ptp::log::crc16(check.data(), check.size()), 0x29B1u);
}

TEST(LogRing, FifoAndCountedDrops) {
  ptp::LogRing<std::array<float, 3>, 4> ring;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.push({static_cast<float>(i), 0.f, 0.f}));
  EXPECT_FALSE(ring.push({9.f, 0.f, 0.f}));  // full: the new record is dropped, not an old one
  EXPECT_EQ(ring.dropped(), 1u);
  EXPECT_EQ(ring.size(), 4u);
  std::array<float, 3> r{};
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.pop(r));
    EXPECT_EQ(r[0], static_cast<float>(i));
  }
  EXPECT_FALSE(ring.pop(r));
  for (int i = 0; i < 10; ++i) {  // wraps around
    EXPECT_TRUE(ring.push({static_cast<float>(10 + i), 0.f, 0.f}));
    ASSERT_TRUE(ring.pop(r));
    EXPECT_EQ(r[0], static_cast<float>(10 + i));
  }
}

// A stream as the firmware sends it: the header, then one frame per record (zeros included, so
// COBS has work to do). starts[i]: where frame i begins.
std::vector<std::uint8_t> stream_of(int records, std::vector<std::size_t>& starts) {
  std::vector<std::uint8_t> s;
  std::array<std::uint8_t, ptp::log::max_frame_size(64)> buf{};
  std::uint16_t seq = 0;
  auto add = [&](std::size_t n) {
    EXPECT_GT(n, 0u);
    starts.push_back(s.size());
    s.insert(s.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  };
  add(ptp::log::encode_header(seq++, 1, "t_s,current_A,position_um", buf.data(), buf.size()));
  for (int k = 0; k < records; ++k)
    add(ptp::log::encode_record<3>(
        seq++, 1, {static_cast<float>(k) * 2e-4f, k % 7 == 0 ? 0.0f : 1.5f, -0.25f * static_cast<float>(k)},
        buf.data(), buf.size()));
  return s;
}

TEST(LogFrame, RoundTrip) {
  std::vector<std::size_t> starts;
  const auto s = stream_of(100, starts);
  const tune::DecodedLog log = tune::decode_log(s);
  ASSERT_EQ(log.tables.size(), 1u);
  const auto& t = log.tables[0];
  ASSERT_EQ(t.columns, (std::vector<std::string>{"t_s", "current_A", "position_um"}));
  ASSERT_EQ(t.rows.size(), 100u);
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(t.rows[static_cast<std::size_t>(k)][0], static_cast<double>(static_cast<float>(k) * 2e-4f));
    EXPECT_EQ(t.rows[static_cast<std::size_t>(k)][1], k % 7 == 0 ? 0.0 : 1.5);
    EXPECT_EQ(t.rows[static_cast<std::size_t>(k)][2], static_cast<double>(-0.25f * static_cast<float>(k)));
  }
  EXPECT_EQ(log.frames_ok, 101u);
  EXPECT_EQ(log.frames_bad, 0u);
  EXPECT_EQ(log.frames_missing, 0u);
}

TEST(LogFrame, ALostByteCostsItsFrameOnly) {
  std::vector<std::size_t> starts;
  auto s = stream_of(100, starts);
  s.erase(s.begin() + static_cast<std::ptrdiff_t>(starts[41] + 5));  // inside record 40's frame
  const tune::DecodedLog log = tune::decode_log(s);
  EXPECT_EQ(log.frames_bad, 1u);
  EXPECT_EQ(log.frames_missing, 1u);
  ASSERT_EQ(log.tables.size(), 1u);
  const auto& rows = log.tables[0].rows;
  ASSERT_EQ(rows.size(), 99u);
  EXPECT_EQ(rows[39][2], -0.25 * 39);
  EXPECT_EQ(rows[40][2], -0.25 * 41);  // record 40 is gone, 41 follows
}

// Two experiments in one stream, each with its own table number (fw_board_log: step I is table
// 1, the gain sweep table 2): a record whose width is not its table's is refused; a lost header
// leaves its table without columns (its rows are never filed under another table's, and the
// other tables keep their numbers); a repeated header fills the columns in late.
struct TwoTables {
  std::vector<std::uint8_t> s;
  std::size_t first_header = 0, second_header = 0;
};
TwoTables two_tables(bool repeat_headers) {
  TwoTables t;
  std::array<std::uint8_t, ptp::log::max_frame_size(64)> buf{};
  std::uint16_t seq = 0;
  const auto add = [&](std::size_t n) {
    EXPECT_GT(n, 0u);
    t.s.insert(t.s.end(), buf.begin(), buf.begin() + static_cast<long>(n));
  };
  add(ptp::log::encode_header(seq++, 1, "a,b,c", buf.data(), buf.size()));
  for (int k = 0; k < 5; ++k)
    add(ptp::log::encode_record<3>(seq++, 1, {1.0f * static_cast<float>(k), 2.0f, 3.0f}, buf.data(),
                                   buf.size()));
  add(ptp::log::encode_record<2>(seq++, 1, {1.0f, 2.0f}, buf.data(), buf.size()));  // wrong width
  if (repeat_headers) add(ptp::log::encode_header(seq++, 1, "a,b,c", buf.data(), buf.size()));
  t.second_header = t.s.size();
  add(ptp::log::encode_header(seq++, 2, "kp,pp,run", buf.data(), buf.size()));  // the same width
  for (int k = 0; k < 3; ++k) {
    add(ptp::log::encode_record<3>(seq++, 2, {0.5f, 0.1f, static_cast<float>(k)}, buf.data(), buf.size()));
    if (repeat_headers && k == 0) add(ptp::log::encode_header(seq++, 2, "kp,pp,run", buf.data(), buf.size()));
  }
  return t;
}

TEST(LogFrame, EachTableIsItsNumber) {
  const auto t = two_tables(false);
  const tune::DecodedLog log = tune::decode_log(t.s);
  ASSERT_EQ(log.tables.size(), 2u);
  ASSERT_NE(log.find(1), nullptr);
  ASSERT_NE(log.find(2), nullptr);
  EXPECT_EQ(log.find(3), nullptr);
  EXPECT_EQ(log.find(1)->columns, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(log.find(1)->rows.size(), 5u);
  EXPECT_EQ(log.find(1)->rows_wrong_width, 1u);
  EXPECT_EQ(log.find(2)->columns, (std::vector<std::string>{"kp", "pp", "run"}));
  EXPECT_EQ(log.find(2)->rows.size(), 3u);
  EXPECT_EQ(log.rows_refused(), 1u);
}

TEST(LogFrame, ALostHeaderIsReportedNeverMergedOrRenumbered) {
  auto t = two_tables(false);
  auto second = t.s;
  second.erase(second.begin() + static_cast<long>(t.second_header + 3));  // table 2's header damaged
  const tune::DecodedLog l = tune::decode_log(second);
  EXPECT_EQ(l.frames_bad, 1u);
  ASSERT_EQ(l.tables.size(), 2u);
  EXPECT_EQ(l.find(1)->rows.size(), 5u);  // the same width, yet not merged into table 1
  ASSERT_NE(l.find(2), nullptr);
  EXPECT_TRUE(l.find(2)->header_lost());
  EXPECT_EQ(l.find(2)->rows.size(), 3u);
  EXPECT_EQ(l.rows_refused(), 4u);  // table 1's wrong-width row and table 2's three

  auto first = t.s;
  first.erase(first.begin() + 3);  // table 1's header damaged: table 2 is still table 2
  const tune::DecodedLog f = tune::decode_log(first);
  ASSERT_NE(f.find(1), nullptr);
  EXPECT_TRUE(f.find(1)->header_lost());
  ASSERT_NE(f.find(2), nullptr);
  EXPECT_EQ(f.find(2)->columns, (std::vector<std::string>{"kp", "pp", "run"}));
  EXPECT_EQ(f.find(2)->rows.size(), 3u);
}

TEST(LogFrame, ARepeatedHeaderNamesTheRowsBeforeIt) {
  auto t = two_tables(true);
  t.s.erase(t.s.begin() + static_cast<long>(t.second_header + 3));  // table 2's first header
  const tune::DecodedLog l = tune::decode_log(t.s);
  ASSERT_NE(l.find(2), nullptr);
  EXPECT_FALSE(l.find(2)->header_lost());
  ASSERT_EQ(l.find(2)->rows.size(), 3u);  // the row before the repeat joins the table
  EXPECT_EQ(l.find(2)->rows[0][2], 0.0);
  EXPECT_EQ(l.find(2)->rows[2][2], 2.0);
  EXPECT_EQ(l.find(1)->rows.size(), 5u);  // table 1's repeat is the same header: nothing changes
  EXPECT_EQ(l.find(1)->headers_conflicting, 0u);
}

TEST(LogFrame, TableNumberZeroIsRefused) {
  std::array<std::uint8_t, ptp::log::max_frame_size(64)> buf{};
  EXPECT_EQ(ptp::log::encode_header(0, 0, "a", buf.data(), buf.size()), 0u);
  EXPECT_EQ(ptp::log::encode_record<1>(0, 0, {1.0f}, buf.data(), buf.size()), 0u);
}

TEST(LogFrame, AFlippedBitOrALostDelimiterIsCaught) {
  std::vector<std::size_t> starts;
  auto flipped = stream_of(50, starts);
  flipped[starts[11] + 6] ^= 0x10u;
  const tune::DecodedLog a = tune::decode_log(flipped);
  EXPECT_EQ(a.frames_bad, 1u);
  EXPECT_EQ(a.tables.at(0).rows.size(), 49u);
  auto merged = stream_of(50, starts);
  merged.erase(merged.begin() + static_cast<std::ptrdiff_t>(starts[21] - 1));  // record 19's delimiter
  const tune::DecodedLog b = tune::decode_log(merged);
  EXPECT_EQ(b.frames_bad, 1u);      // records 19 and 20 run into one frame
  EXPECT_EQ(b.frames_missing, 2u);  // both lost
  EXPECT_EQ(b.tables.at(0).rows.size(), 48u);
}

TEST(LogFrame, LongFramesAndLimits) {
  const std::string name(ptp::log::kMaxBody, 'a');  // over 254 non-zero bytes: COBS's 0xFF blocks
  std::array<std::uint8_t, ptp::log::max_frame_size(ptp::log::kMaxBody)> buf{};
  const std::size_t n = ptp::log::encode_header(7, 1, name.c_str(), buf.data(), buf.size());
  ASSERT_GT(n, 0u);
  const tune::DecodedLog log =
      tune::decode_log(std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)));
  ASSERT_EQ(log.tables.size(), 1u);
  ASSERT_EQ(log.tables[0].columns.size(), 1u);
  EXPECT_EQ(log.tables[0].columns[0], name);
  EXPECT_EQ(ptp::log::encode_header(7, 1, name.c_str(), buf.data(), buf.size() - 1), 0u);  // too small
  const std::string too_long(ptp::log::kMaxBody + 1, 'b');
  std::array<std::uint8_t, 400> big{};
  EXPECT_EQ(ptp::log::encode_header(0, 1, too_long.c_str(), big.data(), big.size()), 0u);
}

}  // namespace
