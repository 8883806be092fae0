# SPDX-License-Identifier: MIT
# ctest: the board logs its own design experiments and the host tunes from them (the first half of
# the closed tuning loop, docs/tuning.md). fw_board_log runs paper 2's step I and the P-only gain
# sweep in TIM2's interrupt on the virtual axes and sends them as two tables of ptp::log frames
# over USART1, captured to a file. `ptp_tune decode` makes the CSVs, `ptp_tune nct` the NCT and
# `ptp_tune pi` the PI gains. Every frame must arrive, the NCT's top speed must be within 5 % of
# the host demo's step I (53.9 mm/s) and the ultimate gain within 5 % of the host demo's
# bisection on the same plants (the "kpu" of docs/paper2_results.md). The headers are left in
# WORK for firmware 2 (board_tuned.cmake).
# Inputs: ELF, QEMU, TUNE (ptp_tune), WORK, RESULTS (docs/paper2_results.md).
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND timeout -s KILL 300 ${QEMU} -M netduinoplus2 -display none -monitor none
                        -serial file:${WORK}/uart.bin -icount shift=0,sleep=off -no-reboot -kernel ${ELF}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/uart.bin)
  message(FATAL_ERROR "the board run failed (${rc}):\n${out}\n${err}")
endif()
foreach(table 1 2)
  set(csv ${WORK}/step.csv)
  if(table EQUAL 2)
    set(csv ${WORK}/sweep.csv)
  endif()
  execute_process(COMMAND ${TUNE} decode --in ${WORK}/uart.bin --out ${csv} --table ${table}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT err MATCHES " 0 damaged, 0 missing, [0-9]+ rows\n"
     OR NOT err MATCHES "table 1: t_s,current_A,position_um,motor_um \\(2500 rows\\)"
     OR NOT err MATCHES "table 2: run,kp,current_pp_A \\(([0-9]+) rows\\)")
    message(FATAL_ERROR "decode (${rc}): not every frame arrived:\n${out}\n${err}")
  endif()
endforeach()
message("${err}")
set(sweep_rows ${CMAKE_MATCH_1})

# the host demo's figures on the same plants
file(STRINGS ${RESULTS} json REGEX "^\\{\"design\"")
string(JSON host_kpu GET "${json}" design kpu)

execute_process(COMMAND ${TUNE} nct --in ${WORK}/step.csv --out ${WORK}/nct.hpp --report ${WORK}/nct.md
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ptp_tune nct failed on the board's log (${rc}):\n${out}\n${err}")
endif()
file(READ ${WORK}/nct.md report)
if(NOT report MATCHES "NCT top speed \\| ([0-9.]+) mm/s")
  message(FATAL_ERROR "no top speed in the report:\n${report}")
endif()
set(top ${CMAKE_MATCH_1})
if(NOT report MATCHES "K \\(eq. 1\\) \\| ([0-9.]+) \\(mm/s\\)/A"
   OR NOT report MATCHES "alpha \\(chord\\) \\| ([0-9.]+) 1/s")
  message(FATAL_ERROR "no K or alpha in the report:\n${report}")
endif()
string(REGEX MATCH "K \\(eq. 1\\) \\| ([0-9.]+)" _ "${report}")
set(K ${CMAKE_MATCH_1})
string(REGEX MATCH "alpha \\(chord\\) \\| ([0-9.]+)" _ "${report}")
set(alpha ${CMAKE_MATCH_1})

execute_process(COMMAND ${TUNE} pi --in ${WORK}/sweep.csv --out ${WORK}/pi.hpp --report ${WORK}/pi.md
                        --K ${K} --alpha ${alpha} --us 6
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ptp_tune pi failed on the board's sweep (${rc}):\n${out}\n${err}")
endif()
file(READ ${WORK}/pi.md pi_report)
if(NOT pi_report MATCHES "\\| K_Pu \\| ([0-9.]+) \\|")
  message(FATAL_ERROR "no K_Pu in the report:\n${pi_report}")
endif()
set(kpu ${CMAKE_MATCH_1})

# |a - b| <= pct % of b, in integer micro-units (CMake's math has no floating point)
include(${CMAKE_CURRENT_LIST_DIR}/decimal.cmake)
function(within what a b pct)
  ptp_decimal(a_u "${a}" 6)
  ptp_decimal(b_u "${b}" 6)
  math(EXPR diff "${a_u} - ${b_u}")
  if(diff LESS 0)
    math(EXPR diff "-${diff}")
  endif()
  math(EXPR lim "${b_u} * ${pct} / 100")
  if(diff GREATER lim)
    message(FATAL_ERROR "${what}: the board gives ${a}, the host demo ${b} (more than ${pct} % apart)")
  endif()
  message("${what}: board ${a}, host demo ${b} (within ${pct} %)")
endfunction()
within("NCT top speed, mm/s" ${top} 53.9 5)
within("ultimate gain K_Pu (${sweep_rows} experiments)" ${kpu} ${host_kpu} 5)
