# SPDX-License-Identifier: MIT
option(PTP_BUILD_FUZZ "Build the libFuzzer harnesses (clang)" OFF)
if(PTP_BUILD_FUZZ)
  add_subdirectory(fuzz)
  return()  # the fuzz build runs only the harnesses
endif()

find_package(GTest QUIET)
if(NOT GTest_FOUND)
  message(FATAL_ERROR "ptp: tests need GoogleTest (Debian: libgtest-dev), or -DPTP_BUILD_TESTS=OFF")
endif()
include(GoogleTest)

add_library(ptp_test_support STATIC support/alloc_guard.cpp)
target_include_directories(ptp_test_support PUBLIC support)
target_link_libraries(ptp_test_support PUBLIC ptp::ptp PRIVATE ptp_strict)

# ptp_add_test(<name> <sources...>): one gtest binary, each TEST a ctest entry.
function(ptp_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ptp::ptp ptp_strict ptp_test_support GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 30)
endfunction()

# One file per block (test_<header name>.cpp) plus topic and scenario files: every test_*.cpp here
# is registered, so a new block's test needs no list (CONFIGURE_DEPENDS: picked up at the next
# build). test_tune needs the ptp_tune example and is registered below.
file(GLOB PTP_TEST_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM PTP_TEST_SOURCES test_tune.cpp)
foreach(src IN LISTS PTP_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  ptp_add_test(${name} ${src})
endforeach()
# the opt-in saturation counter must be on in every source of its binary (it changes inline code)
target_compile_definitions(test_fixed_saturation_count PRIVATE PTP_FIXED_COUNT_SATURATION)
if(PTP_BUILD_EXAMPLES)  # ptp_tune is an example target (defined after tests/: resolved at generation)
  ptp_add_test(test_tune     test_tune.cpp)
  target_compile_definitions(test_tune PRIVATE PTP_TUNE_EXE="$<TARGET_FILE:ptp_tune>"
                             PTP_CXX="${CMAKE_CXX_COMPILER}" PTP_INCLUDE="${PROJECT_SOURCE_DIR}/include")
  add_dependencies(test_tune ptp_tune)
endif()

# --- the demos on a user's machine (docs/machine.md): settings that must not run silently ---
# (demo runs, not unit tests: the sanitizer presets leave paper1.* and paper2.* out; their code runs
# under ASan in test_machine, test_paper1_scenario and test_paper2_scenario)
if(PTP_BUILD_EXAMPLES)
  # name | arguments | the output that must appear (the exit status is not what is checked)
  set(p2 $<TARGET_FILE:ptp_paper2>)
  add_test(NAME paper2.machine.contradiction
           COMMAND ${p2} --quick --set loop.rate_hz=10000 --set plant.period_s=2e-4)
  set_tests_properties(paper2.machine.contradiction PROPERTIES
                       PASS_REGULAR_EXPRESSION "plant.period_s = .* contradicts loop.rate_hz")
  add_test(NAME paper2.machine.unknown_key COMMAND ${p2} --quick --set plant.tabel_mass=20)
  set_tests_properties(paper2.machine.unknown_key PROPERTIES PASS_REGULAR_EXPRESSION
                       "unknown parameter plant.tabel_mass" FAIL_REGULAR_EXPRESSION "Contouring")
  add_test(NAME paper2.machine.u_s_above_amplifier
           COMMAND ${p2} --quick --set plant.current_limit=3 --set design.u_s=6)
  set_tests_properties(paper2.machine.u_s_above_amplifier PROPERTIES PASS_REGULAR_EXPRESSION
                       "design.u_s = 6 A .* contradicts the . axis's plant current_limit = 3 A")
  add_test(NAME paper2.machine.design_stops COMMAND ${p2} --quick --set design.step_current=0.05)
  set_tests_properties(paper2.machine.design_stops PROPERTIES PASS_REGULAR_EXPRESSION
                       "the design procedure stopped: step I" FAIL_REGULAR_EXPRESSION "Contouring")
  # paper 1 at another loop rate: 2 kHz runs the whole demo; a rate whose ILC cycle (160 ms)
  # exceeds the Ilc's capacity (640 samples), a cycle too short for the moves, a pre-roll shorter
  # than the look-ahead, or a move of fewer than 5 samples, is refused naming the keys
  set(p1 $<TARGET_FILE:ptp_paper1>)
  add_test(NAME paper1.machine.rate_2khz COMMAND ${p1} --quick --set loop.rate_hz=2000)
  set_tests_properties(paper1.machine.rate_2khz PROPERTIES PASS_REGULAR_EXPRESSION "Scalar types")
  # a refused setting: the message naming the keys, and no demo run
  function(paper1_refuses name setting message)
    add_test(NAME paper1.machine.${name} COMMAND ${p1} --quick --set ${setting})
    set_tests_properties(paper1.machine.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${message}"
                         FAIL_REGULAR_EXPRESSION "Scalar types")
  endfunction()
  paper1_refuses(rate_too_high loop.rate_hz=5000
                 "ilc.cycle_ms = 160 .*loop.rate_hz = 5000 .*capacity of 640; at most 4000 Hz")
  paper1_refuses(cycle_too_short ilc.cycle_ms=50
                 "ilc.cycle_ms = 50 .*too short for move.pre_roll_ms = 20 .*move.duration_ms = 15")
  paper1_refuses(pre_roll_too_short move.pre_roll_ms=5 "move.pre_roll_ms = 5 .* fewer than the look-ahead")
  paper1_refuses(move_too_short loop.rate_hz=250
                 "move.duration_ms = 15 .* spans fewer than 5 samples at loop.rate_hz = 250")
  add_test(NAME paper1.machine.contradiction
           COMMAND ${p1} --quick --set loop.rate_hz=2000 --set plant.period_s=1e-3)
  set_tests_properties(paper1.machine.contradiction PROPERTIES
                       PASS_REGULAR_EXPRESSION "plant.period_s = .* contradicts loop.rate_hz")
  # bad arguments and outputs: the message, and no demo run (issue 35)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/twice.machine "loop.rate_hz = 5000\nloop.rate_hz = 1000\n")
  # expect_exit(name status message command...): the exit status and the message (tests/expect_exit.cmake)
  function(expect_exit name rc message)
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DRC=${rc} "-DMATCH=${message}"
                                  "-DNOT_MATCH=Scalar types|Contouring|written to"
                                  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake -- ${ARGN})
  endfunction()
  function(demo_refuses name message)  # bad input: exit status 2, the message, no demo run
    expect_exit(${name} 2 "${message}" ${ARGN})
  endfunction()
  demo_refuses(paper2.cli.config_is_a_directory "is a directory, not a machine file" ${p2} --quick --config .)
  demo_refuses(paper2.cli.key_twice "'loop.rate_hz' given twice" ${p2} --quick
               --config ${CMAKE_CURRENT_BINARY_DIR}/twice.machine)
  demo_refuses(paper2.cli.json_in_a_missing_directory "--json /nonexistent/x.json: cannot write there" ${p2}
               --quick --json /nonexistent/x.json)
  demo_refuses(paper2.cli.csv_where_no_directory_can_be "--csv /proc/x: cannot create the output directory"
               ${p2} --quick --csv /proc/x)
  demo_refuses(paper1.cli.json_in_a_missing_directory "--json /nonexistent/x.json: cannot write there"
               ${p1} --quick --json /nonexistent/x.json)
  demo_refuses(paper1.cli.a_mass_the_model_cannot_simulate "plant.mass" ${p1} --quick --set plant.mass=1e-300)
  demo_refuses(paper2.cli.a_mass_the_model_cannot_simulate "table_mass" ${p2} --quick
               --set plant.table_mass=1e-300)
  # one verdict per run, with the sweep's criteria (exit 1 when one is missed): at 2 kHz PI-D / CM
  # on B falls below 2; with the nut 10x softer step IV finds no mode and the notch criterion
  # fails; a heavier X table limit-cycles on the 5 mm circle until the check lowers the gain
  function(verdict name rc message)
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DRC=${rc} "-DMATCH=${message}"
                                  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake -- ${p2} --quick ${ARGN})
  endfunction()
  verdict(paper2.verdict.nominal 0 "verdict: pass")
  verdict(paper2.verdict.loop_2khz 1 "FAIL  PI-D / CM on B >= 2" --set loop.rate_hz=2000)
  # a nut 10x softer (an 80 Hz mode, damping 0.13): step IV sees the swing, cannot confirm the
  # mode (the ringing dies before three zero crossings) and stops; with the mode given it passes
  verdict(paper2.verdict.soft_nut 3 "step IV: the step's deflection swings .* a mode, yet none was estimated"
          --set plant.stiffness=4.5e6)
  verdict(paper2.verdict.soft_nut_given 0 "nut mode 80.4 Hz .notch.freq_hz.*verdict: pass"
          --set plant.stiffness=4.5e6 --set notch.freq_hz=80.4)
  verdict(paper2.verdict.heavy_table_adapted 0 "5 mm circle: CM .* lowering the gain.*verdict: pass"
          --set plant.x.table_mass=43.75)
  # paper 1's verdict: the procedure of --sweep on the machine as given (exit 1 when it misses)
  function(verdict1 name rc message)
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DRC=${rc} "-DMATCH=${message}"
                                  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake -- ${p1} --quick ${ARGN})
  endfunction()
  verdict1(paper1.verdict.nominal 0 "verdict: pass")
  # its P loop unstable at Kp 200: designed at the Kp of a 6 dB margin, where the cases still miss
  verdict1(paper1.verdict.lowpass_halved 1 "FAIL  P \\+ FIR \\+ SMC, base.*adapted: Kp 76 1/s"
           --set plant.lowpass_hz=40)
  # no printed claim the run contradicts: on a table half as heavy ours grows, and the demo says so
  # (it printed "300 cycles ... show no growth" while the error grew to 1.2 mm)
  add_test(NAME paper1.machine.growth_is_reported COMMAND ${p1} --quick --set plant.mass=3.95)
  set_tests_properties(paper1.machine.growth_is_reported PROPERTIES PASS_REGULAR_EXPRESSION
                       "growth \\(ours, 40 cycles\\): GROWS")
  add_test(NAME paper1.machine.no_growth_on_the_nominal_stage COMMAND ${p1} --quick)
  set_tests_properties(paper1.machine.no_growth_on_the_nominal_stage PROPERTIES PASS_REGULAR_EXPRESSION
                       "growth \\(ours, 40 cycles\\): none")
  # ptp_plants --help prints its usage (it made a directory named --help)
  add_test(NAME plants.cli.help COMMAND $<TARGET_FILE:ptp_plants> --help)
  set_tests_properties(plants.cli.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: ptp_plants DIR")
  # paper 1's procedure on every variant: each ILC design (choose_ilc) and FIR fit completes, and
  # every variant meets issue 16's goals (the ILC by cycle 10, every case within 12 um and 5 ms)
  add_test(NAME paper1.sweep COMMAND $<TARGET_FILE:ptp_paper1> --sweep)
  set_tests_properties(paper1.sweep PROPERTIES PASS_REGULAR_EXPRESSION "10 of 10 variants pass"
                       FAIL_REGULAR_EXPRESSION "ILC design:|FIR fit:")
  # the whole procedure on every variant: each design completes and its notch is on the nut mode
  add_test(NAME paper2.sweep COMMAND ${p2} --sweep)
  set_tests_properties(paper2.sweep PROPERTIES PASS_REGULAR_EXPRESSION "of 7 variants pass"
                       FAIL_REGULAR_EXPRESSION "stopped:|notch not within|no notch")
  # both papers at places of the travel: with only the sensors' counts moved, every scalar's
  # result is the origin's bit for bit (exit 0; docs/blocks.md, "Positions")
  add_test(NAME paper1.offsets COMMAND $<TARGET_FILE:ptp_paper1> --offsets)
  set_tests_properties(paper1.offsets PROPERTIES PASS_REGULAR_EXPRESSION "the origin's result, bit for bit")
  add_test(NAME paper2.offsets COMMAND ${p2} --offsets)
  set_tests_properties(paper2.offsets PROPERTIES PASS_REGULAR_EXPRESSION "the origin's currents, bit for bit")
  # the demo output the docs show is what the demos print now (tests/doc_section.cmake, DEMO;
  # SKIPPED with another compiler than the one that generated it)
  function(demo_output name doc marker)  # ARGN: the command [THEN a second command]
    list(FIND ARGN THEN then)
    set(cmd ${ARGN})
    set(cmd2 "")
    if(NOT then EQUAL -1)
      list(SUBLIST ARGN 0 ${then} cmd)
      math(EXPR after "${then} + 1")
      list(SUBLIST ARGN ${after} -1 cmd2)
    endif()
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} -DDEMO=1 "-DCMD=${cmd}" "-DCMD2=${cmd2}"
                     -DDOC=${PROJECT_SOURCE_DIR}/docs/${doc}
                     "-DMARKER=${marker}" -DGENERATED_BY=${PROJECT_SOURCE_DIR}/docs/paper1_results.md
                     -DCOMPILER_ID=${CMAKE_CXX_COMPILER_ID} -DCOMPILER_VERSION=${CMAKE_CXX_COMPILER_VERSION}
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/doc_section.cmake)
    set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  endfunction()
  demo_output(paper1.results_page paper1_results.md "" ${p1})
  demo_output(paper2.results_page paper2_results.md "" ${p2})
  demo_output(paper1.sweep_table paper1.md ptp_sweep1 ${p1} --sweep)
  demo_output(paper2.sweep_table paper2.md ptp_sweep ${p2} --sweep)
  demo_output(paper1.offsets_table blocks.md ptp_offsets ${p1} --offsets THEN ${p2} --offsets)
endif()

# --- every public header compiles on its own (included twice) with the strict embedded flags ---
# Generated from the header list: a new header is covered at the next configure (CONFIGURE_DEPENDS).
file(GLOB_RECURSE PTP_PUBLIC_HEADERS CONFIGURE_DEPENDS
     RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/ptp/*.hpp)
set(PTP_EMBEDDED_FLAGS -std=c++20 -fsyntax-only -fno-exceptions -fno-rtti
    -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Werror)
foreach(h IN LISTS PTP_PUBLIC_HEADERS)
  string(MAKE_C_IDENTIFIER ${h} id)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/headers/${id}.cpp)
  file(WRITE ${src}.in "#include <${h}>\n#include <${h}>\n")
  configure_file(${src}.in ${src} COPYONLY)
  add_test(NAME header_selfcontained.${h}
           COMMAND ${CMAKE_CXX_COMPILER} ${PTP_EMBEDDED_FLAGS} -I${PROJECT_SOURCE_DIR}/include ${src})
endforeach()

# ... the umbrella header includes every embedded one (the header list above is the block list) ...
add_test(NAME header_umbrella_complete
         COMMAND ${CMAKE_COMMAND} -DINCLUDE=${PROJECT_SOURCE_DIR}/include "-DHEADERS=${PTP_PUBLIC_HEADERS}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/umbrella.cmake)

# ... the folders are layers: a header includes only its own folder or those before it ...
add_test(NAME header_layers COMMAND ${CMAKE_COMMAND} -DINCLUDE=${PROJECT_SOURCE_DIR}/include
                                    -P ${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake)

# ... and with an older standard, every header stops at the one #error of ptp/version.hpp.
add_test(NAME header_cxx17_clear_error
         COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DINCLUDE=${PROJECT_SOURCE_DIR}/include
                 "-DHEADERS=${PTP_PUBLIC_HEADERS}" -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cxx17
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cxx17_error.cmake)

add_test(NAME compile_time_rejects_invalid_parameters
         COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DINCLUDE=${PROJECT_SOURCE_DIR}/include
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/compile_time
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_time_reject.cmake)

# --- static analysis of include/ptp (docs/misra.md): where the pinned tools are installed -------
# Pinned: the findings depend on the version, so only clang-tidy 14 and cppcheck 2.10 (Debian 12's)
# register the tests; another version is named in one configure line and left out.
find_program(PTP_CLANG_TIDY NAMES clang-tidy-14)
find_program(PTP_CPPCHECK NAMES cppcheck)
if(PTP_CPPCHECK)
  execute_process(COMMAND ${PTP_CPPCHECK} --version OUTPUT_VARIABLE ptp_cppcheck_version
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT ptp_cppcheck_version MATCHES "^Cppcheck 2\\.10")
    message(STATUS "ptp: static.cppcheck and static.misra need cppcheck 2.10 (found ${ptp_cppcheck_version})")
    set(PTP_CPPCHECK "")
  endif()
endif()
foreach(tool clang_tidy cppcheck misra)
  set(exe ${PTP_CPPCHECK})
  if(tool STREQUAL "clang_tidy")
    set(exe ${PTP_CLANG_TIDY})
  endif()
  if(exe)
    add_test(NAME static.${tool}
             COMMAND ${CMAKE_COMMAND} -DTOOL=${tool} -DEXE=${exe} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/static-${tool}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/static_analysis.cmake)
  else()
    message(STATUS "ptp: static.${tool} not registered (clang-tidy-14 / cppcheck 2.10 not found; Debian: "
                   "clang-tidy-14, cppcheck)")
  endif()
endforeach()

# --- the licence: LICENSE, and an SPDX line in every source file ------------------------------
add_test(NAME license.spdx COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                                   -P ${CMAKE_CURRENT_SOURCE_DIR}/spdx_check.cmake)

# --- the manifests firmware projects pull ptp with (PlatformIO library.json, Zephyr module) ----
add_test(NAME ecosystem.manifests
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/ecosystem -DCXX=${CMAKE_CXX_COMPILER}
                 -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/ecosystem/manifests.cmake)

# --- the installed ptp_tune (component ptp_tune) runs outside the source tree ----------------
if(PTP_BUILD_EXAMPLES AND PTP_INSTALL_TUNE)
  add_test(NAME install.ptp_tune
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-tune
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_tune.cmake)
endif()

# --- consumers: find_package from an install prefix, add_subdirectory, FetchContent ------------
foreach(mode package subdir fetch)
  add_test(NAME consumer.${mode}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DPTP_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-${mode}
                   -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
  set_tests_properties(consumer.${mode} PROPERTIES TIMEOUT 300)
endforeach()

# The firmware tests and what they compare against (the host builds of the firmware sources, the
# trace counter), and the target tables they feed. OFF in the presets that exclude those tests
# (test-clang, asan): they need not build what they do not run.
option(PTP_FIRMWARE_TESTS "Register the firmware tests (cross builds, QEMU runs) when the tools are there" ON)
if(PTP_FIRMWARE_TESTS)
# --- firmware: cross-built examples run under QEMU, compared with the host build --------------
# The host builds of the same sources (fixed point and float), always built.
set(PTP_FW_EXAMPLES fw_fir_smc fw_learn_run fw_cm_nctf)
set(PTP_FW_DIR ${PROJECT_SOURCE_DIR}/examples/firmware)
set(fw_fir_smc_SRC 01_fir_smc.cpp)  # the numbered sources of examples/firmware/
set(fw_learn_run_SRC 02_learn_run.cpp)
set(fw_cm_nctf_SRC 03_cm_nctf.cpp)
foreach(ex IN LISTS PTP_FW_EXAMPLES)
  foreach(v fixed float)
    add_executable(${ex}_host_${v} ${PTP_FW_DIR}/${${ex}_SRC} ${PTP_FW_DIR}/support/host_platform.cpp)
    target_link_libraries(${ex}_host_${v} PRIVATE ptp::ptp ptp_strict)
    target_compile_options(${ex}_host_${v} PRIVATE -ffp-contract=off)
    if(v STREQUAL "float")
      target_compile_definitions(${ex}_host_${v} PRIVATE PTP_FW_FLOAT=1)
    endif()
  endforeach()
endforeach()
foreach(v nctf fir ours)  # compile-time configuration (06_static.cpp), host side
  foreach(sc fixed float)
    add_executable(fw_static_${v}_host_${sc} ${PTP_FW_DIR}/06_static.cpp
                   ${PTP_FW_DIR}/support/host_platform.cpp)
    target_link_libraries(fw_static_${v}_host_${sc} PRIVATE ptp::ptp ptp_strict)
    target_compile_options(fw_static_${v}_host_${sc} PRIVATE -ffp-contract=off)
    string(TOUPPER ${v} V)
    target_compile_definitions(fw_static_${v}_host_${sc} PRIVATE PTP_STATIC_${V}=1
                                                          $<$<STREQUAL:${sc},float>:PTP_FW_FLOAT=1>)
  endforeach()
endforeach()
# The cross toolchain and QEMU are optional. They are looked up on PATH (and CMAKE_PROGRAM_PATH)
# only, not in CMake's built-in system directories, so a PATH without them behaves exactly like a
# machine without the packages: .ci/run checks that path on every run.
find_program(PTP_ARM_GXX NAMES arm-none-eabi-g++ NO_CMAKE_SYSTEM_PATH)
find_program(PTP_ARM_NM NAMES arm-none-eabi-nm NO_CMAKE_SYSTEM_PATH)
find_program(PTP_ARM_OBJDUMP NAMES arm-none-eabi-objdump NO_CMAKE_SYSTEM_PATH)
find_program(PTP_QEMU NAMES qemu-system-arm NO_CMAKE_SYSTEM_PATH)
# The second firmware compiler: Clang with LLD (cmake/arm-clang.cmake), on the same newlib.
find_program(PTP_FW_CLANGXX NAMES clang++ clang++-14 NO_CMAKE_SYSTEM_PATH)
find_program(PTP_FW_LLD NAMES ld.lld ld.lld-14 NO_CMAKE_SYSTEM_PATH)
set(fw_missing "")
set(fw_packages "")
if(NOT PTP_ARM_GXX OR NOT PTP_ARM_NM OR NOT PTP_ARM_OBJDUMP)
  list(APPEND fw_missing arm-none-eabi-g++)
  list(APPEND fw_packages gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi
                          binutils-arm-none-eabi)
endif()
if(NOT PTP_QEMU)
  list(APPEND fw_missing qemu-system-arm)
  list(APPEND fw_packages qemu-system-arm)
endif()
include(${PROJECT_SOURCE_DIR}/cmake/ptp_cores.cmake)
set(fw_compilers gcc clang)
set(fw_clang_missing OFF)
if(NOT PTP_FW_CLANGXX OR NOT PTP_FW_LLD)
  set(fw_clang_missing ON)
endif()
if(fw_missing)
  list(JOIN fw_missing " and " fw_missing_text)
  list(JOIN fw_packages " " fw_packages_text)
  message(STATUS "ptp: firmware tests disabled (not run): ${fw_missing_text} not on PATH "
                 "(Debian: apt-get install ${fw_packages_text})")
else()
  list(JOIN PTP_CORES " " fw_cores_text)
  list(JOIN PTP_CORES_CLANG " " fw_clang_cores_text)
  message(STATUS "ptp: firmware tests run on ${fw_cores_text} with GCC (${PTP_QEMU})")
  if(fw_clang_missing)
    message(STATUS "ptp: firmware tests with Clang disabled (not run): clang++ and ld.lld not both "
                   "on PATH (Debian: apt-get install clang lld)")
  else()
    set(fw_clang_run_only ${PTP_CORES})
    list(REMOVE_ITEM fw_clang_run_only ${PTP_CORES_CLANG})
    list(JOIN fw_clang_run_only " " fw_clang_run_text)
    message(STATUS "ptp: firmware tests run on ${fw_clang_cores_text} with Clang + LLD "
                   "(and the examples on ${fw_clang_run_text})")
  endif()
endif()
set(fw_tools -DQEMU=${PTP_QEMU} -DNM=${PTP_ARM_NM})
# The counted kernels (the list in bench/kernels.hpp) and the trace counter.
add_executable(ptp_trace_count firmware/trace_count.cpp)
target_link_libraries(ptp_trace_count PRIVATE ptp_strict)
# The board's virtual plants' models for firmware.board_frf (the measured FRF against them).
add_executable(ptp_frf_check firmware/frf_check.cpp)
target_link_libraries(ptp_frf_check PRIVATE ptp::ptp ptp_strict)
# The call graph of a board example's control interrupt, from its disassembly (no soft-double).
add_executable(ptp_no_double firmware/no_double.cpp)
target_link_libraries(ptp_no_double PRIVATE ptp_strict)
target_compile_features(ptp_no_double PRIVATE cxx_std_20)
file(STRINGS ${PROJECT_SOURCE_DIR}/bench/kernels.hpp fw_probe_rows REGEX "^//@ [a-z0-9_]+,(yes|no),")
list(TRANSFORM fw_probe_rows REPLACE "^//@ " "")
set(fw_kernels "")
foreach(row IN LISTS fw_probe_rows)
  string(REGEX REPLACE ",.*" "" k "${row}")
  list(APPEND fw_kernels ${k})
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/kernels.hpp
                                                               ${PROJECT_SOURCE_DIR}/cmake/ptp_cores.cmake)
set(PTP_FW_COUNTS ${CMAKE_BINARY_DIR}/fw-counts)
# The examples of one build (bin, tag, machine, variant): each run against its host build
# (bit-exact in Q15.16) and checked for heap use; appended to fw_tests.
macro(ptp_fw_example_tests)
  foreach(ex IN LISTS PTP_FW_EXAMPLES)
    set(exact OFF)
    if(variant STREQUAL "fixed")
      set(exact ON)
    endif()
    add_test(NAME firmware.${ex}.${tag}
             COMMAND ${CMAKE_COMMAND} -DELF=${bin}/${ex}.elf -DMACHINE=${machine}
                     -DHOST=$<TARGET_FILE:${ex}_host_${variant}>
                     -DEXACT=${exact} -DTOL=500 ${fw_tools}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/run.cmake)
    add_test(NAME firmware.noheap.${ex}.${tag}
             COMMAND ${CMAKE_COMMAND} -DELF=${bin}/${ex}.elf ${fw_tools}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/noheap.cmake)
    list(APPEND fw_tests firmware.${ex}.${tag} firmware.noheap.${ex}.${tag})
  endforeach()
endmacro()
# One firmware build per core and compiler; the tests of the GCC build are named by the core
# (firmware.count.fir.m4f), those of the Clang build by core-clang (firmware.count.fir.m4f-clang).
foreach(core IN LISTS PTP_CORES)
  ptp_core(${core} fwc)
  set(machine ${fwc_MACHINE})
  set(variant fixed)
  if(fwc_FPU)
    set(variant float)
  endif()
  foreach(cc IN LISTS fw_compilers)
    if(cc STREQUAL "gcc")
      set(tag ${core})
      set(toolchain arm-none-eabi.cmake)
    else()
      set(tag ${core}-clang)
      set(toolchain arm-clang.cmake)
    endif()
    set(bin ${CMAKE_CURRENT_BINARY_DIR}/firmware-${tag})
    # A Clang core outside PTP_CORES_CLANG (M3, M7): its three examples built and run against
    # their host builds, and checked for heap use; not counted (the Clang tables have one core
    # per architecture), which keeps CI's time.
    if(cc STREQUAL "clang" AND NOT core IN_LIST PTP_CORES_CLANG)
      add_test(NAME firmware.build.${tag}
               COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DBIN=${bin} -DCPU=${core}
                       -DARM_GXX=${PTP_ARM_GXX} -DTOOLCHAIN=${toolchain} "-DTARGETS=${PTP_FW_EXAMPLES}"
                       "-DGENERATOR=${CMAKE_GENERATOR}" -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/build.cmake)
      set_tests_properties(firmware.build.${tag} PROPERTIES FIXTURES_SETUP fw_${tag} TIMEOUT 900)
      set(fw_tests "")
      ptp_fw_example_tests()
      set_tests_properties(${fw_tests} PROPERTIES FIXTURES_REQUIRED fw_${tag} TIMEOUT 300)
      if(fw_missing OR fw_clang_missing)
        set_tests_properties(firmware.build.${tag} ${fw_tests} PROPERTIES DISABLED TRUE)
      endif()
      continue()
    endif()
    set(fw_tests firmware.icount_repeatable.${tag} firmware.heap_probe_fails_to_link.${tag})
    add_test(NAME firmware.build.${tag}
             COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DBIN=${bin} -DCPU=${core}
                     -DARM_GXX=${PTP_ARM_GXX} -DTOOLCHAIN=${toolchain}
                     "-DGENERATOR=${CMAKE_GENERATOR}" -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/build.cmake)
    set_tests_properties(firmware.build.${tag} PROPERTIES FIXTURES_SETUP fw_${tag} TIMEOUT 900)
    # two traced runs of one count image agree: P + FirIncrement + tail + SMC, two regimes and
    # 1200 instructions a step on the M0+ (count_fir's on-target check made this test 12 s there)
    add_test(NAME firmware.icount_repeatable.${tag}
             COMMAND ${CMAKE_COMMAND} -DELF=${bin}/count_pfirsmc_ours.elf -DMACHINE=${machine} ${fw_tools}
                     -DCOUNTER=$<TARGET_FILE:ptp_trace_count>
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/icount.cmake)
    # The --wrap guard turns a heap use into a link error: the probe must fail to link, and for
    # that reason (the undefined __wrap_malloc), not for any other.
    add_test(NAME firmware.heap_probe_fails_to_link.${tag}
             COMMAND ${CMAKE_COMMAND} -DBIN=${bin} -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/heap_probe.cmake)
    ptp_fw_example_tests()
    # the M0+'s board is an ARMv6-M core: a v7-M instruction faults there, and runs on the M3's
    if(core STREQUAL "m0plus" AND cc STREQUAL "gcc" AND "m3" IN_LIST PTP_CORES)
      ptp_core(m3 fwv7)
      add_test(NAME firmware.v6m_model.${tag}
               COMMAND ${CMAKE_COMMAND} -DV6_ELF=${bin}/fw_v7m_probe.elf -DV6_MACHINE=${machine}
                       -DV7_ELF=${CMAKE_CURRENT_BINARY_DIR}/firmware-m3/fw_v7m_probe.elf
                       -DV7_MACHINE=${fwv7_MACHINE} ${fw_tools}
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/v6m_model.cmake)
      list(APPEND fw_tests firmware.v6m_model.${tag})
    endif()
    # the size-lean path (MinSizeRel) of P + FirIncrement<10,8> + tail + SMC on the M0+, with each
    # compiler: at most 2 KB of flash at no more than 1.3x the -O2 instructions per step
    if(core STREQUAL "m0plus")
      add_test(NAME firmware.lean.${tag}
               COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DRELEASE_BIN=${bin} -DCOMPILER=${cc}
                       -DLEAN_BIN=${CMAKE_CURRENT_BINARY_DIR}/firmware-${tag}-lean -DARM_GXX=${PTP_ARM_GXX}
                       "-DGENERATOR=${CMAKE_GENERATOR}" -DMACHINE=${machine} -DQEMU=${PTP_QEMU}
                       -DCOUNTER=$<TARGET_FILE:ptp_trace_count>
                       -DBUDGETS=${PROJECT_SOURCE_DIR}/bench/budgets.csv
                       -DRESULTS=${PTP_FW_COUNTS} -DHOST=$<TARGET_FILE:fw_static_ours_host_fixed>
                       -DLIMIT=2048 -DRATIO_X100=130 -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/lean.cmake)
      list(APPEND fw_tests firmware.lean.${tag})
    endif()
    # the board examples' control interrupts reach no soft-double routine: on the M4F and the M0+
    # (their board images, docs/firmware.md), with both compilers
    if(core STREQUAL "m4f" OR core STREQUAL "m0plus")
      set(roots_fw_board "TIM2_IRQHandler;.*on_error.*")  # fw_board's error hook: called through a pointer
      set(roots_fw_board_ilc "TIM2_IRQHandler")
      set(roots_fw_board_frf "TIM2_IRQHandler")
      set(no_double_examples fw_board fw_board_ilc)
      if(core STREQUAL "m4f")
        list(APPEND no_double_examples fw_board_frf)
      endif()
      foreach(ex IN LISTS no_double_examples)
        add_test(NAME firmware.no_double.${ex}.${tag}
                 COMMAND ${CMAKE_COMMAND} -DELF=${bin}/${ex}.elf -DOBJDUMP=${PTP_ARM_OBJDUMP}
                         "-DROOTS=${roots_${ex}}" -DCHECKER=$<TARGET_FILE:ptp_no_double>
                         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/no-double-${tag}
                         -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/no_double.cmake)
        list(APPEND fw_tests firmware.no_double.${ex}.${tag})
      endforeach()
    endif()
    if(core STREQUAL "m0plus")  # the board examples in Q15.16, run on the M4 board (both compilers)
      add_test(NAME firmware.board_mailbox.${tag}
               COMMAND ${CMAKE_COMMAND} -DELF=${bin}/fw_board.elf -DMODE=mailbox -DQEMU=${PTP_QEMU}
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/board.cmake)
      add_test(NAME firmware.board_ilc.${tag}
               COMMAND ${CMAKE_COMMAND} -DELF=${bin}/fw_board_ilc.elf -DMODE=ilc -DQEMU=${PTP_QEMU}
                       -DHOST=$<TARGET_FILE:fw_learn_run_host_fixed>
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/board.cmake)
      list(APPEND fw_tests firmware.board_mailbox.${tag} firmware.board_ilc.${tag})
    endif()
    if(core STREQUAL "m4f")  # the STM32F405 board example and its negative control
      foreach(mode mailbox torn slow)
        set(elf fw_board)
        if(NOT mode STREQUAL "mailbox")
          set(elf fw_board_${mode})
        endif()
        add_test(NAME firmware.board_${mode}.${tag}
                 COMMAND ${CMAKE_COMMAND} -DELF=${bin}/${elf}.elf -DMODE=${mode} -DQEMU=${PTP_QEMU}
                         -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/board.cmake)
        list(APPEND fw_tests firmware.board_${mode}.${tag})
      endforeach()
      set(ilc_tune "")
      if(PTP_BUILD_EXAMPLES)  # ptp_tune fir on the last cycle's log
        set(ilc_tune -DTUNE=$<TARGET_FILE:ptp_tune> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/board-ilc-${tag})
      endif()
      add_test(NAME firmware.board_ilc.${tag}
               COMMAND ${CMAKE_COMMAND} -DELF=${bin}/fw_board_ilc.elf -DMODE=ilc -DQEMU=${PTP_QEMU}
                       -DHOST=$<TARGET_FILE:fw_learn_run_host_float> ${ilc_tune}
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/board.cmake)
      list(APPEND fw_tests firmware.board_ilc.${tag})
      # the closed tuning loop: firmware 1's logs -> ptp_tune -> headers -> firmware 2, with GCC only
      # (firmware 1 runs 37 s of QEMU and firmware 2 15 s, and CI's time is short; Clang builds both)
      if(PTP_BUILD_EXAMPLES AND cc STREQUAL "gcc")  # ptp_tune is an example target
        set(tuned ${CMAKE_CURRENT_BINARY_DIR}/board-log-${tag})
        add_test(NAME firmware.board_log.${tag}
                 COMMAND ${CMAKE_COMMAND} -DELF=${bin}/fw_board_log.elf -DQEMU=${PTP_QEMU}
                         -DTUNE=$<TARGET_FILE:ptp_tune> -DWORK=${tuned}
                         -DRESULTS=${PROJECT_SOURCE_DIR}/docs/paper2_results.md
                         -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/board_log.cmake)
        set_tests_properties(firmware.board_log.${tag} PROPERTIES FIXTURES_SETUP board_tuned_${tag})
        add_test(NAME firmware.board_tuned.${tag}
                 COMMAND ${CMAKE_COMMAND} -DBIN=${bin} -DTUNED=${tuned} -DQEMU=${PTP_QEMU}
                         -DRESULTS=${PROJECT_SOURCE_DIR}/docs/paper2_results.md
                         -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/board_tuned.cmake)
        list(APPEND fw_tests firmware.board_log.${tag} firmware.board_tuned.${tag})
        # identifying the machine: firmware 1 excites and logs, ptp_tune frf / nct / ilc, and the ILC
        # designed from the measured FRF built into the next image and run (34 s of QEMU, then 2 x 3 s)
        add_test(NAME firmware.board_frf.${tag}
                 COMMAND ${CMAKE_COMMAND} -DELF=${bin}/fw_board_frf.elf -DBIN=${bin} -DQEMU=${PTP_QEMU}
                         -DTUNE=$<TARGET_FILE:ptp_tune> -DCHECK=$<TARGET_FILE:ptp_frf_check>
                         -DSTEP=${tuned}/step.csv -DWORK=${CMAKE_CURRENT_BINARY_DIR}/board-frf-${tag}
                         -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/board_frf.cmake)
        list(APPEND fw_tests firmware.board_frf.${tag})
      endif()
      add_test(NAME firmware.noheap.fw_board.${tag}
               COMMAND ${CMAKE_COMMAND} -DELF=${bin}/fw_board_real.elf ${fw_tools}
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/noheap.cmake)
      list(APPEND fw_tests firmware.noheap.fw_board.${tag})
    endif()
    # configured at compile time: no design math in the image, and a bound on its flash (the
    # unrolled 18-tap MAC of `ours` takes 8.4 KB at -O2 on the M0+; firmware.lean.m0plus: -Os)
    set(static_limit_nctf 8192)
    set(static_limit_fir 8192)
    set(static_limit_ours 12288)
    foreach(v nctf fir ours)
      add_test(NAME firmware.static_config.${v}.${tag}
               COMMAND ${CMAKE_COMMAND} -DBIN=${bin} -DVARIANT=${v} -DLIMIT=${static_limit_${v}}
                       -DMACHINE=${machine}
                       -DHOST=$<TARGET_FILE:fw_static_${v}_host_${variant}> ${fw_tools}
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/static_config.cmake)
      list(APPEND fw_tests firmware.static_config.${v}.${tag})
    endforeach()
    if(core STREQUAL "m4f" AND cc STREQUAL "gcc")  # an out-of-tree project on the installed kit
      add_test(NAME firmware.consumer_package.${tag}
               COMMAND ${CMAKE_COMMAND} -DMODE=firmware -DPTP_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                       -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-firmware
                       "-DGENERATOR=${CMAKE_GENERATOR}" -DCXX=${CMAKE_CXX_COMPILER} -DARM_GXX=${PTP_ARM_GXX}
                       -DQEMU=${PTP_QEMU}
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
      list(APPEND fw_tests firmware.consumer_package.${tag})
    endif()
    if(core STREQUAL "m4f" AND cc STREQUAL "gcc")  # no double block without a double FPU
      add_test(NAME firmware.soft_double
               COMMAND ${CMAKE_COMMAND} -DARM_GXX=${PTP_ARM_GXX} -DINCLUDE=${PROJECT_SOURCE_DIR}/include
                       -DWORK=${CMAKE_CURRENT_BINARY_DIR}/soft-double
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/soft_double.cmake)
      list(APPEND fw_tests firmware.soft_double)
    endif()
    if(core STREQUAL "m4f" AND cc STREQUAL "clang")  # a Clang directory serves one core
      add_test(NAME firmware.core_mismatch
               COMMAND ${CMAKE_COMMAND} -DMODE=core_mismatch -DPTP_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                       -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-mismatch
                       "-DGENERATOR=${CMAKE_GENERATOR}" -DCXX=${CMAKE_CXX_COMPILER} -DARM_GXX=${PTP_ARM_GXX}
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
      list(APPEND fw_tests firmware.core_mismatch)
    endif()
    add_test(NAME firmware.ramfunc.${tag}
             COMMAND ${CMAKE_COMMAND} -DELF=${bin}/fw_cm_nctf.elf -DCOMPILER=${cc} ${fw_tools}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/ramfunc.cmake)
    list(APPEND fw_tests firmware.ramfunc.${tag})
    foreach(k IN LISTS fw_kernels)
      add_test(NAME firmware.count.${k}.${tag}
               COMMAND ${CMAKE_COMMAND} -DBIN=${bin} -DNAME=${k} -DCORE=${core} -DCOMPILER=${cc}
                       -DMACHINE=${machine}
                       -DQEMU=${PTP_QEMU} -DCOUNTER=$<TARGET_FILE:ptp_trace_count>
                       -DBUDGETS=${PROJECT_SOURCE_DIR}/bench/budgets.csv -DRESULTS=${PTP_FW_COUNTS}
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/count.cmake)
      set_tests_properties(firmware.count.${k}.${tag} PROPERTIES FIXTURES_SETUP fw_counts)
      list(APPEND fw_tests firmware.count.${k}.${tag})
    endforeach()
    set_tests_properties(${fw_tests} PROPERTIES FIXTURES_REQUIRED fw_${tag} TIMEOUT 300)
    if(TEST firmware.lean.${tag})  # after the Release build's count; the lean table's figures
      set_tests_properties(firmware.lean.${tag} PROPERTIES DEPENDS firmware.count.pfirsmc_ours.${tag}
                                                           FIXTURES_SETUP fw_counts)
    endif()
    if(TEST firmware.v6m_model.${tag})  # it also runs the M3's probe
      set_property(TEST firmware.v6m_model.${tag} APPEND PROPERTY FIXTURES_REQUIRED fw_m3)
    endif()
    foreach(t board_tuned board_frf)  # after the board's own logs have been tuned (board_frf: its step I)
      if(TEST firmware.${t}.${tag})
        set_tests_properties(firmware.${t}.${tag} PROPERTIES FIXTURES_REQUIRED "fw_${tag};board_tuned_${tag}")
      endif()
    endforeach()
    if(fw_missing OR (cc STREQUAL "clang" AND fw_clang_missing))
      set_tests_properties(firmware.build.${tag} ${fw_tests} PROPERTIES DISABLED TRUE)
    endif()
  endforeach()
endforeach()

# --- docs: the target tables of docs/benchmarks.md are what the counts above measure ----------
set(fw_clang_arg "")
if(NOT fw_clang_missing)
  set(fw_clang_arg -DCLANG=${PTP_FW_CLANGXX})
endif()
add_test(NAME docs.target_tables
         COMMAND ${CMAKE_COMMAND} -DRESULTS=${PTP_FW_COUNTS} -DKERNELS=${PROJECT_SOURCE_DIR}/bench/kernels.hpp
                 -DDOC=${PROJECT_SOURCE_DIR}/docs/benchmarks.md -DMODE=check -DARM_GXX=${PTP_ARM_GXX}
                 ${fw_clang_arg} -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/target_tables.cmake)
set_tests_properties(docs.target_tables PROPERTIES FIXTURES_REQUIRED fw_counts
                                                   SKIP_REGULAR_EXPRESSION "SKIPPED:")
if(fw_missing)
  set_tests_properties(docs.target_tables PROPERTIES DISABLED TRUE)
endif()
endif()  # PTP_FIRMWARE_TESTS

# --- docs: the parameter references are what the field lists say ------------------------------
if(PTP_BUILD_EXAMPLES)
  # each generated section of a doc is what its command prints now (tests/doc_section.cmake): the
  # blocks' and the plants' parameter references, and the demos' key tables
  function(doc_section name doc marker)  # ARGN: the command
    add_test(NAME docs.${name}
             COMMAND ${CMAKE_COMMAND} "-DCMD=${ARGN}" -DDOC=${PROJECT_SOURCE_DIR}/docs/${doc}
                     "-DMARKER=${marker}" -P ${CMAKE_CURRENT_SOURCE_DIR}/doc_section.cmake)
  endfunction()
  doc_section(params_reference blocks.md "ptp_params" $<TARGET_FILE:ptp_params>)
  doc_section(sim_params_reference simulation.md "ptp_params --sim" $<TARGET_FILE:ptp_params> --sim)
  doc_section(paper1_keys paper1.md "ptp_paper1 --keys" $<TARGET_FILE:ptp_paper1> --keys)
  doc_section(paper2_keys paper2.md "ptp_paper2 --keys" $<TARGET_FILE:ptp_paper2> --keys)
endif()
# the written docs state each result on one page, open with what they are for and list every
# numbered example (doc_checks.cpp)
add_executable(ptp_doc_checks doc_checks.cpp)
target_link_libraries(ptp_doc_checks PRIVATE ptp_strict)
target_compile_features(ptp_doc_checks PRIVATE cxx_std_20)
add_test(NAME docs.figures_once
         COMMAND ptp_doc_checks figures ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/doc_figures_allowed.txt)
add_test(NAME docs.page_purpose COMMAND ptp_doc_checks purpose ${PROJECT_SOURCE_DIR})
add_test(NAME docs.examples_listed COMMAND ptp_doc_checks examples ${PROJECT_SOURCE_DIR})
# every block has the places of docs/blocks.md's "Adding a block" (and its parameter table)
add_test(NAME docs.adding_a_block
         COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/adding_a_block.cmake)

# --- soak: the short version (the documented 1e8-step run: docs/robustness.md) ----------------
if(PTP_BUILD_EXAMPLES)  # ptp_soak is an example target (defined after tests/: resolved at generation)
  add_test(NAME soak.short COMMAND ptp_soak --steps 2000000)
  set_tests_properties(soak.short PROPERTIES TIMEOUT 600)
endif()
