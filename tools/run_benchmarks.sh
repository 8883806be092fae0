#!/usr/bin/env bash
# Loop-timing benchmarks, one command: the host Google Benchmark suite (with its baseline) and
# instructions per step of every block on the emulated Cortex-M0+, M3, M4F and M7 (QEMU
# -icount shift=0 + SysTick). Writes build/gcc-release/bench-results/benchmarks.json and
# docs/benchmarks.md.   tools/run_benchmarks.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset gcc-release > /dev/null
cmake --build --preset gcc-release > /dev/null
out=build/gcc-release/bench-results
mkdir -p "$out"
echo "host benchmarks ..."
./build/gcc-release/bench/ptp_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_format=json --benchmark_out="$out/host.json" > /dev/null
echo "target images ..."
ctest --preset gcc-release -R 'firmware\.build' > /dev/null
: > "$out/targets.txt"
for core in m0plus m3 m4f m7; do
  case $core in m0plus|m3) board=mps2-an385 ;; m4f) board=mps2-an386 ;; m7) board=mps2-an500 ;; esac
  for elf in build/gcc-release/tests/firmware-$core/probe_*.elf; do
    probe=$(basename "$elf" .elf)
    ticks=$(timeout 120 qemu-system-arm -M "$board" -nographic -icount shift=0 \
              -semihosting-config enable=on,target=native -kernel "$elf" 2>&1 | awk '/^systick_ticks/ {print $2}')
    echo "$core ${probe#probe_} $ticks" >> "$out/targets.txt"
  done
done
/usr/bin/python3 tools/bench_report.py "$out" > docs/benchmarks.md
echo "wrote docs/benchmarks.md and $out/benchmarks.json"
