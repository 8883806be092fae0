# SPDX-License-Identifier: MIT
# The target tables of docs/benchmarks.md, from the exact per-step counts that the
# firmware.count.<kernel>.<core>[-clang] tests wrote (RESULTS/<core>-<compiler>/<kernel>.txt),
# for every core of cmake/ptp_cores.cmake and both compilers.
#
#   cmake -DRESULTS=... -DKERNELS=bench/kernels.hpp -DDOC=docs/benchmarks.md -DMODE=check \
#         -P target_tables.cmake
#   MODE=check: fail when the section between the markers differs (ctest docs.target_tables);
#   MODE=write: rewrite that section (tools/run_benchmarks.sh).
# Instruction counts are deterministic for a given compiler, so the committed doc can always be
# compared with the code; with another compiler version than the doc names, check is skipped.
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/ptp_cores.cmake)
set(cores ${PTP_CORES})
set(compilers gcc clang)
set(gcc_cores ${PTP_CORES})
set(clang_cores ${PTP_CORES_CLANG})
set(gcc_name GCC)
set(clang_name Clang)

file(STRINGS ${KERNELS} rows REGEX "^//@ [a-z0-9_]+,(yes|no),")  # the kernel list
list(TRANSFORM rows REPLACE "^//@ " "")
set(kernels "")
foreach(r IN LISTS rows)
  string(REGEX MATCH "^([a-z0-9_]+),[a-z]+,(.*)$" m "${r}")
  list(APPEND kernels ${CMAKE_MATCH_1})
  set(label_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
endforeach()

foreach(cc IN LISTS compilers)
  foreach(c IN LISTS ${cc}_cores)
    foreach(k IN LISTS kernels)
      set(f ${RESULTS}/${c}-${cc}/${k}.txt)
      if(NOT EXISTS ${f})
        if(MODE STREQUAL "check" AND cc STREQUAL "clang" AND NOT DEFINED CLANG)
          message("SKIPPED: no Clang counts on this machine (clang++ and ld.lld): the tables name both")
          return()
        endif()
        message(FATAL_ERROR "no count for ${k} on ${c} (${cc}, ${f}): run ctest -R firmware.count first")
      endif()
      file(STRINGS ${f} line LIMIT_COUNT 1)
      string(REPLACE "," ";" v "${line}")
      list(GET v 3 min_${k}_${c}_${cc})
      list(GET v 4 mean_${k}_${c}_${cc})
      list(GET v 5 max_${k}_${c}_${cc})
      list(GET v 6 regime_${k}_${c}_${cc})
      list(GET v 7 stack_${k}_${c}_${cc})
      list(GET v 8 frame_${k}_${c}_${cc})
    endforeach()
  endforeach()
endforeach()

set(md "")
foreach(cc IN LISTS compilers)
  string(APPEND md "${${cc}_name}: mean / worst executed instructions of one step over the recorded "
                   "closed-loop "
                   "samples, minus the empty kernel's call (`-O2`, the firmware flags):\n\n| kernel |")
  foreach(c IN LISTS ${cc}_cores)
    ptp_core(${c} t)
    string(APPEND md " ${t_NAME} |")
  endforeach()
  string(APPEND md "\n| --- |")
  foreach(c IN LISTS ${cc}_cores)
    string(APPEND md " --- |")
  endforeach()
  string(APPEND md "\n")
  foreach(k IN LISTS kernels)
    string(APPEND md "| ${label_${k}} |")
    foreach(c IN LISTS ${cc}_cores)
      string(APPEND md " ${mean_${k}_${c}_${cc}} / ${max_${k}_${c}_${cc}} |")
    endforeach()
    string(APPEND md "\n")
  endforeach()
  string(APPEND md "\n")
endforeach()

string(APPEND md "M4F in detail, both compilers: the single steps' minimum / mean / maximum, the regime "
                 "(branch) of the worst step, and the stack: the painted high-water mark below the caller's "
                 "stack pointer / the step function's own frame from `-fstack-usage` (bytes):\n\n")
string(APPEND md "| kernel | GCC min / mean / max | worst step | stack / frame | "
                 "Clang min / mean / max | worst step | stack / frame |\n"
                 "| --- | --- | --- | --- | --- | --- | --- |\n")
foreach(k IN LISTS kernels)
  string(APPEND md "| ${label_${k}} |")
  foreach(cc IN LISTS compilers)
    string(APPEND md " ${min_${k}_m4f_${cc}} / ${mean_${k}_m4f_${cc}} / ${max_${k}_m4f_${cc}} | "
                     "${regime_${k}_m4f_${cc}} | ${stack_${k}_m4f_${cc}} / ${frame_${k}_m4f_${cc}} |")
  endforeach()
  string(APPEND md "\n")
endforeach()

# the goals (issue 14): mean unless said otherwise
function(goal label kernel core what limit)
  set(row "| ${label} | ${what} <= ${limit} |")
  foreach(cc IN LISTS compilers)
    if(what STREQUAL "worst")
      set(v ${max_${kernel}_${core}_${cc}})
      set(cmp ${v})
    else()
      set(v ${mean_${kernel}_${core}_${cc}})
      string(REGEX REPLACE "\\..*" "" cmp "${v}")
      if(v MATCHES "\\.[1-9]")
        math(EXPR cmp "${cmp} + 1")  # 80.3 is over 80
      endif()
    endif()
    if(cmp GREATER limit)
      set(r "**not met**")
    else()
      set(r "met")
    endif()
    string(APPEND row " ${v} | ${r} |")
  endforeach()
  set(md "${md}${row}\n" PARENT_SCOPE)
endfunction()
string(APPEND md "\nThe goals, as measured:\n\n| goal | target | GCC | | Clang | |\n"
                 "| --- | --- | --- | --- | --- | --- |\n")
goal("M4F: 7-tap float FIR + push" fir m4f mean 30)
goal("M4F: 7-tap Q15 FIR + push (register chosen by the weights)" fir_q15 m4f mean 25)
goal("M4F: 7-tap Q15 FIR + push (FirSum::narrow)" fir_q15_narrow m4f mean 25)
goal("M4F: P + Fir<3,4> + SMC" pfirsmc_paper m4f mean 70)
goal("M4F: P + FirIncrement<10,8> + tail + SMC" pfirsmc_ours m4f mean 110)
goal("M4F: CM-NCTF" cm_nctf m4f mean 80)
goal("M4F: CM-NCTF" cm_nctf m4f worst 100)
goal("M0+ (Q15.16): CM-NCTF" cm_nctf m0plus mean 400)
goal("M0+ (Q15.16): P + Fir<3,4> + SMC" pfirsmc_paper m0plus mean 600)

# the size-lean path on the M0+ (firmware.lean.m0plus, firmware.lean.m0plus-clang)
set(lean_rows "")
set(lean_verdict "met")
foreach(cc IN LISTS compilers)
  set(lean_file ${RESULTS}/m0plus-${cc}/lean.txt)
  if(NOT EXISTS ${lean_file})
    message(FATAL_ERROR "no ${lean_file}: run ctest -R firmware.lean first")
  endif()
  file(STRINGS ${lean_file} lean LIMIT_COUNT 1)
  string(REPLACE "," ";" lean "${lean}")
  list(GET lean 1 o2_flash)
  list(GET lean 2 o2_mean)
  list(GET lean 3 o2_max)
  list(GET lean 4 os_flash)
  list(GET lean 5 os_mean)
  list(GET lean 6 os_max)
  string(REPLACE "." "" o2_mean_x10 "${o2_mean}")
  string(REPLACE "." "" os_mean_x10 "${os_mean}")
  math(EXPR r_mean "(${os_mean_x10} * 100 + ${o2_mean_x10} - 1) / ${o2_mean_x10}")  # rounded up
  math(EXPR r_max "(${os_max} * 100 + ${o2_max} - 1) / ${o2_max}")
  foreach(r r_mean r_max)
    math(EXPR i "${${r}} / 100")
    math(EXPR f "${${r}} % 100")
    if(f LESS 10)
      set(f "0${f}")
    endif()
    set(${r} "${i}.${f}")
  endforeach()
  if(os_flash GREATER 2048 OR r_mean VERSION_GREATER 1.30 OR r_max VERSION_GREATER 1.30)
    set(lean_verdict "**not met**")
  endif()
  if(cc STREQUAL "gcc")
    set(name GCC)
  else()
    set(name Clang)
  endif()
  string(APPEND lean_rows "| ${name} | Release (`-O2`) | ${o2_flash} | ${o2_mean} / ${o2_max} | 1 / 1 |\n"
                          "| ${name} | MinSizeRel (`-Os`, the looped MACs) | ${os_flash} "
                          "| ${os_mean} / ${os_max} | ${r_mean} / ${r_max} |\n")
endforeach()
string(APPEND md "\nThe size-lean path on the M0+ (Q15.16; `firmware.lean.m0plus`, "
                 "`firmware.lean.m0plus-clang`): "
                 "P + FirIncrement<10,8> + tail + SMC configured at compile time "
                 "(`fw_static_ours` minus `fw_static_none`, flash bytes) and counted per step "
                 "(`count_pfirsmc_ours`), in the Release and the MinSizeRel build of each compiler. "
                 "Goal: at most 2 KB at no more than 1.3x the -O2 instructions, with each compiler: "
                 "${lean_verdict}.\n\n"
                 "| compiler | build | flash of the loop | instructions per step, mean / worst "
                 "| x of -O2, mean / worst |\n"
                 "| --- | --- | --- | --- | --- |\n"
                 "${lean_rows}")

# loop rates from the worst step: 168 MHz M4F, 1.25 cycles per instruction assumed, 10 % CPU
string(APPEND md "\nHighest loop rate from the **worst** step on a 168 MHz M4F (1.25 cycles per instruction ")
string(APPEND md "assumed; the control step given 10 % of the CPU):\n\n| controller | GCC | Clang |\n"
                 "| --- | --- | --- |\n")
foreach(k pfirsmc_paper pfirsmc_ours cm_nctf cm_nctf_loop)
  string(APPEND md "| ${label_${k}} |")
  foreach(cc IN LISTS compilers)
    math(EXPR khz "13440 / ${max_${k}_m4f_${cc}}")
    string(APPEND md " ${khz} kHz |")
  endforeach()
  string(APPEND md "\n")
endforeach()

if(MODE STREQUAL "check")
  file(READ ${DOC} doc_all)
  foreach(tool ARM_GXX CLANG)
    if(NOT DEFINED ${tool})
      continue()
    endif()
    execute_process(COMMAND ${${tool}} --version OUTPUT_VARIABLE ver)
    string(REGEX MATCH "^[^\n]*" ver "${ver}")
    string(FIND "${doc_all}" "${ver}" at)
    if(at LESS 0)
      message("SKIPPED: ${DOC} was generated with another compiler than '${ver}': "
              "counts differ between versions")
      return()
    endif()
  endforeach()
endif()

set(begin "<!-- target-counts: begin -->\n")
set(end "<!-- target-counts: end -->")
file(READ ${DOC} doc)
string(FIND "${doc}" "${begin}" b)
string(FIND "${doc}" "${end}" e)
if(b LESS 0 OR e LESS 0)
  message(FATAL_ERROR "${DOC} has no target-counts markers")
endif()
string(LENGTH "${begin}" bl)
math(EXPR from "${b} + ${bl}")
math(EXPR len "${e} - ${from}")
string(SUBSTRING "${doc}" ${from} ${len} have)
if(MODE STREQUAL "write")
  string(SUBSTRING "${doc}" 0 ${from} head)
  string(SUBSTRING "${doc}" ${e} -1 tail)
  file(WRITE ${DOC} "${head}${md}${tail}")
  message("wrote the target tables of ${DOC}")
elseif(NOT have STREQUAL md)
  file(WRITE ${RESULTS}/target_tables.md "${md}")
  message(FATAL_ERROR "the target tables of ${DOC} are not what the code measures now "
                      "(new: ${RESULTS}/target_tables.md): run tools/run_benchmarks.sh")
else()
  message("the target tables of ${DOC} match the counts")
endif()
