// SPDX-License-Identifier: MIT
// Blocks configured at compile time (constinit, ptp/core/compile_time.hpp): the same coefficients
// and the same steps as blocks configured at run time, for Q15.16 and float; the constexpr math
// against <cmath>.
#include <ptp/core/compile_time.hpp>
#include <ptp/detail/cx_math.hpp>
#include <ptp/loop/lookahead_queue.hpp>
#include <ptp/loop/position_loop.hpp>
#include <ptp/paper1/fir.hpp>
#include <ptp/paper1/p_control.hpp>
#include <ptp/paper1/sliding_mode.hpp>
#include <ptp/paper2/nctf_controller.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace {

using Q16 = ptp::fixed<std::int32_t, 16>;
constexpr std::size_t kM = 16;

constexpr ptp::NctfControllerParams<kM> nctf_params() {
  ptp::NctfControllerParams<kM> p;
  p.nct.spacing = 0.5;
  for (std::size_t i = 0; i < kM; ++i)
    p.nct.rate[i] = 0.2 * static_cast<double>(i) + 0.01 * static_cast<double>(i * i);
  p.nct.alpha = 0.4;
  p.pi = {.kp = 4.616, .ki_per_s = 3278.0, .output_limit = 6.0, .sample_rate_hz = 5000.0};
  p.notch = {.freq_hz = 259.2,
             .zeta = 1.0,
             .sample_rate_hz = 5000.0,
             .d_micro = 0.211,
             .hysteresis = 0.5,
             .require_rest = true,
             .rest_rate = 1e-6,
             .fade_samples = 16,
             .dwell_samples = 10};
  p.use_notch = true;
  return p;
}
constexpr auto kNctf = nctf_params();

template <class T>
using Nctf = ptp::NctfController<T, kM, ptp::nctf::ContinuousMotion>;
constinit Nctf<Q16> g_nctf_q16 = ptp::make_configured<Nctf<Q16>>(kNctf);
constinit Nctf<float> g_nctf_float = ptp::make_configured<Nctf<float>>(kNctf);

template <class T>
using FirLoop = ptp::PositionLoop<T, ptp::LookaheadQueue<T, 3, 4>, ptp::PControl<T>, ptp::Fir<T, 3, 4>,
                                  ptp::SlidingMode<T>>;
constexpr ptp::FirParams<7> kFir{.w = {0.02, -0.11, 0.5, 0.9, -0.6, 0.3, -1.01}};  // sum w = 0
template <class T>
consteval FirLoop<T> make_fir_loop() {
  FirLoop<T> l;
  ptp::require_configured(l.template block<0>().set_params({.kp = 1.6}));
  ptp::require_configured(l.template block<1>().set_params(kFir));
  ptp::require_configured(
      l.template block<2>().set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 0.3}));
  return l;
}
constinit FirLoop<Q16> g_fir_q16 = make_fir_loop<Q16>();
constinit FirLoop<float> g_fir_float = make_fir_loop<float>();

template <class T>
double d(T v) {
  return ptp::to_double(v);
}

// The same inputs through the compile-time and the run-time configured controller.
template <class T>
void same_steps(Nctf<T>& at_compile_time, double tol) {
  Nctf<T> at_run_time;
  ASSERT_EQ(at_run_time.set_params(kNctf), ptp::Status::ok);
  ASSERT_TRUE(at_compile_time.ready());
  for (int k = 0; k < 3000; ++k) {
    const double x = 0.5 * std::sin(0.003 * k) + (k > 2000 ? 0.1 : 0.0);  // moves, then rests near 0.1
    const double r = k > 2000 ? 0.1 : 0.5 * std::sin(0.003 * k + 0.01);
    const double rate = k > 2000 ? 0.0 : 0.5 * 0.003 * 5.0 * std::cos(0.003 * k);
    const T a = at_compile_time.step(ptp::from_double<T>(r - x), ptp::from_double<T>(rate),
                                     ptp::from_double<T>(rate * 0.9));
    const T b = at_run_time.step(ptp::from_double<T>(r - x), ptp::from_double<T>(rate),
                                 ptp::from_double<T>(rate * 0.9));
    ASSERT_NEAR(d(a), d(b), tol) << "step " << k;
  }
}

TEST(CompileTime, CmNctfWithNotchQ16IsBitExact) { same_steps(g_nctf_q16, 0.0); }
TEST(CompileTime, CmNctfWithNotchFloat) { same_steps(g_nctf_float, 1e-5); }

template <class T>
void same_fir_loop(FirLoop<T>& at_compile_time) {
  FirLoop<T> at_run_time;
  ASSERT_EQ(at_run_time.template block<0>().set_params({.kp = 1.6}), ptp::Status::ok);
  ASSERT_EQ(at_run_time.template block<1>().set_params(kFir), ptp::Status::ok);
  ASSERT_EQ(
      at_run_time.template block<2>().set_params({.lambda_per_sample = 1.0, .delta = 8.0, .f_max = 0.3}),
      ptp::Status::ok);
  ptp::LookaheadQueue<T, 3, 4> qa, qb;
  for (int k = 0; k < 500; ++k) {
    const ptp::Position ref = ptp::Position::from_double(20.0 * std::sin(0.02 * k));
    (void)qa.push(ref);
    (void)qb.push(ref);
    const ptp::Position x = ptp::Position::from_double(19.0 * std::sin(0.02 * k - 0.05));
    ASSERT_EQ(d(at_compile_time.step(qa, x)), d(at_run_time.step(qb, x))) << "step " << k;
  }
}
TEST(CompileTime, PFirSmcLoopQ16) { same_fir_loop(g_fir_q16); }
TEST(CompileTime, PFirSmcLoopFloat) { same_fir_loop(g_fir_float); }

// cx:: at compile time against <cmath> at run time, over the arguments the designs use.
constexpr double xs[] = {1e-6, 0.01, 0.163, 0.5, 0.785, 1.0, 1.5, 2.4, 3.1, -0.7, -2.2, 6.0, 12.5};
TEST(CompileTime, ConstexprMathMatchesCmath) {
  constexpr auto at_compile_time = [] {
    std::array<std::array<double, 4>, std::size(xs)> r{};
    for (std::size_t i = 0; i < std::size(xs); ++i)
      r[i] = {ptp::cx::sin(xs[i]), ptp::cx::cos(xs[i]), ptp::cx::tan(xs[i]), ptp::cx::exp(-xs[i])};
    return r;
  }();
  for (std::size_t i = 0; i < std::size(xs); ++i) {
    const double x = xs[i];
    EXPECT_NEAR(at_compile_time[i][0], std::sin(x), 4e-16 * std::fmax(1.0, std::fabs(x))) << x;
    EXPECT_NEAR(at_compile_time[i][1], std::cos(x), 4e-16 * std::fmax(1.0, std::fabs(x))) << x;
    EXPECT_NEAR(at_compile_time[i][2], std::tan(x), 1e-15 * std::fmax(1.0, std::fabs(std::tan(x)))) << x;
    EXPECT_NEAR(at_compile_time[i][3], std::exp(-x), 1e-15 * std::exp(-x)) << x;
  }
  static_assert(!ptp::cx::isfinite(std::numeric_limits<double>::infinity()));
  static_assert(!ptp::cx::isfinite(std::numeric_limits<double>::quiet_NaN()));
  static_assert(ptp::cx::isfinite(1e308) && ptp::cx::fabs(-2.5) == 2.5);
}

}  // namespace
