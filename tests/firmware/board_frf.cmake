# SPDX-License-Identifier: MIT
# ctest firmware.board_frf.m4f: identifying the machine on the board, the whole chain (docs/tuning.md
# step 1). fw_board_frf excites paper 1's virtual stage and paper 2's virtual ball screw (nominal,
# the nut x0.1, the table x5) with the loop closed and logs them over USART1; `ptp_tune decode` and
# `ptp_tune frf` estimate each FRF. Checked:
#   - every frame arrived (the rows of each table);
#   - each measured FRF against its plant's model (ptp_frf_check): every trusted point within 1 dB
#     and 5 degrees, over 1-500 Hz for the stage and up to the nut mode for the screws, with at
#     least 90 % of those points trusted;
#   - the notch that `ptp_tune nct --frf` takes from each screw's FRF within 3 % of its nut mode
#     (the NCT from firmware.board_log's step I, in STEP);
#   - `ptp_tune ilc` designs the ILC for the base move from the measured FRF and from the model's;
#     each is built into fw_board_ilc_designed (in BIN) and run: the measured design meets paper 1's
#     targets (overshoot <= 8 um, 5 um-settling <= 3 ms, max error <= 20 um) by the model design's
#     cycle, +-1.
# Inputs: ELF, BIN, QEMU, TUNE (ptp_tune), CHECK (ptp_frf_check), STEP, WORK.
cmake_minimum_required(VERSION 3.25)
foreach(v ELF BIN QEMU TUNE CHECK STEP WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "board_frf.cmake: ${v} not set")
  endif()
endforeach()
if(NOT EXISTS ${STEP})
  message(FATAL_ERROR "${STEP} is missing: firmware.board_log must run first")
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

# run CMD... in WORK, failing with its output unless it exits 0; its stdout in `out`
function(step what)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${o}\n${e}")
  endif()
  set(out "${o}" PARENT_SCOPE)
  set(err "${e}" PARENT_SCOPE)
endfunction()
include(${CMAKE_CURRENT_LIST_DIR}/decimal.cmake)

step("the board run" timeout -s KILL 300 ${QEMU} -M netduinoplus2 -display none -monitor none
     -serial file:${WORK}/uart.bin -icount shift=0,sleep=off -no-reboot -kernel ${ELF})
set(plants stage screw screw_soft screw_heavy)
set(rows 20000 20000 20000 20000)
foreach(t 1 2 3 4)
  step("decode" ${TUNE} decode --in uart.bin --out table${t}.csv --table ${t})
  math(EXPR i "${t} - 1")
  list(GET rows ${i} n)
  if(NOT err MATCHES " 0 damaged, 0 missing, "
     OR NOT err MATCHES "table ${t}: excitation,command,position \\(${n} rows\\)")
    message(FATAL_ERROR "decode: not every frame of table ${t} arrived (${n} rows expected):\n${err}")
  endif()
endforeach()

# the FRFs: the stage's 1 Hz needs 2 s segments; the screws' modes a fine grid (100 points a decade)
step("ptp_tune frf (the stage)" ${TUNE} frf --in table1.csv --out frf_stage.csv --report frf_stage.md
     --period 0.001 --f-min 1 --f-max 500 --segment 2048 --overlap 0.667 --skip-s 1)
set(failed "")
foreach(t 2 3 4)
  math(EXPR i "${t} - 1")
  list(GET plants ${i} p)
  step("ptp_tune frf (${p})" ${TUNE} frf --in table${t}.csv --out frf_${p}.csv --report frf_${p}.md
       --period 0.0002 --f-min 20 --f-max 2000 --segment 4096 --skip-s 0.5 --resonance-order 2
       --per-decade 100)
endforeach()
foreach(p IN LISTS plants)
  set(hi mode)
  set(lo 20)
  if(p STREQUAL "stage")
    set(hi 500)
    set(lo 1)
  endif()
  execute_process(COMMAND ${CHECK} compare ${p} frf_${p}.csv ${lo} ${hi} WORKING_DIRECTORY ${WORK}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  string(REGEX MATCH "${p}: [^\n]*" verdict "${o}")
  message("${verdict}")
  if(NOT rc EQUAL 0)
    message("${o}${e}")
    string(APPEND failed " the ${p}'s FRF;")
  endif()
endforeach()

# the notch from each screw's measured FRF (the NCT from the board's own step I)
foreach(p screw screw_soft screw_heavy)
  step("ptp_tune nct --frf (${p})" ${TUNE} nct --in ${STEP} --frf frf_${p}.csv --out nct_${p}.hpp
       --report nct_${p}.md --d-micro-um 0.2)
  file(READ ${WORK}/nct_${p}.hpp h)
  if(NOT h MATCHES "kNotchHz = ([0-9.]+);[^\n]*measured FRF")
    message(FATAL_ERROR "no notch from the measured FRF in nct_${p}.hpp:\n${h}")
  endif()
  set(notch ${CMAKE_MATCH_1})
  step("ptp_frf_check mode" ${CHECK} mode ${p})
  string(STRIP "${out}" mode)
  ptp_decimal(n_u ${notch} 6)
  ptp_decimal(m_u ${mode} 6)
  math(EXPR diff "${n_u} - ${m_u}")
  if(diff LESS 0)
    math(EXPR diff "-${diff}")
  endif()
  math(EXPR bp "${diff} * 10000 / ${m_u}")  # hundredths of a percent
  math(EXPR pct "${bp} / 100")
  math(EXPR frac "${bp} % 100 + 100")
  string(SUBSTRING ${frac} 1 2 frac)
  set(verdict "within 3 %")
  math(EXPR lim "${m_u} * 3 / 100")
  if(diff GREATER lim)
    set(verdict "MORE than 3 % off")
    string(APPEND failed " the ${p}'s notch;")
  endif()
  message("${p}: the notch from the measured FRF ${notch} Hz, the nut mode ${mode} Hz "
          "(${pct}.${frac} %, ${verdict})")
endforeach()

# the ILC for the base move (4000 counts in 15 ms, P at 3.2768 codes per count, a 160-sample
# cycle), cold, from the measured FRF and from the model's; each built and run on the board
step("ptp_frf_check model" ${CHECK} model stage frf_model.csv)
set(first "")
foreach(src model stage)
  step("ptp_tune ilc (${src})" ${TUNE} ilc --in frf_${src}.csv --out ilc_${src}.hpp --report ilc_${src}.md
       --kp 3.2768 --move 4000 --move-s 0.015 --cycle-s 0.16 --warm-cycles 0)
  configure_file(${WORK}/ilc_${src}.hpp ${BIN}/tuned/ilc.hpp COPYONLY)
  file(LOCK ${BIN}/ptp-build.lock GUARD PROCESS TIMEOUT 600)  # one build at a time in BIN (board_tuned)
  step("building fw_board_ilc_designed from ilc_${src}.hpp"
       ${CMAKE_COMMAND} --build ${BIN} --target fw_board_ilc_designed)
  file(LOCK ${BIN}/ptp-build.lock RELEASE)
  step("fw_board_ilc_designed (${src})" timeout -s KILL 300 ${QEMU} -M netduinoplus2 -display none
       -monitor none -serial stdio -serial null -icount shift=0,sleep=off -no-reboot
       -kernel ${BIN}/fw_board_ilc_designed.elf)
  file(WRITE ${WORK}/ilc_${src}.txt "${out}")
  if(NOT out MATCHES "exit 0")
    message(FATAL_ERROR "fw_board_ilc_designed (${src}) failed:\n${out}")
  endif()
  set(met 0)
  set(line "")
  foreach(c RANGE 1 12)
    set(re "ilc_cycle${c}\\.overshoot_nm (-?[0-9]+)\nilc_cycle${c}\\.settle_samples ([0-9]+)\n")
    string(APPEND re "ilc_cycle${c}\\.max_err_nm ([0-9]+)\n")
    if(NOT out MATCHES "${re}")
      message(FATAL_ERROR "no metrics for cycle ${c} (${src}):\n${out}")
    endif()
    string(APPEND line " ${c}: ${CMAKE_MATCH_1}/${CMAKE_MATCH_2}/${CMAKE_MATCH_3}")
    if(met EQUAL 0 AND CMAKE_MATCH_1 LESS_EQUAL 8000 AND CMAKE_MATCH_2 LESS_EQUAL 3
       AND CMAKE_MATCH_3 LESS_EQUAL 20000)
      set(met ${c})
    endif()
  endforeach()
  file(STRINGS ${WORK}/ilc_${src}.hpp design REGEX "kIlc(K|TauSamples|BandHz|Sections) =")
  list(TRANSFORM design REPLACE "^inline constexpr [a-z]+ ([A-Za-z]+ = [0-9.]+);.*" "\\1")
  list(JOIN design ", " design)
  set(label "the model's FRF")
  if(src STREQUAL "stage")
    set(label "the measured FRF")
  endif()
  message("ILC from ${label} (${design}): overshoot nm / settle samples / max error nm per cycle:${line}")
  if(met EQUAL 0)
    message("  never meets the targets in 12 cycles")
    string(APPEND failed " the ${src} ILC design;")
    set(met 99)
  else()
    message("  meets the targets at cycle ${met}")
  endif()
  list(APPEND first ${met})
endforeach()
list(GET first 0 from_model)
list(GET first 1 from_measured)
math(EXPR d "${from_measured} - ${from_model}")
if(d GREATER 1 OR d LESS -1)
  string(APPEND failed " the measured design's cycle ${from_measured} against the model's ${from_model};")
endif()
if(failed)
  message(FATAL_ERROR "board_frf:${failed}")
endif()
message("the design from the measured FRF meets the targets at cycle ${from_measured}, "
        "the model's at ${from_model}")
