// SPDX-License-Identifier: MIT
// The timed kernels: every ptp block's step, the composed controllers, and the hand-written
// peers an MCU engineer would write instead — defined once here and run by both the firmware
// counts (examples/firmware/probes/block_probe.cpp: exact instructions per step on the emulated cores)
// and the host benchmark (bench/bench_blocks.cpp). The list below names them; kernel `k_<name>`
// belongs to its line `<name>`.
//
// The kernel list, one `//@ probe,size,label` line each (CMake and the tools read these lines): it
// drives the firmware images (block_probe.cpp: a size image and a count image each, measured
// against the empty kernel `none`), the instruction tables, the budgets (bench/budgets.csv,
// tools/set_budgets.py), the host benchmark and tools/firmware_sizes.py (the lines with size =
// yes). Adding a kernel: its k_<probe> below and a line here, in the order of the tables.
//@ probe,size,label
//@ p,yes,PControl
//@ p_loop,no,PControl in a PositionLoop (the error from integer positions)
//@ smc,yes,SlidingMode
//@ fir,yes,Fir<3,4> (7 taps) + queue push
//@ fir_q15,no,Fir<3,4> in Q15 + queue push
//@ fir_q15_narrow,no,Fir<3,4> in Q15 with FirSum::narrow + queue push
//@ fir_10_8,no,Fir<10,8> (18 taps)
//@ fir_16_16,no,Fir<16,16> (32 taps)
//@ fir_32_32,no,Fir<32,32> (64 taps)
//@ fir_inc,yes,FirIncrement<10,8> + queue
//@ ripple,yes,RippleFeedforward<64> + queue
//@ friction,yes,FrictionFeedforward + queue
//@ ilc,yes,Ilc<160> (end_cycle in the last step of each cycle)
//@ ilc_1000,no,Ilc<1000> (end_cycle in the last step of each cycle)
//@ nct_64,no,NctTable<64>
//@ nct,yes,NctTable<256>
//@ nct_1024,no,NctTable<1024>
//@ pi,yes,PiFreeze
//@ notch,yes,ConditionalNotch
//@ pid,no,PidAntiWindup (the PI-D baseline of paper 2)
//@ jump_gate,no,JumpGate on the reference rate
//@ guard,no,SensorGuard: a reading checked (jump and travel)
//@ position_rate,no,PositionRate: the velocity from two counts
//@ cm_nctf,yes,CM-NCTF step (NCT 256 + PI + notch)
//@ cm_nctf_loop,yes,the same CM-NCTF in a PositionLoop (rate from the queue)
//@ adopt_cm_nctf,no,adopt() of that loop's whole set (NCT 256 + PI + notch)
//@ pfirsmc_paper,no,P + Fir<3,4> + SMC (paper)
//@ pfirsmc_ours,no,P + FirIncrement<10,8> + tail + SMC (ours)
//@ adopt_ours,no,adopt() of that loop's whole set (a retune)
//@ adopt_p,no,adopt(): PControl
//@ adopt_smc,no,adopt(): SlidingMode
//@ adopt_fir,no,adopt(): Fir<3,4>
//@ adopt_fir_inc,no,adopt(): FirIncrement<10,8>
//@ adopt_tail,no,adopt(): OnePoleTail
//@ adopt_friction,no,adopt(): FrictionFeedforward
//@ adopt_ripple,no,adopt(): RippleFeedforward<64>
//@ adopt_ilc,no,adopt(): Ilc<160>
//@ adopt_nct,no,adopt(): NctTable<256>
//@ adopt_pi,no,adopt(): PiFreeze
//@ adopt_notch,no,adopt(): ConditionalNotch (off)
//@ adopt_pid,no,adopt(): PidAntiWindup
//@ adopt_jump_gate,no,adopt(): JumpGate
//@ adopt_guard,no,adopt(): SensorGuard
//@ adopt_position_rate,no,adopt(): PositionRate
//@ adopt_nctf,no,adopt(): NctfController<256> (NCT + PI + notch)
//@ hand_fir,no,peer: hand-written 7-tap FIR (shift delay line, unrolled)
//@ hand_fir_q15,no,peer: hand-written 7-tap Q15 FIR (int32 accumulator)
//@ gen_poly5,yes,PathGenerator: Poly5Move (1 m, 1 nm counts)
//@ gen_limited,yes,PathGenerator: LimitedMove (jerk-limited, 1 m)
//@ gen_sequence,no,PathGenerator: MoveSequence (two overlapping moves)
//@ excite_prbs,no,Excitation: PRBS (10 bits, each held 2 samples)
//@ excite_multisine,no,Excitation: Multisine<64> (24 lines, 20-400 Hz at 1 kHz)
//@ excite_chirp,yes,Excitation: LogChirp<256> (20-400 Hz in 2 s)
//@ gen_sine,yes,PeriodicGenerator: Sine (0.25 m)
//@ gen_triangle,no,PeriodicGenerator: Triangle (0.25 m)
//
// A kernel is configured once by setup() (not timed) and then stepped on the recorded
// closed-loop samples of bench/recorded_inputs.hpp, converted to its scalar type at compile
// time (no conversion in the timed step). regime() names the branch the last step took, so a
// report can say which regime gives the worst step.
//
//   template <class T> struct k_name {
//     using Scalar = ...;                      // T, or a fixed type (the Q15 kernels)
//     using Input = In1<Scalar> or In2<Scalar>; // paper 1 or paper 2 samples
//     static constexpr double input_scale;     // recorded value * scale -> the kernel's input
//     static constexpr unsigned passes;        // times the recorded samples are stepped
//     static constexpr std::array<const char*, R> regimes;
//     ptp::Status setup();  Scalar step(const Input&);  unsigned regime() const;
//   };
#pragma once

// A kernel's step stands for the body of the control interrupt (a push, a loop's step): it is
// inlined into the measured call as that body is into the handler, so the compiler's view of a
// wrapper with one caller does not decide the figure.
#define PTP_KERNEL_STEP [[gnu::always_inline]]

#include <ptp/axis/path_generator.hpp>
#include <ptp/axis/periodic_generator.hpp>
#include <ptp/axis/position.hpp>
#include <ptp/axis/position_rate.hpp>
#include <ptp/core/compile_time.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/machine/excitation.hpp>
#include <ptp/machine/sensor_guard.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/friction_feedforward.hpp>
#include <ptp/paper1/ilc.hpp>
#include <ptp/paper1/one_pole_tail.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/ripple_feedforward.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/paper2/conditional_notch.hpp>
#include <ptp/paper2/jump_gate.hpp>
#include <ptp/paper2/nct_table.hpp>
#include <ptp/paper2/nctf_controller.hpp>
#include <ptp/paper2/pi_freeze.hpp>
#include <ptp/paper2/pid_anti_windup.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "recorded_inputs.hpp"

namespace ptp_bench {

namespace rec = recorded;

/// Paper 1 samples: the reference `Future` samples ahead (what the generator pushes, an absolute
/// position), the encoder's reading (a whole count) and the error e = x_r - x in the kernel's
/// unit (what a block on its own gets from the loop).
template <class T>
struct In1 {
  ptp::Position ref_ahead{};
  std::int32_t x{};
  T e{};
};
/// Paper 2 samples: the reference and the laser's reading in its counts, and what the CM-NCTF
/// that ran them got (the error in um, the reference rate and the velocity in um/ms) and its inner
/// signals: the PI input u_p and the PI output u (the notch's input).
template <class T>
struct In2 {
  ptp::Position ref{};
  std::int32_t x{};
  T e{}, ref_rate{}, v{}, up{}, u{};
};

inline constexpr std::size_t p1_samples = rec::p1_ref.size();
inline constexpr std::size_t p2_samples = rec::p2_ref_counts.size();

template <class T>
constexpr std::array<In1<T>, p1_samples> p1_inputs(double scale) {
  std::array<In1<T>, p1_samples> a{};
  for (std::size_t k = 0; k < p1_samples; ++k)
    a[k] = {ptp::Position::from_double(rec::p1_ref_ahead[k]), static_cast<std::int32_t>(rec::p1_x[k]),
            ptp::from_double<T>((rec::p1_ref[k] - rec::p1_x[k]) * scale)};
  return a;
}
template <class T>
constexpr std::array<In2<T>, p2_samples> p2_inputs(double scale) {
  std::array<In2<T>, p2_samples> a{};
  for (std::size_t k = 0; k < p2_samples; ++k)
    a[k] = {
        ptp::Position::from_double(rec::p2_ref_counts[k]), static_cast<std::int32_t>(rec::p2_x_counts[k]),
        ptp::from_double<T>(rec::p2_e[k] * scale),         ptp::from_double<T>(rec::p2_ref_rate[k] * scale),
        ptp::from_double<T>(rec::p2_v[k] * scale),         ptp::from_double<T>(rec::p2_up[k] * scale),
        ptp::from_double<T>(rec::p2_u[k] * scale)};
  return a;
}
/// The recorded samples of a kernel, in its own type.
template <class K>
constexpr auto inputs() {
  using S = typename K::Scalar;
  if constexpr (std::is_same_v<typename K::Input, In1<S>>)
    return p1_inputs<S>(K::input_scale);
  else
    return p2_inputs<S>(K::input_scale);
}

// --- shared parameter sets -------------------------------------------------------------------
/// 200 1/s in command units per count (paper 1).
inline constexpr ptp::PControlParams p1_p{.kp = 3.2768};
inline constexpr ptp::SlidingModeParams p1_smc{.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0};
/// Thresholds of the regime queries, in the kernel's type at compile time (no run-time
/// conversion, which costs thousands of instructions in soft-float).
template <class T>
inline constexpr T smc_delta = ptp::from_double<T>(p1_smc.delta);
template <class T>
inline constexpr T pi_limit = ptp::from_double<T>(rec::p2_pi.output_limit);
/// The paper's FIR (n1 = 3, n2 = 4) of its Table 3.
inline constexpr std::array<double, 7> paper_w{-1.4118, 3.8596, -5.5755, -0.146, -2.0807, -0.8289, 6.1833};
/// Weights for the long FIRs: alternating, decaying, the last one making sum w = 0 (eq. 16; the
/// count does not depend on their values, but for Q15 their coefficients on the increments stay
/// within the narrow register's sum |c| < 2).
template <std::size_t Taps>
constexpr ptp::FirParams<Taps> synthetic_fir() {
  ptp::FirParams<Taps> p{};
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < Taps; ++i)
    sum += p.w[i] = (i % 2 ? -0.25 : 0.25) / static_cast<double>(i + 1);
  p.w[Taps - 1] = -sum;
  return p;
}
/// The recorded CM-NCTF design resampled to M points (the same curve on another grid).
template <std::size_t M>
constexpr ptp::NctTableParams<M> p2_nct() {
  constexpr std::size_t R = rec::p2_nct_rate.size();
  ptp::NctTableParams<M> p;
  p.spacing = rec::p2_nct_spacing * static_cast<double>(R - 1) / static_cast<double>(M - 1);
  p.alpha = rec::p2_nct_alpha;
  for (std::size_t i = 0; i < M; ++i) {
    const double u = static_cast<double>(i) * static_cast<double>(R - 1) / static_cast<double>(M - 1);
    const auto j = static_cast<std::size_t>(u);
    p.rate[i] = j + 1 < R ? rec::p2_nct_rate[j] +
                                (rec::p2_nct_rate[j + 1] - rec::p2_nct_rate[j]) * (u - static_cast<double>(j))
                          : rec::p2_nct_rate[R - 1];
  }
  return p;
}
constexpr ptp::NctfControllerParams<256> p2_nctf() {
  ptp::NctfControllerParams<256> p;
  p.nct = p2_nct<256>();
  p.pi = rec::p2_pi;
  p.notch = rec::p2_notch;
  p.use_notch = true;
  return p;
}

/// Block b configured from Params(): at compile time in the traced count images (PTP_COUNT: the
/// trace logs every instruction, and on the M0+ the soft-double conversion of a 1024-point table
/// was 96 % of the run), at run time elsewhere (the size images keep set_params' code).
template <auto Params, class B>
ptp::Status configure_block(B& b) {
#if defined(PTP_COUNT)
  static constexpr B kConfigured = ptp::make_configured<B>(Params());
  b = kConfigured;
  return ptp::Status::ok;
#else
  return b.set_params(Params());
#endif
}

/// What every kernel shares: its scalar and input type, no input scaling, one pass, no branches
/// worth naming (a kernel with regimes declares its own `regimes` and `regime()`).
template <class S, template <class> class In>
struct Kernel {
  using Scalar = S;
  using Input = In<S>;
  static constexpr double input_scale = 1.0;
  static constexpr unsigned passes = 1;
  static constexpr std::array<const char*, 1> regimes{"-"};
  [[nodiscard]] unsigned regime() const { return 0; }
};

// --- the empty reference ---------------------------------------------------------------------
/// The same call with no work: its count is subtracted from every kernel's.
template <class T>
struct k_none : Kernel<T, In1> {
  ptp::Status setup() { return ptp::Status::ok; }
  PTP_KERNEL_STEP T step(const In1<T>& in) { return in.e; }
};

// --- paper 1 blocks --------------------------------------------------------------------------
template <class T>
struct k_p : Kernel<T, In1> {
  ptp::PControl<T> b;
  ptp::Status setup() { return b.set_params(p1_p); }
  PTP_KERNEL_STEP T step(const In1<T>& in) { return b.step(in.e); }
};

/// The same P in a PositionLoop: the error e = x_r - x formed from the absolute positions (the
/// reference pushed, the encoder's count), exactly in integers, then converted: against k_p,
/// what the integer error costs per step.
template <class T>
struct k_p_loop : Kernel<T, In1> {
  using Q = ptp::LookaheadQueue<T, 1, 0>;
  ptp::PositionLoop<T, Q, ptp::PControl<T>> b;
  Q q;
  ptp::Status setup() { return b.template block<0>().set_params(p1_p); }
  PTP_KERNEL_STEP T step(const In1<T>& in) {
    (void)q.push(in.ref_ahead);
    return b.step(q, ptp::Position::from_counts(in.x));
  }
};

template <class T>
struct k_smc : Kernel<T, In1> {
  static constexpr std::array<const char*, 2> regimes{"in the layer", "saturated"};
  ptp::SlidingMode<T> b;
  ptp::Status setup() { return b.set_params(p1_smc); }
  PTP_KERNEL_STEP T step(const In1<T>& in) { return b.step(in.e); }
  [[nodiscard]] unsigned regime() const { return ptp::abs(b.surface()) >= smc_delta<T> ? 1u : 0u; }
};

/// The FIR kernels' check on the target itself (probes/block_verify.cpp runs verify() after the counts, and
/// count.cmake fails on a mismatch): Fir<S, N1, N2> and its LookaheadQueue against a plain loop
/// over a shift delay line of the queue's increments, on a stimulus of pseudo-random increments
/// with the extremes mixed in, for weights w. Fixed point: an int64 sum of raw products, rounded
/// ties toward +inf and saturated (fixed.hpp's rule); floating point: the products summed in tap
/// order. Returns the number of outputs that differ. It reaches the code a core selects for itself
/// (the dual-MAC SMLAD path on ARMv7E-M and ARMv8-M mainline) that the host tests cannot run.
template <class S, std::size_t N1, std::size_t N2, ptp::FirSum Sum = ptp::FirSum::by_weights>
unsigned fir_mismatches(const ptp::FirParams<N1 + N2>& w) {
  constexpr std::size_t n = N1 + N2 - 1;  // taps on the increments
  ptp::Fir<S, N1, N2, Sum> f;
  ptp::LookaheadQueue<S, N1, N2> q;
  if (ptp::is_error(f.set_params(w))) return 1;
  std::array<S, n> line{};
  std::uint32_t seed = 12345u;
  ptp::Position x{};
  unsigned bad = 0;
  for (unsigned k = 0; k < 600; ++k) {
    seed = seed * 1664525u + 1013904223u;
    std::int64_t d = 0;  // the increment, Q32.32 counts
    if constexpr (ptp::scalar_traits<S>::is_fixed) {
      using R = typename S::storage_type;
      const unsigned pick = (seed >> 8) % 8u;  // 1 in 4 an extreme: min() (-max() once queued), max()
      R r = static_cast<R>(static_cast<std::int32_t>(seed) >> (32 - 8 * static_cast<int>(sizeof(R))));
      if (pick == 0) r = std::numeric_limits<R>::min();
      if (pick == 1) r = std::numeric_limits<R>::max();
      d = static_cast<std::int64_t>(r) * (std::int64_t{1} << (32 - S::frac_bits));
    } else {
      d = static_cast<std::int64_t>(static_cast<std::int32_t>(seed >> 8) - 8388608) * (std::int64_t{1} << 20);
    }
    x = x + ptp::Displacement::from_raw(d);
    (void)q.push(x);
    const S got = f.step(q);
    const S din = q.increment(static_cast<int>(N2));  // what the queue stores
    for (std::size_t i = 0; i + 1 < n; ++i) line[i] = line[i + 1];
    line[n - 1] = din;
    S want{};
    if constexpr (ptp::scalar_traits<S>::is_fixed) {
      using R = typename S::storage_type;
      std::int64_t acc = 0;
      for (std::size_t i = 0; i < n; ++i)
        acc += std::int64_t{f.increment_weights()[i].raw()} * std::int64_t{line[i].raw()};
      acc = (acc + (std::int64_t{1} << (S::frac_bits - 1))) >> S::frac_bits;
      const std::int64_t hi = std::numeric_limits<R>::max(), lo = std::numeric_limits<R>::min();
      want = S::from_raw(static_cast<R>(acc > hi ? hi : acc < lo ? lo : acc));
    } else {
      want = f.increment_weights()[0] * line[0];
      for (std::size_t i = 1; i < n; ++i) want += f.increment_weights()[i] * line[i];
    }
    if (k >= n && !(got == want)) ++bad;  // from the first full window
  }
  return bad;
}
/// ptp::dot<N> against a plain loop (the same order and register as the block's rule) for
/// 1..Max taps, and ShiftLine<S, N>::push against plain moves for 2..Max elements: on the cores
/// with a single-precision FPU both take ptp's block loads and stores (detail/block_moves.hpp), whose
/// register lists differ with N. Returns the number of results that differ.
template <class S, std::size_t Max>
unsigned dot_and_shift_mismatches() {
  std::array<S, Max> w{}, x{};
  std::uint32_t seed = 777u;
  const auto next = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(static_cast<std::int32_t>(seed >> 8) - 8388608) / 8388608.0;  // [-1, 1)
  };
  unsigned bad = 0;
  for (unsigned trial = 0; trial < 20; ++trial) {
    for (std::size_t i = 0; i < Max; ++i)
      w[i] = ptp::from_double<S>(0.4 * next()), x[i] = ptp::from_double<S>(next());
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      const auto one = [&]<std::size_t N>() {
        S want{};
        if constexpr (ptp::scalar_traits<S>::is_fixed) {
          ptp::Accumulator<S> acc;
          for (std::size_t i = 0; i < N; ++i) acc.mac(w[i], x[i]);
          want = acc.value();
        } else {
          want = w[0] * x[0];
          for (std::size_t i = 1; i < N; ++i) want += w[i] * x[i];
        }
        if (!(ptp::dot<N>(w.data(), x.data()) == want)) ++bad;
        if constexpr (N >= 2) {
          ptp::ShiftLine<S, N> line;
          std::array<S, N> plain{};
          for (std::size_t i = 0; i < N; ++i) line.push(x[i]), plain[i] = x[i];
          line.push(w[0]);
          for (std::size_t i = 0; i + 1 < N; ++i) plain[i] = plain[i + 1];
          plain[N - 1] = w[0];
          for (std::size_t i = 0; i < N; ++i)
            if (!(line.window()[i] == plain[i])) ++bad;
        }
      };
      (one.template operator()<I + 1>(), ...);
    }
    (std::make_index_sequence<Max>{});
  }
  return bad;
}
/// LookaheadQueue's positions and increments against a plain history, for look-aheads of 0 to 10
/// samples: the positions move as a line (block moves through d registers on an FPU, up to 8) or
/// a ring beyond. Pseudo-random positions over the whole count, the 2^32 wrap included.
template <class S>
unsigned queue_mismatches() {
  unsigned bad = 0;
  [&]<std::size_t... F>(std::index_sequence<F...>) {
    const auto one = [&]<std::size_t Fut>() {
      ptp::LookaheadQueue<S, 2, Fut> q;
      std::array<ptp::Position, 64> hist{};
      std::uint32_t seed = 4242u + static_cast<std::uint32_t>(Fut);
      ptp::Position x = ptp::Position::from_counts(std::int32_t{2147483000});
      q.prime(x);
      hist.fill(x);
      for (std::size_t k = 0; k < 40; ++k) {
        seed = seed * 1664525u + 1013904223u;
        x = x + ptp::Displacement::from_raw(static_cast<std::int64_t>(static_cast<std::int32_t>(seed)) << 8);
        (void)q.push(x);
        hist[k % 64] = x;
        const auto at = [&](std::size_t back) { return hist[(k + 64 - back) % 64]; };  // back <= k
        if (k < Fut + 1) continue;
        if (!(q.newest() == x) || !(q.current() == at(Fut))) ++bad;
        for (std::size_t j = 0; j <= Fut; ++j)
          if (!(q.position(j) == at(Fut - j))) ++bad;
        bool sat = false;
        if (!(q.increment(0) == q.to_units(at(Fut) - at(Fut + 1), sat))) ++bad;
      }
    };
    (one.template operator()<F>(), ...);
  }
  (std::make_index_sequence<11>{});
  return bad;
}
/// Weights whose coefficients on the increments sum |c| past the narrow register's bound (the
/// wide, saturating path): c alternates 0.95, -0.9, ...
template <std::size_t Taps>
constexpr ptp::FirParams<Taps> heavy_fir() {
  ptp::FirParams<Taps> p{};
  std::array<double, Taps - 1> c{};
  for (std::size_t i = 0; i + 1 < Taps; ++i) c[i] = (i % 2 ? -0.9 : 0.95);
  // w_0 = -c_0, w_i = c_{i-1} - c_i, w_last = c_last: sum w = 0, and c back from it
  p.w[0] = -c[0];
  for (std::size_t i = 1; i + 1 < Taps; ++i) p.w[i] = c[i - 1] - c[i];
  p.w[Taps - 1] = c[Taps - 2];
  return p;
}

/// Fir<N1, N2> on the queue it reads, with the push of the new reference sample.
template <class T, std::size_t N1, std::size_t N2>
struct FirKernel : Kernel<T, In1> {
  ptp::Fir<T, N1, N2> b;
  ptp::LookaheadQueue<T, N1, N2> q;
  ptp::Status setup() {
    if constexpr (N1 + N2 == 7) {
      ptp::FirParams<7> p{};
      p.w = paper_w;
      return b.set_params(p);
    } else {
      return b.set_params(synthetic_fir<N1 + N2>());
    }
  }
  PTP_KERNEL_STEP T step(const In1<T>& in) {
    (void)q.push(in.ref_ahead);
    return b.step(q);
  }
};
template <class T>
struct k_fir : FirKernel<T, 3, 4> {
  // 16 taps as well: on M0+ the Q15.16 narrow sum is cut into groups beyond 8 taps
  static unsigned verify() {
    return fir_mismatches<T, 3, 4>(synthetic_fir<7>()) + fir_mismatches<T, 3, 4>(heavy_fir<7>()) +
           fir_mismatches<T, 8, 8>(synthetic_fir<16>()) + dot_and_shift_mismatches<T, 33>() +
           queue_mismatches<T>();
  }
};
template <class T>
struct k_fir_10_8 : FirKernel<T, 10, 8> {};
template <class T>
struct k_fir_16_16 : FirKernel<T, 16, 16> {};
template <class T>
struct k_fir_32_32 : FirKernel<T, 32, 32> {};

/// The 7-tap FIR in Q15 (the queue scales counts into [-1, 1): 2^-13 per count) with the sum
/// register Sum.
template <ptp::FirSum Sum>
struct FirQ15Kernel : Kernel<ptp::q15, In1> {
  static constexpr double input_scale = 1.0 / 8192.0;
  ptp::Fir<Scalar, 3, 4, Sum> b;
  ptp::LookaheadQueue<Scalar, 3, 4, ptp::Units::scaled> q;
  ptp::Status setup() {
    return ptp::worst(b.set_params(synthetic_fir<7>()), q.set_params({.units_per_count = input_scale}));
  }
  PTP_KERNEL_STEP Scalar step(const Input& in) {
    (void)q.push(in.ref_ahead);
    return b.step(q);
  }
};
/// The register chosen by set_params from the weights.
template <class>
struct k_fir_q15 : FirQ15Kernel<ptp::FirSum::by_weights> {
  static unsigned verify() {
    return fir_mismatches<Scalar, 3, 4>(synthetic_fir<7>()) + fir_mismatches<Scalar, 3, 4>(heavy_fir<7>()) +
           fir_mismatches<Scalar, 8, 8>(synthetic_fir<16>());
  }
};
/// FirSum::narrow: the int32 register always, no test per step. Its check adds that weights which
/// do not prove that register exact are refused and leave the block as it was.
template <class>
struct k_fir_q15_narrow : FirQ15Kernel<ptp::FirSum::narrow> {
  static unsigned verify() {
    ptp::Fir<Scalar, 3, 4, ptp::FirSum::narrow> f;
    unsigned bad = f.set_params(synthetic_fir<7>()) == ptp::Status::ok ? 0u : 1u;
    const auto before = f.increment_weights();
    bad += f.set_params(heavy_fir<7>()) == ptp::Status::out_of_range ? 0u : 1u;
    bad += f.increment_weights() == before ? 0u : 1u;
    return bad + fir_mismatches<Scalar, 3, 4, ptp::FirSum::narrow>(synthetic_fir<7>());
  }
};

template <class T>
struct k_fir_inc : Kernel<T, In1> {
  ptp::FirIncrement<T, 10, 8> b;
  ptp::LookaheadQueue<T, 11, 8> q;
  ptp::Status setup() {
    ptp::FirIncrementParams<18> p{};
    for (std::size_t i = 0; i < 18; ++i) p.c[i] = rec::p1_fir_inc[i];
    return b.set_params(p);
  }
  PTP_KERNEL_STEP T step(const In1<T>& in) {
    (void)q.push(in.ref_ahead);
    return b.step(q);
  }
};

/// RippleFeedforward<64> over the 16 mm pitch (32000 counts) of paper 1's stage, with its queue
/// push. The tables are a triangle of the fitted size (the shape does not change the step's cost;
/// a triangle needs no libm on the target).
inline ptp::RippleFeedforwardParams<64> ripple_params(double scale) {
  ptp::RippleFeedforwardParams<64> p{};
  p.pitch_counts = 32000.0;
  for (std::size_t i = 0; i < 64; ++i) {
    const double tri = (i < 32 ? static_cast<double>(i) : static_cast<double>(64 - i)) / 32.0;  // 0..1..0
    p.accel_gain[i] = scale * (0.25 + 0.56 * (2.0 * tri - 1.0));
    p.rate_gain[i] = scale * 0.06 * (2.0 * tri - 1.0);
  }
  return p;
}
template <class T>
struct k_ripple : Kernel<T, In1> {
  ptp::RippleFeedforward<T, 64, 1> b;
  ptp::LookaheadQueue<T, 2, 2> q;
  ptp::Status setup() { return b.set_params(ripple_params(1.0)); }
  PTP_KERNEL_STEP T step(const In1<T>& in) {
    (void)q.push(in.ref_ahead);
    return b.step(q);
  }
};

/// FrictionFeedforward at the drive's integral corner (kvi 50 rad/s at 1 kHz) with the gain paper 1's
/// demo fits on the nominal stage and its 0.5 mm/s band (1 count per sample), with its queue push.
template <class T>
struct k_friction : Kernel<T, In1> {
  ptp::FrictionFeedforward<T, 1> b;
  ptp::LookaheadQueue<T, 1, 1> q;
  ptp::Status setup() { return b.set_params({.pole = 0.951229, .gain = 23.4, .rate_band = 1.0}); }
  PTP_KERNEL_STEP T step(const In1<T>& in) {
    (void)q.push(in.ref_ahead);
    return b.step(q);
  }
};

/// One ILC sample; at the end of a cycle the between-cycle update runs in the same step (as
/// it would in the control interrupt): that step is the worst, the mean amortises it.
template <class T, std::size_t N>
struct IlcKernel : Kernel<T, In1> {
  static constexpr unsigned passes = N > p1_samples ? static_cast<unsigned>(N / p1_samples + 1) : 1u;
  static constexpr std::array<const char*, 2> regimes{"step", "step + end_cycle"};
  ptp::Ilc<T, N, 1> b;
  bool ended{false};
  ptp::Status setup() {
    return b.set_params({.k = 3.2768, .tau_samples = 5, .cutoff_hz = 150.0, .sample_rate_hz = 1000.0});
  }
  PTP_KERNEL_STEP T step(const In1<T>& in) {
    const T v = b.step(in.e);
    ended = b.position() >= N;
    if (ended) (void)b.end_cycle();
    return v;
  }
  [[nodiscard]] unsigned regime() const { return ended ? 1u : 0u; }
};
template <class T>
struct k_ilc : IlcKernel<T, 160> {};
template <class T>
struct k_ilc_1000 : IlcKernel<T, 1000> {};

/// P + Fir<3,4> + SMC, the paper's loop.
template <class T>
struct k_pfirsmc_paper : Kernel<T, In1> {
  static constexpr std::array<const char*, 2> regimes{"SMC in the layer", "SMC saturated"};
  using Q = ptp::LookaheadQueue<T, 3, 4>;
  ptp::PositionLoop<T, Q, ptp::PControl<T, ptp::PLimit::none>, ptp::Fir<T, 3, 4>, ptp::SlidingMode<T>> b;
  Q q;
  ptp::Status setup() {
    ptp::FirParams<7> w{};
    w.w = paper_w;
    ptp::SlidingModeParams s = p1_smc;
    s.f_max = 100.0;  // the paper's
    return ptp::worst(b.template get<ptp::PControl<T, ptp::PLimit::none>>().set_params(p1_p),
                      ptp::worst(b.template get<ptp::Fir<T, 3, 4>>().set_params(w),
                                 b.template get<ptp::SlidingMode<T>>().set_params(s)));
  }
  PTP_KERNEL_STEP T step(const In1<T>& in) {
    (void)q.push(in.ref_ahead);
    return b.step(q, ptp::Position::from_counts(in.x));  // an encoder's whole count
  }
  [[nodiscard]] unsigned regime() const {
    return ptp::abs(b.template get<ptp::SlidingMode<T>>().surface()) >= smc_delta<T> ? 1u : 0u;
  }
};

/// P + FirIncrement<10,8> + tail + SMC, ours.
template <class T>
struct k_pfirsmc_ours : Kernel<T, In1> {
  static constexpr std::array<const char*, 2> regimes{"SMC in the layer", "SMC saturated"};
  using Q = ptp::LookaheadQueue<T, 11, 8>;
  ptp::PositionLoop<T, Q, ptp::PControl<T, ptp::PLimit::none>, ptp::FirIncrement<T, 10, 8>,
                    ptp::OnePoleTail<T>, ptp::SlidingMode<T>>
      b;
  Q q;
  ptp::Status setup() {
    ptp::FirIncrementParams<18> c{};
    for (std::size_t i = 0; i < 18; ++i) c.c[i] = rec::p1_fir_inc[i];
    return ptp::worst(ptp::worst(b.template get<ptp::PControl<T, ptp::PLimit::none>>().set_params(p1_p),
                                 b.template get<ptp::FirIncrement<T, 10, 8>>().set_params(c)),
                      ptp::worst(b.template get<ptp::OnePoleTail<T>>().set_params(
                                     {.pole = rec::p1_tail_pole, .gain = rec::p1_tail_gain}),
                                 b.template get<ptp::SlidingMode<T>>().set_params(p1_smc)));
  }
  PTP_KERNEL_STEP T step(const In1<T>& in) {
    (void)q.push(in.ref_ahead);
    return b.step(q, ptp::Position::from_counts(in.x));  // an encoder's whole count
  }
  [[nodiscard]] unsigned regime() const {
    return ptp::abs(b.template get<ptp::SlidingMode<T>>().surface()) >= smc_delta<T> ? 1u : 0u;
  }
};

/// The run-time retune of that whole loop (coefficients.hpp): each step adopts the other of two
/// sets (the design and its gains x1.25) at the sample boundary, as the interrupt does with a set
/// from a Mailbox; the loop's own step is not in it (k_pfirsmc_ours has that).
template <class T>
struct k_adopt_ours : Kernel<T, In1> {
  k_pfirsmc_ours<T> live, other;
  std::array<typename decltype(live.b)::Coefficients, 2> sets{};
  unsigned next{0};
  ptp::Status setup() {
    ptp::Status s = ptp::worst(live.setup(), other.setup());
    s = ptp::worst(
        s, other.b.template get<ptp::PControl<T, ptp::PLimit::none>>().set_params({.kp = 1.25 * p1_p.kp}));
    sets = {live.b.coefficients(), other.b.coefficients()};
    return s;
  }
  PTP_KERNEL_STEP T step(const In1<T>&) {
    (void)live.b.adopt(sets[next]);
    next ^= 1u;
    return live.b.output();
  }
};

// --- paper 2 blocks --------------------------------------------------------------------------
template <class T, std::size_t M>
struct NctKernel : Kernel<T, In2> {
  static constexpr std::array<const char*, 2> regimes{"in the table", "beyond its end"};
  ptp::NctTable<T, M> b;
  T last_e{}, end{};
  ptp::Status setup() {
    static constexpr double kEnd = p2_nct<M>().spacing * static_cast<double>(M - 1);
    end = ptp::from_double<T>(kEnd);
    return configure_block<&p2_nct<M>>(b);
  }
  PTP_KERNEL_STEP T step(const In2<T>& in) {
    last_e = in.e;
    return b.rate(last_e);
  }
  [[nodiscard]] unsigned regime() const { return ptp::abs(last_e) >= end ? 1u : 0u; }
};
template <class T>
struct k_nct_64 : NctKernel<T, 64> {};
template <class T>
struct k_nct : NctKernel<T, 256> {};
template <class T>
struct k_nct_1024 : NctKernel<T, 1024> {};

template <class T>
struct k_pi : Kernel<T, In2> {
  static constexpr std::array<const char*, 3> regimes{"linear", "saturated", "frozen"};
  ptp::PiFreeze<T> b;
  ptp::Status setup() { return b.set_params(rec::p2_pi); }
  PTP_KERNEL_STEP T step(const In2<T>& in) { return b.step(in.up); }
  [[nodiscard]] unsigned regime() const {
    if (b.frozen()) return 2;
    return ptp::abs(b.output()) >= pi_limit<T> ? 1u : 0u;
  }
};

template <class T>
struct k_notch : Kernel<T, In2> {
  static constexpr std::array<const char*, 3> regimes{"off", "on", "fading out"};
  ptp::ConditionalNotch<T> b;
  ptp::Status setup() { return b.set_params(rec::p2_notch); }
  PTP_KERNEL_STEP T step(const In2<T>& in) { return b.step(in.u, in.e, in.ref_rate); }
  [[nodiscard]] unsigned regime() const { return b.active() ? 1u : b.fading() ? 2u : 0u; }
};

/// The PI-D baseline of paper 2's comparisons on its samples: the PI's gains, KD on the velocity.
inline constexpr ptp::PidAntiWindupParams p2_pid{.kp = rec::p2_pi.kp,
                                                 .ki_per_s = rec::p2_pi.ki_per_s,
                                                 .kd = 0.01,
                                                 .output_limit = rec::p2_pi.output_limit,
                                                 .sample_rate_hz = rec::p2_pi.sample_rate_hz};
template <class T>
struct k_pid : Kernel<T, In2> {
  static constexpr std::array<const char*, 2> regimes{"linear", "saturated"};
  ptp::PidAntiWindup<T> b;
  ptp::Status setup() { return b.set_params(p2_pid); }
  PTP_KERNEL_STEP T step(const In2<T>& in) { return b.step(in.e, in.v); }
  [[nodiscard]] unsigned regime() const { return ptp::abs(b.output()) >= pi_limit<T> ? 1u : 0u; }
};

/// JumpGate on the reference rate: drops the first rate after rest (paper 2's jump from rest).
template <class T>
struct k_jump_gate : Kernel<T, In2> {
  static constexpr std::array<const char*, 2> regimes{"passed", "dropped"};
  ptp::JumpGate<T> b;
  ptp::Status setup() { return b.set_params({.rest_rate = 0.0}); }
  PTP_KERNEL_STEP T step(const In2<T>& in) { return b.step(in.ref_rate); }
  [[nodiscard]] unsigned regime() const { return b.dropped() ? 1u : 0u; }
};

/// SensorGuard on the laser's counts, with both checks armed: the jump per sample and the travel
/// (every recorded reading is plausible, so every step is an accepted one).
template <class T>
struct k_guard : Kernel<T, In2> {
  static constexpr std::array<const char*, 2> regimes{"accepted", "refused"};
  ptp::SensorGuard b;
  ptp::Status st{};
  ptp::Status setup() {
    return b.set_params({.max_jump_counts = 1e6, .travel_min_counts = -1e9, .travel_span_counts = 2e9});
  }
  PTP_KERNEL_STEP ptp::Position step(const In2<T>& in) {
    st = b.check(ptp::Position::from_counts(in.x));
    return b.last();
  }
  [[nodiscard]] unsigned regime() const { return st == ptp::Status::ok ? 0u : 1u; }
};

/// PositionRate on the laser's counts: the velocity in um/ms from two readings (5 kHz).
template <class T>
struct k_position_rate : Kernel<T, In2> {
  ptp::PositionRate<T> b;
  ptp::Status setup() {
    return b.set_params({.rate_per_count = rec::p2_laser_count_um * rec::p2_pi.sample_rate_hz * 1e-3});
  }
  PTP_KERNEL_STEP T step(const In2<T>& in) { return b.step(ptp::Position::from_counts(in.x)); }
};

/// The regime of a CM-NCTF step, the costliest part first.
template <class C>
unsigned nctf_regime(const C& c) {
  if (c.notch().fading()) return 3;
  if (c.pi().frozen()) return 2;
  return c.notch().active() ? 1u : 0u;
}
inline constexpr std::array<const char*, 4> nctf_regimes{"notch off", "notch on", "PI frozen",
                                                         "notch fading out"};

template <class T>
struct k_cm_nctf : Kernel<T, In2> {
  static constexpr auto regimes = nctf_regimes;
  using Nctf = ptp::NctfController<T, 256, ptp::nctf::ContinuousMotion>;
  Nctf b;
  ptp::Status setup() { return configure_block<&p2_nctf>(b); }
  PTP_KERNEL_STEP T step(const In2<T>& in) { return b.step(in.e, in.ref_rate, in.v); }
  [[nodiscard]] unsigned regime() const { return nctf_regime(b); }
};

/// The same CM-NCTF composed in a PositionLoop: the error and the reference rate from the
/// positions in the laser's counts (the queue scales them to um).
template <class T>
struct k_cm_nctf_loop : Kernel<T, In2> {
  static constexpr auto regimes = nctf_regimes;
  using Nctf = ptp::NctfController<T, 256, ptp::nctf::ContinuousMotion>;
  using Q = ptp::LookaheadQueue<T, 2, 0, ptp::Units::scaled>;
  // the queue before the loop and its 1 KB table: its words stay within a VLDR's reach (1020 B)
  // of the one base address (docs/firmware.md, "Placing objects")
  Q q;
  ptp::PositionLoop<T, Q, Nctf> b;
  ptp::Status setup() {
    return ptp::worst(ptp::worst(configure_block<&p2_nctf>(b.template get<Nctf>()),
                                 b.set_params({.rate_scale = rec::p2_pi.sample_rate_hz * 1e-3})),  // per ms
                      q.set_params({.units_per_count = rec::p2_laser_count_um}));
  }
  PTP_KERNEL_STEP T step(const In2<T>& in) {
    (void)q.push(in.ref);
    return b.step(q, ptp::Position::from_counts(in.x), in.v);  // the laser's whole count
  }
  [[nodiscard]] unsigned regime() const { return nctf_regime(b.template get<Nctf>()); }
};

/// The run-time retune of that loop: each step adopts the other of two whole sets (the NCT table
/// of 256 points, the PI, the notch, the rate scale; the second with KP x1.25), as fw_board's
/// interrupt does; the loop's own step is not in it.
template <class T>
struct k_adopt_cm_nctf : Kernel<T, In2> {
  using Nctf = ptp::NctfController<T, 256, ptp::nctf::ContinuousMotion>;
  k_cm_nctf_loop<T> live, other;
  std::array<typename decltype(live.b)::Coefficients, 2> sets{};
  unsigned next{0};
  ptp::Status setup() {
    ptp::Status s = ptp::worst(live.setup(), other.setup());
    ptp::PiFreezeParams pi = rec::p2_pi;
    pi.kp *= 1.25;
    s = ptp::worst(s, other.b.template get<Nctf>().pi().set_params(pi));
    sets = {live.b.coefficients(), other.b.coefficients()};
    return s;
  }
  PTP_KERNEL_STEP T step(const In2<T>&) {
    (void)live.b.adopt(sets[next]);
    next ^= 1u;
    return live.b.output();
  }
};

// --- the excitation of a frequency-response measurement --------------------------------------
/// 20-400 Hz at 1 kHz, half a unit of command; the chirp sweeps in 2 s, the PRBS holds its bits 2 samples.
constexpr ptp::ExcitationParams excite_params() {
  return {.amplitude = 0.5,
          .sample_rate_hz = 1000.0,
          .f_min_hz = 20.0,
          .f_max_hz = 400.0,
          .sweep_samples = 2000,
          .prbs_order = 10,
          .prbs_hold_samples = 2,
          .repeats = 0};
}
/// One sample of the test signal (the input is not used): configured at compile time in the count
/// images (configure_block), so the trace does not run the tables' design in soft double.
template <class T, class Signal>
struct ExciteKernel : Kernel<T, In1> {
  ptp::Excitation<T, Signal> b;
  ptp::Status setup() { return configure_block<&excite_params>(b); }
  PTP_KERNEL_STEP T step(const In1<T>&) { return b.step(); }
};
template <class T>
struct k_excite_prbs : ExciteKernel<T, ptp::excite::Prbs> {};
template <class T>
struct k_excite_multisine : ExciteKernel<T, ptp::excite::Multisine<64>> {};
template <class T>
struct k_excite_chirp : ExciteKernel<T, ptp::excite::LogChirp<256>> {};

// --- adopt() of each block on its own ---------------------------------------------------------
/// A block's run-time retune (coefficients.hpp): each step adopts the other of two sets, the
/// block as its kernel `Live` configures it and the same with one parameter changed by
/// `Self::change(block)`, at the sample boundary as an interrupt does with a set from a Mailbox.
/// The block's step is not in it (Live's own kernel has that); the block was never stepped, so a
/// notch adopts while off. The empty asm tells the compiler the adopted block is read afterwards.
template <class Live, class Self>
struct AdoptKernel {
  using Scalar = typename Live::Scalar;
  using Input = typename Live::Input;
  using Block = decltype(Live::b);
  static constexpr double input_scale = Live::input_scale;
  static constexpr unsigned passes = 1;
  static constexpr std::array<const char*, 1> regimes{"-"};
  [[nodiscard]] unsigned regime() const { return 0; }
  Live live, other;
  std::array<typename Block::Coefficients, 2> sets{};
  unsigned next{0};
  ptp::Status setup() {
    const ptp::Status s = ptp::worst(ptp::worst(live.setup(), other.setup()), Self::change(other.b));
    sets = {live.b.coefficients(), other.b.coefficients()};
    return s;
  }
  PTP_KERNEL_STEP Scalar step(const Input& in) {
    (void)live.b.adopt(sets[next]);
    next ^= 1u;
    __asm__ volatile("" : : "r"(&live.b) : "memory");
    return in.e;
  }
};
/// OnePoleTail has no kernel of its own (k_pfirsmc_ours steps it): paper 1's tail.
template <class T>
struct TailBlock : Kernel<T, In1> {
  ptp::OnePoleTail<T> b;
  ptp::Status setup() { return b.set_params({.pole = rec::p1_tail_pole, .gain = rec::p1_tail_gain}); }
};
/// The recorded NCT with a gentler approach (alpha x0.8): configured at compile time as p2_nct.
constexpr ptp::NctTableParams<256> p2_nct_other() {
  ptp::NctTableParams<256> p = p2_nct<256>();
  p.alpha *= 0.8;
  return p;
}
template <class T>
struct k_adopt_p : AdoptKernel<k_p<T>, k_adopt_p<T>> {
  static ptp::Status change(ptp::PControl<T>& b) { return b.set_params({.kp = 1.25 * p1_p.kp}); }
};
template <class T>
struct k_adopt_smc : AdoptKernel<k_smc<T>, k_adopt_smc<T>> {
  static ptp::Status change(ptp::SlidingMode<T>& b) {
    ptp::SlidingModeParams p = p1_smc;
    p.f_max = 20.0;
    return b.set_params(p);
  }
};
template <class T>
struct k_adopt_fir : AdoptKernel<k_fir<T>, k_adopt_fir<T>> {
  static ptp::Status change(ptp::Fir<T, 3, 4>& b) { return b.set_params(synthetic_fir<7>()); }
};
template <class T>
struct k_adopt_fir_inc : AdoptKernel<k_fir_inc<T>, k_adopt_fir_inc<T>> {
  static ptp::Status change(ptp::FirIncrement<T, 10, 8>& b) {
    ptp::FirIncrementParams<18> p{};
    for (std::size_t i = 0; i < 18; ++i) p.c[i] = 1.1 * rec::p1_fir_inc[i];
    return b.set_params(p);
  }
};
template <class T>
struct k_adopt_tail : AdoptKernel<TailBlock<T>, k_adopt_tail<T>> {
  static ptp::Status change(ptp::OnePoleTail<T>& b) {
    return b.set_params({.pole = rec::p1_tail_pole, .gain = 1.1 * rec::p1_tail_gain});
  }
};
template <class T>
struct k_adopt_friction : AdoptKernel<k_friction<T>, k_adopt_friction<T>> {
  static ptp::Status change(ptp::FrictionFeedforward<T, 1>& b) {
    return b.set_params({.pole = 0.951229, .gain = 20.0, .rate_band = 1.0});
  }
};
template <class T>
struct k_adopt_ripple : AdoptKernel<k_ripple<T>, k_adopt_ripple<T>> {
  static ptp::Status change(ptp::RippleFeedforward<T, 64, 1>& b) { return b.set_params(ripple_params(0.9)); }
};
template <class T>
struct k_adopt_ilc : AdoptKernel<k_ilc<T>, k_adopt_ilc<T>> {
  static ptp::Status change(ptp::Ilc<T, 160, 1>& b) {
    return b.set_params({.k = 2.0, .tau_samples = 5, .cutoff_hz = 150.0, .sample_rate_hz = 1000.0});
  }
};
template <class T>
struct k_adopt_nct : AdoptKernel<k_nct<T>, k_adopt_nct<T>> {
  static ptp::Status change(ptp::NctTable<T, 256>& b) { return configure_block<&p2_nct_other>(b); }
};
template <class T>
struct k_adopt_pi : AdoptKernel<k_pi<T>, k_adopt_pi<T>> {
  static ptp::Status change(ptp::PiFreeze<T>& b) {
    ptp::PiFreezeParams p = rec::p2_pi;
    p.kp *= 1.25;
    return b.set_params(p);
  }
};
template <class T>
struct k_adopt_notch : AdoptKernel<k_notch<T>, k_adopt_notch<T>> {
  static ptp::Status change(ptp::ConditionalNotch<T>& b) {
    ptp::ConditionalNotchParams p = rec::p2_notch;
    p.freq_hz = 300.0;
    return b.set_params(p);
  }
};
template <class T>
struct k_adopt_pid : AdoptKernel<k_pid<T>, k_adopt_pid<T>> {
  static ptp::Status change(ptp::PidAntiWindup<T>& b) {
    ptp::PidAntiWindupParams p = p2_pid;
    p.kd = 0.02;
    return b.set_params(p);
  }
};
template <class T>
struct k_adopt_jump_gate : AdoptKernel<k_jump_gate<T>, k_adopt_jump_gate<T>> {
  static ptp::Status change(ptp::JumpGate<T>& b) { return b.set_params({.rest_rate = 0.5}); }
};
template <class T>
struct k_adopt_guard : AdoptKernel<k_guard<T>, k_adopt_guard<T>> {
  static ptp::Status change(ptp::SensorGuard& b) {
    return b.set_params({.max_jump_counts = 5e5, .travel_min_counts = -1e9, .travel_span_counts = 2e9});
  }
};
template <class T>
struct k_adopt_position_rate : AdoptKernel<k_position_rate<T>, k_adopt_position_rate<T>> {
  static ptp::Status change(ptp::PositionRate<T>& b) {
    return b.set_params({.rate_per_count = 2.0 * rec::p2_laser_count_um * rec::p2_pi.sample_rate_hz * 1e-3});
  }
};
template <class T>
struct k_adopt_nctf : AdoptKernel<k_cm_nctf<T>, k_adopt_nctf<T>> {
  static ptp::Status change(typename k_cm_nctf<T>::Nctf& b) {
    ptp::PiFreezeParams p = rec::p2_pi;
    p.kp *= 1.25;
    return b.pi().set_params(p);
  }
};

// --- the reference generators --------------------------------------------------------------
/// A generator's step: the reference of the next sample (the input is not used). Planned at
/// thread level (double math) in setup(); every step is in motion (the move spans the samples).
template <class T, class G>
struct GeneratorKernel : Kernel<T, In1> {
  G g;
  PTP_KERNEL_STEP ptp::Position step(const In1<T>&) { return g.step(); }
};
/// 1 m in 0.4 s at 1 kHz in 1 nm counts, from a count near the int32 wrap: eq. 20 (a quintic).
inline constexpr ptp::SamplingParams gen_sampling{.counts_per_unit = 1e9, .period = 1e-3};
inline constexpr ptp::Position gen_origin = ptp::Position::from_counts(std::int32_t{2147000000});
template <class T>
struct k_gen_poly5 : GeneratorKernel<T, ptp::PathGenerator<3>> {
  ptp::Status setup() { return this->g.plan(ptp::Poly5Move{0.0, 1.0, 0.4}, gen_origin, gen_sampling); }
};
/// 1 m jerk-limited (2.5 m/s, 20 m/s^2, 400 m/s^3: seven phases, cubics), the same counts.
template <class T>
struct k_gen_limited : GeneratorKernel<T, ptp::PathGenerator<9>> {
  ptp::Status setup() {
    return this->g.plan(ptp::LimitedMove{0.0, 1.0, 2.5, 20.0, 400.0}, gen_origin, gen_sampling);
  }
};
/// Two overlapping eq. 20 moves (their sum a quintic on each piece), the same counts.
template <class T>
struct k_gen_sequence : GeneratorKernel<T, ptp::PathGenerator<6>> {
  ptp::Status setup() {
    ptp::MoveSequence<2> m(0.0);
    const ptp::Status s = ptp::worst(m.add({0.0, 0.5, 0.3}), m.add({0.1, -0.25, 0.3}));
    return ptp::worst(s, this->g.plan(m, gen_origin, gen_sampling));
  }
};
/// A 0.25 m sine at 2 Hz (1 kHz, 1 nm counts).
template <class T>
struct k_gen_sine : GeneratorKernel<T, ptp::PeriodicGenerator> {
  ptp::Status setup() { return this->g.plan(ptp::Sine{0.25, 2.0, 0.3, 0.0}, gen_origin, gen_sampling); }
};
/// A 0.25 m triangle, 0.5 s period (1 kHz, 1 nm counts).
template <class T>
struct k_gen_triangle : GeneratorKernel<T, ptp::PeriodicGenerator> {
  ptp::Status setup() { return this->g.plan(ptp::Triangle{0.25, 0.5, 0.1, 0.0}, gen_origin, gen_sampling); }
};

// --- hand-written peers (what an engineer writes without a library) --------------------------
/// A 7-tap FIR on the window relative to the current reference, as an engineer writes it for an
/// absolute count: the increment formed from the last count (a 64-bit difference), six
/// increments on a shift delay line, fully unrolled; float, or Q15.16 raw integers with an int64
/// sum on the FPU-less cores. No saturation, no check: the plain version.
template <class T>
struct k_hand_fir : Kernel<T, In1> {
  static constexpr bool fixed = ptp::scalar_traits<T>::is_fixed;
  using Raw = std::conditional_t<fixed, std::int32_t, T>;
  std::array<Raw, 6> c{}, x{};
  std::uint64_t last{0};
  ptp::Status setup() {
    ptp::Fir<T, 3, 4> f;  // the same coefficients on the increments as the block's
    ptp::FirParams<7> w{};
    w.w = paper_w;
    const ptp::Status s = f.set_params(w);
    for (std::size_t i = 0; i < 6; ++i) {
      if constexpr (fixed)
        c[i] = f.increment_weights()[i].raw();
      else
        c[i] = f.increment_weights()[i];
    }
    return s;
  }
  PTP_KERNEL_STEP T step(const In1<T>& in) {
    const auto d = static_cast<std::int64_t>(in.ref_ahead.raw() - last);
    last = in.ref_ahead.raw();
#pragma GCC unroll 8
    for (std::size_t i = 0; i + 1 < 6; ++i) x[i] = x[i + 1];
    if constexpr (fixed) {
      x[5] = static_cast<std::int32_t>(d >> 16);
      std::int64_t acc = 0;
#pragma GCC unroll 8
      for (std::size_t i = 0; i < 6; ++i) acc += static_cast<std::int64_t>(c[i]) * x[i];
      return T::from_raw(static_cast<std::int32_t>(acc >> 16));
    } else {
      x[5] = static_cast<T>(static_cast<std::int32_t>(d >> 32)) +
             static_cast<T>(static_cast<std::uint32_t>(d)) * static_cast<T>(0x1p-32);
      T acc = 0;
#pragma GCC unroll 8
      for (std::size_t i = 0; i < 6; ++i) acc += c[i] * x[i];
      return acc;
    }
  }
};

/// The same 7-tap FIR in Q15 with an int32 accumulator (CMSIS-style q15 arithmetic, one sample),
/// counts scaled by 2^-13 (the increment's raw value is the Q32.32 difference shifted by 30).
template <class>
struct k_hand_fir_q15 : Kernel<ptp::q15, In1> {
  static constexpr double input_scale = 1.0 / 8192.0;
  std::array<std::int16_t, 6> c{}, x{};
  std::uint64_t last{0};
  ptp::Status setup() {
    ptp::Fir<Scalar, 3, 4> f;
    const ptp::Status s = f.set_params(synthetic_fir<7>());
    for (std::size_t i = 0; i < 6; ++i) c[i] = f.increment_weights()[i].raw();
    return s;
  }
  PTP_KERNEL_STEP Scalar step(const Input& in) {
    const auto d = static_cast<std::int64_t>(in.ref_ahead.raw() - last);
    last = in.ref_ahead.raw();
#pragma GCC unroll 8
    for (std::size_t i = 0; i + 1 < 6; ++i) x[i] = x[i + 1];
    x[5] = static_cast<std::int16_t>(d >> 30);
    std::int32_t acc = 0;
#pragma GCC unroll 8
    for (std::size_t i = 0; i < 6; ++i) acc += static_cast<std::int32_t>(c[i]) * x[i];
    acc = (acc + (1 << 14)) >> 15;
    acc = acc > 32767 ? 32767 : acc < -32768 ? -32768 : acc;
    return Scalar::from_raw(static_cast<std::int16_t>(acc));
  }
};

}  // namespace ptp_bench
