# SPDX-License-Identifier: MIT
# ctest: the firmware image holds no allocator, exception or atexit machinery (toolchain.md).
# Inputs: ELF, NM (found at configure time).
cmake_minimum_required(VERSION 3.25)
if(NOT EXISTS "${NM}" OR NOT EXISTS "${ELF}")
  message(FATAL_ERROR "arm-none-eabi-nm '${NM}' or ${ELF} missing")
endif()
execute_process(COMMAND ${NM} ${ELF} OUTPUT_VARIABLE syms RESULT_VARIABLE rc)
foreach(bad malloc free realloc _malloc_r _free_r _sbrk _sbrk_r _Znwj _Znaj _ZdlPv __cxa_ __gxx_personality
            _Unwind_ atexit)
  if(bad MATCHES "_$")  # a prefix: any symbol starting with it
    string(REGEX MATCH "[ \t]${bad}[A-Za-z0-9_]*" hit "${syms}")
  else()
    string(REGEX MATCH "[ \t]${bad}\n" hit "${syms}")
  endif()
  if(hit)
    message(FATAL_ERROR "${ELF} contains '${hit}'")
  endif()
endforeach()
message("no heap, exception or atexit symbols in ${ELF}")
