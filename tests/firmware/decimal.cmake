# SPDX-License-Identifier: MIT
# ptp_decimal(<var> <text> <digits>): a plain decimal ("12", "3.25") as an integer count of
# 10^-digits, the digits beyond cut off (CMake's math has no floating point). The board tests
# compare the tools' and the demos' figures with it.
function(ptp_decimal var text digits)
  if(NOT text MATCHES "^([0-9]+)(\\.([0-9]*))?$")
    message(FATAL_ERROR "'${text}' is not a plain decimal")
  endif()
  set(int ${CMAKE_MATCH_1})
  string(REPEAT "0" ${digits} zeros)
  string(SUBSTRING "${CMAKE_MATCH_3}${zeros}" 0 ${digits} frac)
  math(EXPR v "${int} * 1${zeros} + 1${frac} - 1${zeros}")
  set(${var} ${v} PARENT_SCOPE)
endfunction()
