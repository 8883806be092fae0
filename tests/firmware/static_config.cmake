# SPDX-License-Identifier: MIT
# ctest: controllers configured at compile time (examples/firmware/06_static.cpp) carry no design
# math: the image has no soft-float double routine (no __aeabi_d* symbol: on M0+/M3 every double
# operation is one; with an FPU they would show the same way) and adds at most LIMIT bytes of
# flash over the empty image (fw_static_none); it runs and gives the host build's checksum.
# Inputs: BIN (the core's firmware build), VARIANT (nctf or fir), NM, QEMU, MACHINE, HOST, LIMIT.
cmake_minimum_required(VERSION 3.25)
set(elf ${BIN}/fw_static_${VARIANT}.elf)
foreach(f ${elf} ${BIN}/fw_static_none.elf.size.txt ${elf}.size.txt)
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "${f} missing (the firmware.build fixture builds it)")
  endif()
endforeach()
execute_process(COMMAND ${NM} ${elf} OUTPUT_VARIABLE syms RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on ${elf}")
endif()
string(REGEX MATCHALL "__aeabi_d[a-z0-9_]*" dsyms "${syms}")
if(dsyms)
  list(REMOVE_DUPLICATES dsyms)
  message(FATAL_ERROR "fw_static_${VARIANT} contains double routines: ${dsyms}")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/image_size.cmake)
flash_of(${BIN}/fw_static_none.elf.size.txt empty)
flash_of(${elf}.size.txt full)
math(EXPR added "${full} - ${empty}")
message("fw_static_${VARIANT}: ${added} bytes of flash over the empty image (${full} - ${empty}), "
        "no __aeabi_d*")
if(added GREATER LIMIT)
  message(FATAL_ERROR "fw_static_${VARIANT} adds ${added} bytes of flash, over ${LIMIT}")
endif()
checksum_as_host(${elf} ${MACHINE} ${QEMU} ${HOST} target_sum)
message("checksum ${target_sum} on the target and the host")
