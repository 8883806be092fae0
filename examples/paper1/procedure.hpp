// SPDX-License-Identifier: MIT
// Paper 1's design procedure on one machine (what --sweep runs on each variant of the stage and what
// every run's verdict runs on the machine as given): the ILC designed from the FRF, learned, our FIR
// fitted to it, and the check in motion. Computation only: ptp_paper1 prints the rows.
#pragma once

#include <ptp/design/ilc_design.hpp>

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scenario.hpp"

namespace paper1 {

struct Variant {
  const char* name;
  double mass{1}, friction{1};  // factors on the machine's mass and on Coulomb and breakaway
  double rate_hz{0};            // another loop rate (0: the machine's)
};
struct SweepRow {
  std::string name;
  ptp::design::IlcChoice ilc;
  int first_designed{-1}, first_fixed{-1};  // the cycle meeting the ILC targets (warm-started, fixed design)
  int first_cold{-1};                       // ... the designed ILC from a cold start (v^ = 0)
  int frozen_at{0};  // the cycle at which the designed ILC's divergence guard froze learning; 0 = never
  Metrics c10;       // cycle 10 of the designed ILC
  std::array<Metrics, 5> cases{};  // base, 1, 2, 3a, 3b with P + FIR + SMC
  ptp::SlidingModeParams smc{};    // the SMC the check in motion kept
  int nominal_smc_fails{0};        // cases failing with the nominal SMC
  std::vector<std::string> fails;
  double period_s{kT};  // the variant's loop period
  double kp{0};         // 1/s, the Kp the procedure kept
  bool smc_adapted{false};
  bool cases_run{false};  // the check in motion ran (not when there was no ILC design or FIR fit)
  double seconds{0};
};
inline constexpr std::array<const char*, 5> kCaseNames{"base", "case 1", "case 2", "case 3a", "case 3b"};
inline constexpr double kKpLowered = 0.75;  // the check's second Kp, a factor on the machine's
// the procedure's warm start: the ILC learns this many cycles on the FRF's model first
// (design::ilc_model_learned) unless ilc.warm_cycles gives another count
inline constexpr unsigned kSweepWarmCycles = 40;
inline constexpr int kProcedureCycles = 40;  // the cycles the procedure learns on the stage

/// The FRF the setup designs from (design_frf), with Kp lowered where the P loop is unstable on it:
/// a gain margin below 1, or no response to measure (a limit cycle: measured again at half the
/// gain, up to four times), gets the Kp of a 6 dB margin from the FRF, as a user must lower it
/// before any design. Returns whether Kp was lowered; `margin` is the P loop's at the Kp kept.
inline bool stabilise_kp(Setup& s, std::vector<ptp::design::FrfPoint>& frf, double& margin) {
  const auto gm = [&] {
    return frf.empty()
               ? 0.0
               : ptp::design::p_loop_gain_margin(std::span<const ptp::design::FrfPoint>(frf), s.kp_units())
                     .value;
  };
  frf = design_frf(s);
  bool lowered = false;
  for (int halvings = 0; frf.empty() && halvings < 4; ++halvings, lowered = true) {
    s.kp *= 0.5;
    frf = design_frf(s);
  }
  margin = gm();
  if (frf.empty() || (!lowered && margin >= 1.0)) return lowered;
  s.kp *= std::min(margin / 2.0, 1.0);  // the Kp of a 6 dB margin
  frf = design_frf(s);
  margin = gm();
  return true;
}

/// The procedure on one setup: the ILC designed from its FRF, learned for 40 cycles, our FIR fitted
/// to what it learned, the ripple table fitted from the base move learned at the setup's places
/// (a failed fit is a failure), and P + FIR + SMC on the base move and cases 1-3b (the check in motion,
/// which adapts the SMC). Fails against the procedure's goals: ILC targets by cycle 10; every case
/// within 12 um overshoot and 5 ms 5 um-settling.
inline SweepRow design_and_check(Setup s, SweepRow row, const ptp::design::IlcChoice& design) {
  row.kp = s.kp;
  row.ilc = design;
  if (ptp::is_error(row.ilc.status)) {  // nothing runs: every criterion missed, none passed unrun
    row.fails.push_back(std::string("ILC design: ") + ptp::to_string(row.ilc.status));
    row.fails.push_back("ILC targets not met by cycle 10");
    for (const char* c : kCaseNames) row.fails.push_back(std::string(c) + ": not run (no ILC design)");
    return row;
  }
  apply(s, row.ilc);
  const auto ilc = run_ilc<double>(s);
  row.first_designed = first_meeting(ilc.cycles);
  {
    Setup cold = s;
    cold.ilc_warm_cycles = 0;
    row.first_cold = first_meeting(run_ilc<double>(cold).cycles);
  }
  row.c10 = ilc.cycles[9];
  if (row.first_designed < 0 || row.first_designed > 10)
    row.fails.push_back("ILC targets not met by cycle 10");
  row.frozen_at = ilc.frozen_at;
  if (row.frozen_at > 0)
    row.fails.push_back("ILC divergence guard tripped at cycle " + std::to_string(row.frozen_at));
  const FirFit fit = fit_ours_fir(s, ilc);
  if (ptp::is_error(fit.status)) {
    row.fails.push_back(std::string("FIR fit: ") + ptp::to_string(fit.status));
    return row;
  }
  const RippleResult ripple = fit_ripple(s, ilc, fit);
  if (s.ripple_pitch_m > 0.0 && ptp::is_error(ripple.status))
    row.fails.push_back(std::string("ripple fit: ") + ptp::to_string(ripple.status));
  const MotionCheck mc = check_in_motion(with_ripple(s, ripple), fit.coeffs);
  row.cases = mc.cases;
  row.cases_run = true;
  row.smc = mc.smc;
  row.nominal_smc_fails = mc.nominal_fails;
  row.smc_adapted = mc.smc.f_max != s.smc.f_max || mc.smc.delta != s.smc.delta;
  for (std::size_t i = 0; i < row.cases.size(); ++i)
    if (check_fails(row.cases[i]))
      row.fails.push_back(std::string(kCaseNames[i]) + ": beyond 12 um or 5 ms" +
                          (row.cases[i].overshoot_um > kCheckOvershootUm ? " (overshoot" : " (settling") +
                          ", Kp " + std::to_string(static_cast<int>(row.kp)) + ", SMC f_max " +
                          std::to_string(static_cast<int>(row.smc.f_max)) + " U, delta " +
                          std::to_string(static_cast<int>(row.smc.delta)) + " counts)");
  return row;
}

/// One variant: the procedure with the machine's Kp and, when anything fails, again with Kp
/// lowered by a quarter (a design step to redo: the lighter table settles by stick-slip with
/// the nominal Kp, and a larger Kp is worse on every variant at 1 kHz, docs/paper1.md). At each
/// Kp the ILC design with the better predicted error goes first, then the best design with the
/// other band order (one or two sections): the prediction has no friction, and the FIR fitted to
/// what each learned generalises differently to the cases. The first candidate that passes
/// everything ends the search; otherwise the fewer failures win, then the smaller excess of the
/// cases over the limits, then the earlier candidate.
inline SweepRow sweep_one(const Setup& nominal, const Variant& v) {
  SweepRow row;
  row.name = v.name;
  Setup s = nominal;
  s.plant.mass *= v.mass;
  s.plant.friction.coulomb *= v.friction;
  s.plant.friction.breakaway *= v.friction;
  if (v.rate_hz > 0) s.set_period(1.0 / v.rate_hz);
  row.period_s = s.period_s();
  s.ilc_cycles = kProcedureCycles;
  {
    Setup fixed = s;  // the nominal stage's design, from a cold start
    fixed.ilc_warm_cycles = 0;
    row.first_fixed = first_meeting(run_ilc<double>(fixed).cycles);
  }
  if (s.ilc_warm_cycles == 0) s.ilc_warm_cycles = kSweepWarmCycles;  // the procedure warm-starts the ILC
  std::vector<ptp::design::FrfPoint> frf;
  double margin = 0.0;
  // an unstable P loop: the Kp of a 6 dB margin is the one to try (a lower one has no reason)
  const bool unstable = stabilise_kp(s, frf, margin);
  const auto key = [](const SweepRow& r) { return std::pair{r.fails.size(), check_score(r.cases).second}; };
  std::optional<SweepRow> best;
  const std::array<double, 2> kps{s.kp, kKpLowered * s.kp};
  for (std::size_t ki = 0; ki < (unstable ? 1u : 2u); ++ki) {
    const double kp = kps[ki];
    Setup sk = s;
    sk.kp = kp;
    std::array<ptp::design::IlcChoice, 2> designs{};
    for (std::size_t n = 1; n <= 2; ++n)
      designs[n - 1] = design_ilc(sk, frf, {.min_sections = n, .max_sections = n});
    if (ptp::is_usable(designs[1].status) &&
        (!ptp::is_usable(designs[0].status) || designs[1].score < designs[0].score))
      std::swap(designs[0], designs[1]);
    for (const auto& d : designs) {
      SweepRow r = design_and_check(sk, row, d);
      if (!best || key(r) < key(*best)) best = std::move(r);
      if (best->fails.empty()) return *best;
    }
  }
  return *best;
}

/// The harder stages (the stage's drive, not its load or friction, changed): the ILC alone, designed
/// from the variant's FRF with eq. 4's zero-phase band and with a learning filter fitted to the FRF
/// (IlcSearchParams::learning_taps), each learned cold and warm-started; the goal is the targets by
/// cycle 10. A P loop the FRF shows unstable at the machine's Kp (its gain margin below 1, or no
/// response to measure: a limit cycle, then measured again at half the gain) gets the Kp of a 6 dB
/// gain margin from the FRF, as a user must lower it before any design.
struct HarderVariant {
  const char* name;
  double mass{1}, kv{1}, lowpass{1};  // factors on the machine's mass, drive gain and filter cut-off
};
struct HarderRow {
  std::string name;
  double kp{0};           // 1/s, the Kp the designs ran with
  double gain_margin{0};  // the P loop's at that Kp (from the FRF)
  ptp::design::IlcChoice eq4, filter;
  int eq4_cold{-1}, eq4_warm{-1}, filter_cold{-1}, filter_warm{-1};  // the first cycle meeting the targets
  [[nodiscard]] bool met() const noexcept {
    const auto in10 = [](int c) { return c > 0 && c <= 10; };
    return (in10(eq4_cold) && in10(eq4_warm)) || (in10(filter_cold) && in10(filter_warm));
  }
};
inline HarderRow harder_one(const Setup& nominal, const HarderVariant& v, unsigned cycles = 12) {
  HarderRow row;
  row.name = v.name;
  Setup s = nominal;
  s.plant.mass *= v.mass;
  s.plant.kv *= v.kv;
  s.plant.lowpass_hz *= v.lowpass;
  std::vector<ptp::design::FrfPoint> frf;
  (void)stabilise_kp(s, frf, row.gain_margin);
  row.kp = s.kp;
  s.ilc_learning_taps = 1;
  row.eq4 = design_ilc(s, frf);
  s.ilc_learning_taps = kLearningTaps;
  row.filter = design_ilc(s, frf);
  const auto first = [&](const ptp::design::IlcChoice& d, unsigned warm) {
    if (!ptp::is_usable(d.status) && d.status != ptp::Status::warn_targets_missed) return -1;
    Setup r = s;
    apply(r, d);
    r.ilc_warm_cycles = warm;
    r.ilc_cycles = static_cast<int>(cycles);
    return first_meeting(run_ilc<double>(r).cycles);
  };
  row.eq4_cold = first(row.eq4, 0);
  row.eq4_warm = first(row.eq4, kSweepWarmCycles);
  if (row.filter.taps > 1) {
    row.filter_cold = first(row.filter, 0);
    row.filter_warm = first(row.filter, kSweepWarmCycles);
  } else {  // eq. 4's own design met the targets' prediction: no filter was fitted
    row.filter_cold = row.eq4_cold;
    row.filter_warm = row.eq4_warm;
  }
  return row;
}

}  // namespace paper1
