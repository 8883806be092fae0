// SPDX-License-Identifier: MIT
// One eq. 20 move through a P + FIR + ... PositionLoop on the simulated stage, measured online:
// shared by fw_fir_smc and fw_learn_run. The move starts after a 20 ms pre-roll (so the
// look-ahead acts before it); the reference generator (ptp::PathGenerator, integer counts)
// runs Future samples ahead. The encoder reads `origin` counts at the plant's zero.
#pragma once

#include <ptp/axis/path_generator.hpp>
#include <ptp/axis/position.hpp>
#include <ptp/axis/reference.hpp>
#include <ptp/sim/linear_stage.hpp>

#include <cstdint>

#include "loop_metrics.hpp"
#include "platform.hpp"

namespace fw {

template <class T, class Loop, class Queue>
void run_move(const char* name, Loop& loop, Queue& q, ptp::sim::LinearStage& plant, double x0,
              double distance, double duration, std::int32_t samples, double count, double unit,
              ptp::Position origin = {}) {
  constexpr double kT = 1e-3;
  constexpr auto kAhead = static_cast<std::int32_t>(Queue::future);
  const ptp::Poly5Move m{0.02, distance, duration};
  plant.reset(x0);
  loop.reset();
  const auto counts = [&](double metres) { return origin + ptp::Displacement::from_double(metres / count); };
  ptp::PathGenerator<3> gen;
  require(gen.plan(m, counts(x0), {.counts_per_unit = 1.0 / count, .period = kT}), "the move's generator");
  q.prime(gen.step());
  for (std::int32_t j = 1; j <= kAhead; ++j) (void)q.push(gen.step());
  MoveMetrics mm{x0, x0 + distance, static_cast<std::int32_t>((0.02 + duration) / kT + 0.5)};
  for (std::int32_t k = 0; k < samples; ++k) {
    if (k > 0) (void)q.push(gen.step());
    const double x = plant.measured();
    mm.sample(k, x0 + m.at(k * kT).x, x);
    const T u = loop.step(q, counts(x));
    (void)plant.step(ptp::to_double(u) * unit);
  }
  mm.print(name);
}

}  // namespace fw
