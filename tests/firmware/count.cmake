# SPDX-License-Identifier: MIT
# ctest: exact instructions of every single step of one kernel on one core, and its budget.
#
# Runs count_<NAME>.elf and count_none.elf under QEMU with one instruction per translation block
# and the exec trace piped into ptp_trace_count (tests/firmware/trace_count.cpp): per step,
# the instructions between the markers. The kernel's figures are its counts minus none's (the
# same out-of-line call with no work, a constant). Writes one result line to
# RESULTS/<CORE>-<COMPILER>/<NAME>.txt (tools and the docs check read them) and fails when the
# kernel is over its line in BUDGETS (bench/budgets.csv): mean or worst instructions, or stack.
#
# Inputs: BIN (the firmware build), NAME, CORE, COMPILER, MACHINE, QEMU, COUNTER, BUDGETS, RESULTS.
cmake_minimum_required(VERSION 3.25)
foreach(v BIN NAME CORE COMPILER MACHINE QEMU COUNTER BUDGETS RESULTS)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "count.cmake: ${v} not set")
  endif()
endforeach()

include(${CMAKE_CURRENT_LIST_DIR}/trace_run.cmake)

trace_run(${BIN}/count_none.elf none_stats none_out)
string(REGEX MATCH "all ([0-9]+) [0-9.]+ ([0-9]+)" m "${none_stats}")
set(none_min ${CMAKE_MATCH_1})
if(NOT m OR NOT CMAKE_MATCH_1 EQUAL CMAKE_MATCH_2)
  message(FATAL_ERROR "the empty kernel's count is not constant:\n${none_stats}")
endif()

trace_run(${BIN}/count_${NAME}.elf stats out)
if(NOT stats MATCHES "all ([0-9]+) ([0-9.]+) ([0-9]+) ([0-9]+) (-?[0-9]+)")
  message(FATAL_ERROR "no counts for ${NAME}:\n${stats}\n${out}")
endif()
math(EXPR min "${CMAKE_MATCH_1} - ${none_min}")
math(EXPR max "${CMAKE_MATCH_3} - ${none_min}")
set(mean_raw ${CMAKE_MATCH_2})
set(worst_regime ${CMAKE_MATCH_5})
# mean - none with one decimal, in integer arithmetic (CMake has no floating point)
string(REGEX REPLACE "^([0-9]+)\\.([0-9])([0-9]).*" "\\1\\2\\3" mean_x100 "${mean_raw}")
math(EXPR mean_x10 "(${mean_x100} - ${none_min} * 100 + 5) / 10")
math(EXPR mean_i "${mean_x10} / 10")
math(EXPR mean_f "${mean_x10} % 10")
set(mean "${mean_i}.${mean_f}")

# every image prints the line: the mismatches of its check, or -1 for a kernel without one (a
# kernel with verify() must have its check built in: block_probe.cpp's static_assert), so a check
# that did not run cannot pass for one that found nothing
if(NOT out MATCHES "verify_mismatches (-?[0-9]+)")
  message(FATAL_ERROR "${NAME}: the image printed no verify_mismatches line:\n${out}")
endif()
if(NOT CMAKE_MATCH_1 EQUAL 0 AND NOT CMAKE_MATCH_1 EQUAL -1)
  message(FATAL_ERROR "${NAME}: ${CMAKE_MATCH_1} outputs differ from the plain reference loop on the target")
endif()
if(NOT out MATCHES "stack_bytes ([0-9]+)")
  message(FATAL_ERROR "no stack figure for ${NAME}:\n${out}")
endif()
set(stack ${CMAKE_MATCH_1})  # the whole depth below the caller's stack pointer (none's is ~4 B)
set(regime_name "-")
if(out MATCHES "regime ${worst_regime}\n([^\n]*)\n")
  set(regime_name "${CMAKE_MATCH_1}")
endif()
# the step's own frame as the compiler reports it (-fstack-usage)
set(frame "?")
file(GLOB su_files ${BIN}/CMakeFiles/count_${NAME}.dir/probes/block_probe.cpp*.su)
foreach(su IN LISTS su_files)
  file(STRINGS ${su} su_lines REGEX "kernel_step")
  foreach(l IN LISTS su_lines)
    if(l MATCHES "\t([0-9]+)\t")
      set(frame ${CMAKE_MATCH_1})
    endif()
  endforeach()
endforeach()

set(line "${NAME},${CORE},${COMPILER},${min},${mean},${max},${regime_name},${stack},${frame}")
file(WRITE ${RESULTS}/${CORE}-${COMPILER}/${NAME}.txt "${line}\n")
message("${NAME} on ${CORE} (${COMPILER}): instructions per step min ${min}, mean ${mean}, max ${max} "
        "(worst: ${regime_name}); stack ${stack} B (step frame ${frame} B)")
string(REGEX MATCHALL "regime [0-9]+ [0-9]+ [0-9]+ [0-9.]+ [0-9]+" per "${stats}")
foreach(p IN LISTS per)
  message("  ${p}")
endforeach()

# the budget
file(STRINGS ${BUDGETS} budget_lines REGEX "^${NAME},${CORE},${COMPILER},")
if(NOT budget_lines)
  message(FATAL_ERROR "no budget for ${NAME} on ${CORE} (${COMPILER}) in ${BUDGETS}: add one")
endif()
list(GET budget_lines 0 b)
string(REPLACE "," ";" b "${b}")
list(GET b 3 b_mean)
list(GET b 4 b_max)
list(GET b 5 b_stack)
set(over "")
math(EXPR b_mean_x10 "${b_mean} * 10")
if(mean_x10 GREATER b_mean_x10)
  string(APPEND over " mean ${mean} > ${b_mean};")
endif()
if(max GREATER b_max)
  string(APPEND over " worst ${max} > ${b_max};")
endif()
if(stack GREATER b_stack)
  string(APPEND over " stack ${stack} B > ${b_stack} B;")
endif()
if(over)
  message(FATAL_ERROR "${NAME} on ${CORE} (${COMPILER}) is over its budget:${over}")
endif()
