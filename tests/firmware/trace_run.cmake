# SPDX-License-Identifier: MIT
# Included by count.cmake and icount.cmake: trace_run(ELF OUT_STATS OUT_SEMIHOST) runs a count
# image under QEMU with one instruction per translation block and the exec trace piped into
# ptp_trace_count (COUNTER), on MACHINE with QEMU. QEMU >= 8.1 spells the option
# -accel tcg,one-insn-per-tb=on; 7.2 (Debian 12) -singlestep.
execute_process(COMMAND ${QEMU} -accel tcg,help OUTPUT_VARIABLE accel_help ERROR_VARIABLE accel_help)
if(accel_help MATCHES "one-insn-per-tb")
  set(one_insn -accel tcg,one-insn-per-tb=on)
else()
  set(one_insn -singlestep)
endif()

function(trace_run elf out_stats out_semihost)
  if(NOT EXISTS ${elf})
    message(FATAL_ERROR "${elf} missing (the firmware.build fixture builds it)")
  endif()
  execute_process(COMMAND timeout -s KILL 300 ${QEMU} -M ${MACHINE} -display none -monitor none -serial none
                          -semihosting-config enable=on,target=native ${one_insn} -d exec,nochain
                          -D /dev/stdout -kernel ${elf}
                  COMMAND ${COUNTER}
                  RESULTS_VARIABLE rcs OUTPUT_VARIABLE stats ERROR_VARIABLE semihost)
  foreach(rc IN LISTS rcs)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${elf}: the traced run failed (${rcs}):\n${stats}\n${semihost}")
    endif()
  endforeach()
  set(${out_stats} "${stats}" PARENT_SCOPE)
  set(${out_semihost} "${semihost}" PARENT_SCOPE)
endfunction()
