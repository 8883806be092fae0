// SPDX-License-Identifier: MIT
// ptp_paper1's settings: the --config / --set keys (docs/paper1.md, "Parameters") read into a Setup,
// each range checked with the keys that set it named.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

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

/// The demo's own settings as keys, in the units their names carry (mm, ms): one field list gives
/// the keys, their ranges and the table of docs/paper1.md (`ptp_paper1 --keys`). The plant's keys
/// are its parameter structs' (host::read_linear_stage), the ILC's and the SMC's their blocks'.
struct DemoKeys {
  inline static const Setup kDefaults{};  // the demo's defaults: a Setup as constructed
  double kp{kDefaults.kp};
  double k_ratio{kDefaults.ilc_k_ratio};
  int cycles{kDefaults.ilc_cycles};
  int sections{static_cast<int>(kDefaults.ilc_sections)};
  int warm_cycles{static_cast<int>(kDefaults.ilc_warm_cycles)};
  int learning_taps{static_cast<int>(kDefaults.ilc_learning_taps)};
  double measured_frf_s{kDefaults.measured_frf_s};
  double learn_after_ms{kDefaults.ilc_learn_after_s * 1e3};
  double cycle_ms{kDefaults.cycle_s * 1e3};
  double ridge{kDefaults.fir_ridge};
  double tail_corner{kDefaults.tail_corner};
  double distance_mm{kDefaults.distance * 1e3};
  double duration_ms{kDefaults.duration * 1e3};
  double pre_roll_ms{kDefaults.pre_roll_s * 1e3};
  double ripple_pitch_mm{kDefaults.ripple_pitch_m * 1e3};
  int ripple_places{kDefaults.ripple_places};
  double friction_move_mm{kDefaults.friction_move_m * 1e3};
  double friction_move_ms{kDefaults.friction_move_s * 1e3};
  double friction_band_mm_s{kDefaults.friction_band_m_s * 1e3};
  int seeds{kDefaults.seeds};

  static constexpr const char* block = "ptp_paper1";
  static constexpr const char* reference_doc = "docs/paper1.md, Parameters";
  static constexpr auto fields() noexcept {
    using ptp::field;
    using K = DemoKeys;
    return std::tuple{
        field("ctrl.kp", &K::kp, "1/s", "position gain Kp").greater_than(0).at_most(1e5),
        field("ilc.k_ratio", &K::k_ratio, "", "the ILC gain as k / Kp").greater_than(0).at_most(100),
        field("ilc.cycles", &K::cycles, "cycles", "learning cycles").at_least(1).at_most(100000),
        field("ilc.sections", &K::sections, "", "the learning band's Butterworth sections")
            .at_least(1)
            .at_most(2),
        field("ilc.warm_cycles", &K::warm_cycles, "cycles",
              "the ILC's warm start: what this many cycles learn on the stage's FRF "
              "(design::ilc_model_learned, "
              "Ilc::preload); 0: v starts at 0, the paper's. The sweep uses 40")
            .at_least(0)
            .at_most(1000),
        field("ilc.learning_taps", &K::learning_taps, "",
              "the learning filter the design may fit where eq. 4's best misses the targets: 1, eq. 4 only "
              "(the "
              "paper's law); 2-8 taps, a model-inverse filter fitted to the FRF (IlcParams::learning_shape)")
            .at_least(1)
            .at_most(static_cast<double>(kLearningTaps)),
        field("ilc.measured_frf_s", &K::measured_frf_s, "s",
              "the FRF the ILC is designed and warm-started from: 0, the stage's linear model; 20-600, an "
              "excitation experiment of this many seconds on the simulated stage, estimated as ptp_tune frf "
              "does")
            .at_least(0)
            .at_most(600),
        field("ilc.learn_after_ms", &K::learn_after_ms, "ms",
              "the designed ILC's learning window: it learns the move and this long after it settles (3 ms "
              "after its end), the P loop alone holds the rest (IlcParams::window_samples); 0: the whole "
              "cycle, the paper's. 60: three time constants of the drive's integral corner")
            .at_least(0)
            .at_most(1e5),
        field("ilc.cycle_ms", &K::cycle_ms, "ms",
              "the ILC cycle: pre-roll, move and rest (at most 640 samples)")
            .greater_than(0)
            .at_most(1e5),
        field("fir.ridge", &K::ridge, "", "relative ridge of the FIR's least-squares fit")
            .at_least(0)
            .at_most(1),
        field("fir.tail_corner", &K::tail_corner, "rad/s", "the FIR's one-pole tail corner; 0: no tail")
            .at_least(0)
            .at_most(1e5),
        field("move.distance_mm", &K::distance_mm, "mm", "the base move (counts must fit Q15.16)")
            .at_least(0)
            .at_most(15),
        field("move.duration_ms", &K::duration_ms, "ms", "the base move's duration").at_least(5).at_most(1e5),
        field("move.pre_roll_ms", &K::pre_roll_ms, "ms", "the rest before every move")
            .at_least(0)
            .at_most(1e5),
        field("ripple.pitch_mm", &K::ripple_pitch_mm, "mm", "the ripple table's pitch; 0: no table")
            .at_least(0)
            .at_most(1000),
        field("ripple.places", &K::ripple_places, "",
              "the places over one pitch where the base move is learned for the table's fit")
            .at_least(2)
            .at_most(16),
        field("friction.move_mm", &K::friction_move_mm, "mm",
              "the second move the ILC learns for the friction term's fit, at another speed than the base "
              "move's; 0: no friction term")
            .at_least(0)
            .at_most(15),
        field("friction.move_ms", &K::friction_move_ms, "ms", "that move's duration")
            .at_least(5)
            .at_most(1e5),
        field("friction.band_mm_s", &K::friction_band_mm_s, "mm/s",
              "the reference rate from which the friction term's sign is full")
            .greater_than(0)
            .at_most(1000),
        field("run.seeds", &K::seeds, "", "noise seeds (--quick: 1)").at_least(1).at_most(1000)};
  }

  /// The values a Setup holds, as keys.
  [[nodiscard]] static DemoKeys of(const Setup& s) {
    DemoKeys k;
    k.kp = s.kp;
    k.k_ratio = s.ilc_k_ratio;
    k.cycles = s.ilc_cycles;
    k.sections = static_cast<int>(s.ilc_sections);
    k.warm_cycles = static_cast<int>(s.ilc_warm_cycles);
    k.learning_taps = static_cast<int>(s.ilc_learning_taps);
    k.measured_frf_s = s.measured_frf_s;
    k.learn_after_ms = s.ilc_learn_after_s * 1e3;
    k.cycle_ms = s.cycle_s * 1e3;
    k.ridge = s.fir_ridge;
    k.tail_corner = s.tail_corner;
    k.distance_mm = s.distance * 1e3;
    k.duration_ms = s.duration * 1e3;
    k.pre_roll_ms = s.pre_roll_s * 1e3;
    k.ripple_pitch_mm = s.ripple_pitch_m * 1e3;
    k.ripple_places = s.ripple_places;
    k.friction_move_mm = s.friction_move_m * 1e3;
    k.friction_move_ms = s.friction_move_s * 1e3;
    k.friction_band_mm_s = s.friction_band_m_s * 1e3;
    k.seeds = s.seeds;
    return k;
  }
  /// Into a Setup (mm and ms to the Setup's SI units: the one place the demo converts them).
  void apply_to(Setup& s) const {
    s.kp = kp;
    s.ilc_k_ratio = k_ratio;
    s.ilc_cycles = cycles;
    s.ilc_sections = static_cast<std::size_t>(sections);
    s.ilc_warm_cycles = static_cast<unsigned>(warm_cycles);
    s.ilc_learning_taps = static_cast<std::size_t>(learning_taps);
    s.measured_frf_s = measured_frf_s;
    s.ilc_learn_after_s = learn_after_ms * 1e-3;
    s.cycle_s = cycle_ms * 1e-3;
    s.fir_ridge = ridge;
    s.tail_corner = tail_corner;
    s.distance = distance_mm * 1e-3;
    s.duration = duration_ms * 1e-3;
    s.pre_roll_s = pre_roll_ms * 1e-3;
    s.ripple_pitch_m = ripple_pitch_mm * 1e-3;
    s.ripple_places = ripple_places;
    s.friction_move_m = friction_move_mm * 1e-3;
    s.friction_move_s = friction_move_ms * 1e-3;
    s.friction_band_m_s = friction_band_mm_s * 1e-3;
    s.seeds = seeds;
  }
};

inline bool apply_params(host::ParamSet& ps, Setup& s, std::string& err) {
  // the machine description's loop rate (docs/machine.md) first: the per-sample defaults (the SMC,
  // the ILC's look-ahead) are carried to its period, then the keys given override them
  double rate_hz = 1.0 / s.period_s();
  if (!host::read_loop_rate(ps, rate_hz, rate_hz, err)) return false;
  if (rate_hz != 1.0 / s.period_s()) s.set_period(1.0 / rate_hz);
  if (!host::read_linear_stage(ps, s.plant, err)) return false;
  DemoKeys k = DemoKeys::of(s);
  if (!host::FieldKeys<DemoKeys>("").read_into(ps, k, err) ||
      !host::FieldKeys<ptp::IlcParams>("ilc", {"k", "sample_rate_hz", "cycle_samples"})
           .read_into(ps, s.ilc, err) ||
      !host::FieldKeys<ptp::SlidingModeParams>("smc").read_into(ps, s.smc, err))
    return false;
  // the relations between keys
  if (!(k.measured_frf_s == 0.0 || k.measured_frf_s >= 20.0)) {
    err =
        ps.where("ilc.measured_frf_s") +
        ": ilc.measured_frf_s must be 0 (the model's FRF) or 20-600 s (a measured one: at 1 kHz, 20 s gives "
        "the 4 segments of 4096 samples the estimate needs)";
    return false;
  }
  k.apply_to(s);
  if (s.has_friction_term() && std::fabs(s.friction_move_s / s.friction_move_m - s.duration / s.distance) <
                                   0.1 * s.duration / s.distance) {
    err =
        "friction.move_mm / friction.move_ms must be a move of another speed than move.distance_mm / "
        "move.duration_ms (10 % apart at least): the friction term is what does not grow with the speed";
    return false;
  }
  return check_timing(ps, s, err);
}

}  // namespace paper1
