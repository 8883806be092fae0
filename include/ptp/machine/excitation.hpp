// SPDX-License-Identifier: MIT
// ptp/machine/excitation.hpp — a test signal for measuring the machine's frequency response on the
// target: injected at the command (or added to the reference), amplitude-limited, stopped by a
// fault.
//
//   Excitation<T, excite::Prbs>          a maximal-length pseudo-random binary sequence, +-A,
//                                        each bit held hold samples: period (2^n - 1) hold;
//                                        a flat spectrum up to about 0.45 fs / hold
//   Excitation<T, excite::Multisine<L>>  one period of L samples, the harmonics of fs / L from
//                                        f_min to f_max with Schroeder's phases (a low crest
//                                        factor), scaled to a peak of exactly A
//   Excitation<T, excite::LogChirp<L>>   a sine whose frequency rises exponentially from f_min
//                                        to f_max over sweep_samples (equal time per octave)
//
// The signal is played `repeats` times (periods, sweeps), then the output is 0 and done() is
// true; repeats = 0 plays until stop(). |output| <= amplitude always (the tables are saturated to
// it when they are built). stop() silences it from the next sample on, as a fault must.
//
// Slow motion (motion_counts_per_s): friction sticks an axis that only dithers about one point, and
// its response at low frequencies is then the friction's, not the machine's. motion() is a constant
// step per sample for the reference, so the axis slides through the measurement; it stops with the
// excitation. Detrend the record linearly (design::Detrend::linear) before estimating the FRF.
//
// Integer state only in the interrupt: the PRBS is a Galois LFSR, the chirp a 32-bit phase
// accumulator whose increment grows by an exact 32 x 32 -> 64 product per sample, read from a
// sine table of L points with linear interpolation. The tables are computed by set_params (double
// math): thread level only. Interrupt: step(), stop(), reset(), the accessors, adopt().
#pragma once

#include "../version.hpp"  // first: stops a pre-C++20 build with one clear error

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <tuple>

#include "../axis/position.hpp"
#include "../core/coefficients.hpp"
#include "../core/params.hpp"
#include "../core/scalar.hpp"
#include "../core/status.hpp"
#include "../detail/cx_math.hpp"
#include "../detail/wide_int.hpp"

namespace ptp {

/// Parameters of Excitation (every signal reads the fields it names). Units: the output's (a
/// current command, or pos when it is added to the reference).
struct ExcitationParams {
  double amplitude{0.0};               ///< peak |output|
  double sample_rate_hz{1000.0};       ///< loop rate
  double f_min_hz{1.0};                ///< multisine: lowest line; chirp: start
  double f_max_hz{100.0};              ///< multisine: highest line; chirp: end (below fs / 2)
  std::uint32_t sweep_samples{10000};  ///< chirp: samples from f_min to f_max
  std::uint16_t prbs_order{10};        ///< PRBS: register bits n, period 2^n - 1 bits
  std::uint16_t prbs_hold_samples{1};  ///< PRBS: samples per bit
  std::uint32_t repeats{1};            ///< periods or sweeps to play; 0 = until stop()
  double motion_counts_per_s{0.0};     ///< the slow motion under the excitation; 0 = none

  [[nodiscard]] constexpr bool operator==(const ExcitationParams&) const noexcept = default;

  static constexpr const char* block = "Excitation";

  static constexpr const char* summary =
      "`ptp/machine/excitation.hpp`: the test signal of a frequency-response measurement (PRBS, multisine, "
      "chirp), on the target.";
  static constexpr auto fields() noexcept {
    using P = ExcitationParams;
    return std::tuple{
        field("amplitude", &P::amplitude, "cmd", "peak |output|; the output never exceeds it")
            .greater_than(0)
            .at_most(max_signal),
        field("sample_rate_hz", &P::sample_rate_hz, "Hz", "loop rate").greater_than(0).at_most(1e7),
        field("f_min_hz", &P::f_min_hz, "Hz", "multisine: lowest line; chirp: start frequency")
            .greater_than(0)
            .at_most(1e7),
        field("f_max_hz", &P::f_max_hz, "Hz", "multisine: highest line; chirp: end, below fs / 2")
            .greater_than(0)
            .at_most(1e7),
        field("sweep_samples", &P::sweep_samples, "samples", "chirp: samples from f_min to f_max")
            .at_least(2),
        field("prbs_order", &P::prbs_order, "bits", "PRBS: register length n (period 2^n - 1 bits)")
            .at_least(2)
            .at_most(24),
        field("prbs_hold_samples", &P::prbs_hold_samples, "samples", "PRBS: samples per bit").at_least(1),
        field("repeats", &P::repeats, "", "periods (sweeps) to play, then 0; 0 = until stop()"),
        field("motion_counts_per_s", &P::motion_counts_per_s, "counts/s",
              "slow motion under the excitation (motion()); 0 = none")
            .at_least(-1e9)
            .at_most(1e9)};
  }
  [[nodiscard]] constexpr ErrorInfo check() const noexcept { return check_fields(*this); }
  [[nodiscard]] constexpr Status validate() const noexcept { return check().status; }
};

namespace excite {
/// A maximal-length binary sequence of prbs_order bits, each held prbs_hold_samples.
struct Prbs {};
/// One period of L samples: the harmonics of fs / L in [f_min, f_max], Schroeder's phases.
template <std::size_t L>
struct Multisine {
  static_assert(L >= 4 && L <= 65535, "ptp::excite::Multisine: a period of 4 to 65535 samples");
};
/// An exponential sweep read from a sine table of L points (a power of two, linear interpolation).
template <std::size_t L = 256>
struct LogChirp {
  static_assert(L >= 16 && L <= 65536 && (L & (L - 1)) == 0,
                "ptp::excite::LogChirp: the sine table's size L is a power of two in [16, 65536]");
};
}  // namespace excite

namespace detail {
/// Feedback masks of maximal-length Galois LFSRs (taps of primitive trinomials and pentanomials),
/// orders 2..24; tests/test_excitation.cpp checks that each period is 2^n - 1.
inline constexpr std::array<std::uint32_t, 25> lfsr_masks{
    0,       0,       0x3,     0x6,      0xC,      0x14,     0x30,    0x60,   0xB8,
    0x110,   0x240,   0x500,   0xE08,    0x1C80,   0x3802,   0x6000,  0xD008, 0x12000,
    0x20400, 0x72000, 0x90000, 0x140000, 0x300000, 0x420000, 0xE10000};
/// f / 65536 in T for f in [0, 65536): the interpolation weight, without a division.
template <Scalar T>
[[nodiscard]] constexpr T q16_fraction(std::uint32_t f) noexcept {
  if constexpr (scalar_traits<T>::is_fixed) {
    using R = typename T::storage_type;
    constexpr int F = T::frac_bits;
    if constexpr (F >= 16)
      return T::from_raw(static_cast<R>(f << (F - 16)));
    else
      return T::from_raw(static_cast<R>(f >> (16 - F)));
  } else {
    return static_cast<T>(f) * static_cast<T>(1.0 / 65536.0);
  }
}
/// ln x for x > 1 (a chirp's frequency ratio), also at compile time: x = m 2^e with m in [1, 2),
/// ln m = 2 atanh((m - 1) / (m + 1)) by its series.
constexpr double excite_log(double x) noexcept {
  if (!std::is_constant_evaluated()) return std::log(x);
  int e = 0;
  while (x >= 2.0) x *= 0.5, ++e;
  const double z = (x - 1.0) / (x + 1.0), z2 = z * z;
  double term = z, sum = 0.0;
  for (int i = 1; i < 60; i += 2) {
    sum += term / static_cast<double>(i);
    term *= z2;
  }
  return 2.0 * sum + static_cast<double>(e) * 0.693147180559945309417232121458176568;
}
/// e^x - 1 for 0 < x < ln 2 (a chirp's growth per sample), without the cancellation of
/// exp(x) - 1 near 0, also at compile time: its series.
constexpr double excite_expm1(double x) noexcept {
  if (!std::is_constant_evaluated()) return std::expm1(x);
  double term = x, sum = 0.0;
  for (int i = 2; i < 40; ++i) {
    sum += term;
    term *= x / static_cast<double>(i);
  }
  return sum;
}
/// The table's entries within +-a: a rounding cannot take the output past the amplitude.
template <Scalar T, std::size_t N>
constexpr void saturate_table(std::array<T, N>& t, T a) noexcept {
  for (T& v : t) v = saturate(v, a);
}
/// What every signal shares: the coefficients' hand-over, the repeats, stop(), the diagnostics.
/// Derived: the signal's Excitation, with reset() (its own state, then restart()).
template <class Derived, Scalar T, class V>
class ExcitationCommon {
 public:
  using Params = ExcitationParams;
  using Values = V;
  using Coefficients = CoefficientSet<Values>;

  [[nodiscard]] constexpr bool ready() const noexcept { return ready_; }
  [[nodiscard]] constexpr ErrorInfo last_error() const noexcept { return diag_.last_error(); }
  /// This signal's coefficients, for a live block's adopt() (not valid until set_params succeeded).
  [[nodiscard]] constexpr Coefficients coefficients() const noexcept { return detail::stamp(k_, ready_); }
  /// Switch to `c` between two samples, O(size of the set); the new signal starts from its
  /// beginning. Status::not_ready for a set no configured block produced (nothing changes).
  constexpr Status adopt(const Coefficients& c) noexcept {
    const Status s = detail::adopt_values(k_, ready_, c, "Excitation::adopt");
    if (is_ok(s)) static_cast<Derived&>(*this).reset();
    return s;
  }
  /// Silence from the next sample on (a fault). Interrupt.
  constexpr void stop() noexcept { stopped_ = true; }
  /// Stopped or played out: the output is 0.
  [[nodiscard]] constexpr bool done() const noexcept { return stopped_; }
  [[nodiscard]] constexpr T output() const noexcept { return out_; }
  /// The slow motion's step for this sample, to add to the reference (`ref = ref + ex.motion()`):
  /// motion_counts_per_s / sample_rate_hz in counts with a 32-bit fraction, exact in integers. Zero
  /// once done(): a stop() halts the motion with the excitation. Interrupt.
  [[nodiscard]] constexpr Displacement motion() const noexcept {
    return ready_ && !stopped_ ? Displacement::from_raw(k_.motion) : Displacement{};
  }

 protected:
  /// set_params' checks that every signal makes.
  [[nodiscard]] static constexpr ErrorInfo check_common(const Params& p) noexcept {
    ErrorInfo e = p.check();
    if (is_ok(e.status))
      e = check_representable<T, Params>(std::array<Converted, 1>{{{"amplitude", p.amplitude}}});
    // a motion step of 2^30 counts per sample or more is no slow motion (and would near the wrap)
    if (is_ok(e.status) && !((p.motion_counts_per_s < 0.0 ? -p.motion_counts_per_s : p.motion_counts_per_s) <
                             1073741824.0 * p.sample_rate_hz))
      e = field_error<Params>(Status::inconsistent, "motion_counts_per_s");
    return e;
  }
  /// set_params' common values: the motion step in 2^-32 counts.
  static constexpr void take_common(const Params& p, Values& k) noexcept {
    k.motion = Displacement::from_double(p.motion_counts_per_s / p.sample_rate_hz).raw();
  }
  /// The end of a successful set_params: ready, and the signal from its beginning.
  constexpr Status accept(Status s) noexcept {
    ready_ = true;
    diag_.accept();
    static_cast<Derived&>(*this).reset();
    return s;
  }
  constexpr void restart() noexcept {
    played_ = 0;
    stopped_ = false;
    out_ = T{};
  }
  /// True when this sample is silent (unconfigured or stopped); the output is then 0.
  [[nodiscard]] constexpr bool silent() noexcept {
    if (!ready_ || stopped_) [[unlikely]] {
      out_ = T{};
      return true;
    }
    return false;
  }
  /// At the start of a period: true when the repeats are played (then stopped and silent).
  [[nodiscard]] constexpr bool played_out() noexcept {
    if (k_.repeats != 0 && played_ >= k_.repeats) [[unlikely]] {
      stopped_ = true;
      out_ = T{};
      return true;
    }
    return false;
  }

  // the per-sample state first: the M0+'s byte and word loads reach it with their short offsets
  bool stopped_{false}, ready_{false};
  std::uint32_t played_{0};
  T out_{};
  Values k_{};
  ParamDiagnostics diag_{};
};

template <Scalar T>
struct PrbsValues {
  T amplitude{};
  std::uint32_t mask{0}, start{1}, period{1};  ///< feedback mask, first state, bits per period
  std::uint32_t repeats{0};
  std::uint16_t hold{1};
  std::int64_t motion{0};  ///< the slow motion per sample, 2^-32 counts
};
template <Scalar T, std::size_t L>
struct MultisineValues {
  std::array<T, L> table{};
  std::uint32_t repeats{0};
  std::uint16_t first{0}, lines{0};  ///< the harmonics k f_s / L excited: first .. first + lines - 1
  std::int64_t motion{0};            ///< the slow motion per sample, 2^-32 counts
};
template <Scalar T, std::size_t L>
struct LogChirpValues {
  std::array<T, L + 1> sine{};  ///< amplitude sin(2 pi i / L), the last entry the first again
  std::uint32_t inc0{0};        ///< phase increment at f_min, 2^32 per turn
  std::uint32_t growth{0};      ///< (r - 1) 2^32: inc += inc growth / 2^32 per sample
  std::uint32_t sweep{2}, repeats{0};
  std::int64_t motion{0};  ///< the slow motion per sample, 2^-32 counts
};
}  // namespace detail

template <Scalar T, class Signal>
class Excitation;

/// The PRBS: +-amplitude from the LFSR's output bit.
template <Scalar T>
class Excitation<T, excite::Prbs>
    : public detail::ExcitationCommon<Excitation<T, excite::Prbs>, T, detail::PrbsValues<T>> {
  using Base = detail::ExcitationCommon<Excitation, T, detail::PrbsValues<T>>;

 public:
  using typename Base::Params;
  Excitation() = default;
  /// Thread level only. Restarts the sequence.
  constexpr Status set_params(const Params& p) noexcept {
    const ErrorInfo e = Base::check_common(p);
    if (is_error(e.status)) return this->diag_.reject(e);
    this->k_.amplitude = from_double<T>(p.amplitude);
    this->k_.mask = detail::lfsr_masks[p.prbs_order];
    this->k_.start = 1;
    this->k_.period = (std::uint32_t{1} << p.prbs_order) - 1u;
    this->k_.repeats = p.repeats;
    this->k_.hold = p.prbs_hold_samples;
    Base::take_common(p, this->k_);
    return this->accept(e.status);
  }
  /// From the start of the sequence; a stop() is undone.
  constexpr void reset() noexcept {
    state_ = this->k_.start;
    held_ = 0;
    bit_ = 0;
    this->restart();
  }

  /// The next sample's excitation. Interrupt: a shift, a compare, no multiply.
  [[nodiscard]] T step() noexcept {
    if (this->silent()) return T{};
    if (held_ == 0) {
      if (bit_ == 0 && this->played_out()) return T{};
      const std::uint32_t lsb = state_ & 1u;
      state_ >>= 1;
      if (lsb != 0) state_ ^= this->k_.mask;
      this->out_ = lsb != 0 ? this->k_.amplitude : -this->k_.amplitude;
      if (++bit_ == this->k_.period) {
        bit_ = 0;
        ++this->played_;
      }
    }
    if (++held_ == this->k_.hold) held_ = 0;
    return this->out_;
  }
  /// Samples in one period of the sequence.
  [[nodiscard]] constexpr std::uint64_t period_samples() const noexcept {
    return std::uint64_t{this->k_.period} * this->k_.hold;
  }

 private:
  std::uint32_t state_{1}, bit_{0};
  std::uint16_t held_{0};
};

/// The multisine: one period of L samples, computed by set_params.
template <Scalar T, std::size_t L>
class Excitation<T, excite::Multisine<L>>
    : public detail::ExcitationCommon<Excitation<T, excite::Multisine<L>>, T, detail::MultisineValues<T, L>> {
  using Base = detail::ExcitationCommon<Excitation, T, detail::MultisineValues<T, L>>;

 public:
  using typename Base::Params;
  Excitation() = default;
  /// Thread level only: 2 L x lines cosines in double. `inconsistent` when no harmonic of fs / L
  /// lies in [f_min, f_max] or f_max is not below fs / 2. Restarts the period.
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = Base::check_common(p);
    if (is_ok(e.status) && !(p.f_max_hz < 0.5 * p.sample_rate_hz && p.f_min_hz <= p.f_max_hz))
      e = field_error<Params>(Status::inconsistent, "f_max_hz");
    const double df = p.sample_rate_hz / static_cast<double>(L);
    // the harmonics k df in [f_min, f_max] (a hair of tolerance for a boundary on a line)
    const double q0 = p.f_min_hz / df - 1e-9, q1 = p.f_max_hz / df + 1e-9;
    const std::size_t k1 = q1 < static_cast<double>(L) ? static_cast<std::size_t>(q1) : L;
    std::size_t k0 = q0 < static_cast<double>(L) ? static_cast<std::size_t>(q0) : L;
    if (static_cast<double>(k0) < q0) ++k0;
    if (is_ok(e.status) && (k0 > k1 || k0 == 0)) e = field_error<Params>(Status::inconsistent, "f_min_hz");
    if (is_error(e.status)) return this->diag_.reject(e);
    const double nk = static_cast<double>(k1 - k0 + 1);
    const auto at = [&](std::size_t n) {  // the unscaled sum at sample n
      double s = 0.0;
      for (std::size_t k = k0; k <= k1; ++k) {
        const double i = static_cast<double>(k - k0 + 1);
        const double schroeder = -std::numbers::pi * i * (i - 1.0) / nk;  // a low crest factor
        s += cx::cos(2.0 * std::numbers::pi * static_cast<double>(k * n % L) / static_cast<double>(L) +
                     schroeder);
      }
      return s;
    };
    double peak = 0.0;  // two passes: no table of L doubles on the stack
    for (std::size_t n = 0; n < L; ++n) {
      const double m = cx::fabs(at(n));
      peak = m > peak ? m : peak;
    }
    for (std::size_t n = 0; n < L; ++n) this->k_.table[n] = from_double<T>(p.amplitude * at(n) / peak);
    detail::saturate_table(this->k_.table, from_double<T>(p.amplitude));
    this->k_.repeats = p.repeats;
    this->k_.first = static_cast<std::uint16_t>(k0);
    this->k_.lines = static_cast<std::uint16_t>(k1 - k0 + 1);
    Base::take_common(p, this->k_);
    return this->accept(e.status);
  }
  /// From the start of the period; a stop() is undone.
  constexpr void reset() noexcept {
    n_ = 0;
    this->restart();
  }

  /// The next sample's excitation: a table read.
  [[nodiscard]] T step() noexcept {
    if (this->silent() || (n_ == 0 && this->played_out())) return T{};
    this->out_ = this->k_.table[n_];
    if (++n_ == L) {
      n_ = 0;
      ++this->played_;
    }
    return this->out_;
  }
  [[nodiscard]] static constexpr std::uint64_t period_samples() noexcept { return L; }
  /// The harmonics k f_s / L it excites: lines() of them, from first_line().
  [[nodiscard]] constexpr std::uint16_t lines() const noexcept { return this->k_.lines; }
  [[nodiscard]] constexpr std::uint16_t first_line() const noexcept { return this->k_.first; }

 private:
  std::size_t n_{0};
};

/// The logarithmic chirp: phase increment inc(k+1) = inc(k) r, r = (f_max / f_min)^(1 / sweep).
template <Scalar T, std::size_t L>
class Excitation<T, excite::LogChirp<L>>
    : public detail::ExcitationCommon<Excitation<T, excite::LogChirp<L>>, T, detail::LogChirpValues<T, L>> {
  using Base = detail::ExcitationCommon<Excitation, T, detail::LogChirpValues<T, L>>;

 public:
  using typename Base::Params;
  Excitation() = default;
  /// Thread level only. `inconsistent` unless f_min < f_max < fs / 2, the growth r - 1 per sample
  /// is below 1 (less than an octave per sample) and f_min is at least one phase unit per sample.
  /// Restarts the sweep.
  constexpr Status set_params(const Params& p) noexcept {
    ErrorInfo e = Base::check_common(p);
    if (is_ok(e.status) && !(p.f_min_hz < p.f_max_hz && p.f_max_hz < 0.5 * p.sample_rate_hz))
      e = field_error<Params>(Status::inconsistent, "f_max_hz");
    const double turn = 4294967296.0;  // 2^32
    const double r1 = detail::excite_expm1(detail::excite_log(p.f_max_hz / p.f_min_hz) /
                                           static_cast<double>(p.sweep_samples));  // r - 1, small
    const double inc0 = p.f_min_hz / p.sample_rate_hz * turn;
    if (is_ok(e.status) && !(r1 * turn < turn - 1.0 && inc0 >= 1.0))
      e = field_error<Params>(Status::inconsistent, "sweep_samples");
    if (is_error(e.status)) return this->diag_.reject(e);
    for (std::size_t i = 0; i <= L; ++i)
      this->k_.sine[i] =
          from_double<T>(p.amplitude * cx::sin(2.0 * std::numbers::pi * static_cast<double>(i % L) /
                                               static_cast<double>(L)));
    detail::saturate_table(this->k_.sine, from_double<T>(p.amplitude));
    // both positive and below 2^32: + 0.5 rounds to nearest
    this->k_.inc0 = static_cast<std::uint32_t>(inc0 + 0.5);         // NOLINT(bugprone-incorrect-roundings)
    this->k_.growth = static_cast<std::uint32_t>(r1 * turn + 0.5);  // NOLINT(bugprone-incorrect-roundings)
    this->k_.sweep = p.sweep_samples;
    this->k_.repeats = p.repeats;
    Base::take_common(p, this->k_);
    return this->accept(e.status);
  }
  /// From the start of the sweep; a stop() is undone.
  constexpr void reset() noexcept {
    phase_ = 0;
    inc_ = this->k_.inc0;
    inc_frac_ = 0;
    n_ = 0;
    this->restart();
  }

  /// The next sample's excitation: a table read with interpolation, then the phase advances.
  [[nodiscard]] T step() noexcept {
    if (this->silent() || (n_ == 0 && this->played_out())) return T{};
    constexpr int index_bits = std::countr_zero(L);
    const std::uint32_t i = phase_ >> (32 - index_bits);
    const std::uint32_t f = (phase_ << index_bits) >> 16;  // the position between i and i + 1, Q16
    const T y0 = this->k_.sine[i], y1 = this->k_.sine[i + 1];
    this->out_ = y0 + (y1 - y0) * detail::q16_fraction<T>(f);  // within +-amplitude: between two entries
    phase_ += inc_;                                            // modulo 2^32: one turn
    // inc *= r exactly: inc + inc (r - 1), the product's low word carried in inc_frac_
    const std::uint64_t d = detail::mul_u32(inc_, this->k_.growth);
    const std::uint32_t lo = static_cast<std::uint32_t>(d);
    inc_frac_ += lo;
    inc_ += static_cast<std::uint32_t>(d >> 32) + (inc_frac_ < lo ? 1u : 0u);
    if (++n_ == this->k_.sweep) {  // the sweep starts again at f_min
      n_ = 0;
      ++this->played_;
      phase_ = 0;
      inc_ = this->k_.inc0;
      inc_frac_ = 0;
    }
    return this->out_;
  }
  [[nodiscard]] constexpr std::uint64_t period_samples() const noexcept { return this->k_.sweep; }
  /// The phase increment now, 2^32 per turn: the instantaneous frequency is inc f_s / 2^32.
  [[nodiscard]] constexpr std::uint32_t phase_increment() const noexcept { return inc_; }

 private:
  std::uint32_t phase_{0}, inc_{0}, inc_frac_{0}, n_{0};
};

}  // namespace ptp
