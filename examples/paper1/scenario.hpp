// SPDX-License-Identifier: MIT
// Paper 1 scenarios on the simulated stage (host code: shared by ptp_paper1 and the tests).
//
// Controller units follow the paper's drive units (docs/design_notes.md): positions in encoder counts of
// 0.5 um, velocity commands in U = 2^-15 m/s (the 16-bit DAC). With these, Table 1's W, f_max
// = 100 and delta = 4 um = 8 counts read directly, and one scalar type (float, double or the
// 32-bit fixed point Q15.16) holds every signal the blocks see: errors and increments of up to
// +-32768 counts = +-16 mm, +-32768 U = +-1 m/s. Absolute positions are ptp::Position counts: the
// encoder reads Setup::origin_counts at the plant's zero (the axis's place on its travel), the
// reference comes from a ptp::PathGenerator, and every block sees the same numbers at any place.
#pragma once

#include <ptp/axis/path_generator.hpp>
#include <ptp/axis/position.hpp>
#include <ptp/axis/reference.hpp>
#include <ptp/design/feedforward_rows.hpp>
#include <ptp/design/fir_fit.hpp>
#include <ptp/design/frf_estimate.hpp>
#include <ptp/design/ilc_design.hpp>
#include <ptp/design/ripple_fit.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/friction_feedforward.hpp>
#include <ptp/paper1/ilc.hpp>
#include <ptp/paper1/one_pole_tail.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/ripple_feedforward.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/sim/frf.hpp>
#include <ptp/sim/linear_stage.hpp>
#include <ptp/sim/metrics.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>
#include "../common/checked.hpp"
#include "../common/frf_experiment.hpp"

namespace paper1 {

inline constexpr double kCount = 0.5e-6;     // m per encoder count
inline constexpr double kU = 1.0 / 32768.0;  // m/s per command unit
inline constexpr double kT = 1e-3;           // s, the paper's loop period (1 kHz): Setup's default
// The ILC's capacity in samples: its cycle (Setup::cycle_s, 160 ms) is set at run time, so it
// lasts the same time at any loop rate up to 4 kHz
inline constexpr std::size_t kIlcCapacity = 640;
inline constexpr std::size_t kLearningTaps = 8;  // the Ilc's learning filter (ilc.learning_taps <= it)
// the points of our loop's RippleFeedforward over one pitch, and its look-ahead in samples
inline constexpr std::size_t kRipplePoints = 64;
inline constexpr std::size_t kRippleLead = 1;
// the look-ahead of our loop's FrictionFeedforward in samples (the drive's one-sample delay)
inline constexpr std::size_t kFrictionLead = 1;
using Q16 = ptp::fixed<std::int32_t, 16>;  // Q15.16

struct Setup {
  ptp::sim::LinearStageParams plant{};  // plant.period is the loop period (set_period)
  double kp{200.0};                     // 1/s (SI); 3.2768 U/count
  // ILC (ours by default; the paper's: k_ratio 0.25, tau 4, cutoff 50)
  double ilc_k_ratio{1.0};  // k / Kp: the ILC block's k is this times Kp (ilc.k is not a key)
  // the ILC's look-ahead and band (--set ilc.tau_samples, ilc.cutoff_hz, ...); k and the sample
  // rate are filled in from k_ratio and the loop rate when the block is configured
  ptp::IlcParams ilc{.k = 1.0, .tau_samples = 5, .cutoff_hz = 150.0, .sample_rate_hz = 1.0 / kT};
  // the band's Butterworth sections (Ilc's FilterSections): 1 or 2, chosen by the design
  std::size_t ilc_sections{1};
  // the ILC's warm start (Ilc::preload): what design::ilc_model_learned predicts it learns in this
  // many cycles on the stage's FRF (its linear model); 0 = a cold start, v^ = 0 (the paper's)
  unsigned ilc_warm_cycles{0};
  // the FRF the ILC's design and warm start come from: 0, the stage's linear model (stage_frf);
  // > 0, an excitation experiment of this many seconds on the simulated stage (measured_stage_frf)
  double measured_frf_s{0.0};
  // the learning filter design::choose_ilc may fit where eq. 4 cannot meet the targets: 1, eq. 4
  // only (the paper's law); up to kLearningTaps taps (IlcParams::learning_shape)
  std::size_t ilc_learning_taps{1};
  // the designed ILC's learning window (IlcSearchParams::learn_after_s): it learns the move and
  // this long after it settles (3 ms after its end); beyond, the P loop holds the axis and v^ is
  // kept. 0: the whole cycle (the paper's). 60 ms: three time constants of the drive's integral
  // corner (1 / kvi = 20 ms, its tail decayed to 5 %). ilc_windowed: the ILC runs with it (a
  // design from choose_ilc, apply()); the demo's own gains ("ours") learn the whole cycle
  // (ilc.window_samples unless set), as the paper's
  double ilc_learn_after_s{0.060};
  bool ilc_windowed{false};
  int ilc_cycles{40};
  double pre_roll_s{0.020};  // before the move starts (>= max(n2, tau) samples)
  double cycle_s{0.160};     // the ILC cycle: pre-roll + move + rest
  // SMC (per-sample reading: lambda 1/sample, delta in counts, f_max in U); in-layer gain
  // f_max lambda / delta = 25/8 U/count ~ 190 1/s (paper: f_max 100). These are the 1 kHz
  // values: set_period() carries them to another loop period.
  ptp::SlidingModeParams smc{.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0};
  double fir_ridge{1e-6};  // relative ridge for the increment-form fit
  // our FirIncrement window in samples: 10 ms / 8 ms at 1 kHz; set_period keeps its time, the
  // nearest compiled window (kFirWindows) is the one run
  std::size_t fir_n1{10}, fir_n2{8};
  int seeds{5};  // noise seeds for settling statistics (worst reported)
  // base move (eq. 20)
  double distance{0.002};
  double duration{0.015};

  double tail_corner{50.0};  // rad/s, the OnePoleTail corner (the drive's kvi); 0 = no tail
  // the thrust-ripple feedforward (RippleFeedforward): its pitch (the motor's magnet pitch, 0 =
  // none) and the places over one pitch where the base move is learned for its fit; `ripple`
  // is the fitted table (fit_ripple), used by our loop when it has one (a pitch > 0)
  double ripple_pitch_m{0.016};
  int ripple_places{4};
  ptp::RippleFeedforwardParams<kRipplePoints> ripple{};
  [[nodiscard]] bool has_ripple_table() const { return ripple.pitch_counts > 0.0; }
  // the encoder's count at the plant's zero: where on its travel the axis works (0: near the
  // count's origin; 2e6: 1 m away). The plant's physics do not change, only the counts do
  std::int64_t origin_counts{0};
  [[nodiscard]] ptp::Position origin() const { return ptp::Position::from_counts(origin_counts); }
  /// A plant reading (m from the plant's zero) as the encoder's absolute position.
  [[nodiscard]] ptp::Position position_of(double m) const {
    return origin() + ptp::Displacement::from_double(m / kCount);
  }
  /// How a description in m and s becomes counts and samples.
  [[nodiscard]] ptp::SamplingParams sampling() const {
    return {.counts_per_unit = 1.0 / kCount, .period = period_s()};
  }
  // the friction feedforward (FrictionFeedforward, docs/paper1.md "Friction"): its gain is fitted
  // with the FIR to the base move and to a second move of another speed (friction_move_m in
  // friction_move_s; 0 m = no friction term), learned by the ILC; the smooth sign is full from
  // the reference rate friction_band_m_s
  double friction_move_m{0.006}, friction_move_s{0.025};
  double friction_band_m_s{0.5e-3};
  [[nodiscard]] bool has_friction_term() const { return friction_move_m > 0.0 && tail_corner > 0.0; }
  /// The sign's band in counts per sample at this loop period.
  [[nodiscard]] double friction_band() const { return friction_band_m_s * period_s() / kCount; }
  [[nodiscard]] double kp_units() const { return kp * kCount / kU; }
  [[nodiscard]] double tail_pole() const {
    return tail_corner > 0 ? ptp::OnePoleTail<double>::pole_for(tail_corner, period_s()) : 0.0;
  }
  /// s, the loop period (1 / loop.rate_hz): the plant is sampled by the loop.
  [[nodiscard]] double period_s() const { return plant.period; }
  /// Samples in a time t at this loop period (rounded).
  [[nodiscard]] std::size_t samples(double t) const {
    return static_cast<std::size_t>(std::lround(t / period_s()));
  }
  /// The pre-roll and the ILC cycle in samples at this loop period.
  [[nodiscard]] std::size_t pre_roll() const { return samples(pre_roll_s); }
  [[nodiscard]] std::size_t cycle() const { return samples(cycle_s); }
  /// The learning window of the move learned now (IlcParams::window_samples): choose_ilc's rule
  /// (design::ilc_window_samples) for this move, so the base move's is the design's.
  [[nodiscard]] std::uint32_t ilc_window() const {
    if (!ilc_windowed) return 0;
    return static_cast<std::uint32_t>(ptp::design::ilc_window_samples(
        samples(pre_roll_s + duration + 0.003), ilc_learn_after_s, period_s(), cycle()));
  }
  /// A new loop period t, with the per-sample settings keeping their meaning in time. The SMC's
  /// surface s = de + lambda e differences once per sample, so the same lambda in 1/s is
  /// lambda t / T per sample, and s (hence the layer delta) scales by the same factor; the ILC's
  /// look-ahead keeps its time. ptp_paper1 calls it when the loop rate is read, before the keys
  /// that may override these.
  void set_period(double t) {
    const double r = t / plant.period;
    plant.period = t;
    smc.lambda_per_sample *= r;
    smc.delta *= r;
    ilc.tau_samples = static_cast<std::uint32_t>(std::lround(static_cast<double>(ilc.tau_samples) / r));
    ilc.sample_rate_hz = 1.0 / t;
    set_fir_window(0.010 / t, 0.008 / t);
  }
  /// The compiled window nearest to n1 and n2 samples (the sum of the relative differences).
  void set_fir_window(double n1, double n2);
};

/// The FirIncrement windows (n1, n2) compiled into the demo: 10 ms / 8 ms at 0.5, 1, 2 and 4 kHz.
inline constexpr std::array<std::array<std::size_t, 2>, 4> kFirWindows{{{5, 4}, {10, 8}, {20, 16}, {40, 32}}};
inline void Setup::set_fir_window(double n1, double n2) {
  double best = 1e300;
  for (const auto& w : kFirWindows) {
    const double d =
        std::fabs(static_cast<double>(w[0]) / n1 - 1.0) + std::fabs(static_cast<double>(w[1]) / n2 - 1.0);
    if (d < best) {
      best = d;
      fir_n1 = w[0];
      fir_n2 = w[1];
    }
  }
}
/// f(n1, n2) with the setup's window as compile-time constants (std::integral_constant), for
/// each window of kFirWindows; a window not in it stops.
template <std::size_t I = 0, class F>
decltype(auto) with_fir_window(const Setup& s, F&& f) {
  constexpr auto w = kFirWindows[I];
  if constexpr (I + 1 < kFirWindows.size()) {
    if (s.fir_n1 != w[0] || s.fir_n2 != w[1]) return with_fir_window<I + 1>(s, std::forward<F>(f));
  } else {
    ptp_examples::require(s.fir_n1 == w[0] && s.fir_n2 == w[1] ? ptp::Status::ok : ptp::Status::out_of_range,
                          "fir.n1 / fir.n2: a compiled window (kFirWindows)");
  }
  return f(std::integral_constant<std::size_t, w[0]>{}, std::integral_constant<std::size_t, w[1]>{});
}

struct Metrics {
  double overshoot_um{0}, settle_ms{0}, max_err_um{0}, steady_um{0};
};

struct Trace {
  std::vector<double> t, xr, x, e, u_fb, u_ff, u_smc;
  double period{kT};  // s, the loop period the samples are taken at
  void clear() { *this = Trace{}; }
};

/// The reference of a run: a move sequence in metres, sampled at the loop period, and the
/// generator that steps it in counts (every move's start and end a segment, and two holds).
using Moves = ptp::MoveSequence<16>;
using MovesGenerator = ptp::PathGenerator<2 * 16 + 2>;

inline Metrics measure(const Trace& tr, double start, double target, double move_end) {
  Metrics m;
  m.overshoot_um = ptp::sim::overshoot(tr.x, start, target) * 1e6;
  m.settle_ms = ptp::sim::settle_time(tr.e, tr.period, move_end, 5e-6) * 1e3;
  m.max_err_um = ptp::sim::max_abs(tr.e) * 1e6;
  m.steady_um = ptp::sim::steady_state_error(tr.e, 20) * 1e6;
  return m;
}

/// Plant parameters for one noise seed (random force and encoder noise re-seeded).
inline ptp::sim::LinearStageParams seeded(const Setup& s, std::uint64_t seed) {
  auto p = s.plant;
  p.disturbance.seed = seed;
  p.encoder.seed = seed * 7919u + 1u;
  return p;
}

// ---------------------------------------------------------------------------------------------
// P only and P + ILC
template <class T>
struct IlcResult {
  std::vector<Metrics> cycles;                // one per cycle (cycle 1 is P only)
  std::vector<double> xr_counts, vhat_units;  // the learned signal after the last cycle
  std::vector<Trace> kept;                    // traces of the cycles asked for
  double lag_ms{0};                           // cycle 1 (P only): lag at half stroke
  int frozen_at{0};  // the cycle whose end_cycle() froze learning (the divergence guard); 0 = never
};

/// The ILC's warm start for the setup's move and design (ilc_warm_cycles cycles on the FRF's model).
inline ptp::Status ilc_warm_start(const Setup& s, std::array<double, kIlcCapacity>& v0);

template <class T, std::size_t Sections>
IlcResult<T> run_ilc_sections(const Setup& s, const std::vector<int>& keep, double offset) {
  using Q = ptp::LookaheadQueue<T, 1, 0>;
  ptp::PositionLoop<T, Q, ptp::PControl<T, ptp::PLimit::none>,
                    ptp::Ilc<T, kIlcCapacity, Sections, ptp::ilc::InPlace, kLearningTaps>>
      loop;
  ptp_examples::configure(loop.template block<0>(), {.kp = s.kp_units()});
  ptp::IlcParams ip = s.ilc;
  ip.k = s.ilc_k_ratio * s.kp_units();
  ip.sample_rate_hz = 1.0 / s.period_s();
  // a designed ILC: the procedure's window for the move learned now; the demo's own gains: the
  // ilc.window_samples given (0, the whole cycle, unless set)
  if (s.ilc_windowed) ip.window_samples = s.ilc_window();
  const std::size_t n = s.cycle();
  ip.cycle_samples = static_cast<std::uint32_t>(n);
  ptp_examples::configure(loop.template block<1>(), ip);
  const double dt = s.period_s();
  const ptp::Poly5Move move{s.pre_roll_s, s.distance, s.duration};
  if (s.ilc_warm_cycles > 0) {
    std::array<double, kIlcCapacity> v0{};
    ptp_examples::require(
        ilc_warm_start(s, v0),
        "ilc.warm_cycles: the warm start (ilc_model_learned; diverging: the design grows on "
        "the FRF's model, |F| > 1: warm-start a design with |F| <= 1)");
    ptp_examples::require(loop.template block<1>().preload(std::span<const double>(v0.data(), n)),
                          "Ilc::preload");
  }
  IlcResult<T> r;
  ptp::sim::LinearStage plant;
  ptp::PathGenerator<3> gen;  // the reference in counts, as the firmware steps it
  ptp_examples::require(gen.plan(move, s.position_of(offset), s.sampling()), "the move's generator");
  for (int c = 1; c <= s.ilc_cycles; ++c) {
    ptp_examples::require(plant.set_params(seeded(s, static_cast<std::uint64_t>(c))), "plant");
    plant.reset(offset);
    auto& ilc = loop.template block<1>();
    ilc.begin_cycle();
    gen.restart();
    Q q;
    q.prime(s.position_of(offset));
    Trace tr;
    tr.period = dt;
    for (std::size_t k = 0; k < n; ++k) {
      const ptp::Position ref = gen.step();
      const double xr = (ref - s.origin()).to_double() * kCount;  // m from the plant's zero
      (void)q.push(ref);
      const T u = loop.step(q, s.position_of(plant.measured()));
      tr.t.push_back(static_cast<double>(k) * dt);
      tr.xr.push_back(xr);
      tr.x.push_back(plant.measured());
      tr.e.push_back(xr - plant.measured());
      const double ufb = ptp::to_double(loop.template block<0>().output());  // each block's share, logged
      tr.u_fb.push_back(ufb);
      tr.u_ff.push_back(ptp::to_double(u) - ufb);
      tr.u_smc.push_back(0.0);
      plant.step(ptp::to_double(u) * kU);
    }
    if (c == s.ilc_cycles) {  // the learned signal: the samples that learn (the window, if any)
      r.xr_counts.clear();
      r.vhat_units.clear();
      const std::size_t learned = ip.window_samples != 0 ? std::min<std::size_t>(n, ip.window_samples) : n;
      for (std::size_t k = 0; k < learned; ++k) {
        r.xr_counts.push_back(tr.xr[k] / kCount);
        r.vhat_units.push_back(tr.u_ff[k]);
      }
    }
    // diverging: the guard froze learning (v^ kept, the loop runs on); reported, not fatal
    if (ilc.end_cycle() == ptp::Status::diverging && r.frozen_at == 0) r.frozen_at = c;
    r.cycles.push_back(measure(tr, offset, offset + s.distance, move.end_time()));
    if (c == 1) r.lag_ms = ptp::sim::crossing_lag(tr.xr, tr.x, 0.5 * s.distance, dt) * 1e3;
    for (int kc : keep)
      if (kc == c) r.kept.push_back(tr);
  }
  return r;
}

/// P + ILC over s.ilc_cycles cycles of the base move, with the band of s.ilc_sections sections
/// (the Ilc's FilterSections is a compile-time size: one instance per count), starting at rest at
/// `offset` m (0: where the demo learns it).
template <class T>
IlcResult<T> run_ilc(const Setup& s, const std::vector<int>& keep = {}, double offset = 0.0) {
  // a count without an instance here (a design searched up to 3 or 4) stops, never runs as 1
  ptp_examples::require(
      s.ilc_sections == 1 || s.ilc_sections == 2 ? ptp::Status::ok : ptp::Status::out_of_range,
      "ilc_sections (1 or 2)");
  return s.ilc_sections == 2 ? run_ilc_sections<T, 2>(s, keep, offset)
                             : run_ilc_sections<T, 1>(s, keep, offset);
}

/// The first cycle meeting the paper's ILC targets (overshoot <= 8 um, 5 um-settling <= 3 ms,
/// max error <= 20 um); -1 when none does.
inline int first_meeting(const std::vector<Metrics>& cs) {
  for (std::size_t c = 0; c < cs.size(); ++c)
    if (cs[c].overshoot_um <= 8 && cs[c].settle_ms <= 3 && cs[c].max_err_um <= 20)
      return static_cast<int>(c + 1);
  return -1;
}

// ---------------------------------------------------------------------------------------------
// The ILC designed from the stage's frequency response (ptp::design::choose_ilc)

/// The stage's FRF in controller units (counts per U), 0.5 Hz up to below Nyquist (499.5 Hz at
/// 1 kHz) in 0.5 Hz steps: what a sine sweep on the machine measures; here the linear model of the
/// simulated stage (its friction, cogging and noise are not in it) at the plant's period.
inline std::vector<ptp::design::FrfPoint> stage_frf(const ptp::sim::LinearStageParams& p) {
  std::vector<ptp::design::FrfPoint> frf;
  const auto n = static_cast<int>(std::lround(1.0 / p.period));  // 0.5 Hz steps to Nyquist
  for (int i = 1; i < n; ++i) {
    auto g = ptp::sim::linear_stage_frf(p, 0.5 * i);
    g.magnitude *= kU / kCount;
    frf.push_back(g);
  }
  return frf;
}
/// What an excitation experiment measures on the simulated stage, as `ptp_tune frf` does on the
/// machine: the P loop closed with Kp, a PRBS of 0.005 m/s (order 17) added to its output and a
/// 10 mm/s slow motion (so friction slides, not sticks) for `seconds`, estimated by
/// design::estimate_frf (4096-sample Hann segments, linearly detrended) at 20 points per decade
/// from 1 Hz to 0.45 fs. Only the trusted points (coherence >= 0.9), in controller units.
inline std::vector<ptp::design::FrfPoint> measured_stage_frf(const Setup& s, double seconds) {
  const double rate = 1.0 / s.period_s();
  const auto rec = host::stage_experiment(s.plant, s.kp,
                                          {.amplitude = 0.005,
                                           .sample_rate_hz = rate,
                                           .prbs_order = 17,
                                           .repeats = 0,
                                           .motion_counts_per_s = 0.010 / kCount},
                                          seconds);
  const ptp::design::FrfEstimateParams p{.sample_rate_hz = rate,
                                         .segment_samples = 4096,
                                         .detrend = ptp::design::Detrend::linear,
                                         .skip_samples = static_cast<std::size_t>(rate)};
  std::vector<double> f(400);
  f.resize(ptp::design::frf_frequencies(p, 1.0, 0.45 * rate, 20.0, f));
  std::vector<ptp::design::FrfEstimate> pts(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) pts[i].freq_hz = f[i];
  std::vector<ptp::design::FrfPoint> out;
  if (!ptp::is_usable(ptp::design::estimate_frf(rec.excitation, rec.command, rec.position, p, pts).status))
    return out;
  for (const auto& q : pts)
    if (q.trusted) out.push_back({q.freq_hz, q.magnitude * kU / kCount, q.phase_rad});
  return out;
}
/// The FRF the setup designs from (Setup::measured_frf_s).
inline std::vector<ptp::design::FrfPoint> design_frf(const Setup& s) {
  return s.measured_frf_s > 0.0 ? measured_stage_frf(s, s.measured_frf_s) : stage_frf(s.plant);
}
/// k, tau and the band for this stage and the base move, predicted from the FRF: the paper's
/// targets in counts (20 um during the move, 5 um from 3 ms after its end), scored at cycle 10.
inline ptp::design::IlcChoice design_ilc(const Setup& s, const std::vector<ptp::design::FrfPoint>& frf,
                                         ptp::design::IlcSearchParams sp = {}) {
  const double T = s.period_s();
  std::array<double, kIlcCapacity> r{};
  const ptp::Poly5Move move{s.pre_roll_s, s.distance, s.duration};
  const std::size_t n = s.cycle();  // beyond the capacity choose_ilc returns invalid_parameter
  for (std::size_t k = 0; k < std::min(n, kIlcCapacity); ++k)
    r[k] = move.at(static_cast<double>(k) * T).x / kCount;
  sp.move_tolerance = 20e-6 / kCount;
  sp.settle_tolerance = 5e-6 / kCount;
  sp.learning_taps = s.ilc_learning_taps;
  sp.learn_after_s = s.ilc_learn_after_s;
  const std::size_t settle_from = s.samples(s.pre_roll_s + s.duration + 0.003);
  return ptp::design::choose_ilc(std::span<const ptp::design::FrfPoint>(frf), s.kp_units(), T, r,
                                 std::min(settle_from, n - 1), sp, n);
}
inline ptp::Status ilc_warm_start(const Setup& s, std::array<double, kIlcCapacity>& v0) {
  const double T = s.period_s();
  std::array<double, kIlcCapacity> r{};
  const ptp::Poly5Move move{s.pre_roll_s, s.distance, s.duration};
  const std::size_t n = std::min(s.cycle(), kIlcCapacity);
  for (std::size_t k = 0; k < n; ++k) r[k] = move.at(static_cast<double>(k) * T).x / kCount;
  const auto frf = design_frf(s);
  ptp::design::IlcChoice design{.status = ptp::Status::ok,
                                .k = s.ilc_k_ratio * s.kp_units(),
                                .k_ratio = s.ilc_k_ratio,
                                .tau_samples = s.ilc.tau_samples,
                                .cutoff_hz = s.ilc.cutoff_hz,
                                .sections = s.ilc_sections,
                                .window_samples = s.ilc_windowed ? s.ilc_window() : s.ilc.window_samples};
  for (std::size_t i = 0; i < s.ilc.learning_shape.size(); ++i)  // the learning filter, if any
    if (s.ilc.learning_shape[i] != 0.0) design.taps = i + 1;
  if (s.ilc.learning_shape[design.taps - 1] != 0.0) design.shape = s.ilc.learning_shape;
  return ptp::design::ilc_model_learned(std::span<const ptp::design::FrfPoint>(frf), s.kp_units(), T, r,
                                        design, s.ilc_warm_cycles, v0, n);
}
/// The chosen design into the setup (k as a ratio of Kp, as Setup keeps it).
inline void apply(Setup& s, const ptp::design::IlcChoice& c) {
  s.ilc_k_ratio = c.k_ratio;
  s.ilc.tau_samples = static_cast<std::uint32_t>(c.tau_samples);
  s.ilc.cutoff_hz = c.cutoff_hz;
  s.ilc_sections = c.sections;
  s.ilc.learning_shape = {};  // eq. 4
  if (c.taps > 1) s.ilc.learning_shape = c.shape;
  s.ilc_windowed = c.window_samples > 0;
}

// ---------------------------------------------------------------------------------------------
// FIR fits to the learned signal (eqs. 14-16), position form and increment form
struct FirFit {
  std::vector<double> coeffs;
  double ssd{0};  // sum of squared deviations from v^ over the fit window, U^2
  ptp::Status status{ptp::Status::ok};
};

inline double xr_at(const std::vector<double>& xr, long k) {
  if (k < 0) return xr.front();
  if (k >= static_cast<long>(xr.size())) return xr.back();
  return xr[static_cast<std::size_t>(k)];
}

/// eq. 13 regressors x_r(k - N1 + 1) ... x_r(k + N2), fitted (eq. 15) and scored over samples
/// [k1, kl] (Remark 7: the whole transient); eq. 16 applied when `eq16`.
template <std::size_t N1, std::size_t N2>
FirFit fit_position_fir_window(const std::vector<double>& xr, const std::vector<double>& vhat, std::size_t k1,
                               std::size_t kl, bool eq16) {
  constexpr std::size_t n = N1 + N2;
  ptp::design::LeastSquares<n> ls;
  const auto row = [&](long k) {
    std::array<double, n> r{};
    for (std::size_t i = 0; i < n; ++i)
      r[i] = xr_at(xr, k - static_cast<long>(N1) + 1 + static_cast<long>(i));
    return r;
  };
  kl = std::min(kl, xr.size() - 1);
  for (std::size_t k = k1; k <= kl; ++k)
    ptp_examples::require(ls.add(row(static_cast<long>(k)), vhat[k]), "fit row");
  std::array<double, n> w{};
  FirFit f;
  f.status = ls.solve(w);
  if (ptp::is_error(f.status)) return f;
  if (eq16) f.status = ptp::design::remove_dc_gain(w);
  for (std::size_t k = k1; k <= kl; ++k) {
    const auto r = row(static_cast<long>(k));
    double v = 0;
    for (std::size_t i = 0; i < n; ++i) v += w[i] * r[i];
    f.ssd += (v - vhat[k]) * (v - vhat[k]);
  }
  f.coeffs.assign(w.begin(), w.end());
  return f;
}

/// Increment form: regressors x_r(k + j) - x_r(k + j - 1), j = -(N1-1) ... N2, plus (when
/// Tail) the one-pole tail regressor of OnePoleTail, and (when Friction) the high-passed smooth
/// sign of FrictionFeedforward (its s - l, with the tail's pole and `friction_band` counts per
/// sample, at kFrictionLead) as the last coefficients.
template <std::size_t N1, std::size_t N2, bool Tail, bool Friction = false>
struct IncrementRows {
  static constexpr std::size_t nf = N1 + N2, n = nf + (Tail ? 1 : 0) + (Friction ? 1 : 0);
  ptp::design::FeedforwardRows rows;  // the library's rows (ptp_tune ff fits with them too)
  std::vector<double> work;
  IncrementRows(const std::vector<double>& x, double tail_pole, double friction_band = 1.0) {
    const ptp::design::FeedforwardColumns c{.n1 = N1,
                                            .n2 = N2,
                                            .tail = Tail,
                                            .tail_pole = tail_pole,
                                            .friction = Friction,
                                            .friction_band = friction_band,
                                            .friction_lead = kFrictionLead};
    work.resize(ptp::design::FeedforwardRows::work_size(x.size(), c));
    ptp_examples::require(rows.set(x, c, work), "feedforward rows");
  }
  IncrementRows(const IncrementRows&) = delete;  // the rows point at this object's work
  IncrementRows& operator=(const IncrementRows&) = delete;
  [[nodiscard]] std::array<double, n> operator()(long k) const {
    std::array<double, n> r{};
    rows.row(k, r);
    return r;
  }
};
/// The fitted FIR's output for one row of regressors (coefficients beyond the row are ignored).
template <std::size_t N>
double predict(const std::vector<double>& c, const std::array<double, N>& row) {
  double v = 0;
  for (std::size_t i = 0; i < N && i < c.size(); ++i) v += c[i] * row[i];
  return v;
}
/// SSD of increment-form coefficients against a cycle's learned signal (the whole cycle).
template <std::size_t N1, std::size_t N2, bool Tail = false>
double increment_fir_ssd(const std::vector<double>& c, double tail_pole, const std::vector<double>& xr,
                         const std::vector<double>& vhat) {
  const IncrementRows<N1, N2, Tail> row(xr, tail_pole);
  double ssd = 0;
  for (long k = 0; k < static_cast<long>(xr.size()); ++k) {
    const double v = predict(c, row(k));
    ssd += (v - vhat[static_cast<std::size_t>(k)]) * (v - vhat[static_cast<std::size_t>(k)]);
  }
  return ssd;
}
template <std::size_t N1, std::size_t N2, bool Tail = false>
FirFit fit_increment_fir(const std::vector<double>& xr, const std::vector<double>& vhat, double ridge,
                         double tail_pole = 0.0) {
  const IncrementRows<N1, N2, Tail> row(xr, tail_pole);
  ptp::design::LeastSquares<IncrementRows<N1, N2, Tail>::n> ls;
  for (long k = 0; k < static_cast<long>(xr.size()); ++k)
    ptp_examples::require(ls.add(row(k), vhat[static_cast<std::size_t>(k)]), "fit row");
  std::array<double, IncrementRows<N1, N2, Tail>::n> c{};
  FirFit f;
  f.status = ls.solve(c, ridge);
  if (ptp::is_error(f.status)) return f;
  f.coeffs.assign(c.begin(), c.end());
  f.ssd = increment_fir_ssd<N1, N2, Tail>(f.coeffs, tail_pole, xr, vhat);
  return f;
}
/// The increment form with the tail and the friction column, fitted to the rows of several
/// learned cycles at once (the SSD is over all of them).
template <std::size_t N1, std::size_t N2>
FirFit fit_increment_friction_fir(const std::vector<const IlcResult<double>*>& cycles, double ridge,
                                  double tail_pole, double friction_band) {
  using Rows = IncrementRows<N1, N2, true, true>;
  ptp::design::LeastSquares<Rows::n> ls;
  for (const IlcResult<double>* il : cycles) {
    const Rows row(il->xr_counts, tail_pole, friction_band);
    for (long k = 0; k < static_cast<long>(il->xr_counts.size()); ++k)
      ptp_examples::require(ls.add(row(k), il->vhat_units[static_cast<std::size_t>(k)]), "fit row");
  }
  std::array<double, Rows::n> c{};
  FirFit f;
  f.status = ls.solve(c, ridge);
  if (ptp::is_error(f.status)) return f;
  f.coeffs.assign(c.begin(), c.end());
  for (const IlcResult<double>* il : cycles) {
    const Rows row(il->xr_counts, tail_pole, friction_band);
    for (long k = 0; k < static_cast<long>(il->xr_counts.size()); ++k) {
      const double e = predict(f.coeffs, row(k)) - il->vhat_units[static_cast<std::size_t>(k)];
      f.ssd += e * e;
    }
  }
  return f;
}

/// The move the FIR's structure is validated on (n1 and n2 are chosen on a move not used
/// for the fit): neither the base move nor one of the cases.
inline constexpr double kHeldOutDistance = 0.004;  // m
inline constexpr double kHeldOutDuration = 0.022;  // s
/// The ILC learned on another move of the setup's cycle (run_ilc with that distance and duration).
template <class T = double>
IlcResult<T> run_ilc_on(const Setup& s, double distance, double duration) {
  Setup sv = s;
  sv.distance = distance;
  sv.duration = duration;
  return run_ilc<T>(sv);
}
/// The ILC learned on the held-out move.
template <class T = double>
IlcResult<T> run_held_out_ilc(const Setup& s) {
  return run_ilc_on<T>(s, kHeldOutDistance, kHeldOutDuration);
}
/// SSD of position-form coefficients w (eq. 13, n1 taps back) against another cycle's learned
/// signal over its samples [k1, kl].
inline double position_fir_ssd(const std::vector<double>& w, std::size_t n1, const std::vector<double>& xr,
                               const std::vector<double>& vhat, std::size_t k1, std::size_t kl) {
  double ssd = 0;
  for (std::size_t k = k1; k <= std::min(kl, xr.size() - 1); ++k) {
    double y = 0;
    for (std::size_t i = 0; i < w.size(); ++i)
      y += w[i] * xr_at(xr, static_cast<long>(k) - static_cast<long>(n1) + 1 + static_cast<long>(i));
    ssd += (y - vhat[k]) * (y - vhat[k]);
  }
  return ssd;
}
/// The Remark 7 window of a cycle: from the move's start to (T_f + tau) / T after it.
inline std::pair<std::size_t, std::size_t> remark7_window(const Setup& s, double duration) {
  const std::size_t k1 = s.pre_roll();
  return {k1, k1 + s.samples(duration) + s.ilc.tau_samples};
}

// ---------------------------------------------------------------------------------------------
// P + feedforward blocks + SMC on any move sequence. The feedforward blocks (Fir, FirIncrement,
// OnePoleTail) take their coefficients from `coeffs` in order; OnePoleTail uses `tail_pole`.
template <class T, std::size_t N1, std::size_t N2>
void configure(ptp::Fir<T, N1, N2>& b, const std::vector<double>& c, std::size_t& at, double, const Setup&) {
  typename ptp::Fir<T, N1, N2>::Params p{};
  for (std::size_t i = 0; i < p.w.size() && at < c.size(); ++i) p.w[i] = c[at++];
  ptp_examples::configure(b, p);
}
template <class T, std::size_t N1, std::size_t N2>
void configure(ptp::FirIncrement<T, N1, N2>& b, const std::vector<double>& c, std::size_t& at, double,
               const Setup&) {
  typename ptp::FirIncrement<T, N1, N2>::Params p{};
  for (std::size_t i = 0; i < p.c.size() && at < c.size(); ++i) p.c[i] = c[at++];
  ptp_examples::configure(b, p);
}
template <class T>
void configure(ptp::OnePoleTail<T>& b, const std::vector<double>& c, std::size_t& at, double pole,
               const Setup&) {
  ptp_examples::configure(b, {.pole = pole, .gain = at < c.size() ? c[at++] : 0.0});
}
/// The friction gain from the coefficients (0 when there is none), at the tail's pole.
template <class T, std::size_t L>
void configure(ptp::FrictionFeedforward<T, L>& b, const std::vector<double>& c, std::size_t& at, double pole,
               const Setup& s) {
  ptp_examples::configure(
      b, {.pole = pole, .gain = at < c.size() ? c[at++] : 0.0, .rate_band = s.friction_band()});
}
/// The setup's fitted table, or (without one) zero gains: the block then adds nothing.
template <class T, std::size_t M, std::size_t L>
void configure(ptp::RippleFeedforward<T, M, L>& b, const std::vector<double>&, std::size_t&, double,
               const Setup& s) {
  ptp::RippleFeedforwardParams<M> p{};
  if (s.has_ripple_table()) {
    p = s.ripple;
    p.origin_counts += static_cast<double>(s.origin_counts);  // the table's place in the encoder's counts
  } else {
    p.pitch_counts = 65536.0;  // any valid pitch: the gains are zero
  }
  ptp_examples::configure(b, p);
}

template <class T, std::size_t Past, std::size_t Future, class... FF>
Trace run_loop(const Setup& s, const std::vector<double>& coeffs, double tail_pole, const Moves& moves,
               double t_end, std::uint64_t seed, const ptp::sim::DisturbanceParams* dist = nullptr) {
  using Q = ptp::LookaheadQueue<T, Past, Future>;
  using Loop = ptp::PositionLoop<T, Q, ptp::PControl<T, ptp::PLimit::none>, FF..., ptp::SlidingMode<T>>;
  constexpr std::size_t n_ff = sizeof...(FF);
  Loop loop;
  ptp_examples::configure(loop.template block<0>(), {.kp = s.kp_units()});
  std::size_t at = 0;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (configure(loop.template block<1 + I>(), coeffs, at, tail_pole, s), ...);
  }
  (std::make_index_sequence<n_ff>{});
  ptp_examples::configure(loop.template block<1 + n_ff>(), s.smc);
  auto p = seeded(s, seed);
  if (dist != nullptr) p.disturbance = *dist;
  ptp::sim::LinearStage plant;
  ptp_examples::require(plant.set_params(p), "plant");
  plant.reset(moves.start_position());
  Q q;
  // the reference generator runs Future samples ahead of the loop
  const double dt = s.period_s();
  MovesGenerator gen;
  ptp_examples::require(gen.plan(moves, s.origin(), s.sampling()), "the moves' generator");
  q.prime(gen.step());
  for (std::size_t j = 1; j <= Future; ++j) (void)q.push(gen.step());
  Trace tr;
  tr.period = dt;
  const auto n = static_cast<long>(s.samples(t_end));
  for (long k = 0; k < n; ++k) {
    if (k > 0) (void)q.push(gen.step());
    const double xr = (q.current() - s.origin()).to_double() * kCount;  // m from the plant's zero
    const T u = loop.step(q, s.position_of(plant.measured()));
    const double ufb = ptp::to_double(loop.template block<0>().output());  // each block's share, logged
    tr.t.push_back(static_cast<double>(k) * dt);
    tr.xr.push_back(xr);
    tr.x.push_back(plant.measured());
    tr.e.push_back(xr - plant.measured());
    tr.u_fb.push_back(ufb);
    const double usmc = ptp::to_double(loop.template block<1 + n_ff>().output());
    tr.u_ff.push_back(ptp::to_double(u) - ufb - usmc);
    tr.u_smc.push_back(usmc);
    plant.step(ptp::to_double(u) * kU);
  }
  return tr;
}

/// The paper's loop: P + Fir<3, 4> + SMC.
template <class T>
Trace run_paper_fir(const Setup& s, const std::vector<double>& w, const Moves& m, double t_end,
                    std::uint64_t seed, const ptp::sim::DisturbanceParams* d = nullptr) {
  return run_loop<T, 3, 4, ptp::Fir<T, 3, 4>>(s, w, 0.0, m, t_end, seed, d);
}
/// The ILC learned on the setup's second move for the friction term.
inline IlcResult<double> run_friction_ilc(const Setup& s) {
  return run_ilc_on(s, s.friction_move_m, s.friction_move_s);
}
/// Our FIR (increments over the setup's window, n1 10 and n2 8 at 1 kHz, the one-pole tail unless
/// its corner is 0, and the friction term when the setup has one) fitted to the learned signal of
/// the last ILC cycle: with the friction term, together with the cycle the ILC learns on the
/// setup's second move (`second`, learned here when not given). The coefficients are the FIR's,
/// the tail's gain and the friction gain (0 without the term).
inline FirFit fit_ours_fir(const Setup& s, const IlcResult<double>& ilc,
                           const IlcResult<double>* second = nullptr) {
  return with_fir_window(s, [&](auto n1, auto n2) {
    if (s.has_friction_term()) {
      IlcResult<double> learned;
      if (second == nullptr) {
        learned = run_friction_ilc(s);
        second = &learned;
      }
      return fit_increment_friction_fir<n1, n2>({&ilc, second}, s.fir_ridge, s.tail_pole(),
                                                s.friction_band());
    }
    auto f = s.tail_corner > 0
                 ? fit_increment_fir<n1, n2, true>(ilc.xr_counts, ilc.vhat_units, s.fir_ridge, s.tail_pole())
                 : fit_increment_fir<n1, n2, false>(ilc.xr_counts, ilc.vhat_units, s.fir_ridge);
    if (!(s.tail_corner > 0)) f.coeffs.push_back(0.0);
    f.coeffs.push_back(0.0);
    return f;
  });
}

/// The thrust-ripple table of our loop (docs/paper1.md, "Force ripple"): the base move learned by
/// the ILC at s.ripple_places places over one pitch (`at_zero` is the cycle learned at 0, the others
/// are learned here, each from rest), our FIR's prediction subtracted from each learned signal, and
/// what is left fitted by design::RippleFit. The status says why there is no table: not_ready when
/// the setup has no pitch, else the fit's.
struct RippleResult {
  ptp::Status status{ptp::Status::not_ready};
  ptp::RippleFeedforwardParams<kRipplePoints> params{};
  double accel_amplitude{0};  // half the peak-to-peak of g_a, U per count/sample^2
  double rate_amplitude{0};   // ... of g_v, U per count/sample
  double accel_mean{0};       // g_a's mean: the fit's place against the travel's average
};
inline RippleResult fit_ripple(const Setup& s, const IlcResult<double>& at_zero, const FirFit& fit) {
  RippleResult r;
  if (!(s.ripple_pitch_m > 0.0) || s.ripple_places < 2) return r;
  ptp::design::RippleFit<kRipplePoints> rf(s.ripple_pitch_m / kCount, 0.0);
  ptp::Status worst_add = ptp::Status::ok;
  const auto add_cycle = [&](const IlcResult<double>& il) {
    with_fir_window(s, [&](auto n1, auto n2) {
      const IncrementRows<n1, n2, true, true> row(il.xr_counts, s.tail_pole(), s.friction_band());
      const auto& xr = il.xr_counts;
      constexpr long lead = static_cast<long>(kRippleLead);
      for (long k = 0; k < static_cast<long>(xr.size()); ++k) {
        const double pred = predict(fit.coeffs, row(k));
        const double x = xr_at(xr, k + lead), x_prev = xr_at(xr, k + lead - 1),
                     x_next = xr_at(xr, k + lead + 1);
        const ptp::Status st = rf.add(x, x - x_prev, (x_next - x) - (x - x_prev),
                                      il.vhat_units[static_cast<std::size_t>(k)] - pred);
        worst_add = ptp::worst(worst_add, st);
      }
      return 0;
    });
  };
  add_cycle(at_zero);
  for (int i = 1; i < s.ripple_places; ++i)
    add_cycle(run_ilc<double>(s, {}, s.ripple_pitch_m * static_cast<double>(i) / s.ripple_places));
  r.status = ptp::is_error(worst_add) ? worst_add : rf.solve(r.params);
  if (ptp::is_error(r.status)) return r;
  r.accel_amplitude = ptp::design::RippleFit<kRipplePoints>::amplitude(r.params, true);
  r.rate_amplitude = ptp::design::RippleFit<kRipplePoints>::amplitude(r.params, false);
  for (double g : r.params.accel_gain) r.accel_mean += g / static_cast<double>(kRipplePoints);
  return r;
}
/// The setup with the fitted table in our loop, or with none when the fit has none.
inline Setup with_ripple(Setup s, const RippleResult& r) {
  s.ripple = ptp::is_usable(r.status) ? r.params : ptp::RippleFeedforwardParams<kRipplePoints>{};
  return s;
}

/// Ours: P + FirIncrement<n1, n2> + OnePoleTail + RippleFeedforward + SMC (n1, n2: the setup's
/// window, 10 / 8 at 1 kHz; the ripple table only when the setup has one).
template <class T>
Trace run_our_fir(const Setup& s, const std::vector<double>& c, const Moves& m, double t_end,
                  std::uint64_t seed, const ptp::sim::DisturbanceParams* d = nullptr) {
  return with_fir_window(s, [&](auto n1, auto n2) {
    // the fit's coefficients for this window and the tail gain: a fit for another window stops
    // (the friction gain may be left off: then 0)
    ptp_examples::require(
        c.size() == n1 + n2 + 1 || c.size() == n1 + n2 + 2 ? ptp::Status::ok : ptp::Status::invalid_parameter,
        "run_our_fir: n1 + n2 + 1 or + 2 coefficients for the setup's window");
    return run_loop<T, n1 + 1, n2, ptp::FirIncrement<T, n1, n2>, ptp::OnePoleTail<T>,
                    ptp::RippleFeedforward<T, kRipplePoints, kRippleLead>,
                    ptp::FrictionFeedforward<T, kFrictionLead>>(s, c, s.tail_pole(), m, t_end, seed, d);
  });
}

/// A ready-made "ours" loop configuration (FirIncrement<10, 8> coefficients from a fit on this
/// stage, tail at kvi, SMC at ~190 1/s in the layer), used by the soak and the robustness tests.
inline constexpr std::array<double, 18> kExampleFirCoeffs = {1.47, -3.86, 4.27, -2.24, 0.37,  1.25,
                                                             1.62, 1.0,   0.1,  -0.87, -1.12, 0.63,
                                                             4.76, 7.4,   5.0,  -1.14, -6.76, 3.57};
template <class Loop>
void configure_example_fir_loop(Loop& loop) {
  ptp_examples::configure(loop.template block<0>(), {.kp = 200.0 * kCount / kU});
  typename std::remove_reference_t<decltype(loop.template block<1>())>::Params fp{};
  for (std::size_t i = 0; i < fp.c.size(); ++i) fp.c[i] = kExampleFirCoeffs[i];
  ptp_examples::configure(loop.template block<1>(), fp);
  ptp_examples::configure(loop.template block<2>(), {.pole = 0.951, .gain = 1.07});
  ptp_examples::configure(loop.template block<3>(), {.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0});
}

/// Metrics of the segment of a trace belonging to move i of a sequence: until `pre` seconds (one
/// pre-roll at 1 kHz, at least the look-ahead n2 at any rate ptp_paper1 takes) before the next
/// move, whose look-ahead acts that early.
inline Metrics segment_metrics(const Trace& tr, const Moves& moves, std::size_t i, double t_end,
                               double pre = 0.02) {
  const auto& m = moves.move(i);
  const double seg_end = i + 1 < moves.size() ? moves.move(i + 1).start_time - pre : t_end;
  const auto k0 = static_cast<std::size_t>(std::lround(m.start_time / tr.period));
  const auto k1 = std::min(tr.x.size(), static_cast<std::size_t>(std::lround(seg_end / tr.period)));
  Trace seg;
  seg.period = tr.period;
  seg.x.assign(tr.x.begin() + static_cast<long>(k0), tr.x.begin() + static_cast<long>(k1));
  seg.e.assign(tr.e.begin() + static_cast<long>(k0), tr.e.begin() + static_cast<long>(k1));
  const double start = moves.at(m.start_time).x;
  return measure(seg, start, start + m.distance, m.duration);
}

/// Worst of two metrics, field by field.
inline Metrics worst(const Metrics& a, const Metrics& b) {
  return {std::max(a.overshoot_um, b.overshoot_um), std::max(a.settle_ms, b.settle_ms),
          std::max(a.max_err_um, b.max_err_um), std::max(a.steady_um, b.steady_um)};
}

/// Worst metrics over the setup's noise seeds and over the moves of a sequence: run(seed) gives
/// one seed's trace; the trace of seed 1 goes to *first when given.
template <class Run>
Metrics worst_over_seeds(const Setup& s, const Moves& mv, double t_end, Run run, Trace* first = nullptr) {
  Metrics w;
  for (int seed = 1; seed <= s.seeds; ++seed) {
    Trace tr = run(static_cast<std::uint64_t>(seed));
    for (std::size_t i = 0; i < mv.size(); ++i) w = worst(w, segment_metrics(tr, mv, i, t_end));
    if (seed == 1 && first != nullptr) *first = std::move(tr);
  }
  return w;
}

struct CaseMoves {
  Moves base, c1, c2, c3a, c3b;
};
/// The base move (eq. 20) and the paper's cases 1-3b; every move starts after a pre-roll, so
/// the look-ahead acts first.
inline CaseMoves case_moves(const Setup& s) {
  const double t0 = s.pre_roll_s;
  CaseMoves m{Moves(0.0), Moves(0.0), Moves(0.0), Moves(0.0), Moves(0.0)};
  ptp_examples::require(m.base.add({t0, s.distance, s.duration}), "base move");
  ptp_examples::require(m.c1.add({t0, 0.008, 0.025}), "c1 move");
  ptp_examples::require(m.c2.add({t0, 0.002, 0.015}), "c2 move");
  ptp_examples::require(m.c2.add_to(-0.002, 0.2, 0.020), "c2 move");
  for (int i = 0; i < 6; ++i) {
    ptp_examples::require(m.c3a.add({t0 + 0.1 * i, (i % 2 == 0) ? 0.002 : -0.002, 0.015}), "c3a move");
    ptp_examples::require(m.c3b.add({t0 + 0.1 * i, 0.002, 0.015}), "c3b move");
  }
  return m;
}

// ---------------------------------------------------------------------------------------------
// The check in motion: our P + FIR + SMC on the model, on the base move and cases
// 1-3b, against 12 um overshoot and 5 ms of 5 um settling (the worst move and noise seed).
struct MotionCheck {
  std::array<Metrics, 5> cases{};  ///< base, case 1, 2, 3a, 3b
  ptp::SlidingModeParams smc{};    ///< the SMC the check kept
  int fails{0};                    ///< cases beyond the limits with it
  int nominal_fails{0};            ///< ... with the setup's SMC
};
inline constexpr double kCheckOvershootUm = 12.0, kCheckSettleMs = 5.0;

inline std::array<Metrics, 5> check_cases(const Setup& s, const std::vector<double>& coeffs) {
  const CaseMoves m = case_moves(s);
  const std::array<std::pair<const Moves*, double>, 5> runs{
      {{&m.base, 0.2}, {&m.c1, 0.25}, {&m.c2, 0.4}, {&m.c3a, 0.7}, {&m.c3b, 0.7}}};
  std::array<Metrics, 5> r{};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Moves* mv = runs[i].first;  // named copies: Clang 14 does not capture structured bindings
    const double t_end = runs[i].second;
    r[i] = worst_over_seeds(
        s, *mv, t_end, [&](std::uint64_t seed) { return run_our_fir<double>(s, coeffs, *mv, t_end, seed); });
  }
  return r;
}
inline bool check_fails(const Metrics& m) {
  return m.overshoot_um > kCheckOvershootUm || m.settle_ms > kCheckSettleMs;
}

/// The cases beyond the limits, and their summed relative excess over them (the tie-break).
inline std::pair<int, double> check_score(const std::array<Metrics, 5>& r) {
  int n = 0;
  double excess = 0.0;
  for (const Metrics& c : r) {
    n += check_fails(c) ? 1 : 0;
    excess += std::max(0.0, c.overshoot_um / kCheckOvershootUm - 1.0) +
              std::max(0.0, c.settle_ms / kCheckSettleMs - 1.0);
  }
  return {n, excess};
}
/// The check's margin: the smallest ratio of a limit to what a case reached (12 um over the
/// overshoot, 5 ms over the settling; a metric at 0 has no bound), over the cases. Below 1 a case
/// fails; 1 is a case at its limit.
inline double check_margin(const std::array<Metrics, 5>& r) {
  double m = 1e9;
  for (const Metrics& c : r) {
    if (c.overshoot_um > 0.0) m = std::min(m, kCheckOvershootUm / c.overshoot_um);
    if (c.settle_ms > 0.0) m = std::min(m, kCheckSettleMs / c.settle_ms);
  }
  return m;
}
/// The SMC candidates of the check, as factors on the setup's amplitude f_max and layer delta:
/// the amplitude up to 8 times, the in-layer gain f_max lambda / delta at most twice the nominal
/// (four times limit-cycles on the nominal stage). A wider layer with the amplitude keeps the
/// in-layer term and lets the saturated one push harder against a large disturbance (the force
/// ripple in case 3b).
inline constexpr std::array<std::array<double, 2>, 7> kSmcCandidates{
    {{2, 1}, {1, 2}, {2, 2}, {4, 2}, {4, 4}, {8, 4}, {8, 8}}};
/// The cases with the setup's SMC and, if one fails, with each of kSmcCandidates in turn. The
/// fewest failing cases win, then the least excess over the limits, then the earlier candidate
/// (the nominal first).
inline MotionCheck check_in_motion(const Setup& s, const std::vector<double>& coeffs) {
  MotionCheck best;
  best.smc = s.smc;
  best.cases = check_cases(s, coeffs);
  auto best_score = check_score(best.cases);
  best.nominal_fails = best_score.first;
  for (const auto& [amp, layer] : kSmcCandidates) {
    if (best_score.first == 0) break;
    Setup sc = s;
    sc.smc.f_max *= amp;
    sc.smc.delta *= layer;
    const auto r = check_cases(sc, coeffs);
    if (const auto sr = check_score(r); sr < best_score) {
      best_score = sr;
      best.cases = r;
      best.smc = sc.smc;
    }
  }
  best.fails = best_score.first;
  return best;
}

}  // namespace paper1
