# SPDX-License-Identifier: MIT
# ctest install.ptp_tune: `cmake --install <build> --component ptp_tune` puts ptp_tune and its
# plot script into a prefix, and the installed tool runs from outside the source tree: its help,
# and a decode of a capture that the tool refuses with exit 2 when it is empty.
# Inputs: BUILD_DIR, WORK_DIR.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/run)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                        --component ptp_tune
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc}): ${out}${err}")
endif()
set(tool ${WORK_DIR}/prefix/bin/ptp_tune)
foreach(f ${tool} ${WORK_DIR}/prefix/share/ptp/tools/plot_tune.py)
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "the ptp_tune component did not install ${f}")
  endif()
endforeach()
if(EXISTS ${WORK_DIR}/prefix/include)
  message(FATAL_ERROR "the ptp_tune component installed the headers too: it must stand alone")
endif()
execute_process(COMMAND ${tool} --help WORKING_DIRECTORY ${WORK_DIR}/run
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "decode")
  message(FATAL_ERROR "installed ptp_tune --help: exit ${rc}\n${out}${err}")
endif()
file(WRITE ${WORK_DIR}/run/empty.bin "")
execute_process(COMMAND ${tool} decode --in empty.bin --out log.csv WORKING_DIRECTORY ${WORK_DIR}/run
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR EXISTS ${WORK_DIR}/run/log.csv)
  message(FATAL_ERROR "installed ptp_tune decode of an empty capture: exit ${rc}, wrote a CSV\n${out}${err}")
endif()
message(STATUS "installed ptp_tune runs from ${WORK_DIR}/prefix/bin (decode of an empty capture: exit ${rc})")
