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
set(PTP_FW_EXAMPLES fw_fir_smc fw_learn_run fw_cm_nctf)

include(${PTP_ROOT}/cmake/ptp_cores.cmake)
ptp_core(${PTP_FW_CPU} core)
set(cpu ${core_FLAGS})
set(fpu_float ${core_FPU})

# GCC (cmake/arm-none-eabi.cmake) or Clang + LLD (cmake/arm-clang.cmake), the same flags where
# both have them. Clang gets -fno-builtin instead of -ffreestanding: in freestanding mode Clang
# treats main as an ordinary function and mangles it (_Z4mainv), so the startup's call to main
# would not link; -fno-builtin keeps the part that matters for speed (no loop turned into a call
# of newlib-nano's byte-wise memmove). -fomit-frame-pointer: Clang keeps r7 as a frame pointer
# on Arm otherwise (GCC omits it at -O2).
set(compile_flags ${cpu} -O2 -fno-exceptions -fno-rtti -fno-threadsafe-statics
    -fno-use-cxa-atexit -ffunction-sections -fdata-sections -ffp-contract=off
    -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Werror)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND compile_flags -ffreestanding)
  set(ptp_compiler gcc)
  # newlib-nano by specs; GNU ld 2.39+ warns about the RWX RAM segment that holds .ramfunc
  set(link_libs -nostartfiles --specs=nano.specs -Wl,--no-warn-rwx-segments)
  set(fw_libs m)
elseif(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(ptp_compiler clang)
  list(APPEND compile_flags -fno-builtin -fomit-frame-pointer)
  set(link_libs "")  # -nostdlib, then newlib-nano, libm and libgcc by path (arm-clang.cmake)
  set(fw_libs "")
else()
  message(FATAL_ERROR "the firmware examples build with arm-none-eabi-gcc or Clang, not "
                      "${CMAKE_CXX_COMPILER_ID}")
endif()
# The no-heap guard: any use of the allocator becomes an undefined __wrap_* symbol at link time.
set(link_common ${cpu} -L${CMAKE_CURRENT_SOURCE_DIR} ${link_libs} -Wl,--gc-sections
    -Wl,--wrap=malloc,--wrap=_malloc_r,--wrap=calloc,--wrap=realloc,--wrap=free
    -Wl,--wrap=_sbrk,--wrap=_sbrk_r,--wrap=_Znwj,--wrap=_Znaj)
set(link_flags -T${CMAKE_CURRENT_SOURCE_DIR}/${core_LD} ${link_common})
find_program(PTP_ARM_SIZE NAMES arm-none-eabi-size llvm-size llvm-size-14 REQUIRED)

# The startup code, compiled once and linked into every image.
add_library(fw_startup OBJECT startup.cpp)
target_include_directories(fw_startup PRIVATE ${PTP_ROOT}/include)
target_compile_options(fw_startup PRIVATE ${compile_flags})

foreach(ex IN LISTS PTP_FW_EXAMPLES)
  add_executable(${ex} ${ex}.cpp $<TARGET_OBJECTS:fw_startup>)
  set_target_properties(${ex} PROPERTIES SUFFIX ".elf")
  target_include_directories(${ex} PRIVATE ${PTP_ROOT}/include)
  target_compile_options(${ex} PRIVATE ${compile_flags})
  if(fpu_float)
    target_compile_definitions(${ex} PRIVATE PTP_FW_FLOAT=1)
  endif()
  target_link_options(${ex} PRIVATE ${link_flags})
  target_link_libraries(${ex} PRIVATE ${fw_libs})
    if(ex STREQUAL "fw_cm_nctf")  # its control step runs from RAM (ptp/placement.hpp)
    target_compile_definitions(${ex} PRIVATE "PTP_HOT_SECTION=\".ramfunc\"")
  endif()
  add_custom_command(TARGET ${ex} POST_BUILD
    COMMAND ${PTP_ARM_SIZE} -A $<TARGET_FILE:${ex}> > $<TARGET_FILE:${ex}>.size.txt VERBATIM)
endforeach()

# The STM32F405 board example (Cortex-M4F): fw_board runs on QEMU's netduinoplus2 with the virtual
# axis (tests/firmware/board.cmake); fw_board_real is the same firmware on the register-level
# STM32F4 axis (board/stm32f4_axis.hpp) and the real chip's timer values: built, not run;
# fw_board_torn hands the gains over without the mailbox, and its test expects torn sets.
if(PTP_FW_CPU STREQUAL "m4f")
  foreach(t fw_board fw_board_real fw_board_torn)  # _torn: the negative control of the hand-over
    add_executable(${t} fw_board.cpp board/stm32f4_board.cpp $<TARGET_OBJECTS:fw_startup>)
    set_target_properties(${t} PROPERTIES SUFFIX ".elf")
    target_include_directories(${t} PRIVATE ${PTP_ROOT}/include)
    target_compile_options(${t} PRIVATE ${compile_flags})
    target_compile_definitions(${t} PRIVATE PTP_FW_FLOAT=1 $<$<STREQUAL:${t},fw_board_real>:PTP_BOARD_REAL=1>
                                            $<$<STREQUAL:${t},fw_board_torn>:PTP_BOARD_TORN_CONTROL=1>)
    target_link_options(${t} PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/stm32f405.ld ${link_common})
    target_link_libraries(${t} PRIVATE ${fw_libs})
  endforeach()
  # the ILC's between-cycle update in the main loop while the interrupt keeps stepping
  add_executable(fw_board_ilc fw_board_ilc.cpp board/stm32f4_board.cpp $<TARGET_OBJECTS:fw_startup>)
  set_target_properties(fw_board_ilc PROPERTIES SUFFIX ".elf")
  target_include_directories(fw_board_ilc PRIVATE ${PTP_ROOT}/include)
  target_compile_options(fw_board_ilc PRIVATE ${compile_flags})
  target_compile_definitions(fw_board_ilc PRIVATE PTP_FW_FLOAT=1)
  target_link_options(fw_board_ilc PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/stm32f405.ld ${link_common})
  target_link_libraries(fw_board_ilc PRIVATE ${fw_libs})
endif()

# Compile-time configuration (fw_static.cpp): CM-NCTF + notch, P + FIR + SMC, and the empty image
# they are measured against (tests/firmware/static_config.cmake).
foreach(v none nctf fir)
  set(t fw_static_${v})
  add_executable(${t} fw_static.cpp $<TARGET_OBJECTS:fw_startup>)
  set_target_properties(${t} PROPERTIES SUFFIX ".elf")
  target_include_directories(${t} PRIVATE ${PTP_ROOT}/include)
  target_compile_options(${t} PRIVATE ${compile_flags})
  string(TOUPPER ${v} V)
  target_compile_definitions(${t} PRIVATE $<$<BOOL:${fpu_float}>:PTP_FW_FLOAT=1>
                                          $<$<NOT:$<STREQUAL:${v},none>>:PTP_STATIC_${V}=1>)
  target_link_options(${t} PRIVATE ${link_flags})
  target_link_libraries(${t} PRIVATE ${fw_libs})
  add_custom_command(TARGET ${t} POST_BUILD
    COMMAND ${PTP_ARM_SIZE} -A $<TARGET_FILE:${t}> > $<TARGET_FILE:${t}>.size.txt VERBATIM)
endforeach()

# Per kernel of probes.csv (bench/kernels.hpp, k_<name>): count_<name>, which steps the kernel on
# the recorded closed-loop samples between trace markers (tests/firmware/count.cmake), and for the
# rows with size = yes probe_<name> for the size report (size(probe) - size(probe_none)).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/probes.csv probe_rows REGEX "^[a-z0-9_]+,(yes|no),")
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
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/probes.csv)
foreach(pr IN LISTS PTP_FW_PROBES)
  set(kinds count)
  if(pr IN_LIST PTP_FW_SIZED)
    list(APPEND kinds probe)
  endif()
  foreach(kind IN LISTS kinds)
    set(t ${kind}_${pr})
    add_executable(${t} block_probe.cpp $<TARGET_OBJECTS:fw_startup>)
    set_target_properties(${t} PROPERTIES SUFFIX ".elf")
    target_include_directories(${t} PRIVATE ${PTP_ROOT}/include)
    target_compile_options(${t} PRIVATE ${compile_flags})
    target_compile_definitions(${t} PRIVATE PTP_KERNEL=k_${pr} $<$<BOOL:${fpu_float}>:PTP_FW_FLOAT=1>
                                            $<$<STREQUAL:${kind},count>:PTP_COUNT=1>)
    target_link_options(${t} PRIVATE ${link_flags})
    target_link_libraries(${t} PRIVATE ${fw_libs})
    if(kind STREQUAL "probe")
      # only the size report needs them (tools/make_docs.sh builds fw_sizes): not in the default
      # build, which the tests run on every core and compiler
      set_target_properties(${t} PROPERTIES EXCLUDE_FROM_ALL ON)
      list(APPEND fw_size_images ${t})
      add_custom_command(TARGET ${t} POST_BUILD
        COMMAND ${PTP_ARM_SIZE} -A $<TARGET_FILE:${t}> > $<TARGET_FILE:${t}>.size.txt VERBATIM)
    else()
      # the step's own frame, from the compiler (the stack high-water mark is measured at run time)
      target_compile_options(${t} PRIVATE -fstack-usage)
    endif()
  endforeach()
endforeach()

add_custom_target(fw_sizes DEPENDS ${fw_size_images} ${PTP_FW_EXAMPLES})

# Negative control for the no-heap link guard: this probe calls malloc and must fail to link
# (tests/firmware/heap_probe.cmake builds it on request and expects that link error).
add_executable(fw_heap_probe heap_probe.cpp startup.cpp)
set_target_properties(fw_heap_probe PROPERTIES SUFFIX ".elf" EXCLUDE_FROM_ALL ON)
target_include_directories(fw_heap_probe PRIVATE ${PTP_ROOT}/include)
target_compile_options(fw_heap_probe PRIVATE ${cpu} -O2 -fno-exceptions -fno-rtti)
target_link_options(fw_heap_probe PRIVATE ${link_flags})
