// SPDX-License-Identifier: MIT
// Host side of ptp/log_frame.hpp: split a captured byte stream at the 0x00 delimiters, undo
// COBS, check the CRC and the sequence numbers, and collect the header's columns and the
// records. A frame damaged by a lost or flipped byte is rejected and counted; the stream goes on
// at the next delimiter. Every header frame starts a new table (a board may log several
// experiments one after the other, each with its own columns). Used by `ptp_tune decode`.
#pragma once

#include <ptp/log_frame.hpp>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace tune {

struct LogTable {
  std::vector<std::string> columns;       // from its header frame
  std::vector<std::vector<double>> rows;  // one per data frame, in order
};
struct DecodedLog {
  std::vector<LogTable> tables;  // one per header frame, in the order they arrived
  std::size_t frames_ok = 0, frames_bad = 0, frames_missing = 0;  // bad: COBS or CRC; missing: seq gaps
  std::size_t rows_wrong_width = 0;    // data frames whose width is not their header's
  std::size_t rows_before_header = 0;  // data frames before any header (the header was lost)
};

/// COBS-decode one frame (without its delimiter); false when malformed.
inline bool cobs_decode(const std::vector<std::uint8_t>& in, std::vector<std::uint8_t>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < in.size()) {
    const std::uint8_t code = in[i++];
    if (code == 0) return false;
    for (std::uint8_t k = 1; k < code; ++k) {
      if (i >= in.size()) return false;
      if (in[i] == 0) return false;
      out.push_back(in[i++]);
    }
    if (code != 0xFF && i < in.size()) out.push_back(0);
  }
  return true;
}

inline DecodedLog decode_log(const std::vector<std::uint8_t>& stream) {
  DecodedLog log;
  std::vector<std::uint8_t> frame, raw;
  bool have_seq = false;
  std::uint16_t next_seq = 0;
  auto finish = [&]() {
    if (frame.empty()) return;  // two delimiters in a row, or the stream's start
    if (!cobs_decode(frame, raw) || raw.size() < 5) {
      ++log.frames_bad;
      return;
    }
    const std::size_t n = raw.size() - 2;
    const auto crc = static_cast<std::uint16_t>(raw[n] | (raw[n + 1] << 8));
    if (ptp::log::crc16(raw.data(), n) != crc) {
      ++log.frames_bad;
      return;
    }
    const auto seq = static_cast<std::uint16_t>(raw[1] | (raw[2] << 8));
    if (have_seq && seq != next_seq) log.frames_missing += static_cast<std::uint16_t>(seq - next_seq);
    have_seq = true;
    next_seq = static_cast<std::uint16_t>(seq + 1);
    ++log.frames_ok;
    const std::uint8_t* body = raw.data() + 3;
    const std::size_t len = n - 3;
    if (raw[0] == ptp::log::kHeader) {
      auto& columns = log.tables.emplace_back().columns;
      std::string name;
      for (std::size_t i = 0; i <= len; ++i) {
        if (i == len || body[i] == ',') {
          columns.push_back(name);
          name.clear();
        } else {
          name.push_back(static_cast<char>(body[i]));
        }
      }
    } else if (raw[0] == ptp::log::kData) {
      if (log.tables.empty()) {
        ++log.rows_before_header;
        return;
      }
      if (len % 4 != 0 || len / 4 != log.tables.back().columns.size()) {
        ++log.rows_wrong_width;
        return;
      }
      std::vector<double> row(len / 4);
      for (std::size_t k = 0; k < row.size(); ++k) {
        float f = 0;
        std::memcpy(&f, body + 4 * k, 4);
        row[k] = static_cast<double>(f);
      }
      log.tables.back().rows.push_back(std::move(row));
    }
  };
  for (const std::uint8_t b : stream) {
    if (b == 0) {
      finish();
      frame.clear();
    } else {
      frame.push_back(b);
    }
  }
  if (!frame.empty()) ++log.frames_bad;  // cut off at the end of the capture
  return log;
}

}  // namespace tune
