# SPDX-License-Identifier: MIT
# The Cortex-M cores ptp's firmware is built and tested for: the one list that the firmware
# project (examples/firmware), both toolchain files and the host build's firmware tests
# (tests/CMakeLists.txt) read. Adding a core is one block here.
#
# ptp_core(<core> <out-prefix>) sets, for one core:
#   <out-prefix>_FLAGS    compiler flags for the core (GCC and Clang spell them alike)
#   <out-prefix>_TRIPLE   the LLVM target triple (Clang's --target)
#   <out-prefix>_FPU      ON where float is hardware (the examples then run in float, else Q15.16)
#   <out-prefix>_MACHINE  the QEMU board that runs it
#   <out-prefix>_LD       the linker script (examples/firmware), by the board's memory map
#   <out-prefix>_NAME     how the docs name it
set(PTP_CORES m0plus m3 m4f m7 m33)
# The cores whose Clang build the test suite builds, runs and counts: one per architecture
# (ARMv6-M, ARMv7E-M with FPU, ARMv8-M mainline). All five build with Clang (presets
# fw-<core>-clang); on the other two the suite builds and runs the three examples only, not the
# count images, for its run time on a 2-core CI.
set(PTP_CORES_CLANG m0plus m4f m33)

macro(ptp_core core out)
  set(${out}_FPU OFF)
  set(${out}_LD mps2.ld)
  if("${core}" STREQUAL "m0plus")
    set(${out}_NAME "M0+")
    set(${out}_FLAGS -mcpu=cortex-m0plus -mfloat-abi=soft -mthumb)
    set(${out}_TRIPLE thumbv6m-none-eabi)
    set(${out}_MACHINE microbit)  # a Cortex-M0 (ARMv6-M): a v7-M instruction in an M0+ image faults
  elseif("${core}" STREQUAL "m3")
    set(${out}_NAME "M3")
    set(${out}_FLAGS -mcpu=cortex-m3 -mfloat-abi=soft -mthumb)
    set(${out}_TRIPLE thumbv7m-none-eabi)
    set(${out}_MACHINE mps2-an385)
  elseif("${core}" STREQUAL "m4f")
    set(${out}_NAME "M4F")
    set(${out}_FLAGS -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb)
    set(${out}_TRIPLE thumbv7em-none-eabihf)
    set(${out}_FPU ON)
    set(${out}_MACHINE mps2-an386)
  elseif("${core}" STREQUAL "m7")
    set(${out}_NAME "M7")
    set(${out}_FLAGS -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb)
    set(${out}_TRIPLE thumbv7em-none-eabihf)
    set(${out}_FPU ON)
    set(${out}_MACHINE mps2-an500)
  elseif("${core}" STREQUAL "m33")
    set(${out}_NAME "M33")
    # ARMv8-M mainline with the DSP extension and a single-precision FPv5 (fpv5-d16 faults on f64)
    set(${out}_FLAGS -mcpu=cortex-m33 -mfpu=fpv5-sp-d16 -mfloat-abi=hard -mthumb)
    set(${out}_TRIPLE thumbv8m.main-none-eabihf)
    set(${out}_FPU ON)
    set(${out}_MACHINE mps2-an505)
    set(${out}_LD mps2_an505.ld)
  else()
    string(REPLACE ";" ", " _ptp_cores_text "${PTP_CORES}")
    message(FATAL_ERROR "PTP_FW_CPU '${core}' is not a ptp core (one of: ${_ptp_cores_text})")
  endif()
endmacro()
