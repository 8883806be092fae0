# ctest: the board logs its own experiment and the host tunes from it. fw_board_log runs paper 2's
# step I in TIM2's interrupt on the virtual Y axis and sends every sample as a ptp::log frame over
# USART1, captured to a file; `ptp_tune decode` makes the CSV, `ptp_tune nct` the NCT. Every frame
# must arrive (none damaged or missing, 2500 rows), and the NCT's top speed must be within 5 % of
# the host demo's step I on the same plant (53.9 mm/s, docs/paper2_results.md).
# Inputs: ELF, QEMU, TUNE (ptp_tune), WORK.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND timeout -s KILL 120 ${QEMU} -M netduinoplus2 -display none -monitor none
                        -serial file:${WORK}/uart.bin -icount shift=0,sleep=off -no-reboot -kernel ${ELF}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/uart.bin)
  message(FATAL_ERROR "the board run failed (${rc}):\n${out}\n${err}")
endif()
execute_process(COMMAND ${TUNE} decode --in ${WORK}/uart.bin --out ${WORK}/step.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${err}")
if(NOT rc EQUAL 0 OR NOT err MATCHES "2501 frames, 0 damaged, 0 missing, 2500 rows")
  message(FATAL_ERROR "decode (${rc}): not every frame arrived:\n${out}\n${err}")
endif()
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
# within 5 % of 53.9, in integer arithmetic: |top * 1000 - 53900| <= 2695
string(REGEX REPLACE "^([0-9]+)\\.([0-9][0-9][0-9]).*" "\\1\\2" milli "${top}")
math(EXPR diff "${milli} - 53900")
if(diff LESS 0)
  math(EXPR diff "-${diff}")
endif()
if(diff GREATER 2695)
  message(FATAL_ERROR "NCT top speed ${top} mm/s from the board's log, the host's is 53.9 mm/s")
endif()
message("the board's own log gives an NCT top speed of ${top} mm/s (host demo 53.9)")
