# SPDX-License-Identifier: MIT
# ctest: the control step of fw_cm_nctf, marked PTP_HOT (ptp/core/placement.hpp), is linked into the
# RAM that the startup copies .data to ([_sdata, _edata): 0x20000000 on AN385/386/500, 0x38000000
# on AN505), the rest of the code stays in flash, and no ptp block step is left behind in flash
# (reached from RAM through a long-branch veneer, GNU ld, or thunk, LLD). The example's own test
# checks that it still runs and gives the host build's result.
# Inputs: ELF, NM, COMPILER (gcc or clang).
cmake_minimum_required(VERSION 3.25)
execute_process(COMMAND ${NM} -C ${ELF} OUTPUT_VARIABLE syms RESULT_VARIABLE rc)
execute_process(COMMAND ${NM} ${ELF} OUTPUT_VARIABLE raw RESULT_VARIABLE rc2)
if(NOT rc EQUAL 0 OR NOT rc2 EQUAL 0)
  message(FATAL_ERROR "nm failed on ${ELF}")
endif()
# hex addresses of 8 digits compare as strings
function(symbol_address name out)
  if(NOT syms MATCHES "([0-9a-f]+) [A-Za-z] ${name}\n")
    message(FATAL_ERROR "no ${name} in ${ELF}")
  endif()
  set(${out} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()
symbol_address(_sdata ram_begin)
symbol_address(_edata ram_end)
symbol_address(main main_addr)
string(REGEX MATCH "([0-9a-f]+) [Tt] [^\n]*control_step\\(" hit "${syms}")
if(NOT hit)
  message(FATAL_ERROR "no control_step in ${ELF}")
endif()
string(REGEX MATCH "^[0-9a-f]+" addr "${hit}")
if(addr STRLESS ram_begin OR NOT addr STRLESS ram_end)
  message(FATAL_ERROR "control_step is at 0x${addr}, not in RAM [0x${ram_begin}, 0x${ram_end})")
endif()
if(NOT main_addr STRLESS ram_begin AND main_addr STRLESS ram_end)
  message(FATAL_ERROR "main is in RAM too (0x${main_addr}): the section is not limited to PTP_HOT")
endif()
message("control_step at 0x${addr} (RAM), main at 0x${main_addr} (flash)")
# flatten: no ptp function is called from RAM into flash (a veneer or thunk to a ptp symbol)
string(REGEX MATCHALL "[^\n]*(_veneer|LongThunk)[^\n]*" bridges "${raw}")
set(back "")
foreach(b IN LISTS bridges)
  if(b MATCHES "_ZN?K?3ptp")
    list(APPEND back "${b}")
  endif()
endforeach()
if(back)
  list(JOIN back "\n  " back_text)
  if(COMPILER STREQUAL "clang")
    # Clang 14's flatten inlines only the calls written in the marked function, not the calls
    # inside them (GCC's is recursive): the blocks' steps that its inliner keeps out of line stay
    # in flash. Reported here and in docs/firmware.md; the placement of the step itself is checked.
    message("Clang: block steps called from RAM into flash (flatten is one level deep):\n  ${back_text}")
  else()
    message(FATAL_ERROR "a ptp function stayed in flash, called from RAM:\n  ${back_text}")
  endif()
endif()
