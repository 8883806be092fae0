// SPDX-License-Identifier: MIT
// libFuzzer: arbitrary parameter sets and sensor/reference sequences for the paper 1 blocks and
// both composed controllers (P + ILC, P + FIR + tail + SMC), in float, double and Q15.16, with the
// positions anywhere (absurd values, NaN, Inf and the sensor's invalid flag among them), and the
// reference generators planned from arbitrary descriptions.
// Properties: no crash, no UB (ASan + UBSan), no NaN out of a loop, no NaN in the ILC memory.
#include <ptp/axis/path_generator.hpp>
#include <ptp/axis/periodic_generator.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/machine/sensor_guard.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/ilc.hpp>
#include <ptp/paper1/one_pole_tail.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>

#include <cmath>
#include <cstdint>

#include "fuzz_common.hpp"

namespace {

using fuzz::nan;

template <class T>
void run(fuzz::Reader& r) {
  using Q = ptp::LookaheadQueue<T, 11, 8>;
  ptp::PositionLoop<T, Q, ptp::PControl<T>, ptp::FirIncrement<T, 10, 8>, ptp::OnePoleTail<T>,
                    ptp::SlidingMode<T>>
      fir;
  (void)fir.template block<0>().set_params({.kp = r.f64(), .output_limit = r.f64()});
  typename ptp::FirIncrement<T, 10, 8>::Params fp{};
  for (auto& c : fp.c) c = r.value();
  (void)fir.template block<1>().set_params(fp);
  (void)fir.template block<2>().set_params({.pole = r.f64(), .gain = r.value()});
  (void)fir.template block<3>().set_params(
      {.lambda_per_sample = r.f64(), .delta = r.f64(), .f_max = r.f64()});
  ptp::PositionLoop<T, ptp::LookaheadQueue<T, 1, 0>, ptp::PControl<T>, ptp::Ilc<T, 32, 1>> ilc;
  (void)ilc.template block<0>().set_params({.kp = r.f64(), .output_limit = r.f64()});
  (void)ilc.template block<1>().set_params({.k = r.f64(),
                                            .tau_samples = r.u8(),
                                            .cycle_samples = r.u8() % 40u,  // 0..39 in a capacity of 32
                                            .cutoff_hz = r.f64(),
                                            .sample_rate_hz = r.f64(),
                                            .periodic = (r.u8() & 1u) != 0,
                                            .divergence_cycles = r.u8()});
  ptp::SensorGuard guard;
  (void)guard.set_params({.max_jump_counts = r.f64(),
                          .travel_min_counts = r.f64(),
                          .travel_span_counts = r.f64(),
                          .rearm_samples = static_cast<std::uint16_t>(r.u8())});
  // the generators: any description, then steps; a refused plan leaves a defined path
  ptp::PathGenerator<6> path;
  (void)path.plan(ptp::LimitedMove{r.f64(), r.f64(), r.f64(), r.f64(), r.f64()},
                  ptp::Position::from_double(r.f64()), {.counts_per_unit = r.f64(), .period = r.f64()});
  ptp::MoveSequence<2> seq(r.f64());
  (void)seq.add({r.f64(), r.f64(), r.f64()});
  (void)seq.add({r.f64(), r.f64(), r.f64()});
  ptp::PathGenerator<6> path2;
  (void)path2.plan(seq, ptp::Position{}, {.counts_per_unit = r.f64(), .period = r.f64()});
  ptp::PeriodicGenerator wave;
  (void)wave.plan(ptp::Sine{r.f64(), r.f64(), r.f64(), r.f64()}, ptp::Position{},
                  {.counts_per_unit = r.f64(), .period = r.f64()});
  Q q;
  ptp::LookaheadQueue<T, 1, 0> q1;
  ptp::LookaheadQueue<T, 2, 1, ptp::Units::scaled> qs;
  (void)qs.set_params({.units_per_count = r.f64()});
  while (!r.empty()) {
    const double ref = r.value(), raw = r.value();
    // NaN, Inf and values beyond 2^62 counts are a defined 0; a reading the sensor flags is invalid
    const ptp::Position xr = ptp::Position::from_double(ref), x = ptp::Position::from_double(raw);
    const bool valid = std::isfinite(raw);
    (void)q.push(xr);
    (void)q1.push(xr);
    (void)qs.push(xr + (path.step() - path2.step()) + (wave.step() - ptp::Position{}));
    ptp::Status s1 = ptp::Status::ok, s2 = ptp::Status::ok;
    const T u = fir.step_guarded(q, x, guard, &s1, T{}, T{}, valid);
    const T v = ilc.step_guarded(q1, x, guard, &s2, T{}, T{}, valid);
    bool sat = false;
    fuzz::check(!nan(u) && !nan(v) && !nan(qs.error(x, sat)) && !nan(qs.increment(1)));
    auto& learner = ilc.template block<1>();
    fuzz::check(learner.cycle_samples() >= 2 && learner.cycle_samples() <= 32);
    if (learner.position() >= learner.cycle_samples()) {
      (void)learner.end_cycle();
      for (std::size_t t = 0; t < 32; ++t) fuzz::check(!nan(learner.feedforward(t)));
      // a new cycle length between cycles (a retune), valid or not
      (void)learner.set_params(
          {.k = 0.5, .tau_samples = 1, .cycle_samples = r.u8() % 40u, .periodic = ref > 0});
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::dispatch(data, size, [](fuzz::Reader& r, auto tag) { run<decltype(tag)>(r); });
}
