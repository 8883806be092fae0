# SPDX-License-Identifier: MIT
# ctest ecosystem.manifests: the package manifests firmware projects pull ptp with, checked as far
# as this machine can without PlatformIO or the Zephyr SDK.
#   library.json (PlatformIO): valid JSON; name, version = project(VERSION), licence = LICENSE's,
#     the include directory and the listed headers and exported paths exist.
#   zephyr/module.yml: names the module and its build.cmake / kconfig, which exist; the glue
#     (zephyr/CMakeLists.txt) configures and builds an application in a stub of Zephyr's CMake
#     API, and refuses a configuration without C++20.
# Inputs: SOURCE_DIR, VERSION, WORK_DIR, CXX, GENERATOR.
cmake_minimum_required(VERSION 3.25)
file(READ ${SOURCE_DIR}/library.json json)
string(JSON name ERROR_VARIABLE e GET "${json}" name)
if(e)
  message(FATAL_ERROR "library.json: not valid JSON or no name: ${e}")
endif()
string(JSON version GET "${json}" version)
string(JSON licence GET "${json}" license)
string(JSON include_dir GET "${json}" build includeDir)
if(NOT name STREQUAL "ptp" OR NOT version STREQUAL VERSION OR NOT licence STREQUAL "MIT")
  message(FATAL_ERROR "library.json: name ${name}, version ${version} (project: ${VERSION}), "
                      "license ${licence}")
endif()
if(NOT EXISTS ${SOURCE_DIR}/${include_dir}/ptp/ptp.hpp)
  message(FATAL_ERROR "library.json: build.includeDir '${include_dir}' does not hold ptp/ptp.hpp")
endif()
string(JSON n_headers LENGTH "${json}" headers)
math(EXPR last "${n_headers} - 1")
foreach(i RANGE ${last})
  string(JSON h GET "${json}" headers ${i})
  if(NOT EXISTS ${SOURCE_DIR}/${include_dir}/${h})
    message(FATAL_ERROR "library.json: header ${h} missing")
  endif()
endforeach()
string(JSON n_export LENGTH "${json}" export include)
math(EXPR last "${n_export} - 1")
foreach(i RANGE ${last})
  string(JSON x GET "${json}" export include ${i})
  if(NOT EXISTS ${SOURCE_DIR}/${x})
    message(FATAL_ERROR "library.json: exported path ${x} missing")
  endif()
endforeach()

file(READ ${SOURCE_DIR}/zephyr/module.yml yml)
if(NOT yml MATCHES "\nname: ptp\n" OR NOT yml MATCHES "\n  cmake: ([^\n]+)\n" )
  message(FATAL_ERROR "zephyr/module.yml: no name or build.cmake")
endif()
set(cmake_dir ${CMAKE_MATCH_1})
if(NOT EXISTS ${SOURCE_DIR}/${cmake_dir}/CMakeLists.txt)
  message(FATAL_ERROR "zephyr/module.yml: build.cmake '${cmake_dir}' has no CMakeLists.txt")
endif()
if(NOT yml MATCHES "\n  kconfig: ([^\n]+)\n" OR NOT EXISTS ${SOURCE_DIR}/${CMAKE_MATCH_1})
  message(FATAL_ERROR "zephyr/module.yml: build.kconfig missing or absent")
endif()
file(READ ${SOURCE_DIR}/${CMAKE_MATCH_1} kconfig)
if(NOT kconfig MATCHES "config PTP\n")
  message(FATAL_ERROR "zephyr/Kconfig does not define PTP")
endif()

file(REMOVE_RECURSE ${WORK_DIR})
set(stub ${CMAKE_CURRENT_LIST_DIR}/zephyr_stub)
execute_process(COMMAND ${CMAKE_COMMAND} -S ${stub} -B ${WORK_DIR}/ok -G ${GENERATOR}
                        -DCMAKE_CXX_COMPILER=${CXX} -DPTP_MODULE_DIR=${SOURCE_DIR} -DSTUB_CPP20=ON
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the Zephyr glue did not configure:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/ok RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the stub application did not build against the module:\n${out}\n${err}")
endif()
execute_process(COMMAND ${WORK_DIR}/ok/app RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the stub application failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${stub} -B ${WORK_DIR}/no_cpp20 -G ${GENERATOR}
                        -DCMAKE_CXX_COMPILER=${CXX} -DPTP_MODULE_DIR=${SOURCE_DIR}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "CONFIG_PTP needs C\\+\\+20")
  message(FATAL_ERROR "the Zephyr glue accepted a configuration without C++20:\n${err}")
endif()
message(STATUS "library.json and the Zephyr module check out")
