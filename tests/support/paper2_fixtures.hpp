// SPDX-License-Identifier: MIT
// Small paper 2 parameter sets shared by the block tests.
#pragma once

#include <ptp/paper2/nct_table.hpp>

namespace ptp::test {

/// A five-point NCT: grid 2, f = 0, 1, 1.5, 1.8, 2, alpha 0.5.
inline ptp::NctTableParams<5> small_nct() {
  ptp::NctTableParams<5> p;
  p.spacing = 2.0;
  p.rate = {0.0, 1.0, 1.5, 1.8, 2.0};
  p.alpha = 0.5;
  return p;
}

}  // namespace ptp::test
