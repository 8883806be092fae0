# SPDX-License-Identifier: MIT
# ctest fixture: configure and build examples/firmware for one core with the arm toolchain.
# Inputs: SRC (repository root), BIN (build dir), CPU, ARM_GXX (found at configure time; without
# it tests/CMakeLists.txt registers the firmware tests as disabled), GENERATOR (the host build's),
# TOOLCHAIN (a file of cmake/: arm-none-eabi.cmake or arm-clang.cmake); optional BUILD_TYPE
# (Release when not set) and TARGETS (every default target when not set).
cmake_minimum_required(VERSION 3.25)
if(NOT DEFINED BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()
set(target_args "")
if(DEFINED TARGETS)
  set(target_args --target ${TARGETS})
endif()
if(NOT EXISTS "${ARM_GXX}")
  message(FATAL_ERROR "arm-none-eabi-g++ '${ARM_GXX}' is gone since configure: reconfigure the host build")
endif()
get_filename_component(arm_bin "${ARM_GXX}" DIRECTORY)
# The toolchain file names the compilers by name: put the configured toolchain first on PATH.
set(ENV{PATH} "${arm_bin}:$ENV{PATH}")
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SRC}/examples/firmware -B ${BIN} -G ${GENERATOR}
                        -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
                        -DCMAKE_TOOLCHAIN_FILE=${SRC}/cmake/${TOOLCHAIN} -DPTP_FW_CPU=${CPU}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configure failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BIN} --parallel 4 ${target_args}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "build failed (a heap use shows as an undefined __wrap_ symbol):\n${out}\n${err}")
endif()
message("built the firmware examples for ${CPU} (${TOOLCHAIN}, ${BUILD_TYPE})")
