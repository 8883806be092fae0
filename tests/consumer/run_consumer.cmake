# ctest driver: builds tests/consumer against ptp one way (MODE=package|subdir) and runs it.
# Inputs: MODE, PTP_SOURCE_DIR, WORK_DIR, CXX, GENERATOR.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGV}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

set(common -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release)
if(MODE STREQUAL "package")
  # Install ptp alone (no tests/examples) into a private prefix, then find_package it.
  run(${CMAKE_COMMAND} -S ${PTP_SOURCE_DIR} -B ${WORK_DIR}/ptp-build ${common}
      -DPTP_BUILD_TESTS=OFF -DPTP_BUILD_EXAMPLES=OFF -DPTP_BUILD_BENCH=OFF)
  run(${CMAKE_COMMAND} --install ${WORK_DIR}/ptp-build --prefix ${WORK_DIR}/prefix)
  if(NOT EXISTS ${WORK_DIR}/prefix/include/ptp/ptp.hpp)
    message(FATAL_ERROR "install did not place include/ptp/ptp.hpp")
  endif()
  run(${CMAKE_COMMAND} -S ${PTP_SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/consumer ${common}
      -DPTP_CONSUME=package -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
elseif(MODE STREQUAL "subdir")
  run(${CMAKE_COMMAND} -S ${PTP_SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/consumer ${common}
      -DPTP_CONSUME=subdir -DPTP_SOURCE_DIR=${PTP_SOURCE_DIR})
else()
  message(FATAL_ERROR "MODE must be package or subdir")
endif()
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run(${WORK_DIR}/consumer/consumer)
if(NOT last_output MATCHES "ptp consumer: ok")
  message(FATAL_ERROR "consumer printed: ${last_output}")
endif()
message(STATUS "consumer (${MODE}) ok")
