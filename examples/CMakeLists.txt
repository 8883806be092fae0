# SPDX-License-Identifier: MIT
# Host demos. Examples may use the full standard library (include/ptp may not).

# The numbered examples, one idea each (examples/NN_name.cpp): every one is built and run by
# ctest (example.NN_name), which checks its exit status (0) and its output against the regular
# expression on the file's `// expect:` line. A new one needs no list.
file(GLOB PTP_NUMBERED_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(src IN LISTS PTP_NUMBERED_EXAMPLES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE ptp::ptp ptp_strict)
  target_include_directories(example_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # tune/, the host tools
  file(STRINGS ${src} expect REGEX "^// expect: ")
  if(NOT expect)
    message(FATAL_ERROR "${src}: no `// expect: <regex>` line (what ctest checks in its output)")
  endif()
  string(REPLACE "// expect: " "" expect "${expect}")
  add_test(NAME example.${name}
           COMMAND ${CMAKE_COMMAND} -DRC=0 "-DMATCH=${expect}"
                   -P ${PROJECT_SOURCE_DIR}/tests/expect_exit.cmake -- $<TARGET_FILE:example_${name}>)
endforeach()
add_executable(ptp_paper1 paper1/ptp_paper1.cpp)
target_link_libraries(ptp_paper1 PRIVATE ptp::ptp ptp_strict)
target_compile_definitions(ptp_paper1 PRIVATE PTP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# `cmake --workflow --preset demo` builds this target: it runs the main demo.
add_custom_target(run_demo
  COMMAND ptp_paper1
  DEPENDS ptp_paper1
  USES_TERMINAL
  COMMENT "ptp_paper1: paper 1 reproduced on the simulated stage")

add_executable(ptp_plants sim/ptp_plants.cpp)
target_link_libraries(ptp_plants PRIVATE ptp::ptp ptp_strict)

add_executable(ptp_paper2 paper2/ptp_paper2.cpp)
target_link_libraries(ptp_paper2 PRIVATE ptp::ptp ptp_strict)
target_compile_definitions(ptp_paper2 PRIVATE PTP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(ptp_soak soak/ptp_soak.cpp)
target_link_libraries(ptp_soak PRIVATE ptp::ptp ptp_strict)

# ptp_tune: the driver, its shared parts, and one file per subcommand (examples/tune/cmd_<name>.cpp)
add_executable(ptp_tune tune/ptp_tune.cpp tune/command.cpp tune/cmd_nct.cpp tune/cmd_pi.cpp tune/cmd_ilc.cpp
                        tune/cmd_fir.cpp tune/cmd_ff.cpp tune/cmd_decode.cpp tune/cmd_frf.cpp)
target_link_libraries(ptp_tune PRIVATE ptp::ptp ptp_strict)
target_compile_definitions(ptp_tune PRIVATE PTP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           PTP_DATA_SUBDIR="${CMAKE_INSTALL_DATADIR}/ptp")
# Installed with the package (cmake --install, or only it: --component ptp_tune): the tuning
# tool a firmware engineer runs on the board's logs, with its plot script (docs/tuning.md)
if(PTP_INSTALL_TUNE)
  install(TARGETS ptp_tune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ptp_tune)
  install(FILES ${PROJECT_SOURCE_DIR}/tools/plot_tune.py DESTINATION ${CMAKE_INSTALL_DATADIR}/ptp/tools
          COMPONENT ptp_tune)
endif()

# The parameter reference of docs/blocks.md, generated from the field lists (tests: --check).
add_executable(ptp_params params/ptp_params.cpp)
target_link_libraries(ptp_params PRIVATE ptp::ptp ptp_strict)
