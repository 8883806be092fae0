# SPDX-License-Identifier: MIT
# An out-of-tree firmware project against the installed ptp package and its target kit: the
# walkthrough of docs/firmware.md ("Your own firmware project"), built and run by the ctest
# firmware.consumer_package.m4f (tests/consumer/run_consumer.cmake, MODE=firmware).
#   cmake -S . -B build -DCMAKE_TOOLCHAIN_FILE=<prefix>/share/cmake/ptp/arm-none-eabi.cmake \
#         -DPTP_FW_CPU=m4f -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(ptp_firmware_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(ptp 0.1 REQUIRED)

add_executable(app main.cpp)
# QEMU's mps2-an386 (Cortex-M4F): 4 MiB of code memory at 0, RAM at 0x20000000
# PTP_APP_CORE: another core than the build directory's (the ctest firmware.core_mismatch: with
# Clang that must be a configure error, not an image linked against the other core's libraries)
if(NOT DEFINED PTP_APP_CORE)
  set(PTP_APP_CORE ${PTP_FW_CPU})
endif()
ptp_firmware(app CORE ${PTP_APP_CORE} FLASH 0x00000000 256K RAM 0x20000000 64K STACK 8K)
