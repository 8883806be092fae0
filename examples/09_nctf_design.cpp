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
#include <ptp/nct_table.hpp>
#include <ptp/sim/ball_screw.hpp>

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
    if (k >= 1 && k <= 300) defl_um.push_back((axis.laser() - axis.motor_position_measured()) * 1e6);
  }
  // I: the free deceleration after the cut -> the NCT (256 points, chord slope 0.05 1/ms)
  std::size_t first = 0;
  const std::size_t n = ptp::design::free_deceleration(v_um_ms.data(), v_um_ms.size(), kOn, first);
  const double span = std::fabs(x_um[first + n - 1] - x_um[first]);
  ptp::NctTableParams<256> nct{};
  const ptp::Status s1 = ptp::design::build_nct<256>(x_um.data() + first, v_um_ms.data() + first, n,
                                                     span / 255 * 1.02, 0.05, nct);
  const auto fit = ptp::design::fit_first_order(v_um_ms.data() + 1, kOn - 1, kT_ms, kAmps);  // eq. 1
  std::printf("step I: %s, NCT top speed %.1f mm/s, K %.2f (mm/s)/A, alpha %.3f 1/ms\n", ptp::to_string(s1),
              nct.rate[255], fit.K, fit.alpha);
  // IV: the deflection ringing in the first 60 ms of the step, searched from 50 Hz to 0.45 fs
  const auto mode = ptp::design::estimate_mode(defl_um.data(), defl_um.size(), 5000.0, 50.0, 2250.0);
  std::printf("step IV: %s, nut mode %.1f Hz (the model's %.1f Hz), swing %.3f um\n",
              ptp::to_string(mode.status), mode.freq_hz, axis.params().nut_mode_hz(), mode.amplitude);
  const bool ok = ptp::is_ok(s1) && fit.K > 0 && ptp::is_ok(mode.status) &&
                  std::fabs(mode.freq_hz - axis.params().nut_mode_hz()) < 0.03 * axis.params().nut_mode_hz();
  return ok ? 0 : 1;
}
