# SPDX-License-Identifier: MIT
# Stands in for a Zephyr application build (no SDK on this machine): defines the two Zephyr
# CMake functions ptp's glue calls, sets the Kconfig values a prj.conf would, adds the module's
# zephyr/ directory as Zephyr adds a module's build.cmake directory, and builds an application
# that includes <ptp/ptp.hpp> through the interface library the glue declared.
cmake_minimum_required(VERSION 3.25)
project(ptp_zephyr_stub LANGUAGES CXX)
add_executable(app main.cpp)
set_target_properties(app PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
function(zephyr_interface_library_named name)
  add_library(${name} INTERFACE)
endfunction()
function(zephyr_link_libraries)
  target_link_libraries(app PRIVATE ${ARGV})
endfunction()
set(CONFIG_CPP y)
set(CONFIG_PTP y)
if(STUB_CPP20)
  set(CONFIG_STD_CPP20 y)
endif()
add_subdirectory(${PTP_MODULE_DIR}/zephyr ptp_module)
