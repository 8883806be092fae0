# ptp firmware examples for the QEMU MPS2 boards. A project of its own, configured with the
# arm-none-eabi toolchain file once per core (tests/firmware/run.cmake does this):
#   cmake -S examples/firmware -B build/fw-m4f -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake \
#         -DPTP_FW_CPU=m4f
cmake_minimum_required(VERSION 3.25)
project(ptp_firmware LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

set(PTP_FW_CPU "m4f" CACHE STRING "target core: m0plus, m3, m4f or m7")
set(PTP_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(PTP_FW_EXAMPLES fw_fir_smc fw_learn_run fw_cm_nctf)

if(PTP_FW_CPU STREQUAL "m0plus")
  set(cpu -mcpu=cortex-m0plus -mfloat-abi=soft -mthumb)
elseif(PTP_FW_CPU STREQUAL "m3")
  set(cpu -mcpu=cortex-m3 -mfloat-abi=soft -mthumb)
elseif(PTP_FW_CPU STREQUAL "m4f")
  set(cpu -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb)
  set(fpu_float ON)
elseif(PTP_FW_CPU STREQUAL "m7")
  set(cpu -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb)
  set(fpu_float ON)
else()
  message(FATAL_ERROR "PTP_FW_CPU must be m0plus, m3, m4f or m7")
endif()

set(compile_flags ${cpu} -O2 -ffreestanding -fno-exceptions -fno-rtti -fno-threadsafe-statics
    -fno-use-cxa-atexit -ffunction-sections -fdata-sections -ffp-contract=off
    -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Werror)
# The no-heap guard: any use of the allocator becomes an undefined __wrap_* symbol at link time.
set(link_flags ${cpu} -T${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld -nostartfiles --specs=nano.specs -Wl,--gc-sections
    -Wl,--no-warn-rwx-segments
    -Wl,--wrap=malloc,--wrap=_malloc_r,--wrap=calloc,--wrap=realloc,--wrap=free
    -Wl,--wrap=_sbrk,--wrap=_sbrk_r,--wrap=_Znwj,--wrap=_Znaj)

foreach(ex IN LISTS PTP_FW_EXAMPLES)
  add_executable(${ex} ${ex}.cpp startup.cpp)
  set_target_properties(${ex} PROPERTIES SUFFIX ".elf")
  target_include_directories(${ex} PRIVATE ${PTP_ROOT}/include)
  target_compile_options(${ex} PRIVATE ${compile_flags})
  if(fpu_float)
    target_compile_definitions(${ex} PRIVATE PTP_FW_FLOAT=1)
  endif()
  target_link_options(${ex} PRIVATE ${link_flags})
  target_link_libraries(${ex} PRIVATE m)
  if(ex STREQUAL "fw_cm_nctf")  # its control step runs from RAM (ptp/placement.hpp)
    target_compile_definitions(${ex} PRIVATE "PTP_HOT_SECTION=\".ramfunc\"")
  endif()
  add_custom_command(TARGET ${ex} POST_BUILD
    COMMAND arm-none-eabi-size -A $<TARGET_FILE:${ex}> > $<TARGET_FILE:${ex}>.size.txt VERBATIM)
endforeach()

# Per kernel of probes.csv (bench/kernels.hpp, k_<name>): count_<name>, which steps the kernel on
# the recorded closed-loop samples between trace markers (tests/firmware/count.cmake), and for the
# rows with size = yes probe_<name> for the size report (size(probe) - size(probe_none)).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/probes.csv probe_rows REGEX "^[a-z0-9_]+,(yes|no),")
set(PTP_FW_PROBES none)
set(PTP_FW_SIZED none)  # size images only where the size report uses them (size = yes)
foreach(row IN LISTS probe_rows)
  string(REGEX REPLACE ",.*" "" probe "${row}")
  list(APPEND PTP_FW_PROBES ${probe})
  if(row MATCHES "^[a-z0-9_]+,yes,")
    list(APPEND PTP_FW_SIZED ${probe})
  endif()
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/probes.csv)
foreach(pr IN LISTS PTP_FW_PROBES)
  set(kinds count)
  if(pr IN_LIST PTP_FW_SIZED)
    list(APPEND kinds probe)
  endif()
  foreach(kind IN LISTS kinds)
    set(t ${kind}_${pr})
    add_executable(${t} block_probe.cpp startup.cpp)
    set_target_properties(${t} PROPERTIES SUFFIX ".elf")
    target_include_directories(${t} PRIVATE ${PTP_ROOT}/include)
    target_compile_options(${t} PRIVATE ${compile_flags})
    target_compile_definitions(${t} PRIVATE PTP_KERNEL=k_${pr} $<$<BOOL:${fpu_float}>:PTP_FW_FLOAT=1>
                                            $<$<STREQUAL:${kind},count>:PTP_COUNT=1>)
    target_link_options(${t} PRIVATE ${link_flags})
    target_link_libraries(${t} PRIVATE m)
    if(kind STREQUAL "probe")
      add_custom_command(TARGET ${t} POST_BUILD
        COMMAND arm-none-eabi-size -A $<TARGET_FILE:${t}> > $<TARGET_FILE:${t}>.size.txt VERBATIM)
    else()
      # the step's own frame, from the compiler (the stack high-water mark is measured at run time)
      target_compile_options(${t} PRIVATE -fstack-usage)
    endif()
  endforeach()
endforeach()

# Negative control for the no-heap link guard: this probe calls malloc and must fail to link
# (tests/firmware/heap_probe.cmake builds it on request and expects that link error).
add_executable(fw_heap_probe heap_probe.cpp startup.cpp)
set_target_properties(fw_heap_probe PROPERTIES SUFFIX ".elf" EXCLUDE_FROM_ALL ON)
target_include_directories(fw_heap_probe PRIVATE ${PTP_ROOT}/include)
target_compile_options(fw_heap_probe PRIVATE ${cpu} -O2 -ffreestanding -fno-exceptions -fno-rtti)
target_link_options(fw_heap_probe PRIVATE ${link_flags})
