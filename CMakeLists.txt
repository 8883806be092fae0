# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)

# A compiler named by a preset (g++, clang++) but missing from PATH: say so in one line, before
# project() prints CMake's longer message.
if(DEFINED CMAKE_CXX_COMPILER AND NOT IS_ABSOLUTE "${CMAKE_CXX_COMPILER}" AND NOT CMAKE_TOOLCHAIN_FILE)
  find_program(PTP_CXX_ON_PATH NAMES ${CMAKE_CXX_COMPILER} NO_CACHE)
  if(NOT PTP_CXX_ON_PATH)
    message(FATAL_ERROR "ptp: C++ compiler '${CMAKE_CXX_COMPILER}' not on PATH (Debian: g++ or clang)")
  endif()
endif()

project(ptp
  VERSION 0.1.0
  DESCRIPTION "Header-only C++20 precision motion-control blocks for microcontroller firmware"
  LANGUAGES CXX)

if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_CXX_EXTENSIONS OFF)  # -std=c++20, not gnu++20
endif()

# ptp needs C++20 (concepts, <span>, <bit>): one clear line instead of hundreds of errors later.
include(CheckCXXSourceCompiles)
set(PTP_SAVED_CXX_STANDARD ${CMAKE_CXX_STANDARD})
set(CMAKE_CXX_STANDARD 20)
check_cxx_source_compiles([=[
#include <bit>
#include <concepts>
#include <span>
template <std::floating_point T> constexpr T twice(T x) { return x + x; }
int main() { float a[2] = {1.0f, 2.0f}; std::span<float> s(a); return static_cast<int>(twice(s[0])) - 2; }
]=] PTP_HAVE_CXX20)
set(CMAKE_CXX_STANDARD ${PTP_SAVED_CXX_STANDARD})
if(NOT PTP_HAVE_CXX20)
  message(FATAL_ERROR "ptp: needs C++20 (GCC >= 10, Clang >= 13; Debian: g++); see CMakeError.log")
endif()

# The version macros of ptp/version.hpp must match project(VERSION).
file(STRINGS include/ptp/version.hpp ptp_version_lines REGEX "^#define PTP_VERSION_(MAJOR|MINOR|PATCH) ")
set(ptp_version_regex "[^;]*MAJOR ([0-9]+)[^;]*;[^;]*MINOR ([0-9]+)[^;]*;[^;]*PATCH ([0-9]+)[^;]*")
string(REGEX REPLACE "${ptp_version_regex}" "\\1.\\2.\\3" ptp_header_version "${ptp_version_lines}")
if(NOT ptp_header_version STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "ptp: include/ptp/version.hpp says ${ptp_header_version}, "
                      "CMakeLists.txt ${PROJECT_VERSION}")
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# --- the library: headers only -------------------------------------------------------------
add_library(ptp INTERFACE)
add_library(ptp::ptp ALIAS ptp)
target_include_directories(ptp INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ptp INTERFACE cxx_std_20)

# Host parts default on for the top-level project; a cross build (the fw-* presets) builds the
# firmware examples instead.
set(ptp_host_default OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_CROSSCOMPILING)
  set(ptp_host_default ON)
endif()
option(PTP_BUILD_TESTS    "Build the ptp tests"          ${ptp_host_default})
option(PTP_BUILD_EXAMPLES "Build the ptp examples/demos" ${ptp_host_default})
option(PTP_BUILD_BENCH    "Build the ptp benchmarks"     ${ptp_host_default})
option(PTP_INSTALL_TUNE   "Install ptp_tune with the package (component ptp_tune; with the examples)" ON)

# Strict warnings for every target of this project (never exported to consumers).
add_library(ptp_strict INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(ptp_strict INTERFACE
    -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Werror)
endif()

# --- install + export ------------------------------------------------------------------------
set(PTP_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/ptp)   # header-only: architecture independent
install(TARGETS ptp EXPORT ptpTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES LICENSE CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/ptp)
install(EXPORT ptpTargets NAMESPACE ptp:: DESTINATION ${PTP_CMAKE_DIR})
configure_package_config_file(cmake/ptpConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ptpConfig.cmake INSTALL_DESTINATION ${PTP_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ptpConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ptpConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/ptpConfigVersion.cmake
        DESTINATION ${PTP_CMAKE_DIR})
# the target kit: toolchain files, the core list, ptp_firmware() and its startup and linker parts
install(FILES cmake/arm-none-eabi.cmake cmake/arm-clang.cmake cmake/ptp_cores.cmake cmake/ptp_firmware.cmake
        DESTINATION ${PTP_CMAKE_DIR})
install(DIRECTORY cmake/target DESTINATION ${PTP_CMAKE_DIR})

# --- project parts ---------------------------------------------------------------------------
if(PTP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PTP_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PTP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CMAKE_CROSSCOMPILING AND PTP_FW_CPU)
  add_subdirectory(examples/firmware)
endif()
