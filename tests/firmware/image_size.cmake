# SPDX-License-Identifier: MIT
# Included by static_config.cmake and lean.cmake: flash_of(REPORT OUT) sets OUT to an image's
# flash bytes (.vectors + .text + .ARM.exidx + .init_array + .data) from its `size -A` report;
# checksum_as_host(ELF MACHINE QEMU HOST OUT) runs the image under QEMU and fails unless its
# "checksum N" line is the host build's, setting OUT to N.
function(flash_of report out)
  if(NOT EXISTS ${report})
    message(FATAL_ERROR "${report} missing (the firmware build writes it)")
  endif()
  file(STRINGS ${report} lines)
  set(sum 0)
  foreach(l IN LISTS lines)
    if(l MATCHES "^\\.(vectors|text|ARM\\.exidx|init_array|data) +([0-9]+)")
      math(EXPR sum "${sum} + ${CMAKE_MATCH_2}")
    endif()
  endforeach()
  set(${out} ${sum} PARENT_SCOPE)
endfunction()
function(checksum_as_host elf machine qemu host out)
  execute_process(COMMAND timeout 60 ${qemu} -M ${machine} -nographic
                          -semihosting-config enable=on,target=native -kernel ${elf}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT rc EQUAL 0 OR NOT "${o}${e}" MATCHES "checksum (-?[0-9]+)")
    message(FATAL_ERROR "the target run of ${elf} failed (${rc}):\n${o}${e}")
  endif()
  set(target_sum ${CMAKE_MATCH_1})
  execute_process(COMMAND ${host} RESULT_VARIABLE hrc OUTPUT_VARIABLE h)
  if(NOT hrc EQUAL 0 OR NOT h MATCHES "checksum (-?[0-9]+)")
    message(FATAL_ERROR "the host build failed (${hrc}):\n${h}")
  endif()
  if(NOT target_sum STREQUAL CMAKE_MATCH_1)
    message(FATAL_ERROR "checksum ${target_sum} in ${elf}, ${CMAKE_MATCH_1} on the host")
  endif()
  set(${out} ${target_sum} PARENT_SCOPE)
endfunction()
