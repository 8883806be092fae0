// One ptp block in an otherwise empty image: its flash and RAM cost is this image's size minus
// the `none` probe's (docs/firmware.md). Built once per block with -DPTP_PROBE_<NAME>.
// The step runs on volatile inputs so that nothing is folded away.
#include <ptp/scalar.hpp>

#include <cstdint>

#include "platform.hpp"

#include <ptp/conditional_notch.hpp>
#include <ptp/fir.hpp>
#include <ptp/fir_increment.hpp>
#include <ptp/ilc.hpp>
#include <ptp/lookahead_queue.hpp>
#include <ptp/nct_table.hpp>
#include <ptp/nctf_controller.hpp>
#include <ptp/one_pole_tail.hpp>
#include <ptp/p_control.hpp>
#include <ptp/pi_freeze.hpp>
#include <ptp/position_loop.hpp>
#include <ptp/sliding_mode.hpp>

namespace {
using T = fw::Scalar;
// Inputs precomputed in the block's own type (no conversion in the timed loop) and a volatile
// sink for outputs, so nothing is folded away.
template <class S>
struct Source {
  S v[64];
  unsigned i = 0;
  void init(double scale) {
    for (unsigned k = 0; k < 64; ++k)
      v[k] = ptp::from_double<S>(scale * (static_cast<double>(k % 17) - 8.0) / 8.0);
  }
  S next() { return v[i++ & 63u]; }
};
volatile std::uint32_t g_sink = 0;
template <class S>
void sink(S x) {
  std::uint32_t u = 0;
  if constexpr (ptp::scalar_traits<S>::is_fixed)
    u = static_cast<std::uint32_t>(x.raw());
  else
    __builtin_memcpy(&u, &x, sizeof(u) < sizeof(x) ? sizeof(u) : sizeof(x));
  g_sink = u;
}
Source<T> g_src;
[[maybe_unused]] T in() { return g_src.next(); }
[[maybe_unused]] void out(T v) { sink(v); }

#if defined(PTP_PROBE_P)
ptp::PControl<T> g_b;
void setup() { fw::require(g_b.set_params({.kp = 3.2768}), "probe set_params"); }
void step() { out(g_b.step(in())); }
#elif defined(PTP_PROBE_FIR) || defined(PTP_PROBE_FIR_Q15) || defined(PTP_PROBE_FIR_10_8) || \
    defined(PTP_PROBE_FIR_16_16) || defined(PTP_PROBE_FIR_32_32)
#if defined(PTP_PROBE_FIR_10_8)
constexpr std::size_t N1 = 10, N2 = 8;
#elif defined(PTP_PROBE_FIR_16_16)
constexpr std::size_t N1 = 16, N2 = 16;
#elif defined(PTP_PROBE_FIR_32_32)
constexpr std::size_t N1 = 32, N2 = 32;
#else
constexpr std::size_t N1 = 3, N2 = 4;
#endif
#if defined(PTP_PROBE_FIR_Q15)
using F = ptp::q15;  // 16-bit storage, 64-bit accumulator
#else
using F = T;
#endif
ptp::Fir<F, N1, N2> g_b;
ptp::LookaheadQueue<F, N1, N2> g_q;
Source<F> g_fsrc;
void setup() {
  g_fsrc.init(0.5);
  typename ptp::Fir<F, N1, N2>::Params p{};
  for (std::size_t i = 0; i < N1 + N2; ++i) p.w[i] = (i % 2 ? -0.5 : 0.5) / static_cast<double>(i + 1);
  fw::require(g_b.set_params(p), "probe set_params");
}
void step() {
  g_q.push(g_fsrc.next());
  sink(g_b.step(g_q));
}
#elif defined(PTP_PROBE_FIR_INC)
ptp::FirIncrement<T, 10, 8> g_b;
ptp::LookaheadQueue<T, 11, 8> g_q;
void setup() {
  fw::require(g_b.set_params({.c = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5,
                                    1.6, 1.7, 1.8}}),
              "probe set_params");
}
void step() {
  g_q.push(in());
  out(g_b.step(g_q));
}
#elif defined(PTP_PROBE_SMC)
ptp::SlidingMode<T> g_b;
void setup() {
  fw::require(g_b.set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0}), "probe set_params");
}
void step() { out(g_b.step(in(), in())); }
#elif defined(PTP_PROBE_ILC) || defined(PTP_PROBE_ILC_1000)
#if defined(PTP_PROBE_ILC_1000)
constexpr std::size_t N = 1000;
#else
constexpr std::size_t N = 160;
#endif
ptp::Ilc<T, N, 1> g_b;
void setup() {
  fw::require(g_b.set_params({.k = 3.0, .tau_samples = 5, .cutoff_hz = 150.0, .sample_rate_hz = 1000.0}),
              "probe set_params");
}
// one sample, with the between-cycle update (end_cycle) amortised over the N samples of a cycle
void step() {
  out(g_b.step(in()));
  if (g_b.position() >= N) (void)g_b.end_cycle();
}
#elif defined(PTP_PROBE_NCT) || defined(PTP_PROBE_NCT_64) || defined(PTP_PROBE_NCT_1024)
#if defined(PTP_PROBE_NCT_64)
constexpr std::size_t M = 64;
#elif defined(PTP_PROBE_NCT_1024)
constexpr std::size_t M = 1024;
#else
constexpr std::size_t M = 256;
#endif
ptp::NctTable<T, M> g_b;
void setup() {
  ptp::NctTableParams<M> p;
  p.spacing = 5000.0 / static_cast<double>(M - 1);
  p.alpha = 0.05;
  for (std::size_t i = 1; i < M; ++i) p.rate[i] = static_cast<double>(i) * 0.2;
  fw::require(g_b.set_params(p), "probe set_params");
}
void step() { out(g_b.rate(in())); }
#elif defined(PTP_PROBE_PI)
ptp::PiFreeze<T> g_b;
void setup() {
  fw::require(g_b.set_params({.kp = 4.6, .ki_per_s = 3.3e3, .output_limit = 6.0, .sample_rate_hz = 5000.0}),
              "probe set_params");
}
void step() { out(g_b.step(in())); }
#elif defined(PTP_PROBE_NOTCH)
ptp::ConditionalNotch<T> g_b;
void setup() {
  fw::require(g_b.set_params({.freq_hz = 259.0,
                              .zeta = 1.0,
                              .sample_rate_hz = 5000.0,
                              .d_micro = 1.0,
                              .hysteresis = 0.5,
                              .require_rest = true,
                              .rest_rate = 0.01,
                              .fade_samples = 16,
                              .dwell_samples = 0}),
              "probe set_params");
}
void step() { out(g_b.step(in(), in(), T{})); }
#elif defined(PTP_PROBE_CM_NCTF) || defined(PTP_PROBE_CM_NCTF_LOOP)
using Nctf = ptp::NctfController<T, 256, ptp::nctf::ContinuousMotion>;
#if defined(PTP_PROBE_CM_NCTF)
Nctf g_b;
Nctf& nctf() { return g_b; }
#else  // the same controller composed in a PositionLoop (the reference rate from the queue)
using Q = ptp::LookaheadQueue<T, 2, 0>;
ptp::PositionLoop<T, Q, Nctf> g_b;
Q g_q;
Nctf& nctf() { return g_b.get<Nctf>(); }
#endif
void setup() {
  ptp::NctfControllerParams<256> p;
  p.nct.spacing = 20.0;
  p.nct.alpha = 0.05;
  for (std::size_t i = 1; i < 256; ++i) p.nct.rate[i] = static_cast<double>(i) * 0.2;
  p.pi = {.kp = 4.6, .ki_per_s = 3.3e3, .output_limit = 6.0, .sample_rate_hz = 5000.0};
  p.notch = {.freq_hz = 259.0,
             .zeta = 1.0,
             .sample_rate_hz = 5000.0,
             .d_micro = 0.2,
             .hysteresis = 0.5,
             .require_rest = true,
             .rest_rate = 0.01,
             .fade_samples = 16,
             .dwell_samples = 100};
  p.use_notch = true;
  fw::require(nctf().set_params(p), "probe set_params");
#if defined(PTP_PROBE_CM_NCTF_LOOP)
  fw::require(g_b.set_params({.rate_scale = 5.0}), "probe set_params");
#endif
}
#if defined(PTP_PROBE_CM_NCTF)
void step() { out(g_b.step(in(), in(), in(), in())); }
#else
void step() {
  g_q.push(in());
  out(g_b.step(g_q, in(), in()));
}
#endif
#elif defined(PTP_PROBE_PFIRSMC_PAPER)
using Q = ptp::LookaheadQueue<T, 3, 4>;
ptp::PositionLoop<T, Q, ptp::PControl<T>, ptp::Fir<T, 3, 4>, ptp::SlidingMode<T> > g_b;
Q g_q;
void setup() {
  fw::require(g_b.block<0>().set_params({.kp = 3.2768}), "probe set_params");
  fw::require(g_b.block<1>().set_params({.w = {-1.4118, 3.8596, -5.5755, -0.146, -2.0807, -0.8289, 6.1833}}),
              "probe set_params");
  fw::require(g_b.block<2>().set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 100.0}),
              "probe set_params");
}
void step() {
  g_q.push(in());
  out(g_b.step(g_q, in()));
}
#elif defined(PTP_PROBE_PFIRSMC_OURS)
using Q = ptp::LookaheadQueue<T, 11, 8>;
ptp::PositionLoop<T, Q, ptp::PControl<T>, ptp::FirIncrement<T, 10, 8>, ptp::OnePoleTail<T>,
                  ptp::SlidingMode<T> >
    g_b;
Q g_q;
void setup() {
  fw::require(g_b.block<0>().set_params({.kp = 3.2768}), "probe set_params");
  typename ptp::FirIncrement<T, 10, 8>::Params p{};
  for (std::size_t i = 0; i < 18; ++i) p.c[i] = 0.1 * static_cast<double>(i) - 0.9;
  fw::require(g_b.block<1>().set_params(p), "probe set_params");
  fw::require(g_b.block<2>().set_params({.pole = 0.95, .gain = 1.07}), "probe set_params");
  fw::require(g_b.block<3>().set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0}),
              "probe set_params");
}
void step() {
  g_q.push(in());
  out(g_b.step(g_q, in()));
}
#else  // PTP_PROBE_NONE: the baseline image
volatile ptp::Status g_none_status = ptp::Status::ok;
void setup() { fw::require(g_none_status, "none"); }  // the same error report as every probe: it cancels
void step() { out(in()); }                            // the same conversions as every probe, so they cancel
#endif
}  // namespace

// SysTick (SYST_CSR/RVR/CVR). Under QEMU with -icount shift=0 one instruction is 1 ns of virtual
// time and SysTick runs at 25 MHz: one tick per 40 instructions (docs/benchmarks.md).
#define SYST_CSR (*reinterpret_cast<volatile std::uint32_t*>(0xE000E010u))
#define SYST_RVR (*reinterpret_cast<volatile std::uint32_t*>(0xE000E014u))
#define SYST_CVR (*reinterpret_cast<volatile std::uint32_t*>(0xE000E018u))
constexpr int kSteps = 10000;

int main() {
  g_src.init(0.5);
  setup();
  for (int i = 0; i < 16; ++i) step();  // warm up (first-call paths)
  SYST_RVR = 0x00FFFFFFu;
  SYST_CVR = 0u;
  SYST_CSR = 5u;  // enable, processor clock
  const std::uint32_t t0 = SYST_CVR;
  for (int i = 0; i < kSteps; ++i) step();
  const std::uint32_t t1 = SYST_CVR;
  fw::metric("steps", kSteps);
  fw::metric("systick_ticks", static_cast<std::int64_t>((t0 - t1) & 0x00FFFFFFu));
  return 0;
}
