// SPDX-License-Identifier: MIT
// 06: logging from the control interrupt and decoding on the host. The interrupt pushes fixed-size
// records into a LogRing (lock-free, allocation-free; a full ring drops the new record and counts
// it); the main loop drains it into framed bytes for a UART (COBS + CRC-16 + sequence number +
// table number). On the host, `ptp_tune decode` turns a capture into CSV; here its decoder runs
// on the bytes directly, with one byte lost in transit: only that record is lost, and it is counted.
// expect: pushed 64, dropped 0.*decoded table 1: t_s,e_counts,u \(63 rows\), 1 damaged, 1 missing
#include <ptp/runtime/log_frame.hpp>
#include <ptp/runtime/log_ring.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "tune/log_decode.hpp"  // the host's decoder (ptp_tune decode)

using Record = std::array<float, 3>;  // t_s, e_counts, u
ptp::LogRing<Record, 128> g_log;

int main() {
  // --- the control interrupt, 64 samples at 1 kHz ---
  int pushed = 0;
  for (int k = 0; k < 64; ++k)
    pushed += g_log.push({static_cast<float>(k) * 1e-3f, static_cast<float>(10 - k % 20),
                          0.5f * static_cast<float>(k)})
                  ? 1
                  : 0;
  std::printf("pushed %d, dropped %u\n", pushed, static_cast<unsigned>(g_log.dropped()));

  // --- the main loop: drain the ring into frames of table 1 (a byte buffer stands in for the UART) ---
  std::vector<std::uint8_t> uart;
  std::array<std::uint8_t, ptp::log::max_frame_size(16)> frame{};
  std::uint16_t seq = 0;
  const auto send = [&](std::size_t n) {
    uart.insert(uart.end(), frame.begin(), frame.begin() + static_cast<long>(n));
  };
  send(ptp::log::encode_header(seq++, 1, "t_s,e_counts,u", frame.data(), frame.size()));
  std::size_t record_10 = 0;
  for (Record r{}; g_log.pop(r);) {
    if (seq == 11) record_10 = uart.size();  // where record 10's frame starts
    send(ptp::log::encode_record<3>(seq++, 1, r, frame.data(), frame.size()));
  }
  uart.erase(uart.begin() + static_cast<long>(record_10 + 4));  // a byte lost on the wire

  // --- the host ---
  const tune::DecodedLog log = tune::decode_log(uart);
  const tune::LogTable* t = log.find(1);
  if (t == nullptr || t->header_lost()) return 1;
  std::string cols;
  for (const auto& c : t->columns) cols += (cols.empty() ? "" : ",") + c;
  std::printf("decoded table 1: %s (%zu rows), %zu damaged, %zu missing\n", cols.c_str(), t->rows.size(),
              log.frames_bad, log.frames_missing);
  std::printf("row 10 is record %g: the lost one is skipped\n", t->rows[10][0] * 1e3);
  return t->rows.size() == 63 ? 0 : 1;
}
