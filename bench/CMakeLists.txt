# SPDX-License-Identifier: MIT
# The recorder of the closed-loop samples every kernel is timed on (bench/kernels.hpp); the
# firmware counts and the host benchmarks both read bench/recorded_inputs.hpp.
add_executable(ptp_record_inputs record_inputs.cpp)
target_link_libraries(ptp_record_inputs PRIVATE ptp::ptp ptp_strict)
if(PTP_BUILD_TESTS)
  add_test(NAME bench.recorded_inputs_current
           COMMAND ptp_record_inputs --check ${CMAKE_CURRENT_SOURCE_DIR}/recorded_inputs.hpp)
endif()

# Host benchmarks (Google Benchmark, Debian libbenchmark-dev). tools/run_benchmarks.sh runs them
# together with the instruction counts on the emulated cores and writes docs/benchmarks.md.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "ptp: Google Benchmark not found (Debian: libbenchmark-dev); bench/ is skipped")
  return()
endif()
# every kernel of the list in kernels.hpp, the list the firmware counts follow too
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/kernels.hpp rows REGEX "^//@ [a-z0-9_]+,(yes|no),")
list(TRANSFORM rows REPLACE "^//@ " "")
set(list_text "// Generated from the kernel list of bench/kernels.hpp by bench/CMakeLists.txt\n")
foreach(row IN LISTS rows)
  string(REGEX REPLACE ",.*" "" k "${row}")
  string(APPEND list_text "PTP_KERNEL(${k})\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/kernel_list.inc CONTENT "${list_text}")
add_executable(ptp_bench bench_blocks.cpp)
target_include_directories(ptp_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(ptp_bench PRIVATE ptp::ptp ptp_strict benchmark::benchmark)
