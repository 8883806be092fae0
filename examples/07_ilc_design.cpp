// SPDX-License-Identifier: MIT
// 07: designing paper 1's ILC from a frequency response. choose_ilc searches the learning gain k,
// the look-ahead tau and the zero-phase learning band on the FRF's linear model and predicts each
// cycle's error for the move; it returns the design, its prediction and a status that says whether
// the prediction meets the targets (warn_targets_missed when not). The FRF here is the simulated
// stage's model; on a machine it is a measured one (ptp_tune frf, then ptp_tune ilc). Where eq. 4's
// best misses the targets (twice the mass), a learning filter fitted to the FRF meets them.
// expect: choose_ilc: ok: k/Kp [0-9.]+, tau [0-9]+ ms, band [0-9]+ Hz.*mass x2: warn_targets_missed.*filter:
// ok
#include <ptp/axis/reference.hpp>
#include <ptp/design/ilc_design.hpp>
#include <ptp/sim/frf.hpp>

#include <array>
#include <cstdio>
#include <vector>

constexpr double kCount = 0.5e-6, kU = 1.0 / 32768, kT = 1e-3;  // m/count, (m/s)/U, s
constexpr std::size_t kCycle = 160;                             // samples: pre-roll, move, rest

ptp::design::IlcChoice design(const ptp::sim::LinearStageParams& stage, std::size_t learning_taps = 1) {
  std::vector<ptp::design::FrfPoint> frf;  // counts per U, 0.5 Hz steps to below Nyquist
  for (int i = 1; i < 1000; ++i) {
    ptp::design::FrfPoint g = ptp::sim::linear_stage_frf(stage, 0.5 * i);
    g.magnitude *= kU / kCount;
    frf.push_back(g);
  }
  std::array<double, kCycle> r{};  // the reference in counts: 2 mm in 15 ms after 20 ms at rest
  const ptp::Poly5Move move{.start_time = 0.02, .distance = 0.002, .duration = 0.015};
  for (std::size_t k = 0; k < kCycle; ++k) r[k] = move.at(static_cast<double>(k) * kT).x / kCount;
  ptp::design::IlcSearchParams sp;
  sp.move_tolerance = 20e-6 / kCount;   // paper 1's targets: 20 um during the move,
  sp.settle_tolerance = 5e-6 / kCount;  // 5 um from 3 ms after its end, scored at cycle 10
  sp.learning_taps = learning_taps;     // > 1: a learning filter where eq. 4 misses
  const std::size_t settle_from = static_cast<std::size_t>((0.02 + 0.015 + 0.003) / kT);
  return ptp::design::choose_ilc(std::span<const ptp::design::FrfPoint>(frf), 3.2768, kT, r, settle_from, sp);
}

void print(const char* what, const ptp::design::IlcChoice& c) {
  std::printf(
      "%s: %s: k/Kp %.3f, tau %zu ms, band %.0f Hz (%zu section(s), %zu learning tap(s)); predicted at "
      "cycle 10: %.1f um in the move, %.1f um after it (P only: %.0f um)\n",
      what, ptp::to_string(c.status), c.k_ratio, c.tau_samples, c.cutoff_hz, c.sections, c.taps,
      c.move_max * kCount * 1e6, c.settle_max * kCount * 1e6, c.p_only_max * kCount * 1e6);
}

int main() {
  ptp::sim::LinearStageParams stage;  // paper 1's stage (Kp 200 1/s = 3.2768 U per count)
  const auto nominal = design(stage);
  print("choose_ilc", nominal);
  stage.mass *= 2.0;  // a heavier table: no eq. 4 design meets the targets by cycle 10
  const auto heavy = design(stage);
  print("mass x2", heavy);
  const auto filtered = design(stage, 8);  // the Ilc then needs LearningTaps >= filtered.taps
  print("mass x2 with a learning filter", filtered);
  // the Ilc block takes the design: {.k = c.k, .tau_samples = c.tau_samples, .cutoff_hz = c.cutoff_hz,
  // .learning_shape = c.shape} (the shape only when c.taps > 1)
  return nominal.status == ptp::Status::ok && heavy.status == ptp::Status::warn_targets_missed &&
                 filtered.status == ptp::Status::ok && filtered.taps > 1
             ? 0
             : 1;
}
