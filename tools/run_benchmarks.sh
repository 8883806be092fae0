#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Loop-timing benchmarks, one command: the host Google Benchmark suite (with its baseline) and
# the exact instructions of every single step of every kernel on the emulated Cortex-M0+, M3,
# M4F, M7 and M33 with GCC, and M0+, M4F and M33 with Clang (the firmware.count ctests: QEMU
# instruction traces; firmware.lean: the size-lean M0+ builds). Writes
# build/gcc-release/bench-results/benchmarks.json and docs/benchmarks.md.   tools/run_benchmarks.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset gcc-release > /dev/null
cmake --build --preset gcc-release > /dev/null
out=build/gcc-release/bench-results
mkdir -p "$out"
echo "host benchmarks ..."
./build/gcc-release/bench/ptp_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_format=json --benchmark_out="$out/host.json" > /dev/null
echo "target counts (every kernel on every core, exact per step) ..."
ctest --preset gcc-release -R 'firmware\.(build|count|lean)' > /dev/null || {
  echo "a firmware count failed (over budget?):" \
       "ctest --preset gcc-release -R 'firmware.(count|lean)' --output-on-failure"
  exit 1
}
/usr/bin/python3 tools/bench_report.py "$out" > docs/benchmarks.md
cmake -DRESULTS=build/gcc-release/fw-counts -DKERNELS=bench/kernels.hpp \
  -DDOC=docs/benchmarks.md -DMODE=write -P tests/firmware/target_tables.cmake > /dev/null
echo "wrote docs/benchmarks.md and $out/benchmarks.json"
