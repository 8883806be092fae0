# SPDX-License-Identifier: MIT
# ptp's target kit: turn an executable into a bare-metal Cortex-M firmware image. Installed with
# the package next to the toolchain files (find_package(ptp) includes it), and used by ptp's own
# firmware examples, so the walkthrough of docs/firmware.md and the examples build the same way.
#
#   cmake -DCMAKE_TOOLCHAIN_FILE=<prefix>/share/cmake/ptp/arm-none-eabi.cmake -DPTP_FW_CPU=m4f ...
#   find_package(ptp REQUIRED)
#   add_executable(app main.cpp)
#   ptp_firmware(app CORE m4f FLASH 0x00000000 256K RAM 0x20000000 16K)
#
# ptp_firmware(<target> CORE <core> (FLASH <origin> <size> RAM <origin> <size> | LINKER_SCRIPT <file>)
#              [STACK <bytes>] [NO_STARTUP])
#   CORE: a core of ptp_cores.cmake; its flags, and float or not (PTP_FW_FLOAT is defined when
#   the core has an FPU for float). FLASH/RAM: the memory of the part, from which a linker
#   script is generated (target/memory.ld.in + target/sections.ld); or your own LINKER_SCRIPT
#   that INCLUDEs sections.ld (the kit directory is on the linker's search path). STACK: the
#   RAM the link must leave free for the stack (default 4K). The kit's startup (target/startup.cpp:
#   vector table, weak handlers, no semihosting) is added unless NO_STARTUP.
# Also: the firmware flags (no exceptions/RTTI, sections for --gc-sections, the strict warnings as
# errors) and the heap guard (-Wl,--wrap=malloc,...: any allocation fails to link). The
# optimisation is the build type's: -O2 without one and for Release (CMake's -O3 grows the
# unrolled steps for little), -Os for MinSizeRel, -O0 -g for Debug, -O2 -g for RelWithDebInfo.
# With Clang a build directory serves the one core its toolchain file was configured for
# (PTP_FW_CPU: its libraries); a target for another core is a configure error.
include_guard(GLOBAL)
include(${CMAKE_CURRENT_LIST_DIR}/ptp_cores.cmake)
set(PTP_TARGET_KIT_DIR ${CMAKE_CURRENT_LIST_DIR}/target)

# The compile and link flags of a firmware image, by compiler (GCC or Clang + LLD).
set(PTP_FW_COMPILE_FLAGS $<$<OR:$<STREQUAL:$<CONFIG>,>,$<CONFIG:Release>>:-O2>
    -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit
    -ffunction-sections -fdata-sections -ffp-contract=off
    -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Werror
    -Wdouble-promotion -Wfloat-conversion -Wcast-align -Wnull-dereference)
set(PTP_FW_LINK_FLAGS -Wl,--gc-sections
    -Wl,--wrap=malloc,--wrap=_malloc_r,--wrap=calloc,--wrap=realloc,--wrap=free
    -Wl,--wrap=_sbrk,--wrap=_sbrk_r,--wrap=_Znwj,--wrap=_Znaj)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # -Wno-psabi: GCC notes that passing a small struct (a ptp::fixed) by value changed ABI in
  # GCC 9 on every such call; ptp is header-only and built with one compiler, so it cannot matter
  list(APPEND PTP_FW_COMPILE_FLAGS -ffreestanding -Wno-psabi)
  # newlib-nano by specs; GNU ld 2.39+ warns about the RWX RAM segment that holds .ramfunc
  list(APPEND PTP_FW_LINK_FLAGS -nostartfiles --specs=nano.specs -Wl,--no-warn-rwx-segments)
  set(PTP_FW_LIBS m)
elseif(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # -fno-builtin instead of -ffreestanding: in freestanding mode Clang treats main as an ordinary
  # function and mangles it (_Z4mainv), so the startup's call would not link; -fno-builtin keeps
  # the part that matters (no loop turned into a call of newlib-nano's byte-wise memmove).
  # -fomit-frame-pointer: Clang keeps r7 as a frame pointer on Arm otherwise.
  list(APPEND PTP_FW_COMPILE_FLAGS -fno-builtin -fomit-frame-pointer)
  set(PTP_FW_LIBS "")  # -nostdlib; newlib-nano, libm and libgcc by path (arm-clang.cmake)
else()
  message(FATAL_ERROR "ptp firmware builds with arm-none-eabi-gcc or Clang, not ${CMAKE_CXX_COMPILER_ID}")
endif()
find_program(PTP_ARM_SIZE NAMES arm-none-eabi-size llvm-size llvm-size-14)

function(ptp_firmware target)
  cmake_parse_arguments(PARSE_ARGV 1 a "NO_STARTUP" "CORE;LINKER_SCRIPT;STACK" "FLASH;RAM")
  if(NOT a_CORE)
    message(FATAL_ERROR "ptp_firmware(${target}): CORE is required (${PTP_CORES})")
  endif()
  ptp_core(${a_CORE} c)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND DEFINED PTP_FW_CPU AND NOT a_CORE STREQUAL PTP_FW_CPU)
    message(FATAL_ERROR "ptp_firmware(${target}): CORE ${a_CORE}, but this Clang build directory "
                        "links the libraries of PTP_FW_CPU=${PTP_FW_CPU} (arm-clang.cmake): configure "
                        "a build directory with -DPTP_FW_CPU=${a_CORE} for it")
  endif()
  if(NOT a_STACK)
    set(a_STACK 4K)
  endif()
  if(a_LINKER_SCRIPT)
    set(script ${a_LINKER_SCRIPT})
  else()
    list(LENGTH a_FLASH nf)
    list(LENGTH a_RAM nr)
    if(NOT nf EQUAL 2 OR NOT nr EQUAL 2)
      message(FATAL_ERROR "ptp_firmware(${target}): FLASH <origin> <size> and RAM <origin> <size>, "
                          "or LINKER_SCRIPT")
    endif()
    set(PTP_TARGET ${target})
    list(GET a_FLASH 0 PTP_FLASH_ORIGIN)
    list(GET a_FLASH 1 PTP_FLASH_SIZE)
    list(GET a_RAM 0 PTP_RAM_ORIGIN)
    list(GET a_RAM 1 PTP_RAM_SIZE)
    set(PTP_STACK ${a_STACK})
    set(script ${CMAKE_CURRENT_BINARY_DIR}/${target}.ld)
    configure_file(${PTP_TARGET_KIT_DIR}/memory.ld.in ${script} @ONLY)
  endif()
  if(NOT a_NO_STARTUP)
    target_sources(${target} PRIVATE ${PTP_TARGET_KIT_DIR}/startup.cpp)
  endif()
  if(TARGET ptp::ptp)
    target_link_libraries(${target} PRIVATE ptp::ptp)
  endif()
  target_compile_options(${target} PRIVATE ${c_FLAGS} ${PTP_FW_COMPILE_FLAGS})
  if(c_FPU)
    target_compile_definitions(${target} PRIVATE PTP_FW_FLOAT=1)
  endif()
  target_link_options(${target} PRIVATE ${c_FLAGS} -L${PTP_TARGET_KIT_DIR} -T${script} ${PTP_FW_LINK_FLAGS})
  target_link_libraries(${target} PRIVATE ${PTP_FW_LIBS})
  set_target_properties(${target} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${script})
  if(PTP_ARM_SIZE)
    add_custom_command(TARGET ${target} POST_BUILD
      COMMAND ${PTP_ARM_SIZE} -A $<TARGET_FILE:${target}> > $<TARGET_FILE:${target}>.size.txt VERBATIM)
  endif()
endfunction()
