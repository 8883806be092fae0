# SPDX-License-Identifier: MIT
# ctest docs.params_every_block: every parameter struct in include/ptp (each declares
# `static constexpr const char* block = "Name"`) has its table in the generated parameter
# reference of docs/blocks.md, so a new block cannot be left out of examples/params/ptp_params.cpp.
# Inputs: SRC (repository root).
cmake_minimum_required(VERSION 3.25)
file(GLOB_RECURSE headers ${SRC}/include/ptp/*.hpp)
file(READ ${SRC}/docs/blocks.md doc)
set(missing "")
foreach(h IN LISTS headers)
  file(STRINGS ${h} lines REGEX "static constexpr const char\\* block = \"[A-Za-z0-9_]+\"")
  foreach(l IN LISTS lines)
    string(REGEX MATCH "block = \"([A-Za-z0-9_]+)\"" m "${l}")
    if(NOT doc MATCHES "### `${CMAKE_MATCH_1}Params")
      list(APPEND missing "${CMAKE_MATCH_1}Params (${h})")
    endif()
  endforeach()
endforeach()
if(missing)
  list(JOIN missing "\n  " text)
  message(FATAL_ERROR "not in the parameter reference of docs/blocks.md (add a table<...> line to "
                      "examples/params/ptp_params.cpp and run tools/make_docs.sh):\n  ${text}")
endif()
message("every parameter struct is in the reference")
