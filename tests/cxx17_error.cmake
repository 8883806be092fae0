# SPDX-License-Identifier: MIT
# ctest: every public header, included by a C++17 translation unit, stops the build at one clear
# #error from ptp/version.hpp (not the hundreds of errors <span> and concepts would give).
# Inputs: CXX, INCLUDE (include/), HEADERS (list, relative to INCLUDE), WORK (scratch directory).
cmake_minimum_required(VERSION 3.25)
file(MAKE_DIRECTORY ${WORK})
foreach(h IN LISTS HEADERS)
  file(WRITE ${WORK}/tu.cpp "#include <${h}>\n")
  execute_process(COMMAND ${CXX} -std=c++17 -fsyntax-only -I${INCLUDE} ${WORK}/tu.cpp
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${h} compiled as C++17: the C++20 check did not fire")
  endif()
  # diagnostics: the #error, then the fatal missing include that stops the compiler
  string(REGEX MATCHALL "[0-9]: (fatal )?error:" errors "${err}")
  list(LENGTH errors n)
  if(NOT err MATCHES "error: (#error )?\"?ptp needs C\\+\\+20" OR n GREATER 2)
    message(FATAL_ERROR "${h} as C++17: expected the one ptp #error, got ${n} errors:\n${err}")
  endif()
endforeach()
list(LENGTH HEADERS nh)
message("${nh} headers stop a C++17 build at the ptp #error")
