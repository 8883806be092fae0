// SPDX-License-Identifier: MIT
// ptp_trace_count — exact instructions of every single step from a QEMU instruction trace.
//
//   qemu-system-arm -accel tcg,one-insn-per-tb=on (QEMU 7.2: -singlestep) -d exec,nochain
//       -D /dev/stdout -kernel count_<name>.elf | ptp_trace_count
//
// With one instruction per translation block and no chaining, QEMU logs one "Trace" line per
// executed instruction, ending with the name of the function it belongs to. The count image
// (examples/firmware/probes/block_probe.cpp) calls ptp_mark_begin, the step, ptp_mark_end, then
// ptp_regime_<r>: the instructions logged between the two markers are that step's, and <r> is
// the branch it took. Prints the statistics over all steps and per regime:
//   steps N
//   all <min> <mean> <max> <index of the first worst step> <its regime>
//   regime <r> <steps> <min> <mean> <max>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace {
struct Stats {
  long n{0}, min{std::numeric_limits<long>::max()}, max{-1};
  double sum{0};
  void add(long c) {
    ++n;
    sum += static_cast<double>(c);
    if (c < min) min = c;
    if (c > max) max = c;
  }
};
}  // namespace

int main() {
  std::ios::sync_with_stdio(false);
  std::string line;
  bool inside = false;
  long count = 0;
  std::vector<long> steps;
  std::vector<int> regime;
  while (std::getline(std::cin, line)) {
    if (line.compare(0, 6, "Trace ") != 0) continue;
    const auto close = line.find("] ");
    const char* sym = close == std::string::npos ? "" : line.c_str() + close + 2;
    if (std::strncmp(sym, "ptp_mark_begin", 14) == 0) {
      inside = true;
      count = 0;
    } else if (std::strncmp(sym, "ptp_mark_end", 12) == 0) {
      if (inside) {
        steps.push_back(count);
        regime.push_back(-1);
      }
      inside = false;
    } else if (std::strncmp(sym, "ptp_regime_", 11) == 0) {
      if (!regime.empty() && regime.back() < 0) regime.back() = sym[11] - '0';
    } else if (inside) {
      ++count;
    }
  }
  if (steps.empty()) {
    std::fprintf(stderr, "ptp_trace_count: no marked steps in the trace (was it built with PTP_COUNT?)\n");
    return 1;
  }
  Stats all;
  std::vector<Stats> per(4);
  std::size_t worst = 0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    all.add(steps[i]);
    if (steps[i] > steps[worst]) worst = i;
    if (regime[i] >= 0 && regime[i] < 4) per[static_cast<std::size_t>(regime[i])].add(steps[i]);
  }
  std::printf("steps %zu\n", steps.size());
  std::printf("all %ld %.2f %ld %zu %d\n", all.min, all.sum / static_cast<double>(all.n), all.max, worst,
              regime[worst]);
  for (std::size_t r = 0; r < per.size(); ++r)
    if (per[r].n > 0)
      std::printf("regime %zu %ld %ld %.2f %ld\n", r, per[r].n, per[r].min,
                  per[r].sum / static_cast<double>(per[r].n), per[r].max);
  return 0;
}
