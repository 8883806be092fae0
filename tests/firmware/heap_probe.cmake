# SPDX-License-Identifier: MIT
# ctest: negative control for the no-heap link guard. fw_heap_probe calls malloc; with the
# --wrap flags its link must fail on the undefined __wrap_malloc (any other failure is a failure).
# Inputs: BIN (the core's firmware build directory, configured by build.cmake).
cmake_minimum_required(VERSION 3.25)
# one build at a time in BIN: board_tuned and board_frf build their targets there too
file(LOCK ${BIN}/ptp-build.lock GUARD PROCESS TIMEOUT 600)
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BIN} --target fw_heap_probe
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(LOCK ${BIN}/ptp-build.lock RELEASE)
if(rc EQUAL 0)
  message(FATAL_ERROR "fw_heap_probe linked: the --wrap guard does not catch malloc")
endif()
# GNU ld: "undefined reference to `__wrap_malloc'"; LLD: "undefined symbol: __wrap_malloc"
if(NOT "${out}${err}" MATCHES "(undefined reference to .|undefined symbol: )__wrap_malloc")
  message(FATAL_ERROR "fw_heap_probe failed for another reason than the guard:\n${out}\n${err}")
endif()
message("fw_heap_probe fails to link on __wrap_malloc, as it must")
