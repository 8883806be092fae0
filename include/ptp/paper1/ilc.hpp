// SPDX-License-Identifier: MIT
// ptp/paper1/ilc.hpp — A-type iterative learning control with look-ahead (paper 1, eqs. 3-4).
//
//   v_i(t)  = v^_i(t) + Kp e_i(t)                         (eq. 3; Kp is PControl, not here)
//   v^_i(t) = v^_{i-1}(t) + k e_{i-1}(t + tau)            (eq. 4)
//
// Memory: one cycle of v^ and one of e (2N values) in ring buffers, updated in place. N is the
// capacity; the cycle itself is cycle_samples <= N long, set at run time (a move's duration is a
// time: the same firmware runs it at another loop rate or for another move). During
// cycle i, step(e) outputs v^(t) and records e_i(t). end_cycle() forms the update k e(t + tau)
// in place in the error ring (reading e(t + tau) before it is overwritten), passes it through
// the zero-phase learning-band filter (Remark 4; docs/design_notes.md: causal in-loop filters diverge,
// leaky ones stall) and adds it to v^. For t + tau beyond the cycle the error is taken as the
// last sample's (point-to-point: the axis is at rest there) or, with `periodic`, wrapped to the
// cycle's start (a ring: periodic tasks).
//
// Where the update runs: with ilc::InPlace (the default) end_cycle() does it in the caller, in
// O(N) with the band filter (M4F: ~22 000 instructions for N = 160) -- too long for a control
// interrupt. With ilc::Background a second v^ buffer (N more values) lets the main loop run
// update_in_background() while the interrupt keeps stepping: the interrupt records the cycle, the
// main loop computes the next v^ into the buffer the interrupt does not read, and the interrupt's
// next begin_cycle() switches to it (O(1)). A cycle that starts while the update still runs is
// stepped with the old v^ and not recorded; the update then still lands at the next boundary.
//
// A changed cycle length takes effect at the next cycle start, never inside a cycle, so a recorded
// cycle always has one length. v^ beyond the learned length holds its last value (what step()
// outputs past the cycle's end), so a longer cycle starts from the signal the shorter one used.
//
// The cycle should start a pre-roll of at least tau samples before the move (and before the
// look-ahead FIR's n2), so the learned signal can act before the move begins.
// Convergence: eq. 9 exactly (design/ilc_design.hpp), eq. 10 where Kp |G| >> 1.
//
// A learning filter (Ilc<T, N, S, U, LearningTaps> with LearningTaps > 1): eq. 4's k e(t + tau)
// becomes k sum_i shape[i] e(t + tau - i), an FIR over the look-ahead window whose taps all read
// the cycle at or ahead of t (i <= tau), so the in-place update still reads before it writes.
// design::choose_ilc fits the shape to the inverse of the loop's FRF (a model-inverse learning
// filter: Bristow, Tharayil and Alleyne 2006), where one look-ahead cannot match the loop's phase
// over the whole band. A shape of all zeros is eq. 4 itself, bit for bit.
//
// A learning window (`window_samples`, an extension): only the cycle's first window_samples
// samples learn; beyond them v^ keeps what it has. For a point-to-point cycle, the window ends
// after the move and the drive's tail: in the rest the P loop holds the axis, and the error there
// is friction's stick, which does not repeat from cycle to cycle, so learning it only integrates
// it (on paper 1's stage with a slow drive filter it made the axis slip out of the settling band at
// the cycle's end: docs/paper1.md, "On your machine"). 0: the whole cycle, the paper's law.
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/ring_buffer.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../detail/atomic_word.hpp"
#include "../loop/loop_input.hpp"
#include "zero_phase_lowpass.hpp"

namespace ptp {

/// Parameters of Ilc. Units: pos and cmd as the loop's position and command units; one cycle
/// holds cycle_samples (at most N) samples at sample_rate_hz.
struct IlcParams {
  double k{0.0};                   ///< learning gain k, cmd per pos (eq. 4)
  std::uint32_t tau_samples{0};    ///< look-ahead tau in samples, below the cycle length
  std::uint32_t cycle_samples{0};  ///< samples per cycle, 2..N; 0 = N (the capacity)
  double cutoff_hz{0.0};           ///< learning band (zero-phase); 0 = unfiltered
  double sample_rate_hz{1000.0};   ///< loop rate
  bool periodic{false};            ///< e(t + tau) wraps across the cycle end
  /// The divergence guard (on by default): learning freezes after this many consecutive cycles
  /// whose peak |e| grew over the last cycle's and exceeds 4x the smallest peak since the guard
  /// was armed (Ilc::divergence_ratio); 0 = off.
  std::uint8_t divergence_cycles{3};
  /// The learning filter's taps (see the header; the Ilc holds LearningTaps of them): the update
  /// is k sum_i learning_shape[i] e(t + tau - i) with i <= tau. All 0: eq. 4, k e(t + tau).
  static constexpr std::size_t max_learning_taps = 16;
  std::array<double, max_learning_taps> learning_shape{};
  /// Samples from the cycle's start that learn; v^ beyond them is kept (but for the band's smoothing
  /// of the window's edge). 0, or a window at or beyond the cycle's length: the whole cycle (eq. 4).
  std::uint32_t window_samples{0};

  static constexpr const char* block = "Ilc";

  static constexpr const char* summary =
      "`ptp/paper1/ilc.hpp`: A-type iterative learning control with look-ahead tau (paper 1, eqs. 3-4).";
  static constexpr const char* reference_note =  // docs/blocks.md, under the table's title
      "`tau_samples` must also be below the cycle length N of `Ilc<T, N>` (`out_of_range`); `learning_shape` "
      "must not sum below 0 (its DC gain: `inconsistent`); `window_samples` must not exceed N "
      "(`out_of_range`).";
  static constexpr auto fields() noexcept {
    return std::tuple{
        field("k", &IlcParams::k, "cmd/pos", "learning gain k (eq. 4)")
            .greater_than(0)
            .at_most(max_coefficient),
        field("tau_samples", &IlcParams::tau_samples, "samples", "look-ahead tau, below the cycle length"),
        field("cycle_samples", &IlcParams::cycle_samples, "samples",
              "samples per cycle, 2..N; 0 = N (the capacity)"),
        field("cutoff_hz", &IlcParams::cutoff_hz, "Hz", "learning band (zero-phase); 0 = unfiltered")
            .at_least(0),
        field("sample_rate_hz", &IlcParams::sample_rate_hz, "Hz", "loop rate").greater_than(0).at_most(1e7),
        field("periodic", &IlcParams::periodic, "", "e(t + tau) wraps across the cycle end"),
        field("divergence_cycles", &IlcParams::divergence_cycles, "cycles",
              "freeze learning after this many cycles of growing peak error, 4x above the least; 0 = off"),
        field("learning_shape", &IlcParams::learning_shape, "",
              "learning filter k sum_i shape[i] e(t + tau - i), i <= tau; all 0 = eq. 4")
            .at_least(-max_coefficient)
            .at_most(max_coefficient),
        field("window_samples", &IlcParams::window_samples, "samples",
              "samples from the cycle's start that learn (v^ beyond is kept); 0 = the whole cycle")};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept {
    const ErrorInfo e = check_fields(*this);
    if (is_error(e.status)) return e;
    if (cycle_samples == 1) return field_error<IlcParams>(Status::out_of_range, "cycle_samples");
    if (cycle_samples != 0 && tau_samples >= cycle_samples)
      return field_error<IlcParams>(Status::out_of_range, "tau_samples");
    for (std::size_t i = tau_samples + 1u; i < max_learning_taps; ++i)  // a tap behind t: read after written
      if (learning_shape[i] != 0.0)
        return field_error<IlcParams>(Status::inconsistent, "learning_shape", static_cast<int>(i));
    // the filter's DC gain: negative, a constant error grows each cycle (a single negative tap too,
    // which LearningTaps 1 folds into k); 0 (a D-type filter) learns no constant and is allowed
    double dc = 0.0;
    for (const double w : learning_shape) dc += w;
    if (dc < 0.0) return field_error<IlcParams>(Status::inconsistent, "learning_shape");
    const ErrorInfo band =
        ZeroPhaseLowpassParams{.cutoff_hz = cutoff_hz, .sample_rate_hz = sample_rate_hz}.check();
    return is_error(band.status) ? field_error<IlcParams>(band.status, band.field) : e;
  }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

namespace detail {
/// The learning filter an Ilc with LearningTaps > 1 holds: its taps in T and how many are in use.
template <Scalar T, std::size_t L>
struct LearningFilter {
  std::array<T, L> shape{};
  std::size_t taps{0};  ///< 0: eq. 4
};
/// Eq. 4 alone (LearningTaps = 1): nothing to hold; a single tap is folded into k.
struct NoLearningFilter {};
}  // namespace detail

namespace ilc {
struct InPlace {};     ///< end_cycle() updates v^ in place, in the calling context
struct Background {};  ///< update_in_background() from the main loop, adopted at begin_cycle()
}  // namespace ilc

template <Scalar T, std::size_t N, std::size_t FilterSections = 2, class Update = ilc::InPlace,
          std::size_t LearningTaps = 1>
class Ilc {
  static_assert(N >= 2, "ptp::Ilc: the capacity N must be >= 2 samples");
  static_assert(LearningTaps >= 1 && LearningTaps <= IlcParams::max_learning_taps,
                "ptp::Ilc: LearningTaps is 1 (eq. 4) .. IlcParams::max_learning_taps");
  static_assert(N <= 0xFFFFFFFFu, "ptp::Ilc: the capacity N must fit 32 bits");
  static_assert(std::is_same_v<Update, ilc::InPlace> || std::is_same_v<Update, ilc::Background>,
                "ptp::Ilc: Update is ilc::InPlace or ilc::Background");
  static constexpr bool background = std::is_same_v<Update, ilc::Background>;

 public:
  static constexpr std::size_t capacity = N;      ///< the longest cycle, in samples
  static constexpr std::size_t cycle_length = N;  ///< the same as capacity (its name before 0.2)
  /// The divergence guard's threshold: a growing peak |e| counts once it exceeds this many times
  /// the least peak since the guard was armed (set_params, a new length, reset(), unfreeze()).
  static constexpr double divergence_ratio = 4.0;
  static constexpr std::size_t learning_taps = LearningTaps;  ///< the learning filter's taps held
  using Params = IlcParams;
  using LearningFilter = std::conditional_t<(LearningTaps > 1), detail::LearningFilter<T, LearningTaps>,
                                            detail::NoLearningFilter>;
  /// What set_params computes (coefficients.hpp): the learning law, not the memory.
  struct Values {
    ZeroPhaseLowpass<T, FilterSections> filter{};     ///< the zero-phase band, designed
    T k{};                                            ///< learning gain
    std::size_t tau{0};                               ///< look-ahead, samples
    std::uint32_t cycle_samples{0};                   ///< the cycle's length
    std::uint8_t divergence_cycles{3};                ///< the divergence guard
    bool periodic{false};                             ///< periodic extension at the ends
    [[no_unique_address]] LearningFilter learning{};  ///< the learning filter (LearningTaps > 1)
    std::uint32_t window{0};                          ///< the learning window; 0 = the whole cycle
  };
  using Coefficients = CoefficientSet<Values>;
  /// ilc::Background learns in the main loop, so its law is adopted there: PositionLoop::adopt()
  /// (the interrupt) leaves it alone, and the main loop calls this block's adopt() or set_params.
  static constexpr bool adopt_at_thread_level = background;

  constexpr Ilc() noexcept { reset(); }

  /// Takes effect from the next end_cycle(); the learned memory is kept. A changed cycle_samples
  /// takes effect at the next cycle start (begin_cycle(), end_cycle(), reset()), or at once
  /// with ilc::InPlace when the current cycle has not begun.
  /// Thread level only: validation and design math in double. The interrupt retunes with adopt().
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status) && p.cycle_samples > N)
      e = field_error<Params>(Status::out_of_range, "cycle_samples");
    if (is_ok(e.status) && p.tau_samples >= N) e = field_error<Params>(Status::out_of_range, "tau_samples");
    if (is_ok(e.status) && p.window_samples > N)
      e = field_error<Params>(Status::out_of_range, "window_samples");
    if (is_ok(e.status)) e = check_representable<T, Params>(std::array<Converted, 1>{{{"k", p.k}}});
    std::size_t taps = 0;  // the highest nonzero tap + 1 (0: eq. 4)
    for (std::size_t i = 0; i < Params::max_learning_taps; ++i)
      if (p.learning_shape[i] != 0.0) taps = i + 1;
    if (is_ok(e.status) && taps > LearningTaps)  // the block holds fewer taps
      e = field_error<Params>(Status::out_of_range, "learning_shape", static_cast<int>(taps - 1));
    if (is_ok(e.status)) e = check_representable<T, Params>("learning_shape", p.learning_shape);
    // one tap (eq. 4 with a gain on it): folded into k, which T must then hold
    const double k = LearningTaps == 1 && taps == 1 ? p.k * p.learning_shape[0] : p.k;
    if (is_ok(e.status) && k != p.k) e = check_representable<T, Params>(std::array<Converted, 1>{{{"k", k}}});
    if (is_error(e.status)) return diag_.reject(e);
    ZeroPhaseLowpass<T, FilterSections> f;
    const Status fs = f.set_params({.cutoff_hz = p.cutoff_hz, .sample_rate_hz = p.sample_rate_hz});
    if (is_error(fs)) return diag_.reject(field_error<Params>(fs, "cutoff_hz"));
    k_ = from_double<T>(k);
    tau_ = p.tau_samples;
    if constexpr (LearningTaps > 1) {
      learning_ = {};
      for (std::size_t i = 0; i < taps; ++i) learning_.shape[i] = from_double<T>(p.learning_shape[i]);
      learning_.taps = taps;
    }
    periodic_ = p.periodic;
    divergence_cycles_ = p.divergence_cycles;
    window_ = p.window_samples;
    filter_ = f;
    const std::uint32_t len = p.cycle_samples == 0 ? static_cast<std::uint32_t>(N) : p.cycle_samples;
    if constexpr (background) {
      store(next_len_, len, std::memory_order_relaxed);  // the interrupt reads it at begin_cycle()
    } else {
      next_len_ = len;
      if (t_ == 0) adopt_length();
    }
    ready_ = true;
    diag_.accept();
    return e.status;
  }
  [[nodiscard]] ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  [[nodiscard]] bool ready() const noexcept { return ready_; }

  /// This block's learning law, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] Coefficients coefficients() const noexcept {
    return detail::stamp(Values{filter_, k_, tau_, load(next_len_, std::memory_order_relaxed),
                                divergence_cycles_, periodic_, learning_, window_},
                         ready_);
  }
  /// Switch to the learning law `c` (O(FilterSections)), keeping the memory: the learned v^, the
  /// recorded errors, the cycle count and the divergence guard. The output does not move: v^ is
  /// only changed by the next learning update, which uses the new law. The cycle's length as
  /// set_params. With ilc::InPlace call it where end_cycle() is called (the interrupt, between
  /// cycles or within one); with ilc::Background from the thread that calls
  /// update_in_background() (set_params there does the same). Status::not_ready for a set no
  /// configured block produced (nothing changes).
  Status adopt(const Coefficients& c) noexcept {
    if (!c.valid()) return report(Status::not_ready, "Ilc::adopt");
    const Values& k = c.data();
    filter_ = k.filter;
    k_ = k.k;
    tau_ = k.tau;
    learning_ = k.learning;
    periodic_ = k.periodic;
    divergence_cycles_ = k.divergence_cycles;
    window_ = k.window;
    if constexpr (background) {
      store(next_len_, k.cycle_samples, std::memory_order_relaxed);
    } else {
      next_len_ = k.cycle_samples;
      if (t_ == 0) adopt_length();
    }
    ready_ = true;
    return Status::ok;
  }

  /// Forget everything learned: v^ = 0, e = 0, cycle count 0, the divergence guard re-armed.
  constexpr void reset() noexcept {
    for (auto& v : vhat_) v.fill(T{});
    err_.fill(T{});
    t_ = 0;
    cycles_ = 0;
    cycle_peak_ = T{};
    out_ = T{};
    adopt_length();
    if constexpr (background) {
      active_ = 0;
      h_ = Handover{};
    }
    unfreeze();
  }
  /// Re-arm the divergence guard (learning resumes at the next end_cycle()).
  constexpr void unfreeze() noexcept {
    frozen_ = false;
    growing_ = 0;
    armed_ = false;
  }
  [[nodiscard]] bool frozen() const noexcept { return frozen_; }
  /// Samples of this cycle whose error was not finite (recorded as 0: no learning there).
  [[nodiscard]] std::uint32_t bad_samples() const noexcept { return bad_samples_; }
  /// A sensor fault at this sample: advance in time, learn nothing here.
  void on_sensor_fault() noexcept {
    if (t_ < len_) {
      if (recording()) err_.ref_from_oldest(t_) = T{};
      advance();
    }
  }
  /// Start a cycle at t = 0 (recorded errors of an unfinished cycle are overwritten). With
  /// ilc::Background: switch to the v^ that update_in_background() finished, if any (O(1)), and
  /// record this cycle unless that update is running right now.
  void begin_cycle() noexcept {
    if constexpr (background) {
      const std::uint32_t a = load(h_.adopted, std::memory_order_relaxed);
      if (load(h_.published, std::memory_order_acquire) != a) {
        active_ ^= 1u;
        store(h_.adopted, a + 1u, std::memory_order_release);
      }
      bad_samples_ = 0;
      const bool busy = load(h_.updating, std::memory_order_seq_cst) != 0u;
      store(h_.recording, busy ? 0u : 1u, std::memory_order_seq_cst);
    }
    t_ = 0;
    cycle_peak_ = T{};
    adopt_length();
  }

  /// One sample: returns v^(t) and records e(t). Past the cycle's end it outputs its last v^ and
  /// records nothing.
  [[nodiscard]] T step(T e) noexcept {
    const RingBuffer<T, N>& vhat = live();
    if (t_ >= len_) return out_ = vhat.from_oldest(len_ - 1);
    const T v = vhat.from_oldest(t_);
    out_ = v;
    if (recording()) {
      if (!is_finite(e)) ++bad_samples_;  // NaN/Inf never enters the memory
      const T x = is_finite(e) ? safe_input(e) : T{};
      err_.ref_from_oldest(t_) = x;
      if constexpr (!background) {  // the divergence guard's peak, kept here: no scan in end_cycle()
        const T a = abs(x);
        if (cycle_peak_ < a) cycle_peak_ = a;
      }
    }
    advance();
    return v;
  }
  template <class Q>
  [[nodiscard]] T step(const LoopInput<T, Q>& in) noexcept {
    return step(in.error);
  }
  /// The output of the last step, v^(t) (for logging a block's share of the command).
  [[nodiscard]] T output() const noexcept { return out_; }

  /// The learning update between cycles (eq. 4 with the zero-phase band), in the caller (for
  /// ilc::InPlace). not_ready without valid parameters (nothing is learned).
  Status end_cycle() noexcept requires(!background) {
    if (!ready_) return report(Status::not_ready, "Ilc::end_cycle");
    bad_samples_ = 0;
    const Status s = learn(vhat_[0], vhat_[0], len_, cycle_peak_);
    t_ = 0;
    cycle_peak_ = T{};
    adopt_length();
    return s;
  }

  /// ilc::Background, from the main loop: the learning update of the cycle the interrupt
  /// finished recording, into the v^ buffer it does not read; its next begin_cycle() adopts it.
  /// ok when an update was made; not_ready when there is nothing new (no complete recorded cycle
  /// since the last update, or the last update not adopted yet) or when a new cycle began before
  /// this call (its record is being overwritten): nothing changes then; diverging as end_cycle().
  Status update_in_background() noexcept requires(background) {
    if (!ready_) return report(Status::not_ready, "Ilc::update_in_background");
    const std::uint32_t rec = load(h_.recorded, std::memory_order_acquire);
    const std::uint32_t pub = h_.published;
    if (rec == h_.updated_for || pub != load(h_.adopted, std::memory_order_acquire)) return Status::not_ready;
    store(h_.updating, 1u, std::memory_order_seq_cst);          // from here no cycle starts recording
    if (load(h_.recording, std::memory_order_seq_cst) != 0u) {  // one started just before: live record
      store(h_.updating, 0u, std::memory_order_seq_cst);
      return Status::not_ready;
    }
    const std::uint32_t back = active_ ^ 1u;  // the interrupt switches only when published != adopted
    // the recorded cycle's length, stored before `recording` was cleared (seen through it)
    const std::uint32_t len = load(h_.recorded_len, std::memory_order_relaxed);
    T peak{};  // the divergence guard's peak |e|, from the record (the main loop's time)
    for (std::size_t t = 0; t < len; ++t) {
      const T a = abs(err_.from_oldest(t));
      if (peak < a) peak = a;
    }
    const Status s = learn(vhat_[back], vhat_[active_], len, peak);
    h_.updated_for = rec;
    if (is_ok(s)) store(h_.published, pub + 1u, std::memory_order_release);
    store(h_.updating, 0u, std::memory_order_seq_cst);
    return s;
  }
  /// ilc::Background: an update is finished and waits for the next begin_cycle().
  [[nodiscard]] bool update_pending() const noexcept requires(background) {
    return load(h_.published, std::memory_order_acquire) != load(h_.adopted, std::memory_order_acquire);
  }

  /// A warm start between cycles (ilc::InPlace, at a cycle's start): v^(t) = v[t] for the given
  /// values, 0 for the rest of the memory; for example what design::ilc_model_learned predicts
  /// the ILC learns on the FRF's linear model, so that the machine learns only what the model
  /// misses. The recorded errors, the cycle count and the divergence guard are kept. Refused,
  /// changing nothing: more than N values or a value T cannot hold within the blocks' signal
  /// limit (out_of_range), a NaN or Inf (not_finite), mid-cycle (not_ready).
  Status preload(std::span<const double> v) noexcept requires(!background) {
    if (t_ != 0) return report(Status::not_ready, "Ilc::preload");
    if (v.size() > N) return report(Status::out_of_range, "Ilc::preload");
    for (const double x : v) {
      if (!std::isfinite(x)) return report(Status::not_finite, "Ilc::preload");
      if (!representable<T>(x, true) || !(std::fabs(x) <= to_double(safe_limit<T>())))
        return report(Status::out_of_range, "Ilc::preload");
    }
    for (std::size_t t = 0; t < N; ++t)
      vhat_[0].ref_from_oldest(t) = t < v.size() ? from_double<T>(v[t]) : T{};
    return Status::ok;
  }

  [[nodiscard]] T feedforward(std::size_t t) const noexcept { return live().from_oldest(t); }
  [[nodiscard]] T recorded_error(std::size_t t) const noexcept { return err_.from_oldest(t); }
  [[nodiscard]] std::size_t position() const noexcept { return t_; }
  /// Samples in the current cycle (cycle_samples, or N).
  [[nodiscard]] std::size_t cycle_samples() const noexcept { return len_; }
  [[nodiscard]] std::uint32_t cycles() const noexcept { return cycles_; }

 private:
  [[nodiscard]] const RingBuffer<T, N>& live() const noexcept {
    if constexpr (background)
      return vhat_[active_];
    else
      return vhat_[0];
  }
  [[nodiscard]] bool recording() const noexcept {
    if constexpr (background)
      return load(h_.recording, std::memory_order_relaxed) != 0u;
    else
      return true;
  }
  constexpr void adopt_length() noexcept {
    if constexpr (background) {
      if (!std::is_constant_evaluated()) {
        len_ = load(next_len_, std::memory_order_relaxed);
        return;
      }
    }
    len_ = next_len_;
  }
  void advance() noexcept {
    ++t_;
    if constexpr (background) {
      if (t_ == len_ && load(h_.recording, std::memory_order_relaxed) != 0u) {
        store(h_.recorded_len, len_, std::memory_order_relaxed);  // ordered by the next store
        store(h_.recording, 0u, std::memory_order_seq_cst);
        store(h_.recorded, h_.recorded + 1u, std::memory_order_release);
      }
    }
  }
  /// Reverses the recorded errors [a, b).
  void reverse_errors(std::size_t a, std::size_t b) noexcept {
    for (; a + 1 < b; ++a, --b) {
      const T x = err_.from_oldest(a);
      err_.ref_from_oldest(a) = err_.from_oldest(b - 1);
      err_.ref_from_oldest(b - 1) = x;
    }
  }
  /// eq. 4 with the band over a cycle of len samples: out = from + filtered k e(t + tau), from
  /// the recorded error (in place in the error ring); out beyond len holds out(len - 1). out and
  /// from may be the same buffer.
  Status learn(RingBuffer<T, N>& out, const RingBuffer<T, N>& from, std::size_t len, T peak) noexcept {
    // divergence guard on the cycle's peak |e| in T (no squares: no overflow in fixed point, no
    // double in the interrupt); growth is over the last cycle's peak and 4x above the least one
    if (divergence_cycles_ > 0) {
      if (len != peak_len_) {  // another cycle length: another move, its peaks are not comparable
        armed_ = false;
        peak_len_ = len;
      }
      if (!armed_) {
        armed_ = true;
        growing_ = 0;
        least_peak_ = peak;
      } else {
        const bool grew = last_peak_ < peak && least_peak_ < peak * kRatioInverse;
        growing_ = grew ? static_cast<std::uint8_t>(growing_ + 1) : std::uint8_t{0};
        if (peak < least_peak_) least_peak_ = peak;
      }
      last_peak_ = peak;
      if (growing_ >= divergence_cycles_) frozen_ = true;
    }
    if (frozen_) return report(Status::diverging, "Ilc::end_cycle");  // learning frozen, v^ kept as it is
    const std::size_t learned = learn_end(len);                       // the learning window's samples, or all
    // k e(t + tau), in place in the error ring: ascending t reads t + tau >= t before writing t
    if (periodic_) {
      // e(t + tau) with wrap: the cycle rotated left by tau, in place, by three reversals
      const std::size_t tau = tau_ % len;  // tau may be from params set for a longer cycle
      const std::array<std::array<std::size_t, 2>, 3> spans{{{0, tau}, {tau, len}, {0, len}}};
      for (const auto& [a, b] : spans) reverse_errors(a, b);
      if (learning_taps_in_use() == 0) {
        for (std::size_t t = 0; t < len; ++t) err_.ref_from_oldest(t) = k_ * err_.from_oldest(t);
      } else {
        // sum_i shape[i] e(t + tau - i) = sum_i shape[i] e'(t - i) on the rotated cycle e', descending
        // (t - i is read before it is written); the cycle's last taps - 1 values kept for the wrap
        const std::size_t taps = learning_taps_in_use();
        std::array<T, LearningTaps> tail{};
        for (std::size_t j = 0; j + 1 < taps && j < len; ++j) tail[j] = err_.from_oldest(len - 1 - j);
        for (std::size_t t = len; t-- > 0;) {
          T acc{};
          for (std::size_t i = 0; i < taps; ++i)
            acc += shape(i) * (i <= t ? err_.from_oldest(t - i) : tail[(i - t - 1) % LearningTaps]);
          err_.ref_from_oldest(t) = k_ * acc;
        }
      }
    } else {
      const T e_end = err_.from_oldest(len - 1);  // at rest after a point-to-point move
      for (std::size_t t = 0; t < learned; ++t) {
        if (learning_taps_in_use() == 0) {
          const T e_ahead = t + tau_ < len ? err_.from_oldest(t + tau_) : e_end;
          err_.ref_from_oldest(t) = k_ * e_ahead;
        } else {  // every tap at or ahead of t (i <= tau): read before it is written
          T acc{};
          for (std::size_t i = 0; i < learning_taps_in_use(); ++i) {
            const std::size_t at = t + tau_ - i;
            acc += shape(i) * (at < len ? err_.from_oldest(at) : e_end);
          }
          err_.ref_from_oldest(t) = k_ * acc;
        }
      }
    }
    // the learning window: no update beyond it (before the band, which smooths the edge)
    for (std::size_t t = learned; t < len; ++t) err_.ref_from_oldest(t) = T{};
    filter_.apply([this](std::size_t i) -> T& { return err_.ref_from_oldest(i); }, len);
    for (std::size_t t = 0; t < len; ++t) out.ref_from_oldest(t) = from.from_oldest(t) + err_.from_oldest(t);
    const T hold = out.from_oldest(len - 1);  // a longer cycle later continues from here
    for (std::size_t t = len; t < N; ++t) out.ref_from_oldest(t) = hold;
    ++cycles_;
    return Status::ok;
  }

  std::array<RingBuffer<T, N>, background ? 2 : 1> vhat_{};  // ilc::Background: the second is the back buffer
  std::uint32_t active_{0};                                  // the v^ that step() reads (the interrupt's)
  RingBuffer<T, N> err_{};
  ZeroPhaseLowpass<T, FilterSections> filter_{};
  T k_{};
  std::size_t tau_{0};
  std::uint32_t window_{0};  ///< IlcParams::window_samples
  /// The samples of a cycle of len that learn: the window's, or all of them.
  [[nodiscard]] constexpr std::size_t learn_end(std::size_t len) const noexcept {
    return window_ != 0 && window_ < len ? window_ : len;
  }
  [[no_unique_address]] LearningFilter learning_{};
  /// The learning filter's taps in use; 0: eq. 4 (k e(t + tau)).
  [[nodiscard]] constexpr std::size_t learning_taps_in_use() const noexcept {
    if constexpr (LearningTaps > 1)
      return learning_.taps;
    else
      return 0;
  }
  [[nodiscard]] constexpr T shape(std::size_t i) const noexcept {
    if constexpr (LearningTaps > 1)
      return learning_.shape[i];
    else
      return (void)i, T{};
  }
  std::size_t t_{0};
  std::uint32_t len_{static_cast<std::uint32_t>(N)};       // this cycle's length
  std::uint32_t next_len_{static_cast<std::uint32_t>(N)};  // set_params' (main loop) for the next cycle
  std::uint32_t cycles_{0};
  std::uint32_t bad_samples_{0};
  static constexpr T kRatioInverse = from_double<T>(1.0 / divergence_ratio);
  T cycle_peak_{};                // ilc::InPlace: this cycle's peak |e| so far
  T last_peak_{}, least_peak_{};  // the divergence guard's peaks |e|
  std::size_t peak_len_{N};       // the cycle length they were taken over
  std::uint8_t divergence_cycles_{3}, growing_{0};
  bool armed_{false};  // the guard has a first peak
  bool periodic_{false};
  T out_{};
  bool ready_{false};
  bool frozen_{false};
  ParamDiagnostics diag_{};
  // ilc::Background hand-over: each word has one writer (I: interrupt, M: main loop), accessed
  // through detail::atomic_load/store (32-bit loads and stores only: lock-free on every Cortex-M
  // and compiler, detail/atomic_word.hpp) so that
  // the block stays copyable
  struct NoHandover {};
  struct Handover {
    std::uint32_t recording{1};                                 // I: this cycle's errors are being recorded
    std::uint32_t recorded{0};                                  // I: complete recorded cycles
    std::uint32_t adopted{0};                                   // I: updates switched to
    std::uint32_t published{0};                                 // M: updates finished
    std::uint32_t updating{0};                                  // M: an update is reading the record
    std::uint32_t updated_for{0};                               // M: the recorded count the last update used
    std::uint32_t recorded_len{static_cast<std::uint32_t>(N)};  // I: the recorded cycle's length
  };
  [[no_unique_address]] std::conditional_t<background, Handover, NoHandover> h_{};
  static std::uint32_t load(const std::uint32_t& w, std::memory_order o) noexcept {
    return detail::atomic_load(w, o);
  }
  static void store(std::uint32_t& w, std::uint32_t v, std::memory_order o) noexcept {
    detail::atomic_store(w, v, o);
  }
};

}  // namespace ptp
