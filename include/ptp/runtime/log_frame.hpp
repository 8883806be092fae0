// SPDX-License-Identifier: MIT
// ptp/runtime/log_frame.hpp — log records on a byte stream (a UART) in frames that survive a lost or
// corrupted byte: each frame is COBS-encoded and ends with a 0x00 delimiter, so a receiver that
// lost a byte re-synchronises at the next delimiter; a CRC-16 rejects the damaged frame, and
// a 16-bit sequence number shows which frames are missing. `ptp_tune decode` turns a captured
// stream into the CSV files the other ptp_tune commands read (docs/tuning.md).
//
// Frame before COBS:  type (1 byte) | seq (2, little-endian) | table (1) | body | CRC-16/CCITT-FALSE (2, LE)
//   table:    1..255, the experiment the frame belongs to: a receiver files each frame by it, so a
//             lost header never renumbers the other tables or merges their records;
//   type 'H': the table's header, body = its column names as ASCII, comma-separated (send it
//             first and now and then: a receiver that lost it learns the columns from the next);
//   type 'D': one record of the table, body = its values as IEEE-754 binary32, little-endian.
// encode_frame() writes into a caller's buffer: no heap, O(body), fails (returns 0) when the
// buffer is too small.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace ptp::log {

inline constexpr std::uint8_t kHeader = 'H', kData = 'D';

/// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final xor): "123456789" -> 0x29B1.
constexpr std::uint16_t crc16(const std::uint8_t* p, std::size_t n, std::uint16_t crc = 0xFFFFu) noexcept {
  std::uint32_t c = crc;  // unsigned arithmetic throughout (no promotion to int)
  for (std::size_t i = 0; i < n; ++i) {
    c ^= static_cast<std::uint32_t>(p[i]) << 8u;
    for (int b = 0; b < 8; ++b)
      c = (c & 0x8000u) != 0u ? ((c << 1u) ^ 0x1021u) & 0xFFFFu : (c << 1u) & 0xFFFFu;
  }
  return static_cast<std::uint16_t>(c);
}

/// Bytes a frame with `body` bytes takes on the wire, at most (COBS adds one per 254, plus the
/// delimiter).
constexpr std::size_t max_frame_size(std::size_t body) noexcept {
  const std::size_t raw = 1 + 2 + 1 + body + 2;
  return raw + raw / 254 + 1 + 1;
}

inline constexpr std::size_t kMaxBody = 250;  ///< bytes: 62 floats per record (the stack stays small)

/// Encode one frame of table `table` (1..255) into out[0, cap): the number of bytes written (the
/// last one is the 0x00 delimiter), or 0 when cap is too small, the body longer than kMaxBody or
/// the table 0.
inline std::size_t encode_frame(std::uint8_t type, std::uint16_t seq, std::uint8_t table,
                                const std::uint8_t* body, std::size_t n, std::uint8_t* out,
                                std::size_t cap) noexcept {
  if (table == 0u || n > kMaxBody || cap < max_frame_size(n)) return 0;
  std::array<std::uint8_t, 1 + 2 + 1 + kMaxBody + 2> raw{};
  raw[0] = type;
  raw[1] = static_cast<std::uint8_t>(seq & 0xFFu);
  raw[2] = static_cast<std::uint8_t>(seq >> 8);
  raw[3] = table;
  if (n > 0) std::memcpy(raw.data() + 4, body, n);
  const std::uint16_t crc = crc16(raw.data(), 4 + n);
  // raw holds 4 + kMaxBody + 2 bytes and n <= kMaxBody: 5 + n <= 255 (cppcheck 2.10 misreads it)
  // cppcheck-suppress containerOutOfBounds
  raw[4 + n] = static_cast<std::uint8_t>(crc & 0xFFu);
  // cppcheck-suppress containerOutOfBounds
  raw[5 + n] = static_cast<std::uint8_t>(crc >> 8);
  const std::size_t len = 6 + n;
  // COBS: each block starts with the distance to the next zero (or 255 for 254 non-zero bytes)
  std::size_t w = 1, code_at = 0;
  std::uint8_t code = 1;
  for (std::size_t i = 0; i < len; ++i) {
    if (raw[i] == 0u) {
      out[code_at] = code;
      code_at = w++;
      code = 1;
    } else {
      out[w++] = raw[i];
      if (++code == 0xFFu) {
        out[code_at] = code;
        code_at = w++;
        code = 1;
      }
    }
  }
  out[code_at] = code;
  out[w++] = 0u;  // the delimiter
  return w;
}

/// One record of floats as a 'D' frame (IEEE-754 binary32; the targets and hosts here are
/// little-endian, which the static_assert below checks at compile time where it can).
template <std::size_t K>
std::size_t encode_record(std::uint16_t seq, std::uint8_t table, const std::array<float, K>& values,
                          std::uint8_t* out, std::size_t cap) noexcept {
  static_assert(sizeof(float) == 4, "ptp::log: float must be IEEE-754 binary32");
  std::array<std::uint8_t, 4 * K> body{};
  std::memcpy(body.data(), values.data(), 4 * K);
  return encode_frame(kData, seq, table, body.data(), body.size(), out, cap);
}
/// Table `table`'s column names ("t_s,current_A,...") as an 'H' frame.
inline std::size_t encode_header(std::uint16_t seq, std::uint8_t table, const char* columns,
                                 std::uint8_t* out, std::size_t cap) noexcept {
  // a C string's bytes as unsigned bytes: char and unsigned char may alias any object
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(columns);  // NOLINT(*-reinterpret-cast)
  return encode_frame(kHeader, seq, table, bytes, std::strlen(columns), out, cap);
}

#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__)
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "ptp::log frames are little-endian");
#endif

}  // namespace ptp::log
