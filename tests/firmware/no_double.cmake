# SPDX-License-Identifier: MIT
# ctest firmware.no_double.<example>.<core>: no function reachable from the board example's
# control interrupt (TIM2_IRQHandler, and the error hook it reaches through a pointer) calls a
# soft-double routine (__aeabi_d*, __adddf3, ...), read from the image's disassembly by
# ptp_no_double (tests/firmware/no_double.cpp). Its negative control on the same image: the
# virtual axis's plant, advanced in PendSV in double, must be found to reach them, or the check
# proves nothing.
# Inputs: ELF, OBJDUMP, CHECKER, WORK, ROOTS (the interrupt handler and the hook, regular expressions).
cmake_minimum_required(VERSION 3.25)
get_filename_component(name ${ELF} NAME_WE)
file(MAKE_DIRECTORY ${WORK})
set(listing ${WORK}/${name}.dis)
execute_process(COMMAND ${OBJDUMP} -d -t --no-show-raw-insn ${ELF} OUTPUT_FILE ${listing} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${OBJDUMP} -d ${ELF} failed (${rc})")
endif()
execute_process(COMMAND ${CHECKER} ${listing} ${ROOTS} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${name}: the control interrupt reaches soft-double code (or a root is missing)")
endif()
execute_process(COMMAND ${CHECKER} ${listing} ".*advance_thunk.*" RESULT_VARIABLE nrc OUTPUT_VARIABLE nout)
if(NOT nrc EQUAL 1 OR NOT nout MATCHES "soft-double routine reachable")
  message(FATAL_ERROR "${name}: the negative control (the plant's step, in double) was not found to reach "
                      "soft-double code:\n${nout}")
endif()
message("${name}: no soft-double routine from the control interrupt; the plant's step reaches them (control)")
