// SPDX-License-Identifier: MIT
// Host side of ptp/runtime/log_frame.hpp: split a captured byte stream at the 0x00 delimiters, undo
// COBS, check the CRC and the sequence numbers, and collect each table's columns and records. A
// frame damaged by a lost or flipped byte is rejected and counted; the stream goes on at the next
// delimiter. Every frame carries its table's number (a board may log several experiments one
// after the other, each with its own columns), so a table is found by that number, never by the
// order of its headers: a lost header leaves its table without column names (reported, its rows
// never filed under another table's columns), and a repeated header fills them in. Used by
// `ptp_tune decode`.
#pragma once

#include <ptp/runtime/log_frame.hpp>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace tune {

struct LogTable {
  unsigned id = 0;                        // the number its frames carry (1..255)
  std::vector<std::string> columns;       // from its header frame; empty: no header arrived
  std::vector<std::vector<double>> rows;  // one per data frame, in order
  std::size_t rows_wrong_width = 0;       // data frames whose width is not the table's
  std::size_t headers_conflicting = 0;    // header frames with its number naming other columns
  [[nodiscard]] bool header_lost() const { return columns.empty(); }
};
struct DecodedLog {
  std::vector<LogTable> tables;  // one per table number, in the order of their first frame
  std::size_t frames_ok = 0, frames_bad = 0, frames_missing = 0;  // bad: COBS or CRC; missing: seq gaps
  std::size_t frames_unknown = 0;  // a sound frame of an unknown type or with table number 0
  [[nodiscard]] const LogTable* find(unsigned id) const {
    for (const auto& t : tables)
      if (t.id == id) return &t;
    return nullptr;
  }
  [[nodiscard]] std::size_t rows_refused() const {
    std::size_t n = 0;
    for (const auto& t : tables) n += t.rows_wrong_width + (t.header_lost() ? t.rows.size() : 0u);
    return n;
  }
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
  const auto table = [&](unsigned id) -> LogTable& {
    for (auto& t : log.tables)
      if (t.id == id) return t;
    auto& t = log.tables.emplace_back();
    t.id = id;
    return t;
  };
  auto finish = [&]() {
    if (frame.empty()) return;  // two delimiters in a row, or the stream's start
    if (!cobs_decode(frame, raw) || raw.size() < 6) {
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
    const unsigned id = raw[3];
    const std::uint8_t* body = raw.data() + 4;
    const std::size_t len = n - 4;
    if (id == 0 || (raw[0] != ptp::log::kHeader && raw[0] != ptp::log::kData)) {
      ++log.frames_unknown;
      return;
    }
    LogTable& t = table(id);
    if (raw[0] == ptp::log::kHeader) {
      std::vector<std::string> columns;
      std::string name;
      for (std::size_t i = 0; i <= len; ++i) {
        if (i == len || body[i] == ',') {
          columns.push_back(name);
          name.clear();
        } else {
          name.push_back(static_cast<char>(body[i]));
        }
      }
      if (t.header_lost()) {  // the first header (or a repeat after a lost one): rows of another width go
        t.columns = std::move(columns);
        std::vector<std::vector<double>> kept;
        for (auto& r : t.rows) {
          if (r.size() == t.columns.size())
            kept.push_back(std::move(r));
          else
            ++t.rows_wrong_width;
        }
        t.rows = std::move(kept);
      } else if (columns != t.columns) {
        ++t.headers_conflicting;
      }
      return;
    }
    // a record: before its header it waits in its table; its width is the header's (or the first row's)
    const std::size_t width =
        t.header_lost() ? (t.rows.empty() ? len / 4 : t.rows.front().size()) : t.columns.size();
    if (len % 4 != 0 || len / 4 != width || width == 0) {
      ++t.rows_wrong_width;
      return;
    }
    std::vector<double> row(len / 4);
    for (std::size_t k = 0; k < row.size(); ++k) {
      float f = 0;
      std::memcpy(&f, body + 4 * k, 4);
      row[k] = static_cast<double>(f);
    }
    t.rows.push_back(std::move(row));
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
