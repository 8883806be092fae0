// SPDX-License-Identifier: MIT
#include <ptp/ptp.hpp>

#include <cstdio>

int main() {
  constexpr ptp::q15 half(0.5);
  constexpr ptp::q15 quarter = half * half;
  static_assert(quarter.raw() == 8192);
  ptp::RingBuffer<int, 3> rb;
  for (int i = 1; i <= 4; ++i) rb.push_overwrite(i);
  const bool ok = rb.oldest() == 2 && rb.newest() == 4 && ptp::is_ok(ptp::Status::ok);
  std::printf("ptp consumer: %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
