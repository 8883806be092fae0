# SPDX-License-Identifier: MIT
# ctest: the per-step instruction counts are deterministic — two traced runs of the same count
# image give identical statistics (the budgets and the docs check in CI rely on this).
# Inputs: ELF, MACHINE, QEMU, COUNTER (ptp_trace_count).
cmake_minimum_required(VERSION 3.25)
if(NOT EXISTS "${QEMU}" OR NOT EXISTS "${ELF}")
  message(FATAL_ERROR "qemu-system-arm '${QEMU}' or ${ELF} missing")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/trace_run.cmake)
trace_run(${ELF} a semihost_a)
trace_run(${ELF} b semihost_b)
if(NOT a MATCHES "all [0-9]+")
  message(FATAL_ERROR "no counts:\n${a}${semihost_a}")
endif()
if(NOT a STREQUAL b)
  message(FATAL_ERROR "two runs differ:\n${a}\nvs\n${b}")
endif()
message("identical:\n${a}")
