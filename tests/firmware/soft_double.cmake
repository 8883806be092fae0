# SPDX-License-Identifier: MIT
# ctest firmware.soft_double: a block in double does not compile for a core without a
# double-precision FPU (M4F here, also M0+ and M3), and the message names the way out; with
# PTP_ALLOW_SOFT_DOUBLE it compiles, a float block compiles, and on the M7 (double-precision FPU)
# a double block compiles. Including ptp/ptp.hpp (and the plant models) compiles, warning-free, on
# the M0+ and the M4F: the design helpers' double blocks are instantiated only where called.
# Inputs: ARM_GXX, INCLUDE, WORK.
cmake_minimum_required(VERSION 3.25)
file(MAKE_DIRECTORY ${WORK})
set(m4f -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb)
set(m7 -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb)
function(try name scalar want)  # want: ok or refused; ARGN: the core's flags and defines
  file(WRITE ${WORK}/${name}.cpp "#include <ptp/paper2/pi_freeze.hpp>\n"
             "int main() {\n  ptp::PiFreeze<${scalar}> pi;\n"
             "  const ptp::Status s = pi.set_params({.kp = 1.0, .ki_per_s = 10.0, .output_limit = 1.0});\n"
             "  return s == ptp::Status::ok ? 0 : 1;\n}\n")
  execute_process(COMMAND ${ARM_GXX} -std=c++20 -fsyntax-only -fno-exceptions -fno-rtti ${ARGN}
                          -I${INCLUDE} ${WORK}/${name}.cpp
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(want STREQUAL "ok" AND NOT rc EQUAL 0)
    message(FATAL_ERROR "${name}: did not compile:\n${err}")
  elseif(want STREQUAL "refused")
    if(rc EQUAL 0)
      message(FATAL_ERROR "${name}: a double block compiled for a core without a double FPU")
    elseif(NOT err MATCHES "PTP_ALLOW_SOFT_DOUBLE")
      message(FATAL_ERROR "${name}: refused, but the message does not name PTP_ALLOW_SOFT_DOUBLE:\n${err}")
    endif()
  endif()
  message(STATUS "${name}: ${want}")
endfunction()
try(m4f_double double refused ${m4f})
try(m4f_double_allowed double ok ${m4f} -DPTP_ALLOW_SOFT_DOUBLE)
try(m4f_float float ok ${m4f})
try(m7_double double ok ${m7})

# the umbrella header and the plant models, included and not used: nothing in double is instantiated
set(m0plus -mcpu=cortex-m0plus -mfloat-abi=soft -mthumb)
foreach(core m0plus m4f)
  file(WRITE ${WORK}/umbrella_${core}.cpp "#include <ptp/ptp.hpp>\n#include <ptp/sim/ball_screw.hpp>\n"
             "#include <ptp/sim/linear_stage.hpp>\nint main() { return 0; }\n")
  execute_process(COMMAND ${ARM_GXX} -std=c++20 -fsyntax-only -fno-exceptions -fno-rtti -Wall -Wextra
                          -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Werror ${${core}}
                          -I${INCLUDE} ${WORK}/umbrella_${core}.cpp
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ptp/ptp.hpp does not compile for the ${core}:\n${err}")
  endif()
  message(STATUS "umbrella_${core}: ok")
endforeach()
