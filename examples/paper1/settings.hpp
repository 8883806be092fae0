// SPDX-License-Identifier: MIT
// ptp_paper1's settings: the --config / --set keys (docs/paper1.md, "Parameters") read into a Setup,
// each range checked with the keys that set it named.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "../common/host_io.hpp"
#include "../common/machine.hpp"
#include "../common/param_keys.hpp"
#include "scenario.hpp"

namespace paper1 {

/// The ILC cycle (a time) has to hold the pre-roll, the longest move learned (the base move or
/// the held-out one) and 20 ms of rest, and fit the Ilc's capacity at the loop rate; a move has
/// to span at least 5 samples for the look-ahead to shape it. Each limit names the keys that
/// set it.
inline bool check_timing(host::ParamSet& ps, const Setup& s, std::string& err) {
  const double T = s.period_s(),
               longest =
                   std::max({s.duration, kHeldOutDuration, s.has_friction_term() ? s.friction_move_s : 0.0});
  const double pre = s.pre_roll_s, cycle = s.cycle_s;
  const auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  const auto given = [&](const char* key, double v) {
    return std::string(key) + " = " + num(v) + " (" + ps.where(key) + ")";
  };
  if (pre + longest + 0.020 > cycle + 1e-12) {
    err = given("ilc.cycle_ms", cycle * 1e3) + " is too short for " + given("move.pre_roll_ms", pre * 1e3) +
          ", the longest move learned (" + num(longest * 1e3) +
          " ms: " + given("move.duration_ms", s.duration * 1e3) + ", the held-out move " +
          num(kHeldOutDuration * 1e3) + ", " + given("friction.move_ms", s.friction_move_s * 1e3) +
          ") and 20 ms of rest";
    return false;
  }
  if (s.cycle() > kIlcCapacity) {
    err = given("ilc.cycle_ms", cycle * 1e3) + " at " + given("loop.rate_hz", 1.0 / T) + " is " +
          std::to_string(s.cycle()) + " samples, beyond the ILC's capacity of " +
          std::to_string(kIlcCapacity) + "; at most " +
          num(std::floor(static_cast<double>(kIlcCapacity) / cycle)) + " Hz";
    return false;
  }
  if (s.duration < 5.0 * T) {
    err = given("move.duration_ms", s.duration * 1e3) + " spans fewer than 5 samples at " +
          given("loop.rate_hz", 1.0 / T) + ": the look-ahead cannot shape it";
    return false;
  }
  if (s.pre_roll() < std::max<std::size_t>(s.ilc.tau_samples, s.fir_n2)) {
    err = given("move.pre_roll_ms", pre * 1e3) + " is " + std::to_string(s.pre_roll()) +
          " samples, fewer than the look-ahead (ilc.tau_samples = " + std::to_string(s.ilc.tau_samples) +
          ", the FIR's n2 = " + std::to_string(s.fir_n2) +
          "): the learned signal could not act before the move";
    return false;
  }
  return true;
}

inline bool apply_params(host::ParamSet& ps, Setup& s, std::string& err) {
  auto& p = s.plant;
  // the machine description's loop rate (docs/machine.md) first: the per-sample defaults (the SMC,
  // the ILC's look-ahead) are carried to its period, then the keys given override them
  double rate_hz = 1.0 / s.period_s();
  if (!host::read_loop_rate(ps, rate_hz, rate_hz, err)) return false;
  if (rate_hz != 1.0 / s.period_s()) s.set_period(1.0 / rate_hz);
  if (!host::read_linear_stage(ps, p, err)) return false;
  double dist_mm = s.distance * 1e3, dur_ms = s.duration * 1e3;
  double pre_ms = s.pre_roll_s * 1e3, cycle_ms = s.cycle_s * 1e3, ripple_mm = s.ripple_pitch_m * 1e3;
  int warm = static_cast<int>(s.ilc_warm_cycles);
  double fr_mm = s.friction_move_m * 1e3, fr_ms = s.friction_move_s * 1e3,
         fr_band = s.friction_band_m_s * 1e3;
  const bool ok =
      ps.get("ctrl.kp", s.kp, err) && ps.get("ilc.k_ratio", s.ilc_k_ratio, err) &&
      ps.get_int("ilc.cycles", s.ilc_cycles, err) && ps.get_int("ilc.sections", s.ilc_sections, err) &&
      ps.get_int("ilc.warm_cycles", warm, err) && ps.get("ilc.measured_frf_s", s.measured_frf_s, err) &&
      ps.get_int("ilc.learning_taps", s.ilc_learning_taps, err) &&
      host::FieldKeys<ptp::IlcParams>("ilc", {"k", "sample_rate_hz", "cycle_samples"})
          .read_into(ps, s.ilc, err) &&
      host::FieldKeys<ptp::SlidingModeParams>("smc").read_into(ps, s.smc, err) &&
      ps.get("fir.ridge", s.fir_ridge, err) && ps.get("fir.tail_corner", s.tail_corner, err) &&
      ps.get_int("run.seeds", s.seeds, err) && ps.get("move.distance_mm", dist_mm, err) &&
      ps.get("move.duration_ms", dur_ms, err) && ps.get("move.pre_roll_ms", pre_ms, err) &&
      ps.get("ilc.cycle_ms", cycle_ms, err) && ps.get("ripple.pitch_mm", ripple_mm, err) &&
      ps.get_int("ripple.places", s.ripple_places, err) && ps.get("friction.move_mm", fr_mm, err) &&
      ps.get("friction.move_ms", fr_ms, err) && ps.get("friction.band_mm_s", fr_band, err);
  if (!ok) return false;
  if (warm < 0 || warm > 1000) {
    err = "ilc.warm_cycles must be in [0, 1000] (0: a cold start)";
    return false;
  }
  s.ilc_warm_cycles = static_cast<unsigned>(warm);
  if (s.ilc_learning_taps < 1 || s.ilc_learning_taps > kLearningTaps) {
    err = ps.where("ilc.learning_taps") + ": ilc.learning_taps must be 1 (eq. 4) .. " +
          std::to_string(kLearningTaps);
    return false;
  }
  if (!(s.measured_frf_s == 0.0 || (s.measured_frf_s >= 20.0 && s.measured_frf_s <= 600.0))) {
    err =
        ps.where("ilc.measured_frf_s") +
        ": ilc.measured_frf_s must be 0 (the model's FRF) or 20-600 s (a measured one: at 1 kHz, 20 s gives "
        "the 4 segments of 4096 samples the estimate needs)";
    return false;
  }
  s.friction_move_m = fr_mm * 1e-3;
  s.friction_move_s = fr_ms * 1e-3;
  s.friction_band_m_s = fr_band * 1e-3;
  s.distance = dist_mm * 1e-3;
  s.duration = dur_ms * 1e-3;
  s.pre_roll_s = pre_ms * 1e-3;
  s.cycle_s = cycle_ms * 1e-3;
  s.ripple_pitch_m = ripple_mm * 1e-3;
  if (s.ilc_cycles < 1 || s.seeds < 1 || !(s.kp > 0) || !(s.ilc_k_ratio > 0) || s.ilc_sections < 1 ||
      s.ilc_sections > 2 || !(s.pre_roll_s >= 0) || !(s.cycle_s > 0)) {
    err =
        "controller parameters out of range (ilc.cycles >= 1, run.seeds >= 1, ctrl.kp > 0, ilc.k_ratio > 0, "
        "ilc.sections 1 or 2, move.pre_roll_ms >= 0, ilc.cycle_ms > 0)";
    return false;
  }
  if (!(s.ripple_pitch_m >= 0.0 && s.ripple_pitch_m <= 1.0) || s.ripple_places < 2 || s.ripple_places > 16) {
    err = "ripple.pitch_mm must be in [0, 1000] (0: no ripple feedforward) and ripple.places in [2, 16]";
    return false;
  }
  if (!(s.friction_move_m >= 0.0 && s.friction_move_m <= 0.015) || !(s.friction_move_s >= 0.005) ||
      !(s.friction_band_m_s > 0.0 && s.friction_band_m_s <= 1.0)) {
    err =
        "friction.move_mm must be in [0, 15] (0: no friction feedforward), friction.move_ms >= 5 and "
        "friction.band_mm_s in (0, 1000]";
    return false;
  }
  if (s.has_friction_term() && std::fabs(s.friction_move_s / s.friction_move_m - s.duration / s.distance) <
                                   0.1 * s.duration / s.distance) {
    err =
        "friction.move_mm / friction.move_ms must be a move of another speed than move.distance_mm / "
        "move.duration_ms (10 % apart at least): the friction term is what does not grow with the speed";
    return false;
  }
  if (s.distance < 0 || s.distance > 0.015 || !(s.duration >= 0.005)) {
    err = "move.distance_mm must be in [0, 15] and move.duration_ms >= 5 (counts must fit Q15.16)";
    return false;
  }
  return check_timing(ps, s, err);
}

}  // namespace paper1
