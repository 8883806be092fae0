# SPDX-License-Identifier: MIT
# ptp as a Zephyr module (docs/ecosystem.md): list this repository in the west manifest,
# enable CONFIG_PTP, and include <ptp/ptp.hpp>.
name: ptp
build:
  cmake: zephyr
  kconfig: zephyr/Kconfig
