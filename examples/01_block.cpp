// SPDX-License-Identifier: MIT
// 01: one block on its own. A block takes one parameter struct (units in the field names), checks
// it into a Status, and then steps cheaply. Here paper 1's saturated sliding-mode term (eq. 17-18):
// a command that grows with the error inside the boundary layer and saturates at f_max outside.
// expect: delta = -8: invalid_parameter \(SlidingMode.delta\).*e   20.0 ->  25.00
#include <ptp/paper1/sliding_mode.hpp>

#include <cstdio>

int main() {
  ptp::SlidingMode<float> smc;  // the same code for double and the fixed-point types

  // a rejected set names the block and the field, and changes nothing
  ptp::Status s = smc.set_params({.lambda_per_sample = 1.0, .delta = -8.0, .f_max = 25.0});
  std::printf("delta = -8: %s (%s.%s)\n", ptp::to_string(s), smc.last_error().where, smc.last_error().field);

  s = smc.set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0});  // 8 counts, 25 U
  std::printf("delta = 8: %s\n", ptp::to_string(s));
  if (!ptp::is_ok(s)) return 1;

  // errors in counts, one per control sample: inside the layer the term is linear, outside it saturates
  for (const float e : {0.0f, 1.0f, 2.0f, 4.0f, 20.0f, -20.0f})
    std::printf("e %6.1f -> %6.2f\n", e, smc.step(e));
  smc.reset();  // forget the previous sample (the surface uses e(k) - e(k-1))
  std::printf("after reset: e 1 -> %.2f\n", smc.step(1.0f));
  return 0;
}
