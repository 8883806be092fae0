# ctest fixture: configure and build examples/firmware for one core with the arm toolchain.
# Inputs: SRC (repository root), BIN (build dir), CPU. Exit 77 (skipped) without the toolchain.
find_program(ARM_GXX arm-none-eabi-g++)
if(NOT ARM_GXX)
  message("SKIPPED: arm-none-eabi-g++ not found (Debian: gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi)")
  cmake_language(EXIT 77)
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SRC}/examples/firmware -B ${BIN} -G Ninja -DCMAKE_BUILD_TYPE=Release
                        -DCMAKE_TOOLCHAIN_FILE=${SRC}/cmake/arm-none-eabi.cmake -DPTP_FW_CPU=${CPU}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configure failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BIN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "build failed (a heap use shows as an undefined __wrap_ symbol):\n${out}\n${err}")
endif()
message("built the firmware examples for ${CPU}")
