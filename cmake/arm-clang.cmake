# SPDX-License-Identifier: MIT
# Toolchain file for bare-metal Cortex-M with Clang and LLD, using the C and C++ libraries of the
# Debian gcc-arm-none-eabi packages (newlib-nano, libstdc++ headers, libgcc):
#   cmake -DCMAKE_TOOLCHAIN_FILE=cmake/arm-clang.cmake -DPTP_FW_CPU=m4f ...
# Needs clang, lld and arm-none-eabi-gcc on PATH. The core's flags and LLVM triple come from
# ptp_cores.cmake. Debian's `arm-none-eabi-gcc -print-sysroot` prints nothing, so the include
# directories are the ones GCC's own driver searches for this core (`-E -v`, which also names
# the multilib's bits/c++config.h directory), minus GCC's private headers (Clang has its own
# stddef.h, stdint.h, arm_acle.h), and the libraries are the files `-print-file-name` finds.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
if(NOT DEFINED PTP_FW_CPU)
  set(PTP_FW_CPU m4f)
endif()
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES PTP_FW_CPU)
include(${CMAKE_CURRENT_LIST_DIR}/ptp_cores.cmake)
ptp_core(${PTP_FW_CPU} _ptp_tc)

find_program(PTP_CLANGXX NAMES clang++ clang++-14 REQUIRED)
find_program(PTP_LLD NAMES ld.lld ld.lld-14)
if(NOT PTP_LLD)
  message(FATAL_ERROR "arm-clang.cmake: ld.lld not found (Debian: apt-get install lld)")
endif()
find_program(PTP_ARM_GCC NAMES arm-none-eabi-gcc)
if(NOT PTP_ARM_GCC)
  message(FATAL_ERROR "arm-clang.cmake: arm-none-eabi-gcc not found: it supplies newlib and the "
                      "libstdc++ headers (Debian: apt-get install gcc-arm-none-eabi "
                      "libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi)")
endif()
set(CMAKE_CXX_COMPILER ${PTP_CLANGXX})
set(CMAKE_CXX_COMPILER_TARGET ${_ptp_tc_TRIPLE})
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

execute_process(COMMAND ${PTP_ARM_GCC} ${_ptp_tc_FLAGS} -E -x c++ - -v INPUT_FILE /dev/null
                OUTPUT_QUIET ERROR_VARIABLE _ptp_tc_v RESULT_VARIABLE _ptp_tc_rc)
string(REGEX MATCH "#include <...> search starts here:\n(.*)End of search list" _ptp_tc_m "${_ptp_tc_v}")
if(NOT _ptp_tc_rc EQUAL 0 OR NOT _ptp_tc_m)
  message(FATAL_ERROR "arm-clang.cmake: no include list from ${PTP_ARM_GCC}:\n${_ptp_tc_v}")
endif()
string(REGEX REPLACE "\n" ";" _ptp_tc_dirs "${CMAKE_MATCH_1}")
set(_ptp_tc_inc)
foreach(d IN LISTS _ptp_tc_dirs)
  string(STRIP "${d}" d)
  if(d STREQUAL "" OR d MATCHES "/gcc/arm-none-eabi/[^/]+/include(-fixed)?$")
    continue()  # GCC's own builtin headers
  endif()
  get_filename_component(d "${d}" REALPATH)
  list(APPEND _ptp_tc_inc "${d}")
endforeach()
# searched in this order (libstdc++'s before newlib's: <cmath> includes_next <math.h>), then
# Clang's builtin headers; for a bare-metal triple Clang adds no host directory
set(CMAKE_CXX_STANDARD_INCLUDE_DIRECTORIES ${_ptp_tc_inc})

set(_ptp_tc_libs "")
foreach(lib libc_nano.a libm.a)
  execute_process(COMMAND ${PTP_ARM_GCC} ${_ptp_tc_FLAGS} -print-file-name=${lib}
                  OUTPUT_VARIABLE p OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(p "${p}" REALPATH)
  if(NOT EXISTS "${p}")
    message(FATAL_ERROR "arm-clang.cmake: ${lib} for ${PTP_FW_CPU} not found (${p})")
  endif()
  string(APPEND _ptp_tc_libs " ${p}")
endforeach()
# libgcc: the soft-float and division helpers (__aeabi_*); Debian ships no compiler-rt for Arm
execute_process(COMMAND ${PTP_ARM_GCC} ${_ptp_tc_FLAGS} -print-libgcc-file-name
                OUTPUT_VARIABLE p OUTPUT_STRIP_TRAILING_WHITESPACE)
string(APPEND _ptp_tc_libs " ${p}")
# -nostdlib: no crt0 (the firmware brings its startup) and none of Clang's default libraries
# (libc++, compiler-rt: not in Debian for Arm); the libraries above instead, on every link
set(CMAKE_EXE_LINKER_FLAGS_INIT "-fuse-ld=lld -nostdlib")
set(CMAKE_CXX_STANDARD_LIBRARIES_INIT "${_ptp_tc_libs}")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
