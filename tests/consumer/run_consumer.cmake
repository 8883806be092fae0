# SPDX-License-Identifier: MIT
# ctest driver: builds tests/consumer against ptp one way (MODE=package|subdir|fetch) and runs it;
# MODE=firmware: builds tests/consumer/firmware, an out-of-tree firmware project, against the
# installed package and its target kit with the installed toolchain file, and runs it in QEMU.
# Inputs: MODE, PTP_SOURCE_DIR, WORK_DIR, CXX, GENERATOR; for MODE=firmware ARM_GXX, QEMU.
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
elseif(MODE STREQUAL "firmware")
  run(${CMAKE_COMMAND} -S ${PTP_SOURCE_DIR} -B ${WORK_DIR}/ptp-build ${common}
      -DPTP_BUILD_TESTS=OFF -DPTP_BUILD_EXAMPLES=OFF -DPTP_BUILD_BENCH=OFF)
  run(${CMAKE_COMMAND} --install ${WORK_DIR}/ptp-build --prefix ${WORK_DIR}/prefix)
  set(tc ${WORK_DIR}/prefix/share/cmake/ptp/arm-none-eabi.cmake)
  if(NOT EXISTS ${tc})
    message(FATAL_ERROR "install did not place the toolchain file ${tc}")
  endif()
  get_filename_component(arm_bin "${ARM_GXX}" DIRECTORY)
  set(ENV{PATH} "${arm_bin}:$ENV{PATH}")  # the toolchain file names the compilers by name
  run(${CMAKE_COMMAND} -S ${PTP_SOURCE_DIR}/tests/consumer/firmware -B ${WORK_DIR}/consumer -G ${GENERATOR}
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_TOOLCHAIN_FILE=${tc} -DPTP_FW_CPU=m4f
      -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
  run(timeout -s KILL 60 ${QEMU} -M mps2-an386 -nographic -no-reboot -kernel ${WORK_DIR}/consumer/app.elf)
  if(NOT last_output MATCHES "ptp firmware consumer: ok [0-9]+")
    message(FATAL_ERROR "the firmware printed: ${last_output}")
  endif()
  message(STATUS "firmware consumer ok: ${last_output}")
  # the kit takes the build type's optimisation: MinSizeRel (-Os) must give a smaller image than
  # Release (-O2), and it must still run
  run(${CMAKE_COMMAND} -S ${PTP_SOURCE_DIR}/tests/consumer/firmware -B ${WORK_DIR}/consumer-os -G ${GENERATOR}
      -DCMAKE_BUILD_TYPE=MinSizeRel -DCMAKE_TOOLCHAIN_FILE=${tc} -DPTP_FW_CPU=m4f
      -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer-os)
  run(timeout -s KILL 60 ${QEMU} -M mps2-an386 -nographic -no-reboot -kernel ${WORK_DIR}/consumer-os/app.elf)
  if(NOT last_output MATCHES "ptp firmware consumer: ok [0-9]+")
    message(FATAL_ERROR "the MinSizeRel firmware printed: ${last_output}")
  endif()
  foreach(cfg consumer consumer-os)
    file(STRINGS ${WORK_DIR}/${cfg}/app.elf.size.txt text REGEX "^\\.text ")
    string(REGEX MATCH "[0-9]+" text_${cfg} "${text}")
  endforeach()
  if(NOT text_consumer-os LESS text_consumer)
    message(FATAL_ERROR "MinSizeRel's .text (${text_consumer-os} B) is not below Release's "
                        "(${text_consumer} B): the kit did not take the build type's optimisation")
  endif()
  message(STATUS "MinSizeRel ${text_consumer-os} B of .text, Release ${text_consumer} B")
  return()
elseif(MODE STREQUAL "core_mismatch")
  # A Clang build directory is configured for one core (its libraries: arm-clang.cmake); a
  # ptp_firmware() target for another core must stop the configure with a message that says so.
  run(${CMAKE_COMMAND} -S ${PTP_SOURCE_DIR} -B ${WORK_DIR}/ptp-build ${common}
      -DPTP_BUILD_TESTS=OFF -DPTP_BUILD_EXAMPLES=OFF -DPTP_BUILD_BENCH=OFF)
  run(${CMAKE_COMMAND} --install ${WORK_DIR}/ptp-build --prefix ${WORK_DIR}/prefix)
  get_filename_component(arm_bin "${ARM_GXX}" DIRECTORY)
  set(ENV{PATH} "${arm_bin}:$ENV{PATH}")
  set(clang_tc ${WORK_DIR}/prefix/share/cmake/ptp/arm-clang.cmake)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${PTP_SOURCE_DIR}/tests/consumer/firmware
                          -B ${WORK_DIR}/consumer -G ${GENERATOR} -DCMAKE_TOOLCHAIN_FILE=${clang_tc}
                          -DPTP_FW_CPU=m4f -DPTP_APP_CORE=m0plus -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "a CORE m0plus target configured in a Clang build directory for m4f")
  endif()
  if(NOT err MATCHES "CORE m0plus" OR NOT err MATCHES "PTP_FW_CPU=m4f")
    message(FATAL_ERROR "the configure failed, but not with the mismatch's message:\n${out}\n${err}")
  endif()
  message(STATUS "core mismatch refused at configure time")
  return()
elseif(MODE STREQUAL "subdir")
  run(${CMAKE_COMMAND} -S ${PTP_SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/consumer ${common}
      -DPTP_CONSUME=subdir -DPTP_SOURCE_DIR=${PTP_SOURCE_DIR})
elseif(MODE STREQUAL "fetch")
  # FetchContent as a user's project pulls ptp: a git clone of this repository at its current
  # commit (a checkout with uncommitted changes tests what is committed); without git or a .git
  # directory (a source tarball), FetchContent's SOURCE_DIR form on the tree itself.
  find_package(Git QUIET)
  set(fetch_args -DPTP_FETCH_SOURCE=${PTP_SOURCE_DIR})
  if(GIT_FOUND AND EXISTS ${PTP_SOURCE_DIR}/.git)
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PTP_SOURCE_DIR} rev-parse HEAD OUTPUT_VARIABLE head
                    OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
    if(rc EQUAL 0)
      set(fetch_args -DPTP_FETCH_GIT=${PTP_SOURCE_DIR} -DPTP_FETCH_TAG=${head})
    endif()
  endif()
  run(${CMAKE_COMMAND} -S ${PTP_SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/consumer ${common}
      -DPTP_CONSUME=fetch ${fetch_args})
else()
  message(FATAL_ERROR "MODE must be package, subdir, fetch or firmware")
endif()
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run(${WORK_DIR}/consumer/consumer)
if(NOT last_output MATCHES "ptp consumer: ok")
  message(FATAL_ERROR "consumer printed: ${last_output}")
endif()
message(STATUS "consumer (${MODE}) ok")
