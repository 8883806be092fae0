# SPDX-License-Identifier: MIT
# ctest: a block configured at compile time with parameters it rejects does not compile, and
# the error names the reason (ptp/core/compile_time.hpp); the same code with valid parameters
# compiles (so the failure is the rejection, not the snippet).
# Inputs: CXX, INCLUDE (include/), WORK (scratch directory).
cmake_minimum_required(VERSION 3.25)
file(MAKE_DIRECTORY ${WORK})
foreach(kp 4.6 -4.6)
  file(WRITE ${WORK}/tu.cpp "#include <ptp/core/compile_time.hpp>\n#include <ptp/paper2/pi_freeze.hpp>\n"
             "constinit ptp::PiFreeze<float> g = ptp::make_configured<ptp::PiFreeze<float>>(\n"
             "    {.kp = ${kp}, .ki_per_s = 3278.0, .output_limit = 6.0, .sample_rate_hz = 5000.0});\n"
             "int main() { return g.ready() ? 0 : 1; }\n")
  execute_process(COMMAND ${CXX} -std=c++20 -fsyntax-only -I${INCLUDE} ${WORK}/tu.cpp
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(kp STREQUAL "4.6" AND NOT rc EQUAL 0)
    message(FATAL_ERROR "valid parameters did not compile:\n${err}")
  endif()
  if(kp STREQUAL "-4.6")
    if(rc EQUAL 0)
      message(FATAL_ERROR "kp = -4.6 compiled: the rejection at compile time did not fire")
    endif()
    if(NOT err MATCHES "parameters_rejected_at_compile_time")
      message(FATAL_ERROR "kp = -4.6 failed to compile, but not on the rejection:\n${err}")
    endif()
  endif()
endforeach()
message("a rejected compile-time set is a compile error naming parameters_rejected_at_compile_time")
