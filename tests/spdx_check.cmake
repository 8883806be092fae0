# SPDX-License-Identifier: MIT
# ctest license.spdx: every source file of the repository names its licence in an SPDX line
# within its first three lines, and LICENSE holds the licence that line names.
# Inputs: SOURCE_DIR.
cmake_minimum_required(VERSION 3.25)
if(NOT EXISTS ${SOURCE_DIR}/LICENSE)
  message(FATAL_ERROR "LICENSE missing")
endif()
file(READ ${SOURCE_DIR}/LICENSE licence)
if(NOT licence MATCHES "^MIT License")
  message(FATAL_ERROR "LICENSE is not the MIT licence the SPDX lines name")
endif()
set(files ${SOURCE_DIR}/CMakeLists.txt ${SOURCE_DIR}/.ci/run)
foreach(dir include examples tests bench tools cmake)
  file(GLOB_RECURSE found LIST_DIRECTORIES false ${SOURCE_DIR}/${dir}/*.hpp ${SOURCE_DIR}/${dir}/*.cpp
       ${SOURCE_DIR}/${dir}/*.cmake ${SOURCE_DIR}/${dir}/CMakeLists.txt ${SOURCE_DIR}/${dir}/*.py
       ${SOURCE_DIR}/${dir}/*.sh ${SOURCE_DIR}/${dir}/*.ld ${SOURCE_DIR}/${dir}/*.in)
  list(APPEND files ${found})
endforeach()
set(missing "")
list(LENGTH files n)
foreach(f IN LISTS files)
  file(STRINGS ${f} head LIMIT_COUNT 3)
  if(NOT head MATCHES "SPDX-License-Identifier: MIT")
    file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
    string(APPEND missing "  ${rel}\n")
  endif()
endforeach()
if(missing)
  message(FATAL_ERROR "no 'SPDX-License-Identifier: MIT' in the first three lines of:\n${missing}")
endif()
message(STATUS "${n} source files carry the SPDX line")
