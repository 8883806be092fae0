// SPDX-License-Identifier: MIT
// The stub application: one block through the module's include path.
#include <ptp/ptp.hpp>

int main() {
  ptp::PControl<float> p;
  return ptp::is_ok(p.set_params({.kp = 2.0})) && p.step(1.0f) == 2.0f ? 0 : 1;
}
