// One ptp block in an otherwise empty image: its flash and RAM cost is this image's size minus
// the `none` probe's (docs/firmware.md). Built once per block with -DPTP_PROBE_<NAME>.
// The step runs on volatile inputs so that nothing is folded away.
#include <ptp/scalar.hpp>

#include <cstdint>

#include "platform.hpp"

#if defined(PTP_PROBE_P)
#include <ptp/p_control.hpp>
#elif defined(PTP_PROBE_FIR)
#include <ptp/fir.hpp>
#include <ptp/lookahead_queue.hpp>
#elif defined(PTP_PROBE_FIR_INC)
#include <ptp/fir.hpp>
#include <ptp/lookahead_queue.hpp>
#elif defined(PTP_PROBE_SMC)
#include <ptp/smc.hpp>
#elif defined(PTP_PROBE_ILC)
#include <ptp/ilc.hpp>
#elif defined(PTP_PROBE_NCT)
#include <ptp/nct.hpp>
#elif defined(PTP_PROBE_PI)
#include <ptp/pi_freeze.hpp>
#elif defined(PTP_PROBE_NOTCH)
#include <ptp/notch.hpp>
#elif defined(PTP_PROBE_CM_NCTF)
#include <ptp/nctf.hpp>
#endif

namespace {
#if defined(PTP_FW_FLOAT)
using T = float;
#else
using T = ptp::fixed<std::int32_t, 16>;
#endif
volatile double g_in = 0.25;
volatile double g_out = 0.0;
T in() { return ptp::from_double<T>(g_in); }
void out(T v) { g_out = ptp::to_double(v); }

#if defined(PTP_PROBE_P)
ptp::PControl<T> g_b;
void setup() { (void)g_b.set_params({3.2768, 0.0}); }
void step() { out(g_b.step(in())); }
#elif defined(PTP_PROBE_FIR)
ptp::Fir<T, 3, 4> g_b;
ptp::LookaheadQueue<T, 3, 4> g_q;
void setup() { (void)g_b.set_params({{-1.4, 3.9, -5.6, -0.1, -2.1, -0.8, 6.2}}); }
void step() {
  g_q.push(in());
  out(g_b.step(g_q));
}
#elif defined(PTP_PROBE_FIR_INC)
ptp::FirIncrement<T, 10, 8> g_b;
ptp::LookaheadQueue<T, 11, 8> g_q;
void setup() { (void)g_b.set_params({{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8}}); }
void step() {
  g_q.push(in());
  out(g_b.step(g_q));
}
#elif defined(PTP_PROBE_SMC)
ptp::SlidingMode<T> g_b;
void setup() { (void)g_b.set_params({1.0, 8.0, 25.0}); }
void step() { out(g_b.step(in(), in())); }
#elif defined(PTP_PROBE_ILC)
ptp::Ilc<T, 160, 1> g_b;
void setup() { (void)g_b.set_params({3.0, 5, 150.0, 1000.0, false}); }
void step() {
  out(g_b.step(in()));
  if (g_b.position() >= 160) (void)g_b.end_cycle();
}
#elif defined(PTP_PROBE_NCT)
ptp::NctTable<T, 256> g_b;
void setup() {
  ptp::NctParams<256> p;
  p.spacing = 20.0;
  p.alpha = 0.05;
  for (std::size_t i = 1; i < 256; ++i) p.rate[i] = static_cast<double>(i) * 0.2;
  (void)g_b.set_params(p);
}
void step() { out(g_b.rate(in())); }
#elif defined(PTP_PROBE_PI)
ptp::PiFreeze<T> g_b;
void setup() { (void)g_b.set_params({4.6, 3.3, 6.0, 0.2}); }
void step() { out(g_b.step(in())); }
#elif defined(PTP_PROBE_NOTCH)
ptp::ConditionalNotch<T> g_b;
void setup() { (void)g_b.set_params({259.0, 1.0, 5000.0, 1.0, 0.5, true, 0.01, 16, 0}); }
void step() { out(g_b.step(in(), in(), T{})); }
#elif defined(PTP_PROBE_CM_NCTF)
ptp::NctfController<T, 256, ptp::nctf::ContinuousMotion> g_b;
void setup() {
  ptp::NctfParams<256> p;
  p.nct.spacing = 20.0;
  p.nct.alpha = 0.05;
  for (std::size_t i = 1; i < 256; ++i) p.nct.rate[i] = static_cast<double>(i) * 0.2;
  p.pi = {4.6, 3.3, 6.0, 0.2};
  p.notch = {259.0, 1.0, 5000.0, 0.2, 0.5, true, 0.01, 16, 100};
  p.use_notch = true;
  (void)g_b.set_params(p);
}
void step() { out(g_b.step(in(), in(), in(), in())); }
#else  // PTP_PROBE_NONE: the baseline image
void setup() {}
void step() { out(in()); }  // the same conversions as every probe, so they cancel
#endif
}  // namespace

int main() {
  setup();
  for (int i = 0; i < 1000; ++i) step();
  return 0;
}
