# Host benchmarks (Google Benchmark, Debian libbenchmark-dev). tools/run_benchmarks.sh runs them
# together with the instruction counts on the emulated cores and writes docs/benchmarks.md.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "ptp: Google Benchmark not found (Debian: libbenchmark-dev); bench/ is skipped")
  return()
endif()
add_executable(ptp_bench bench_blocks.cpp)
target_link_libraries(ptp_bench PRIVATE ptp::ptp ptp_strict benchmark::benchmark)
