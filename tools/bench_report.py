#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""docs/benchmarks.md (stdout) and benchmarks.json from tools/run_benchmarks.sh's raw results.

    /usr/bin/python3 tools/bench_report.py RESULTS_DIR > docs/benchmarks.md
"""
import json
import os
import platform
import subprocess
import sys

def cmd(c):
    try:
        return subprocess.run(c, capture_output=True, text=True, shell=True).stdout.strip().splitlines()[0]
    except Exception:  # noqa: BLE001
        return "?"


# What limits the target counts: prose from reading the disassembly, kept with the tables.
LIMITS = """\
### What limits them (from the disassembly: `arm-none-eabi-objdump -d -C count_<kernel>.elf`)

- **Integer positions: what a position costs.** A kernel fed by the queue pushes an absolute
  position (`ptp::Position`, counts in Q32.32) and forms its error from the encoder's count. The
  push takes the exact 64-bit increment (`ldrd`, `subs`, `sbc`), converts it to float in four
  instructions (one `vmov` of both words into a register pair, `vcvt.f32.s32` of the counts,
  `vcvt.f32.u32 #32` of the fraction, `vadd`: `detail::q32_32_to_float`, where GCC and Clang emit
  six), and moves the line of the Future + 1 positions with one `vmov`, `vldm` and `vstm`
  (detail/block_moves.hpp; as a ring it took 13). The increments' line of a float queue is a `ShiftLine`
  up to 33 floats on these cores, moved in blocks of 8 (two instructions each, no head arithmetic
  or wrap; the 18 increments of Q<11,8> were a `MirroredRing`). The error is one `subs` of the
  counts and the same conversion. P in a `PositionLoop` (`p_loop`) is 20.0 on M4F with GCC
  against 17.0 for the loop on float positions before (whose push clamped its input), and 91.6
  against 83.9 on M0+. The
  composed loops against the code before (M4F, GCC): P + Fir<3,4> + SMC 52.4 to 62.4,
  P + FirIncrement<10,8> + tail + SMC 105.2 to 109.2, CM-NCTF in its loop 91.3 to 102.3 (two
  conversions, each scaled to um: one `vmul` more each), the 7-tap FIR + push 25 to 34. On M0+
  (Q15.16, GCC): P + Fir<3,4> + SMC 565.7 to 588.4, ours 1464.8 to 1231.1 (FirIncrement now sums
  its coefficients over the queue's increments, and their bound selects the int32 sum), CM-NCTF
  463.9 to 604.1: a scaled conversion (0.00124 um per count) takes a 32 x 32 -> 64-bit product,
  four `muls` and their sums on this core, twice per step; with `Units::counts` (the gains in
  per-count units) a conversion is shifts. Fixed point below 2^15 counts runs in 32-bit
  arithmetic (Q16.16: one `smull` on M3/M4F, a shift on M0+ when the scale is a power of two) and
  tests its saturation in 32 bits; a saturation's report is out of line
  (`detail::report_saturated`), so no step saves registers for it. `PositionLoop::step` is
  always inlined (GCC had left it out of line once the push grew: ours 124.2, inlined 118.2), and
  so is every kernel's wrapper into the measured call, as an interrupt handler's body would be
  (`PTP_KERNEL_STEP` in bench/kernels.hpp: 114.2); the increments' `ShiftLine` and the positions
  through d0..d9 took it to 109.2. The ripple table's phase is kept in integer
  counts (a 64-bit advance and compare with the pitch, two `umull` to table points): 49.1 to 70.1;
  its worst step is the first after a reset, which takes the phase modulo the pitch (a 64-bit
  division, 80 B of stack).
- **Multiply-accumulate on M4F.** GCC 12 never emits `vmla` for Cortex-M4: with `-ffp-contract=off`
  (the ISO default, which keeps host and target rounding alike) each tap is `vmul` + `vadd`; with
  contraction allowed it emits the fused `vfma`, never `vmla`. Per the Cortex-M4 TRM `vmul` and `vadd`
  take 1 cycle each and `vfma`/`vmla` 3, so the separate pair is the faster code although it is one
  more instruction: we keep it.
- **Float loads in blocks (M4F, M7, M33).** Neither GCC 12 nor Clang 14 merges consecutive float
  loads or stores into one `vldm`/`vstm`: a 7-tap dot product was 14 `vldr` + 7 `vmul` + 6 `vadd`.
  On cores with a single-precision FPU, `ptp::dot` loads the weights and the samples in blocks of
  7 taps, one `vldm` each (into s0-s6 and s8-s14: caller-saved registers, so nothing to save), and a
  float `ShiftLine` of 4 to 8 elements pushes with one `vldm` and one `vstm`
  (include/ptp/detail/block_moves.hpp, the only inline assembly in ptp). Only the moves are assembly: the
  products and sums stay C++, in tap order, so the results are bit for bit the portable code's, and
  the count images check that on the target (every dot product from 1 to 33 taps and every
  ShiftLine from 2 to 33 elements against plain loops, and the queue's positions for look-aheads of
  0 to 10, besides the FIRs; dropping one product from a
  block's sum, as a fault, fails the check). The Cortex-M4 TRM gives a `vldm` of n registers 1 + n
  cycles and a `vldr` 2 (less when loads pipeline), so the block loads are no slower; what they
  surely save is instructions and flash. `PTP_NO_BLOCK_MOVES` turns it off. With GCC on M4F it
  took (on float positions, before the integer ones) the 7-tap FIR + push from 39 to 25,
  Fir<16,16> from 146 to 92,
  FirIncrement<10,8> from 97 to 62 (with its fixed-point-only test now compiled out for float) and
  P + Fir<3,4> + SMC from 69.5 to 58.5.
- **Float FIR + push.** A window of at most 32 bytes (the 7-tap float or Q15.16 window) is a
  `ShiftLine`; a longer one a `MirroredRing` (head arithmetic, two stores and a wrap). What remains
  beyond the taps: the push from a position (above) and the block's stored output; at 34 the FIR
  is below the hand-written peer's 46, which forms the same increment from the counts and loads one
  value per instruction. The blocks that take a T input (PI, notch, ILC, JumpGate) clamp it
  (ptp::safe_input); the queue's push did too, before positions. The clamp's in-range test for float is
  one integer compare of the bit pattern shifted left by one against the immediate of 2^40
  (float's safe limit, a power of two for this reason): `vmov`, `lsls`, `cmp`, branch, where `vabs`
  + `vcmp` needed the limit loaded and `vmrs` (1 instruction saved per clamp on M4F; on a soft-float
  core it replaces a library call). NaN and Inf fail it. The clamp's rare path is inline: as an
  out-of-line call it made every caller save `lr` and keep values in callee-saved registers (1
  instruction on the FIR, 3 on P + Fir<3,4> + SMC, 2 on CM-NCTF with GCC on M4F).
- **Q15 FIR.** When the weights' sum of |raw| values proves that an int32 sum cannot overflow (sum |w|
  < 2 for Q15), set_params selects the int32 register and the result is the same as the int64 one;
  otherwise the int64 sum. On the DSP cores two taps are one word load each and one `smlad`
  (docs/fixed_point.md has why it cannot wrap), the rounding and saturation one `ssat`, and the
  7-halfword window moves as three words and a halfword (20 instructions saved on M4F with GCC).
  The push converts the increment with a saturation test (49 on M4F with GCC); the peer shifts the
  raw difference into Q15 unchecked (it wraps beyond 4 counts per sample) and has no choice of
  register: 32. Clang 14 keeps one multiply per tap: its
  bare-metal default forbids the unaligned word loads (`-munaligned-access` allows them). The
  choice of register is one flag load and test per step (and its wide path's register pressure
  around the narrow one); `Fir<..., FirSum::narrow>` fixes the narrow register at compile time and
  refuses weights beyond its bound in set_params, so its step tests nothing: 44 against 49 on M4F
  with GCC (docs/fixed_point.md). Both rows are in the tables.
- **P + Fir<3,4> + SMC.** The SMC stores the surface s only: `output()` recomputes f_max sat(s / δ)
  from it, so a step stores one value where it stored two (with the queue's clamp, 3.7
  instructions off the kernel on M4F with GCC: 73.2 to 69.5). Inside the layer its term is
  s·(f_max/δ), one product with the slope set_params computes, and the layer test compares |s|
  with δ; it was s·(1/δ), tested against 1, then multiplied by f_max. Paper 1's P sets no output
  limit, so the kernels use `PControl<T, PLimit::none>`, whose step has no compare (v = Kp e, the
  paper's eq. 3). Both together, before integer positions: 58.5 to 52.4 on M4F with GCC, 596.8 to
  565.7 on M0+ (62.4 and 588.4 now, with the push from positions).
- **P + FirIncrement<10,8> + tail + SMC.** Its FIR is 18 taps on the queue's increments: 18 `vmul`,
  17 `vadd` and 6 block loads, about 41 instructions that no honest form shortens (`vmla` is
  slower, see above). The tail starts its sum from a product (an add of a zero cost one instruction
  and a literal: IEEE forbids folding 0 + x), and, like the SMC, stores only its state: `output()`
  recomputes c q from it (one store fewer: 115.3 to 114.3 on M4F with GCC). On float positions the
  P without a limit and the SMC's single product took it to 105.2, under the goal of 110 (M4F,
  GCC); with the push from positions (above) it is 109.2, under it still. What remains beyond the
  FIR: the increments' `ShiftLine` push (three blocks: 6 instructions and the store), the push
  from a position and the error (4 more than on float positions), the SMC's layer test (`vabs`,
  `vcmpe`, `vmrs`) and its test for its first sample. Tried and not kept (on float positions): a
  `step(queue, x)` overload that passes no velocity (ours 109.3 where it was 110.3, but GCC then
  stopped inlining P + Fir<3,4> + SMC on M4F: 53.5 to 57.4); reading the ring through `window()` so
  that the readers share its address (113.4 before, 4 B more stack).
- **CM-NCTF.** NCT lookup: `vabs`, one product, one compare that bounds the index (NaN lands on
  the last point), a conversion and the interpolation. The table stores its last point twice, so
  the top of the curve needs no branch of its own. PI: one compare of |u| serves eq. 1's freeze
  test and the output limit. Notch: off, two compares decide (set_params folds "enabled" and "rest
  required" into the thresholds). Its input is the PI's saturated output, so the controller skips
  the notch's input clamp. Switching off keeps the correction y - x of that sample and ramps it to
  zero, so a fade step costs a subtraction where it ran the filter and a cross-fade (18 instructions
  off the worst step on M4F with GCC). NctfController keeps the members its step touches ahead of
  the 1 KB table: `vldr` reaches +-1020 bytes from one base register (7 instructions saved on M4F
  with GCC). The worst steps are the ones that run the filter: notch on with the PI frozen, and
  the switch-off.
- **M0+.** A Q15.16 product is a 32 x 32 -> 64-bit multiply, which the core lacks: ptp builds it from
  four 16 x 16 `muls` on the magnitudes (about 45 instructions with the rounding and saturation,
  against a library call), and these products dominate every M0+ figure. A version on signed
  halves, which needs no magnitudes, came out no shorter: GCC 12 spills registers in its 64-bit
  sums on this core. Where one factor is a fraction (|f| < 1: the NCT's and the ripple table's
  interpolation) its raw value fits 16 bits and `scalar_traits::mul_fraction` takes two
  `muls` on the other factor's halves, bit for bit the full product (tests/test_scalar.cpp), and no
  saturation. The SMC term is one full product inside its layer (s·(f_max/δ); it was a full and a
  fraction product) and +-f_max with no product outside it. The narrow FIR sum
  keeps three sums of 16 x 16 products apart instead (`detail::dot_halves`, exact modulo 2^64,
  docs/fixed_point.md): no magnitudes and no sign fix-up per tap. With GCC it takes Fir<3,4> from
  362.6 to 318.4 and P + Fir<3,4> + SMC from 641.2 to 596.8 (Clang: 597.4 to 542.5; 565.7 and
  500.2 with the P and SMC changes above; 588.4 and 521.2 now, with the push from positions), for
  80-140 B more stack. GCC 12 still forms every
  tap's halves first and spills them; beyond 8 taps an empty asm after every 8 taps bounds that
  (Fir<32,32>: 168 B of stack where the unbounded sum took 1 KB). As a loop instead of unrolled
  the 7-tap sum took 488.
- **ILC.** The worst step is the one that runs `end_cycle()` (the between-cycle update, O(N) with the
  zero-phase band) in the same step: it must not run in the control interrupt (issue 15 moves it to
  the main loop).
- **Clang 14 against GCC 12.** Clang addresses every global by a `movw`/`movt` pair where GCC loads
  one base from the literal pool and uses offsets, so small kernels on globals cost it a few more;
  it turns the hand-written shift loop into a `memmove` call unless built with `-fno-builtin` (we do);
  it does not use the DSP halfword multiplies (`smlabb`) for the Q15 sums, so the Q15 kernels cost
  it more; the notch and the CM-NCTF step are its largest gaps. It left the blocks' steps of a
  `PositionLoop` in a call of their own behind `std::apply`'s invoke layers (28 more instructions
  for P + Fir<3,4> + SMC on M4F); the loop now sums them in one fold. On the long FIRs the two are close.
  It also kept a hot helper with a second caller out of line (the SMC's `term()`, for `step()` and
  `output()`; the notch's `step_bounded()`, for its own step and the controller's), where GCC
  inlines it. `PTP_CLANG_INLINE` (ptp/version.hpp) forces those two for Clang only, because forcing
  them for GCC measured worse (70.2 against 69.5 on P + Fir<3,4> + SMC on M4F). With Clang it gives
  CM-NCTF 90.1 / 111 to 82.1 / 102 on M4F (M33: 88.9 / 107 to 80.9 / 98), and on M0+ P + Fir<3,4> +
  SMC 603.4 to 597.4 and CM-NCTF 368.8 / 680 to 360.8 / 669, at 48 B more stack for that step
  (92 to 140 B). It forces the queue's push and the position's conversion too, which Clang left out
  of line (the Q15 FIR + push: 76 to 70 on M4F). Apart from that macro, the tables list what each
  compiler does with the same source.
- **The call itself.** `kernel_step` is `noipa` for GCC: without it GCC passed the input fields in
  registers to a specialised clone (IPA-SRA), which moved their loads out of the measured region;
  counts published before this fix were 2-4 instructions lower for that reason.
- **Inlining moves the counts.** A second call of a block's step in the same translation unit changes
  the compiler's inlining of the counted one: with the on-target check of the FIR in the count
  image's file, GCC once counted Fir<10,8> on the M0+ 8 % lower. The check of the FIR
  kernels (`verify()`, run after the counts) is therefore built in a file of its own
  (examples/firmware/probes/block_verify.cpp).
- **The composed CM-NCTF (PositionLoop).** It pushes the absolute reference into its queue (the
  exact increment, scaled to um: the reference rate) and forms the error from the laser's count,
  scaled: work the direct call receives precomputed.
"""


def main():
    d = sys.argv[1]
    host = json.load(open(os.path.join(d, "host.json")))
    med = {}
    for b in host["benchmarks"]:
        if b.get("aggregate_name") == "median":
            med[b["run_name"]] = b["real_time"]
    json.dump({"host_ns": med},
              open(os.path.join(d, "benchmarks.json"), "w"), indent=1)

    g = lambda n: med.get(n, float("nan"))  # noqa: E731
    P = print
    P("# Benchmarks")
    P()
    P("Generated by `tools/run_benchmarks.sh` (one command: host benchmarks and target instruction counts);")
    P("raw data in `build/gcc-release/bench-results/benchmarks.json`. Do not edit by hand.")
    P()
    P(f"- host: {platform.machine()}, {cmd('nproc')} cores, `{cmd('g++ --version')}`, `-O3 -DNDEBUG "
      f"-std=c++20`,")
    P("  Google Benchmark, median of 3 repetitions. A shared VM: compare ratios, not absolute nanoseconds.")
    P("- targets: exact executed instructions per step under QEMU, below.")
    P()
    P("## Host: ptp against the usual way (virtual blocks, std::vector buffers, double)")
    P()
    P("| step | ptp float | ptp double | ptp Q15.16 | baseline (double) | baseline / ptp float |")
    P("| --- | --- | --- | --- | --- | --- |")
    rows = [("7-tap FIR + window",
             "BM_Fir<float, 3, 4>", "BM_Fir<double, 3, 4>", "BM_Fir<Q16, 3, 4>", "BM_Baseline_Fir_7"),
            ("P + FIR (18 taps, increments) + SMC",
             "BM_PFirSmc<float>", "BM_PFirSmc<double>", "BM_PFirSmc<Q16>", "BM_Baseline_PFirSmc"),
            ("CM-NCTF (NCT 256, PI, notch)",
             "BM_CmNctf<float>", "BM_CmNctf<double>", "BM_CmNctf<Q16>", "BM_Baseline_CmNctf")]
    for label, f, dd, q, b in rows:
        P(f"| {label} | {g(f):.2f} ns | {g(dd):.2f} ns | {g(q):.2f} ns | {g(b):.2f} ns | "
          f"**{g(b) / g(f):.1f}x** |")
    P()
    P("Every block, host (ns per step, median):")
    P()
    P("| benchmark | ns |")
    P("| --- | --- |")
    for n, v in med.items():
        P(f"| `{n}` | {v:.2f} |")
    P()
    P("## Targets: executed instructions of every single step")
    P()
    P("Every kernel (examples/firmware/probes/probes.csv, defined once in bench/kernels.hpp: "
      "the ptp blocks, the")
    P("composed controllers and the hand-written peers) is one out-of-line call "
      "`kernel_step(&sample)`")
    P("(the kernel's own step inlined into it, as an interrupt handler's body is), stepped")
    P("once per sample recorded from closed-loop runs on the simulated plants "
      "(bench/recorded_inputs.hpp: the")
    P("paper 1 stage under P + FIR + SMC through two moves; the paper 2 X axis under CM-NCTF "
      "(the paper's law,")
    P("without a JumpGate) through a 100 um step with the current saturated and the PI frozen, a 1 um")
    P("step that switches the notch off and on, and the 5 mm circle). QEMU runs with one instruction per")
    P("translation block and logs every executed")
    P("instruction; `ptp_trace_count` counts the instructions between two marker calls around each step and")
    P("reads the regime marker after it. The empty kernel `none` (the same call, no work) is "
      "subtracted. Each step's")
    P("output goes to a volatile of its own type (a float to a float: one store, as `none`'s), so "
      "no kernel pays for")
    P("moving its result between register files. These")
    P("are **executed instructions, not cycles**: QEMU models no pipeline, wait states or FPU latency.")
    P("Deterministic: ctest `firmware.icount_repeatable.<core>` checks two runs agree, and ctest")
    P("`docs.target_tables` regenerates the section below and fails when it differs from this file.")
    P()
    P(f"Target compilers: `{cmd('arm-none-eabi-g++ --version')}` (cmake/arm-none-eabi.cmake) on")
    P(f"every core, and `{cmd('clang++ --version')}` with LLD (cmake/arm-clang.cmake, the same "
      "newlib-nano and")
    P("libstdc++ headers) on M0+, M4F and M33, one core per architecture (ARMv6-M, ARMv7E-M, ARMv8-M "
      "mainline;")
    P("M3 and M7 build with Clang too, presets `fw-m3-clang` and `fw-m7-clang`, but the test suite "
      "leaves them")
    P("out for its run time). Flags in examples/firmware/CMakeLists.txt (`-O2 -ffp-contract=off`; Clang")
    P("`-fno-builtin -fomit-frame-pointer` where GCC has `-ffreestanding`). Scalar type: Q15.16 on M0+/M3,")
    P("float on M4F/M7/M33; the Q15 rows are Q15 everywhere. Stack: the deepest word below the caller's "
      "stack")
    P("pointer that the step wrote (painted), next to the step function's own frame from "
      "`-fstack-usage`.")
    P()
    P("<!-- target-counts: begin -->")
    P("<!-- target-counts: end -->")
    P()
    P(LIMITS.rstrip("\n"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
