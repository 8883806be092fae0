# SPDX-License-Identifier: MIT
# ctest firmware.v6m_model.<tag>: the QEMU board that runs the M0+ images is an ARMv6-M core.
# fw_v7m_probe executes one ARMv7-M instruction (SDIV): on the M0+'s board it must fault (the
# image's HardFault handler prints FAULT and exits with 3), and the same instruction must run on
# the M3's board (the positive control: the probe itself works). Otherwise an M0+ image that
# held v7-M code would pass every other test on a v7-M model.
# Inputs: V6_ELF (the probe built for the M0+), V6_MACHINE, V7_ELF (built for the M3), V7_MACHINE,
# QEMU.
cmake_minimum_required(VERSION 3.25)
function(run_probe elf machine out_rc out_text)
  execute_process(COMMAND timeout 60 ${QEMU} -M ${machine} -nographic
                          -semihosting-config enable=on,target=native -kernel ${elf}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  set(${out_rc} ${rc} PARENT_SCOPE)
  set(${out_text} "${o}${e}" PARENT_SCOPE)
endfunction()
run_probe(${V6_ELF} ${V6_MACHINE} rc6 text6)
if(NOT rc6 EQUAL 3 OR NOT text6 MATCHES "FAULT")
  message(FATAL_ERROR "the M0+'s board (${V6_MACHINE}) ran an ARMv7-M instruction (exit ${rc6}):\n${text6}")
endif()
run_probe(${V7_ELF} ${V7_MACHINE} rc7 text7)
if(NOT rc7 EQUAL 0 OR NOT text7 MATCHES "sdiv 42")
  message(FATAL_ERROR "the probe did not run on the M3's board (${V7_MACHINE}, exit ${rc7}):\n${text7}")
endif()
message("${V6_MACHINE} faults on the ARMv7-M instruction; ${V7_MACHINE} runs it (sdiv 42)")
