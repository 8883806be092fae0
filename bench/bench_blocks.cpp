// SPDX-License-Identifier: MIT
// Host loop-timing benchmarks: every block's step() and the composed controller steps, for
// float, double, Q15 (where it applies) and Q15.16, and the same algorithms written the usual
// way (bench/baseline.hpp) in the same run, for ratios. Run by tools/run_benchmarks.sh.
#include <benchmark/benchmark.h>

#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/fir_increment.hpp>
#include <ptp/paper1/ilc.hpp>
#include <ptp/paper1/one_pole_tail.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/paper2/jump_gate.hpp>
#include <ptp/paper2/nctf_controller.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "baseline.hpp"
#include "kernels.hpp"

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;
using Q15 = ptp::q15;

// Inputs that change every sample (nothing can be folded away).
template <class T>
struct Inputs {
  std::array<T, 1024> v{};
  explicit Inputs(double scale) {
    for (std::size_t i = 0; i < v.size(); ++i)
      v[i] = ptp::from_double<T>(scale * std::sin(0.01 * static_cast<double>(i)));
  }
  T operator[](std::size_t i) const { return v[i & 1023u]; }
};
// Absolute positions in counts that change every sample, far from the origin (1e9 counts).
struct Positions {
  std::array<ptp::Position, 1024> v{};
  explicit Positions(double scale) {
    for (std::size_t i = 0; i < v.size(); ++i)
      v[i] = ptp::Position::from_double(1e9 + scale * std::sin(0.01 * static_cast<double>(i)));
  }
  ptp::Position operator[](std::size_t i) const { return v[i & 1023u]; }
};

/// A block configured from its parameters; a rejected set marks the benchmark as an error.
template <class B>
B configured(benchmark::State& st, const typename B::Params& p) {
  B b;
  if (ptp::is_error(b.set_params(p))) st.SkipWithError(b.last_error().field);
  return b;
}

template <class T, std::size_t N1, std::size_t N2>
void BM_Fir(benchmark::State& st) {
  ptp::Fir<T, N1, N2> fir;
  typename ptp::Fir<T, N1, N2>::Params p{};
  for (std::size_t i = 0; i < N1 + N2; ++i) p.w[i] = 0.5 / static_cast<double>(i + 1) * ((i % 2) ? -1 : 1);
  (void)fir.set_params(p);
  ptp::LookaheadQueue<T, N1, N2> q;
  const Positions in(0.5);
  q.prime(in[0]);
  std::size_t k = 0;
  for (auto _ : st) {
    (void)q.push(in[k++]);
    benchmark::DoNotOptimize(fir.step(q));
  }
  st.counters["taps"] = static_cast<double>(N1 + N2);
}
BENCHMARK_TEMPLATE(BM_Fir, float, 3, 4);
BENCHMARK_TEMPLATE(BM_Fir, double, 3, 4);
BENCHMARK_TEMPLATE(BM_Fir, Q15, 3, 4);
BENCHMARK_TEMPLATE(BM_Fir, Q16, 3, 4);
BENCHMARK_TEMPLATE(BM_Fir, float, 10, 8);
BENCHMARK_TEMPLATE(BM_Fir, Q16, 10, 8);
BENCHMARK_TEMPLATE(BM_Fir, float, 16, 16);
BENCHMARK_TEMPLATE(BM_Fir, Q16, 16, 16);
BENCHMARK_TEMPLATE(BM_Fir, float, 32, 32);
BENCHMARK_TEMPLATE(BM_Fir, Q16, 32, 32);

template <class T>
void BM_FirIncrement(benchmark::State& st) {
  ptp::FirIncrement<T, 10, 8> fir;
  typename ptp::FirIncrement<T, 10, 8>::Params p{};
  for (std::size_t i = 0; i < 18; ++i) p.c[i] = 0.1 * static_cast<double>(i) - 0.9;
  (void)fir.set_params(p);
  ptp::LookaheadQueue<T, 11, 8> q;
  const Positions in(100.0);
  q.prime(in[0]);
  std::size_t k = 0;
  for (auto _ : st) {
    (void)q.push(in[k++]);
    benchmark::DoNotOptimize(fir.step(q));
  }
}
BENCHMARK_TEMPLATE(BM_FirIncrement, float);
BENCHMARK_TEMPLATE(BM_FirIncrement, double);
BENCHMARK_TEMPLATE(BM_FirIncrement, Q16);

template <class T>
void BM_P(benchmark::State& st) {
  ptp::PControl<T> p;
  if (ptp::is_error(p.set_params({.kp = 3.2768}))) st.SkipWithError("PControl params");
  const Inputs<T> in(100.0);
  std::size_t k = 0;
  for (auto _ : st) benchmark::DoNotOptimize(p.step(in[k++]));
}
BENCHMARK_TEMPLATE(BM_P, float);
BENCHMARK_TEMPLATE(BM_P, double);
BENCHMARK_TEMPLATE(BM_P, Q16);

template <class T>
void BM_Smc(benchmark::State& st) {
  ptp::SlidingMode<T> s;
  if (ptp::is_error(s.set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0})))
    st.SkipWithError("SlidingMode params");
  const Inputs<T> in(100.0);
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.step(in[k] - in[k + 7]));
    ++k;
  }
}
BENCHMARK_TEMPLATE(BM_Smc, float);
BENCHMARK_TEMPLATE(BM_Smc, double);
BENCHMARK_TEMPLATE(BM_Smc, Q16);

template <class T, std::size_t N>
void BM_IlcStep(benchmark::State& st) {
  auto ilc = configured<ptp::Ilc<T, N, 1>>(
      st, {.k = 3.0, .tau_samples = 5, .cutoff_hz = 150.0, .sample_rate_hz = 1000.0});
  const Inputs<T> in(10.0);
  std::size_t k = 0;
  for (auto _ : st) {
    if (ilc.position() >= N) ilc.begin_cycle();
    benchmark::DoNotOptimize(ilc.step(in[k++]));
  }
  st.counters["N"] = static_cast<double>(N);
}
BENCHMARK_TEMPLATE(BM_IlcStep, float, 160);
BENCHMARK_TEMPLATE(BM_IlcStep, Q16, 160);
BENCHMARK_TEMPLATE(BM_IlcStep, float, 1000);
BENCHMARK_TEMPLATE(BM_IlcStep, Q16, 1000);

template <class T, std::size_t N>
void BM_IlcEndCycle(benchmark::State& st) {
  auto ilc = configured<ptp::Ilc<T, N, 1>>(
      st, {.k = 3.0, .tau_samples = 5, .cutoff_hz = 150.0, .sample_rate_hz = 1000.0});
  const Inputs<T> in(10.0);
  for (std::size_t k = 0; k < N; ++k) (void)ilc.step(in[k]);
  for (auto _ : st) {
    benchmark::DoNotOptimize(ilc.end_cycle());
    ilc.reset();  // keep the memory bounded
  }
  st.counters["N"] = static_cast<double>(N);
}
BENCHMARK_TEMPLATE(BM_IlcEndCycle, float, 160);
BENCHMARK_TEMPLATE(BM_IlcEndCycle, Q16, 160);
BENCHMARK_TEMPLATE(BM_IlcEndCycle, float, 1000);
BENCHMARK_TEMPLATE(BM_IlcEndCycle, Q16, 1000);

template <std::size_t M>
ptp::NctTableParams<M> nct_params() {
  ptp::NctTableParams<M> p;
  p.spacing = 5000.0 / static_cast<double>(M - 1);
  p.alpha = 0.05;
  for (std::size_t i = 1; i < M; ++i)
    p.rate[i] = std::min(0.05 * p.spacing * static_cast<double>(i),
                         std::sqrt(0.3 * p.spacing * static_cast<double>(i)));
  return p;
}
template <class T, std::size_t M>
void BM_Nct(benchmark::State& st) {
  auto t = configured<ptp::NctTable<T, M>>(st, nct_params<M>());
  const Inputs<T> in(2000.0);
  std::size_t k = 0;
  for (auto _ : st) benchmark::DoNotOptimize(t.rate(in[k++]));
  st.counters["M"] = static_cast<double>(M);
}
BENCHMARK_TEMPLATE(BM_Nct, float, 64);
BENCHMARK_TEMPLATE(BM_Nct, float, 256);
BENCHMARK_TEMPLATE(BM_Nct, float, 1024);
BENCHMARK_TEMPLATE(BM_Nct, double, 256);
BENCHMARK_TEMPLATE(BM_Nct, Q16, 64);
BENCHMARK_TEMPLATE(BM_Nct, Q16, 256);
BENCHMARK_TEMPLATE(BM_Nct, Q16, 1024);

template <class T>
void BM_PiFreeze(benchmark::State& st) {
  auto pi = configured<ptp::PiFreeze<T>>(
      st, {.kp = 4.6, .ki_per_s = 3.3e3, .output_limit = 6.0, .sample_rate_hz = 5000.0});
  const Inputs<T> in(1.0);
  std::size_t k = 0;
  for (auto _ : st) benchmark::DoNotOptimize(pi.step(in[k++]));
}
BENCHMARK_TEMPLATE(BM_PiFreeze, float);
BENCHMARK_TEMPLATE(BM_PiFreeze, double);
BENCHMARK_TEMPLATE(BM_PiFreeze, Q16);

template <class T>
void BM_Notch(benchmark::State& st) {
  auto n = configured<ptp::ConditionalNotch<T>>(st, {.freq_hz = 259.0,
                                                     .zeta = 1.0,
                                                     .sample_rate_hz = 5000.0,
                                                     .d_micro = 10.0,
                                                     .hysteresis = 0.5,
                                                     .require_rest = true,
                                                     .rest_rate = 0.01,
                                                     .fade_samples = 16,
                                                     .dwell_samples = 0});
  const Inputs<T> in(1.0);
  std::size_t k = 0;
  for (auto _ : st) benchmark::DoNotOptimize(n.step(in[k++], T{}, T{}));  // active path
}
BENCHMARK_TEMPLATE(BM_Notch, float);
BENCHMARK_TEMPLATE(BM_Notch, double);
BENCHMARK_TEMPLATE(BM_Notch, Q16);

template <class T>
void BM_JumpGate(benchmark::State& st) {
  auto g = configured<ptp::JumpGate<T>>(st, {.rest_rate = 0.0});
  const Inputs<T> in(1.0);
  std::size_t k = 0;
  for (auto _ : st) benchmark::DoNotOptimize(g.step(in[k++]));
}
BENCHMARK_TEMPLATE(BM_JumpGate, float);
BENCHMARK_TEMPLATE(BM_JumpGate, Q16);

// --- composed controllers ------------------------------------------------------------------
template <class T>
void BM_PFirSmc(benchmark::State& st) {  // ours: P + FirIncrement<10, 8> + tail + SMC
  using Q = ptp::LookaheadQueue<T, 11, 8>;
  ptp::PositionLoop<T, Q, ptp::PControl<T, ptp::PLimit::none>, ptp::FirIncrement<T, 10, 8>,
                    ptp::OnePoleTail<T>, ptp::SlidingMode<T>>
      loop;
  (void)loop.template block<0>().set_params({.kp = 3.2768});
  typename ptp::FirIncrement<T, 10, 8>::Params p{};
  for (std::size_t i = 0; i < 18; ++i) p.c[i] = 0.1 * static_cast<double>(i) - 0.9;
  (void)loop.template block<1>().set_params(p);
  (void)loop.template block<2>().set_params({.pole = 0.95, .gain = 1.0});
  (void)loop.template block<3>().set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 25.0});
  Q q;
  const Positions in(1000.0);
  q.prime(in[0]);
  std::size_t k = 0;
  for (auto _ : st) {
    (void)q.push(in[k + 8]);
    benchmark::DoNotOptimize(loop.step(q, in[k]));
    ++k;
  }
}
BENCHMARK_TEMPLATE(BM_PFirSmc, float);
BENCHMARK_TEMPLATE(BM_PFirSmc, double);
BENCHMARK_TEMPLATE(BM_PFirSmc, Q16);

template <class T>
void BM_PFirSmcPaper(benchmark::State& st) {  // the paper's: P + Fir<3, 4> + SMC
  using Q = ptp::LookaheadQueue<T, 3, 4>;
  ptp::PositionLoop<T, Q, ptp::PControl<T, ptp::PLimit::none>, ptp::Fir<T, 3, 4>, ptp::SlidingMode<T>> loop;
  (void)loop.template block<0>().set_params({.kp = 3.2768});
  (void)loop.template block<1>().set_params(
      {.w = {-1.4118, 3.8596, -5.5755, -0.146, -2.0807, -0.8289, 6.1833}});
  (void)loop.template block<2>().set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 100.0});
  Q q;
  const Positions in(1000.0);
  q.prime(in[0]);
  std::size_t k = 0;
  for (auto _ : st) {
    (void)q.push(in[k + 4]);
    benchmark::DoNotOptimize(loop.step(q, in[k]));
    ++k;
  }
}
BENCHMARK_TEMPLATE(BM_PFirSmcPaper, float);
BENCHMARK_TEMPLATE(BM_PFirSmcPaper, double);
BENCHMARK_TEMPLATE(BM_PFirSmcPaper, Q16);

template <class T>
void BM_CmNctf(benchmark::State& st) {
  ptp::NctfController<T, 256, ptp::nctf::ContinuousMotion> c;
  ptp::NctfControllerParams<256> p;
  p.nct = nct_params<256>();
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
  (void)c.set_params(p);
  const Inputs<T> in(1.0);
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(c.step(in[k] - in[k + 3], in[k + 1], in[k + 5]));
    ++k;
  }
}
BENCHMARK_TEMPLATE(BM_CmNctf, float);
BENCHMARK_TEMPLATE(BM_CmNctf, double);
BENCHMARK_TEMPLATE(BM_CmNctf, Q16);

// --- the baseline: the same algorithms the usual way ------------------------------------------
void BM_Baseline_Fir_7(benchmark::State& st) {
  baseline::Fir fir({-1.4, 3.9, -5.6, -0.1, -2.1, -0.8, 6.2}, 0);
  baseline::Window w(7);
  const Inputs<double> in(0.5);
  std::size_t k = 0;
  for (auto _ : st) {
    w.push(in[k++]);
    const auto& lin = w.linear();
    baseline::Input i{0, 0, 0, 0, 0, &lin};
    benchmark::DoNotOptimize(static_cast<baseline::Block&>(fir).step(i));
  }
}
BENCHMARK(BM_Baseline_Fir_7);

void BM_Baseline_PFirSmc(benchmark::State& st) {
  baseline::Loop loop;
  loop.add(std::make_unique<baseline::P>(3.2768));
  std::vector<double> c(18);
  for (std::size_t i = 0; i < 18; ++i) c[i] = 0.1 * static_cast<double>(i) - 0.9;
  loop.add(std::make_unique<baseline::FirIncrement>(c, 1));
  loop.add(std::make_unique<baseline::Smc>(1.0, 8.0, 25.0));
  baseline::Window w(19);
  const Inputs<double> in(1000.0);
  std::size_t k = 0;
  for (auto _ : st) {
    w.push(in[k + 8]);
    const auto& lin = w.linear();
    const double xr = lin[10];
    baseline::Input i{xr, in[k], xr - in[k], 0, 0, &lin};
    benchmark::DoNotOptimize(loop.step(i));
    ++k;
  }
}
BENCHMARK(BM_Baseline_PFirSmc);

void BM_Baseline_CmNctf(benchmark::State& st) {
  const auto np = nct_params<256>();
  std::vector<double> d(256), f(256);
  for (std::size_t i = 0; i < 256; ++i) {
    d[i] = np.spacing * static_cast<double>(i);
    f[i] = np.rate[i];
  }
  const auto co = ptp::ConditionalNotch<double>::design(259.0, 1.0, 5000.0);
  baseline::Chain c;
  c.add(std::make_unique<baseline::NctDeviation>(baseline::NctTable(d, f)));
  c.add(std::make_unique<baseline::PiFreeze>(4.6, 3.3, 6.0, 0.2));
  c.add(std::make_unique<baseline::Notch>(std::vector<double>{co.b0, co.b1, co.b2, co.a1, co.a2}, 0.2));
  const Inputs<double> in(1.0);
  std::size_t k = 0;
  for (auto _ : st) {
    baseline::Input i{0, 0, in[k], in[k + 1], in[k + 5], nullptr};
    benchmark::DoNotOptimize(c.step(i));
    ++k;
  }
}
BENCHMARK(BM_Baseline_CmNctf);

}  // namespace

// --- every kernel of the list (bench/kernels.hpp), on its recorded samples ----------------------------
namespace {
template <class K>
void BM_Kernel(benchmark::State& st) {
  static const auto in = ptp_bench::inputs<K>();  // converted once, outside the timed loop
  K k;
  if (ptp::is_error(k.setup())) st.SkipWithError("kernel setup");
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(k.step(in[i]));
    i = i + 1 == in.size() ? 0 : i + 1;
  }
}
#define PTP_KERNEL(name)                                                                     \
  BENCHMARK_TEMPLATE(BM_Kernel, ptp_bench::k_##name<float>)->Name("kernel/" #name "/float"); \
  BENCHMARK_TEMPLATE(BM_Kernel, ptp_bench::k_##name<Q16>)->Name("kernel/" #name "/Q15.16");
#include "kernel_list.inc"
#undef PTP_KERNEL
}  // namespace

BENCHMARK_MAIN();
