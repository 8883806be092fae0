// SPDX-License-Identifier: MIT
// 09: paper 2's design steps I and IV on one logged experiment: an open-loop current step on the
// ball screw, then the drive cut. Step I builds the nominal characteristic trajectory (NCT) from
// the free deceleration and fits eq. 1's K to the accelerating part; step IV estimates the nut
// mode from the deflection (table minus motor side), two estimators cross-checked. The record
// here comes from the simulated X axis of paper 2, as `ptp_tune nct` takes it from a board's log.
// Steps II and III need a P-only gain sweep: ptp_tune pi (docs/tuning.md).
// expect: step I: ok, NCT top speed [0-9.]+ mm/s, K [0-9.]+ \(mm/s\)/A.*step IV: ok, nut mode [0-9.]+ Hz
// \(the model's [0-9.]+ Hz\)
#include <ptp/design/nctf_design.hpp>
#include <ptp/sim/ball_screw.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

int main() {
  constexpr double kT_ms = 0.2, kAmps = 2.0;         // 5 kHz; a 2 A step
  constexpr std::size_t kOn = 750, kCoast = 10'000;  // 150 ms driven, 2 s coasting
  ptp::sim::BallScrew axis;                          // paper 2's Table 1 X axis
  std::vector<double> x_um, v_um_ms, defl_um;        // the log: table, motor-side speed, deflection
  double motor_prev = 0.0;
  for (std::size_t k = 0; k < kOn + kCoast; ++k) {
    (void)axis.step(k < kOn ? kAmps : 0.0);
    const double motor = axis.motor_position_measured() * 1e6;
    x_um.push_back(axis.laser() * 1e6);
    v_um_ms.push_back(k == 0 ? 0.0 : (motor - motor_prev) / kT_ms);  // backward difference
    motor_prev = motor;
    if (k >= 1) defl_um.push_back((axis.laser() - axis.motor_position_measured()) * 1e6);
  }
  // I: the NCT from the free deceleration after the cut (chord slope 0.05 1/ms), K from eq. 1
  const auto s1 =
      ptp::design::nct_from_step<256>(x_um.data(), v_um_ms.data(), x_um.size(), 0, kOn, kT_ms, kAmps, 0.05);
  std::printf("step I: %s, NCT top speed %.1f mm/s, K %.2f (mm/s)/A, alpha %.3f 1/ms\n",
              ptp::to_string(s1.status), s1.top_speed, s1.K, s1.alpha_fit);
  // IV: the deflection's ringing after the step's onset; the sensors' count decides what a swing is
  const double count_um =
      std::max(axis.params().laser.resolution, axis.params().lead / axis.params().encoder_counts_per_rev) *
      1e6;
  const auto s4 = ptp::design::nut_mode_from_step(defl_um.data(), defl_um.size(), 5000.0, count_um);
  const double model_hz = axis.params().nut_mode_hz();
  std::printf("step IV: %s, nut mode %.1f Hz (the model's %.1f Hz), d_micro %.3f um\n",
              ptp::to_string(s4.status), s4.notch_hz, model_hz, s4.d_micro);
  const bool ok =
      ptp::is_ok(s1.status) && ptp::is_ok(s4.status) && std::fabs(s4.notch_hz - model_hz) < 0.03 * model_hz;
  return ok ? 0 : 1;
}
