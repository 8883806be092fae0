# SPDX-License-Identifier: MIT
# ptp firmware examples for the QEMU MPS2 boards. A project of its own, configured with the
# arm-none-eabi toolchain file once per core (tests/firmware/run.cmake does this):
#   cmake -S examples/firmware -B build/fw-m4f -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake \
#         -DPTP_FW_CPU=m4f
# (or cmake/arm-clang.cmake for Clang + LLD; the cores are listed in cmake/ptp_cores.cmake).
cmake_minimum_required(VERSION 3.25)
project(ptp_firmware LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

set(PTP_FW_CPU "m4f" CACHE STRING "target core (cmake/ptp_cores.cmake: m0plus, m3, m4f, m7, m33)")
set(PTP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
# The numbered examples (NN_name.cpp) build the targets fw_<name>; support/ holds what they share
# (the platform layer, the linker scripts), probes/ the measurement images, board/ the STM32F405.
set(PTP_FW_EXAMPLES fw_fir_smc fw_learn_run fw_cm_nctf)
set(fw_fir_smc_SRC 01_fir_smc.cpp)
set(fw_learn_run_SRC 02_learn_run.cpp)
set(fw_cm_nctf_SRC 03_cm_nctf.cpp)

# The target kit (cmake/ptp_firmware.cmake, installed with the package): the core's flags, the
# firmware flags of both compilers, the startup, sections.ld and the heap guard.
include(${PTP_ROOT}/cmake/ptp_firmware.cmake)
ptp_core(${PTP_FW_CPU} core)
set(fpu_float ${core_FPU})
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(ptp_compiler gcc)
else()
  set(ptp_compiler clang)
endif()
set(compile_flags ${core_FLAGS} ${PTP_FW_COMPILE_FLAGS})

# The kit's startup and the examples' semihosting platform, compiled once for every image.
add_library(fw_startup OBJECT ${PTP_TARGET_KIT_DIR}/startup.cpp support/semihosting.cpp)
target_include_directories(fw_startup PRIVATE ${PTP_ROOT}/include)
target_compile_options(fw_startup PRIVATE ${compile_flags})
# fw_image(<target> <linker script> <sources>...): an image of this project on the kit
function(fw_image t script)
  add_executable(${t} ${ARGN} $<TARGET_OBJECTS:fw_startup>)
  target_include_directories(${t} PRIVATE ${PTP_ROOT}/include)
  ptp_firmware(${t} CORE ${PTP_FW_CPU} LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/support/${script} NO_STARTUP)
endfunction()

foreach(ex IN LISTS PTP_FW_EXAMPLES)
  fw_image(${ex} ${core_LD} ${${ex}_SRC})
  if(ex STREQUAL "fw_cm_nctf")  # its control step runs from RAM (ptp/core/placement.hpp)
    target_compile_definitions(${ex} PRIVATE "PTP_HOT_SECTION=\".ramfunc\"")
  endif()
endforeach()

# The STM32F405 board example (Cortex-M4F): fw_board runs on QEMU's netduinoplus2 with the virtual
# axis (tests/firmware/board.cmake); fw_board_real is the same firmware on the register-level
# STM32F4 axis (board/stm32f4_axis.hpp) and the real chip's timer values: built, not run;
# fw_board_torn hands the gains over without the mailbox, and its test expects torn sets.
if(PTP_FW_CPU STREQUAL "m4f")
  # _torn: the negative control of the hand-over; _slow: ten samples overrun the timer's period
  foreach(t fw_board fw_board_real fw_board_torn fw_board_slow)
    fw_image(${t} stm32f405.ld 04_board.cpp board/stm32f4_board.cpp)
    target_compile_definitions(${t} PRIVATE $<$<STREQUAL:${t},fw_board_real>:PTP_BOARD_REAL=1>
                                            $<$<STREQUAL:${t},fw_board_torn>:PTP_BOARD_TORN_CONTROL=1>
                                            $<$<STREQUAL:${t},fw_board_slow>:PTP_BOARD_SLOW_STEP=1>)
  endforeach()
  # the ILC's between-cycle update in the main loop while the interrupt keeps stepping
  fw_image(fw_board_ilc stm32f405.ld 05_board_ilc.cpp board/stm32f4_board.cpp)
  # the closed tuning loop (docs/tuning.md): firmware 1 logs step I and the P-only sweep
  # (LogRing + ptp::log frames over USART1); firmware 2 runs CM-NCTF from the headers ptp_tune
  # wrote from those logs into <this build>/tuned/, so it is built on demand, not by default
  fw_image(fw_board_log stm32f405.ld 07_board_log.cpp board/stm32f4_board.cpp)
  fw_image(fw_board_tuned stm32f405.ld 08_board_tuned.cpp board/stm32f4_board.cpp)
  # identifying the machine (docs/tuning.md step 1): firmware 1 excites the virtual stage and ball
  # screws and logs them; the ILC that ptp_tune designed from the stage's measured FRF (in
  # <this build>/tuned/ilc.hpp) runs in fw_board_ilc_designed, built on demand
  fw_image(fw_board_frf stm32f405.ld 09_board_frf.cpp board/stm32f4_board.cpp)
  fw_image(fw_board_ilc_designed stm32f405.ld 05_board_ilc.cpp board/stm32f4_board.cpp)
  target_compile_definitions(fw_board_ilc_designed PRIVATE PTP_BOARD_ILC_DESIGNED=1)
  target_include_directories(fw_board_ilc_designed PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
  set_target_properties(fw_board_ilc_designed PROPERTIES EXCLUDE_FROM_ALL ON)
  set_target_properties(fw_board_tuned PROPERTIES EXCLUDE_FROM_ALL ON)
  target_include_directories(fw_board_tuned PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
elseif(PTP_FW_CPU STREQUAL "m0plus")
  # the same two board examples in Q15.16 for an FPU-less core: ARMv6-M code, which the
  # netduinoplus2's Cortex-M4 runs (tests/firmware/board.cmake), and whose control interrupt
  # must reach no soft-double routine (tests/firmware/no_double.cmake). Built with both
  # compilers: their Mailbox, LogRing and ILC hand-over must link on ARMv6-M with Clang too
  # (no __atomic_* call: ptp/detail/atomic_word.hpp)
  fw_image(fw_board stm32f405.ld 04_board.cpp board/stm32f4_board.cpp)
  fw_image(fw_board_ilc stm32f405.ld 05_board_ilc.cpp board/stm32f4_board.cpp)
endif()

# Compile-time configuration (06_static.cpp): CM-NCTF + notch, P + FIR + SMC, and the empty image
# they are measured against (tests/firmware/static_config.cmake).
foreach(v none nctf fir ours)
  fw_image(fw_static_${v} ${core_LD} 06_static.cpp)
  string(TOUPPER ${v} V)
  target_compile_definitions(fw_static_${v} PRIVATE $<$<NOT:$<STREQUAL:${v},none>>:PTP_STATIC_${V}=1>)
endforeach()

# Per kernel of the list in bench/kernels.hpp (k_<name>): count_<name>, which steps the kernel on
# the recorded closed-loop samples between trace markers (tests/firmware/count.cmake), and for the
# rows with size = yes probe_<name> for the size report (size(probe) - size(probe_none)).
file(STRINGS ${PTP_ROOT}/bench/kernels.hpp probe_rows REGEX "^//@ [a-z0-9_]+,(yes|no),")
list(TRANSFORM probe_rows REPLACE "^//@ " "")
set(PTP_FW_PROBES none)
set(PTP_FW_SIZED none)  # size images only where the size report uses them (size = yes)
set(fw_size_images "")
foreach(row IN LISTS probe_rows)
  string(REGEX REPLACE ",.*" "" probe "${row}")
  list(APPEND PTP_FW_PROBES ${probe})
  if(row MATCHES "^[a-z0-9_]+,yes,")
    list(APPEND PTP_FW_SIZED ${probe})
  endif()
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PTP_ROOT}/bench/kernels.hpp)
# The kernels with a verify() (bench/kernels.hpp): their count images also check the outputs on
# the target against a plain reference loop (probes/block_verify.cpp, a translation unit of its own).
set(PTP_FW_VERIFIED fir fir_q15 fir_q15_narrow)
# The count images differ only in -DPTP_KERNEL, and parsing what block_probe.cpp includes was 70 %
# of each one's compile: they share one precompiled header of it (made by fw_count_pch, with the
# count images' flags and no kernel), which halves the firmware build. The code is the same with or
# without it (the disassembly compared); the size images, built only for docs, do without.
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fw_count_pch.cpp CONTENT "// the PCH's anchor\n")
add_library(fw_count_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/fw_count_pch.cpp)
target_include_directories(fw_count_pch PRIVATE ${PTP_ROOT}/include)
target_compile_options(fw_count_pch PRIVATE ${compile_flags} -fstack-usage)
target_compile_definitions(fw_count_pch PRIVATE PTP_COUNT=1 $<$<BOOL:${core_FPU}>:PTP_FW_FLOAT=1>)
target_precompile_headers(fw_count_pch PRIVATE <ptp/axis/position.hpp> <ptp/core/scalar.hpp> <cstdint>
                          <type_traits> ${PTP_ROOT}/bench/kernels.hpp
                          ${CMAKE_CURRENT_SOURCE_DIR}/support/platform.hpp)
foreach(pr IN LISTS PTP_FW_PROBES)
  set(kinds count)
  if(pr IN_LIST PTP_FW_SIZED)
    list(APPEND kinds probe)
  endif()
  foreach(kind IN LISTS kinds)
    set(t ${kind}_${pr})
    fw_image(${t} ${core_LD} probes/block_probe.cpp)
    target_compile_definitions(${t} PRIVATE PTP_KERNEL=k_${pr} $<$<STREQUAL:${kind},count>:PTP_COUNT=1>)
    if(kind STREQUAL "probe")
      # only the size report needs them (tools/make_docs.sh builds fw_sizes): not in the default
      # build, which the tests run on every core and compiler
      set_target_properties(${t} PROPERTIES EXCLUDE_FROM_ALL ON)
      list(APPEND fw_size_images ${t})
    else()
      # the step's own frame, from the compiler (the stack high-water mark is measured at run time)
      target_compile_options(${t} PRIVATE -fstack-usage)
      target_precompile_headers(${t} REUSE_FROM fw_count_pch)
      if(pr IN_LIST PTP_FW_VERIFIED)
        target_sources(${t} PRIVATE probes/block_verify.cpp)
        set_source_files_properties(probes/block_verify.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
        target_compile_definitions(${t} PRIVATE PTP_VERIFY=1)
      endif()
    endif()
  endforeach()
endforeach()
add_custom_target(fw_sizes DEPENDS ${fw_size_images} ${PTP_FW_EXAMPLES})

# Negative control for the M0+'s board model: an ARMv7-M instruction must fault there
# (tests/firmware/v6m_model.cmake; built on every core, run on the M0+'s and the M3's boards).
fw_image(fw_v7m_probe ${core_LD} probes/v7m_probe.cpp)

# Negative control for the no-heap link guard: this probe calls malloc and must fail to link
# (tests/firmware/heap_probe.cmake builds it on request and expects that link error).
add_executable(fw_heap_probe probes/heap_probe.cpp $<TARGET_OBJECTS:fw_startup>)
target_include_directories(fw_heap_probe PRIVATE ${PTP_ROOT}/include)
ptp_firmware(fw_heap_probe CORE ${PTP_FW_CPU} LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/support/${core_LD}
             NO_STARTUP)
set_target_properties(fw_heap_probe PROPERTIES EXCLUDE_FROM_ALL ON)
