# SPDX-License-Identifier: MIT
# ctest: the second half of the closed tuning loop (docs/tuning.md). The headers that ptp_tune nct
# and pi wrote from the board's own logs (board_log.cmake, in TUNED) build firmware 2
# (fw_board_tuned: CM-NCTF configured at compile time from them) in the firmware build BIN; it
# runs on QEMU netduinoplus2 and contours the 5 mm circle and circle B on the virtual XY table.
# Radial and per-axis errors must be within 25 % of the host demo's (docs/paper2_results.md, CM-NCTF,
# LuGre friction).
# Inputs: BIN, TUNED, QEMU, RESULTS.
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/decimal.cmake)
foreach(h nct pi)
  if(NOT EXISTS ${TUNED}/${h}.hpp)
    message(FATAL_ERROR "${TUNED}/${h}.hpp is missing: firmware.board_log must run first")
  endif()
  configure_file(${TUNED}/${h}.hpp ${BIN}/tuned/${h}.hpp COPYONLY)
endforeach()
file(LOCK ${BIN}/ptp-build.lock GUARD PROCESS TIMEOUT 600)  # one build at a time in BIN (board_frf)
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BIN} --target fw_board_tuned
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(LOCK ${BIN}/ptp-build.lock RELEASE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the generated headers do not build firmware 2 (${rc}):\n${out}\n${err}")
endif()
execute_process(COMMAND timeout -s KILL 300 ${QEMU} -M netduinoplus2 -display none -monitor none
                        -serial stdio -icount shift=0,sleep=off -no-reboot -kernel ${BIN}/fw_board_tuned.elf
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "exit 0")
  message(FATAL_ERROR "firmware 2 failed (${rc}):\n${out}\n${err}")
endif()

file(STRINGS ${RESULTS} json REGEX "^\\{\"design\"")
string(JSON n LENGTH "${json}" contours)
math(EXPR last "${n} - 1")
set(failed "")
foreach(input circle_5mm_0.5Hz B)
  string(REGEX REPLACE "\\." "\\\\." re "${input}")
  if(NOT out MATCHES "${re}\nradial_pm ([0-9]+)\nmax_x_pm ([0-9]+)\nmax_y_pm ([0-9]+)\n")
    message(FATAL_ERROR "no figures for ${input}:\n${out}")
  endif()
  set(board_radial ${CMAKE_MATCH_1})
  set(board_max_x ${CMAKE_MATCH_2})
  set(board_max_y ${CMAKE_MATCH_3})
  foreach(i RANGE ${last})
    string(JSON in GET "${json}" contours ${i} input)
    string(JSON ctrl GET "${json}" contours ${i} controller)
    if(in STREQUAL input AND ctrl STREQUAL "cm_nctf")
      foreach(m radial max_x max_y)
        string(JSON host GET "${json}" contours ${i} ${m}_um)
        # host um -> pm, rounded; |board - host| <= 25 % of host
        ptp_decimal(host_pm7 "${host}" 7)  # tenths of a pm
        math(EXPR host_pm "(${host_pm7} + 5) / 10")
        math(EXPR diff "${board_${m}} - ${host_pm}")
        if(diff LESS 0)
          math(EXPR diff "-${diff}")
        endif()
        math(EXPR lim "${host_pm} / 4")
        set(verdict "within 25 %")
        if(diff GREATER lim)
          set(verdict "MORE than 25 % apart")
          string(APPEND failed " ${input}.${m}")
        endif()
        message("${input} ${m}: board ${board_${m}} pm, host demo ${host_pm} pm (${verdict})")
      endforeach()
    endif()
  endforeach()
endforeach()
if(failed)
  message(FATAL_ERROR "firmware 2 contours differ from the host demo:${failed}")
endif()
