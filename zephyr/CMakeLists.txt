# SPDX-License-Identifier: MIT
# The Zephyr build glue of module.yml: with CONFIG_PTP, an interface library with ptp's headers
# linked into the application (header-only: nothing is compiled here).
if(CONFIG_PTP)
  if(NOT (CONFIG_STD_CPP20 OR CONFIG_STD_CPP2A OR CONFIG_STD_CPP2B OR CONFIG_STD_CPP23))
    message(FATAL_ERROR "ptp: CONFIG_PTP needs C++20 or later (CONFIG_STD_CPP20=y in prj.conf)")
  endif()
  zephyr_interface_library_named(ptp)
  target_include_directories(ptp INTERFACE ${CMAKE_CURRENT_LIST_DIR}/../include)
  zephyr_link_libraries(ptp)
endif()
