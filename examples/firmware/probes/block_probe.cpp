// SPDX-License-Identifier: MIT
// One kernel of bench/kernels.hpp (a ptp block, a composed controller or a hand-written peer)
// in an otherwise empty image, built once per line of the kernel list (bench/kernels.hpp) with
// -DPTP_KERNEL=k_<name>.
//
// Size image (default): the step runs on volatile inputs; its flash and RAM cost is this
// image's size minus the `none` image's (docs/firmware.md).
//
// Count image (-DPTP_COUNT=1): the step runs once per recorded closed-loop sample
// (bench/recorded_inputs.hpp), between two marker calls; QEMU's instruction trace
// (tests/firmware/count.cmake) counts the instructions between the markers for every single
// step, and the regime marker after each step says which branch it took. Every kernel, the
// empty `none` included, is the same out-of-line call `kernel_step(&sample)`, so the call and
// loop overhead cancel exactly when none's count is subtracted. A kernel with verify() is then
// checked against a plain reference loop on the target (block_verify.cpp; count.cmake fails on
// a mismatch).
#include <ptp/axis/position.hpp>
#include <ptp/core/scalar.hpp>

#include <cstdint>
#include <type_traits>

#include "../../../bench/kernels.hpp"
#include "../support/platform.hpp"

#if !defined(PTP_KERNEL)
#error "build with -DPTP_KERNEL=k_<name> (examples/firmware/CMakeLists.txt does)"
#endif

namespace {
using K = ptp_bench::PTP_KERNEL<fw::Scalar>;
using S = typename K::Scalar;
using Input = typename K::Input;

K g_k;
[[maybe_unused]] volatile std::uint32_t g_sink = 0;
[[maybe_unused]] volatile float g_sink_float = 0.0f;

// A float goes to a volatile float: one store from wherever the value is (the empty kernel's
// is a word it loaded). Through the uint32 below, GCC 12 sometimes moved a float returned in s0
// over the stack (sub sp, vstr, ldr, add sp): four instructions of this harness, not of the kernel.
template <class V>
void sink(V x) {
  if constexpr (std::is_same_v<V, float>) {
    g_sink_float = x;
  } else if constexpr (std::is_same_v<V, ptp::Position>) {  // a generator's: both words matter
    g_sink = static_cast<std::uint32_t>(x.raw()) ^ static_cast<std::uint32_t>(x.raw() >> 32);
  } else {
    std::uint32_t u = 0;
    if constexpr (ptp::scalar_traits<V>::is_fixed)
      u = static_cast<std::uint32_t>(x.raw());
    else
      __builtin_memcpy(&u, &x, sizeof(u) < sizeof(x) ? sizeof(u) : sizeof(x));
    g_sink = u;
  }
}

}  // namespace

// The timed call: one step on one sample, its output stored (the same for every kernel). It
// must stay a real call with this signature: GCC's noipa stops it from being cloned with the
// input fields passed in registers (IPA-SRA would move their loads out of the measured call);
// Clang changes no signature of a function with external linkage.
#if defined(__clang__)
__attribute__((noinline)) void kernel_step(const Input* in);
#else
__attribute__((noinline, noipa)) void kernel_step(const Input* in);
#endif
void kernel_step(const Input* in) { sink(g_k.step(*in)); }

#if defined(PTP_COUNT)
#if defined(PTP_VERIFY)
// The kernel's check against a plain reference loop (block_verify.cpp): in a translation unit
// of its own, so that its calls of the kernel's blocks leave the compiler's inlining of the
// counted step in this one as it is without the check.
unsigned ptp_kernel_verify();
#else
// A kernel with a check must be listed in PTP_FW_VERIFIED (examples/firmware/CMakeLists.txt),
// or its check would silently never run.
template <class Kernel>
concept HasVerify = requires {
  Kernel::verify();
};
static_assert(!HasVerify<K>, "this kernel has verify(): add it to PTP_FW_VERIFIED");
#endif
// Markers for the trace: distinct bodies, so no identical-code folding merges them.
extern "C" {
volatile std::uint32_t g_mark = 0;
__attribute__((noinline)) void ptp_mark_begin() { g_mark = 1; }
__attribute__((noinline)) void ptp_mark_end() { g_mark = 2; }
__attribute__((noinline)) void ptp_regime_0() { g_mark = 10; }
__attribute__((noinline)) void ptp_regime_1() { g_mark = 11; }
__attribute__((noinline)) void ptp_regime_2() { g_mark = 12; }
__attribute__((noinline)) void ptp_regime_3() { g_mark = 13; }
}
namespace {
constexpr auto kInputs = ptp_bench::inputs<K>();  // in flash, in the kernel's own type
static_assert(K::regimes.size() <= 4, "four regime markers");
void (*const kRegime[4])() = {ptp_regime_0, ptp_regime_1, ptp_regime_2, ptp_regime_3};

// Stack high-water mark of the steps: main paints the free stack below its own stack pointer
// before the loop and looks for the deepest word a step overwrote.
constexpr std::uint32_t kPaint = 0xA5A5A5A5u, kPaintWords = 512;
}  // namespace

int main() {
  fw::require(g_k.setup(), "kernel setup");
  volatile std::uint32_t* sp = nullptr;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  for (std::uint32_t i = 1; i <= kPaintWords; ++i) sp[-static_cast<std::int32_t>(i)] = kPaint;
  for (unsigned pass = 0; pass < K::passes; ++pass) {
    for (const Input& in : kInputs) {
      ptp_mark_begin();
      kernel_step(&in);
      ptp_mark_end();
      kRegime[g_k.regime()]();
    }
  }
  std::uint32_t deepest = 0;  // before any other call writes below sp
  for (std::uint32_t i = 1; i <= kPaintWords; ++i)
    if (sp[-static_cast<std::int32_t>(i)] != kPaint) deepest = i;
  fw::metric("steps", static_cast<std::int64_t>(kInputs.size() * K::passes));
#if defined(PTP_VERIFY)
  fw::metric("verify_mismatches", static_cast<std::int64_t>(ptp_kernel_verify()));
#else
  fw::metric("verify_mismatches", -1);  // no check for this kernel (count.cmake requires the line)
#endif
  fw::metric("stack_bytes", static_cast<std::int64_t>(deepest * 4u));
  for (std::size_t r = 0; r < K::regimes.size(); ++r) {  // the names behind ptp_regime_<r>
    fw::metric("regime", static_cast<std::int64_t>(r));
    fw::write(K::regimes[r]);
    fw::write("\n");
  }
  return 0;
}

#else  // the size image
namespace {
volatile std::uint32_t g_seed = 1;
S next() {  // a value that changes every call and cannot be folded
  g_seed = g_seed * 1664525u + 1013904223u;
  return ptp::from_double<S>(static_cast<double>(static_cast<std::int32_t>(g_seed >> 20) - 2048) / 4096.0);
}
ptp::Position next_position() {  // counts with a fraction, from integers only
  g_seed = g_seed * 1664525u + 1013904223u;
  return ptp::Position::from_raw(static_cast<std::uint64_t>(static_cast<std::int32_t>(g_seed)) << 12);
}
template <class I>
I make_input() {
  if constexpr (std::is_same_v<I, ptp_bench::In1<S> >)
    return {next_position(), next_position().counts(), next()};
  else
    return {next_position(), next_position().counts(), next(), next(), next(), next(), next()};
}
}  // namespace

int main() {
  fw::require(g_k.setup(), "kernel setup");
  for (int i = 0; i < 1000; ++i) {
    const Input in = make_input<Input>();
    kernel_step(&in);
  }
  return 0;
}
#endif
