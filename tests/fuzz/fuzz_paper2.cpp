// SPDX-License-Identifier: MIT
// libFuzzer: arbitrary NCT curves, PI, notch and PI-D parameters and raw position/velocity
// sequences for the NCTF controllers (both variants), in float, double and Q15.16.
// Properties: no crash, no UB, no NaN out, no NaN in the integrator.
#include <ptp/axis/position_rate.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/machine/sensor_guard.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/paper2/pid_anti_windup.hpp>

#include <cmath>
#include <cstdint>

#include "fuzz_common.hpp"

namespace {

using fuzz::nan;

template <class T>
void run(fuzz::Reader& r) {
  ptp::NctfControllerParams<16> p;
  p.nct.spacing = r.f64();
  p.nct.alpha = r.f64();
  double acc = 0;
  for (std::size_t i = 1; i < 16; ++i) {
    acc += std::fabs(r.value());
    p.nct.rate[i] = (r.u8() & 7u) == 0 ? r.f64() : acc;  // mostly monotone, sometimes not
  }
  p.pi = {.kp = r.f64(), .ki_per_s = r.f64(), .output_limit = r.f64(), .sample_rate_hz = r.f64()};
  p.notch = {.freq_hz = r.f64(),
             .zeta = r.f64(),
             .sample_rate_hz = r.f64(),
             .d_micro = r.f64(),
             .hysteresis = r.f64(),
             .require_rest = (r.u8() & 1u) != 0,
             .rest_rate = r.f64(),
             .fade_samples = r.u8(),
             .dwell_samples = r.u8()};
  p.use_notch = (r.u8() & 1u) != 0;
  using Q = ptp::LookaheadQueue<T, 2, 0, ptp::Units::scaled>;
  ptp::PositionLoop<T, Q, ptp::NctfController<T, 16, ptp::nctf::ContinuousMotion>> cm;
  ptp::NctfController<T, 16, ptp::nctf::Conventional> cv;
  (void)cm.template block<0>().set_params(p);
  (void)cm.set_params({.rate_scale = r.f64()});
  (void)cv.set_params(p);
  Q q;
  (void)q.set_params({.units_per_count = r.f64()});
  ptp::PositionRate<T> vel;
  (void)vel.set_params({.rate_per_count = r.f64()});
  ptp::PidAntiWindup<T> pid;
  (void)pid.set_params({.kp = r.f64(),
                        .ki_per_s = r.f64(),
                        .kd = r.f64(),
                        .output_limit = r.f64(),
                        .sample_rate_hz = r.f64()});
  ptp::SensorGuard guard;
  (void)guard.set_params({.max_jump_counts = r.f64(),
                          .travel_min_counts = r.f64(),
                          .travel_span_counts = r.f64(),
                          .rearm_samples = static_cast<std::uint16_t>(r.u8())});
  while (!r.empty()) {
    const double ref = r.value(), x = r.value(), motor = r.value();
    const ptp::Position pr = ptp::Position::from_double(ref), px = ptp::Position::from_double(x);
    (void)q.push(pr);
    ptp::Status s = ptp::Status::ok;
    const T a =
        cm.step_guarded(q, px, guard, &s, T{}, vel.step(ptp::Position::from_double(motor)), std::isfinite(x));
    const T rate = ptp::from_double<T>(r.value());
    const T b = cv.step(ptp::safe_input(ptp::from_double<T>(ref - x)), rate, ptp::from_double<T>(r.value()));
    const auto& nctf = cm.template block<0>();
    fuzz::check(!nan(a) && !nan(b) && !nan(nctf.pi().integral()) && !nan(cv.pi().integral()));
    if (std::isfinite(x) && std::isfinite(motor)) {
      bool sat = false;
      const T c = pid.step(q.error(px, sat), ptp::safe_input(ptp::from_double<T>(motor)));
      fuzz::check(!nan(c) && !nan(pid.integral()));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::dispatch(data, size, [](fuzz::Reader& r, auto tag) { run<decltype(tag)>(r); });
}
