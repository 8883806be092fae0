# SPDX-License-Identifier: MIT
# libFuzzer harnesses (clang): `cmake --workflow --preset fuzz` builds them with ASan + UBSan and
# runs each for PTP_FUZZ_SECONDS.
set(PTP_FUZZ_SECONDS 20 CACHE STRING "seconds each fuzz harness runs under ctest")
foreach(h fuzz_paper1 fuzz_paper2)
  add_executable(${h} ${h}.cpp)
  target_link_libraries(${h} PRIVATE ptp::ptp ptp_strict)
  target_compile_options(${h} PRIVATE -fsanitize=fuzzer)
  target_link_options(${h} PRIVATE -fsanitize=fuzzer)
  add_test(NAME fuzz.${h} COMMAND ${h} -max_total_time=${PTP_FUZZ_SECONDS} -seed=1 -print_final_stats=1)
  set_tests_properties(fuzz.${h} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
