# A tiny project that uses ptp the two supported ways:
#   -DPTP_CONSUME=package : find_package(ptp CONFIG REQUIRED) from an install prefix
#   -DPTP_CONSUME=subdir  : add_subdirectory(<ptp source>) with -DPTP_SOURCE_DIR=...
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
else()
  message(FATAL_ERROR "set PTP_CONSUME to package or subdir")
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ptp::ptp)
