# ctest: instruction counts under QEMU -icount shift=0 are deterministic: two runs of the same
# probe print the same SysTick count (docs/benchmarks.md relies on this).
# Inputs: ELF, MACHINE, QEMU (found at configure time).
cmake_minimum_required(VERSION 3.25)
if(NOT EXISTS "${QEMU}" OR NOT EXISTS "${ELF}")
  message(FATAL_ERROR "qemu-system-arm '${QEMU}' or ${ELF} missing")
endif()
set(runs "")
foreach(i 1 2)
  execute_process(COMMAND timeout 120 ${QEMU} -M ${MACHINE} -nographic -icount shift=0 -semihosting-config enable=on,target=native
                          -kernel ${ELF} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX MATCH "systick_ticks [0-9]+" t "${out}${err}")
  if(NOT rc EQUAL 0 OR NOT t)
    message(FATAL_ERROR "run ${i} failed (${rc}):\n${out}${err}")
  endif()
  list(APPEND runs "${t}")
endforeach()
list(GET runs 0 a)
list(GET runs 1 b)
if(NOT a STREQUAL b)
  message(FATAL_ERROR "two runs differ: '${a}' vs '${b}'")
endif()
message("identical: ${a}")
