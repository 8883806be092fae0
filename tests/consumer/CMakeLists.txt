# SPDX-License-Identifier: MIT
# A tiny project that uses ptp the three supported ways:
#   -DPTP_CONSUME=package : find_package(ptp CONFIG REQUIRED) from an install prefix
#   -DPTP_CONSUME=subdir  : add_subdirectory(<ptp source>) with -DPTP_SOURCE_DIR=...
#   -DPTP_CONSUME=fetch   : FetchContent, from a git repository (-DPTP_FETCH_GIT=... -DPTP_FETCH_TAG=...)
#                           or a source tree (-DPTP_FETCH_SOURCE=...)
cmake_minimum_required(VERSION 3.25)
project(ptp_consumer LANGUAGES CXX)

if(PTP_CONSUME STREQUAL "package")
  find_package(ptp 0.1 CONFIG REQUIRED)
elseif(PTP_CONSUME STREQUAL "subdir")
  add_subdirectory(${PTP_SOURCE_DIR} ptp)
  # Consumed, not top level: ptp's own tests, examples and benchmarks must stay off.
  if(PTP_BUILD_TESTS OR PTP_BUILD_EXAMPLES OR PTP_BUILD_BENCH)
    message(FATAL_ERROR "ptp built its tests/examples/bench although it is not the top-level project")
  endif()
elseif(PTP_CONSUME STREQUAL "fetch")
  include(FetchContent)
  if(PTP_FETCH_GIT)
    FetchContent_Declare(ptp GIT_REPOSITORY ${PTP_FETCH_GIT} GIT_TAG ${PTP_FETCH_TAG})
  else()
    FetchContent_Declare(ptp SOURCE_DIR ${PTP_FETCH_SOURCE})
  endif()
  FetchContent_MakeAvailable(ptp)
  if(PTP_BUILD_TESTS OR PTP_BUILD_EXAMPLES OR PTP_BUILD_BENCH)
    message(FATAL_ERROR "ptp built its tests/examples/bench although it is not the top-level project")
  endif()
else()
  message(FATAL_ERROR "set PTP_CONSUME to package, subdir or fetch")
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ptp::ptp)
