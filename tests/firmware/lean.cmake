# SPDX-License-Identifier: MIT
# ctest firmware.lean.m0plus and firmware.lean.m0plus-clang: the size-lean path on ARMv6-M, with
# GCC or Clang (COMPILER gcc or clang, the Release build's compiler). The M0+ firmware built with
# CMAKE_BUILD_TYPE=MinSizeRel (the kit's -Os, and the looped MAC that -Os selects in ptp::dot)
# against the Release (-O2) build, for P + FirIncrement<10,8> + tail + SMC:
#   flash: fw_static_ours (the loop configured at compile time) minus fw_static_none, at most
#          LIMIT bytes in the lean build;
#   instructions per step: count_pfirsmc_ours (count.cmake, budget line <COMPILER>-os), mean
#          and worst at most RATIO_X100 / 100 times the Release build's (its count, written by
#          firmware.count.pfirsmc_ours.m0plus);
#   and the lean image computes what the host computes (the checksum of fw_static_ours).
# Writes RESULTS/m0plus-<COMPILER>/lean.txt (docs/benchmarks.md's lean table, docs/firmware_sizes.md):
#   lean,<O2 flash>,<O2 mean>,<O2 worst>,<lean flash>,<lean mean>,<lean worst>
# Inputs: SRC, RELEASE_BIN, LEAN_BIN, ARM_GXX, GENERATOR, QEMU, MACHINE, COUNTER, BUDGETS,
# RESULTS, HOST (fw_static_ours's host build), LIMIT, RATIO_X100, COMPILER.
cmake_minimum_required(VERSION 3.25)
foreach(v SRC RELEASE_BIN LEAN_BIN ARM_GXX GENERATOR QEMU MACHINE COUNTER BUDGETS RESULTS HOST LIMIT
          RATIO_X100 COMPILER)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "lean.cmake: ${v} not set")
  endif()
endforeach()
include(${CMAKE_CURRENT_LIST_DIR}/image_size.cmake)

# 1. the MinSizeRel build of the four images
set(BIN ${LEAN_BIN})
set(CPU m0plus)
if(COMPILER STREQUAL "gcc")
  set(TOOLCHAIN arm-none-eabi.cmake)
  set(cc_name GCC)
elseif(COMPILER STREQUAL "clang")
  set(TOOLCHAIN arm-clang.cmake)
  set(cc_name Clang)
else()
  message(FATAL_ERROR "lean.cmake: COMPILER is gcc or clang, not '${COMPILER}'")
endif()
set(BUILD_TYPE MinSizeRel)
set(TARGETS count_none count_pfirsmc_ours fw_static_none fw_static_ours)
include(${CMAKE_CURRENT_LIST_DIR}/build.cmake)
file(STRINGS ${LEAN_BIN}/CMakeCache.txt bt REGEX "^CMAKE_BUILD_TYPE:")
if(NOT bt MATCHES "=MinSizeRel$")
  message(FATAL_ERROR "${LEAN_BIN} is not a MinSizeRel build: ${bt}")
endif()

# 2. flash of the loop over the empty image, both builds
foreach(b RELEASE LEAN)
  flash_of(${${b}_BIN}/fw_static_ours.elf.size.txt full)
  flash_of(${${b}_BIN}/fw_static_none.elf.size.txt empty)
  math(EXPR flash_${b} "${full} - ${empty}")
endforeach()

# 3. instructions per step: the lean build counted here, the Release build's count read back
execute_process(COMMAND ${CMAKE_COMMAND} -DBIN=${LEAN_BIN} -DNAME=pfirsmc_ours -DCORE=m0plus
                        -DCOMPILER=${COMPILER}-os -DMACHINE=${MACHINE} -DQEMU=${QEMU} -DCOUNTER=${COUNTER}
                        -DBUDGETS=${BUDGETS} -DRESULTS=${RESULTS} -P ${CMAKE_CURRENT_LIST_DIR}/count.cmake
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the lean build's count failed")
endif()
function(read_count compiler out_mean out_max)
  set(f ${RESULTS}/m0plus-${compiler}/pfirsmc_ours.txt)
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "${f} missing: firmware.count.pfirsmc_ours.m0plus writes it (run it first)")
  endif()
  file(STRINGS ${f} line LIMIT_COUNT 1)
  string(REPLACE "," ";" v "${line}")
  list(GET v 4 mean)
  list(GET v 5 max)
  set(${out_mean} ${mean} PARENT_SCOPE)
  set(${out_max} ${max} PARENT_SCOPE)
endfunction()
read_count(${COMPILER} mean_RELEASE max_RELEASE)
read_count(${COMPILER}-os mean_LEAN max_LEAN)
# ratios in hundredths, rounded up (1.301 is over 1.30), in integers: the means have one decimal
foreach(b RELEASE LEAN)
  string(REPLACE "." "" mean_x10_${b} "${mean_${b}}")
endforeach()
math(EXPR mean_ratio "(${mean_x10_LEAN} * 100 + ${mean_x10_RELEASE} - 1) / ${mean_x10_RELEASE}")
math(EXPR max_ratio "(${max_LEAN} * 100 + ${max_RELEASE} - 1) / ${max_RELEASE}")

# 4. the lean image computes what the host computes
checksum_as_host(${LEAN_BIN}/fw_static_ours.elf ${MACHINE} ${QEMU} ${HOST} target_sum)

file(WRITE ${RESULTS}/m0plus-${COMPILER}/lean.txt
     "lean,${flash_RELEASE},${mean_RELEASE},${max_RELEASE},${flash_LEAN},${mean_LEAN},${max_LEAN}\n")
message("P + FirIncrement<10,8> + tail + SMC on the M0+ (${cc_name}): -O2 ${flash_RELEASE} B, "
        "${mean_RELEASE} / ${max_RELEASE} instructions per step; MinSizeRel ${flash_LEAN} B, "
        "${mean_LEAN} / ${max_LEAN} (x${mean_ratio}/100 mean, x${max_ratio}/100 worst); "
        "checksum ${target_sum} as on the host")
set(fail "")
if(flash_LEAN GREATER LIMIT)
  string(APPEND fail " flash ${flash_LEAN} B > ${LIMIT} B;")
endif()
if(mean_ratio GREATER RATIO_X100 OR max_ratio GREATER RATIO_X100)
  string(APPEND fail " instructions x${mean_ratio}/100 (mean), x${max_ratio}/100 (worst) of -O2's, "
                     "over x${RATIO_X100}/100;")
endif()
if(fail)
  message(FATAL_ERROR "the size-lean path misses its goal:${fail}")
endif()
