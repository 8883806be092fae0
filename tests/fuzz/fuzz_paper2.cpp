// SPDX-License-Identifier: MIT
// libFuzzer: arbitrary NCT curves, PI, notch and PI-D parameters and raw position/velocity
// sequences for the NCTF controllers (both variants), in float, double and Q15.16.
// Properties: no crash, no UB, no NaN out, no NaN in the integrator.
#include <ptp/nctf_controller.hpp>
#include <ptp/pid_anti_windup.hpp>
#include <ptp/sensor_guard.hpp>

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
  ptp::NctfController<T, 16, ptp::nctf::ContinuousMotion> cm;
  ptp::NctfController<T, 16, ptp::nctf::Conventional> cv;
  (void)cm.set_params(p);
  (void)cv.set_params(p);
  ptp::PidAntiWindup<T> pid;
  (void)pid.set_params({.kp = r.f64(),
                        .ki_per_s = r.f64(),
                        .kd = r.f64(),
                        .output_limit = r.f64(),
                        .sample_rate_hz = r.f64()});
  ptp::SensorGuard guard;
  (void)guard.set_params(
      {.max_jump = r.f64(), .max_abs = r.f64(), .rearm_samples = static_cast<std::uint16_t>(r.u8())});
  const double vmax = std::fabs(r.value());
  while (!r.empty()) {
    const T xr = ptp::from_double<T>(r.value()), rate = ptp::from_double<T>(r.value());
    const double x = r.value(), v = r.value();
    ptp::Status s = ptp::Status::ok;
    const T a = cm.step_guarded(xr, rate, x, v, guard, vmax, &s);
    const T b = cv.step_guarded(xr, rate, x, v, guard, vmax, &s);
    fuzz::check(!nan(a) && !nan(b) && !nan(cm.pi().integral()) && !nan(cv.pi().integral()));
    if (std::isfinite(x) && std::isfinite(v)) {
      const T c =
          pid.step(ptp::safe_input(xr - ptp::from_double<T>(x)), ptp::safe_input(ptp::from_double<T>(v)));
      fuzz::check(!nan(c) && !nan(pid.integral()));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz::dispatch(data, size, [](fuzz::Reader& r, auto tag) { run<decltype(tag)>(r); });
}
