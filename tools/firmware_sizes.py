#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Flash and RAM of the firmware images, per example and per block (block = its probe image
minus the empty probe), from the `arm-none-eabi-size -A` reports of the ctest firmware builds.

    /usr/bin/python3 tools/firmware_sizes.py BUILD_TESTS_DIR > table.md
"""
import os
import sys

CORES = ["m0plus", "m3", "m4f", "m7", "m33"]
EXAMPLES = ["fw_fir_smc", "fw_learn_run", "fw_cm_nctf"]
_KERNELS = os.path.join(os.path.dirname(__file__), "..", "bench", "kernels.hpp")
with open(_KERNELS) as _f:  # the kernel list: its "//@ probe,size,label" lines, after the title line
    _rows = [line[4:].rstrip("\n").split(",", 2) for line in _f if line.startswith("//@ ")][1:]
BLOCKS = [(p, label) for p, size, label in _rows if size == "yes"]  # the probe list of the firmware build
STATIC = [("nctf", "CM-NCTF + notch (NCT 64)"), ("fir", "P + Fir<3,4> + SMC"),
          ("ours", "P + FirIncrement<10,8> + tail + SMC")]


def size(path):
    sec = {}
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 2 and parts[0].startswith(".") and parts[1].isdigit():
                sec[parts[0]] = int(parts[1])
    flash = sum(sec.get(s, 0) for s in (".vectors", ".text", ".ARM.exidx", ".init_array", ".data"))
    ram = sec.get(".data", 0) + sec.get(".bss", 0)
    return flash, ram


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    d = sys.argv[1]
    rep = lambda core, name: os.path.join(d, "firmware-" + core, name + ".elf.size.txt")  # noqa: E731
    print("| example | " + " | ".join(f"{c} flash / RAM" for c in CORES) + " |")
    print("| --- |" + " --- |" * len(CORES))
    for ex in EXAMPLES:
        cells = []
        for c in CORES:
            f, r = size(rep(c, ex))
            cells.append(f"{f} / {r}")
        print(f"| {ex} | " + " | ".join(cells) + " |")
    print()
    print("| block (one step() in a loop, minus the empty image) | " + " | ".join(f"{c} flash / "
          "RAM" for c in CORES) + " |")
    print("| --- |" + " --- |" * len(CORES))
    base = {c: size(rep(c, "probe_none")) for c in CORES}
    for key, label in BLOCKS:
        cells = []
        for c in CORES:
            f, r = size(rep(c, "probe_" + key))
            cells.append(f"{f - base[c][0]} / {r - base[c][1]}")
        print(f"| {label} | " + " | ".join(cells) + " |")
    print()
    # the loops configured at compile time (06_static.cpp: no set_params, no design math), and
    # the M0+'s MinSizeRel build of firmware.lean.m0plus where it has run
    lean = os.path.join(d, "firmware-m0plus-lean")
    have_lean = os.path.exists(os.path.join(lean, "fw_static_ours.elf.size.txt"))
    lean_head = " | m0plus MinSizeRel flash / RAM |" if have_lean else " |"
    print("| configured at compile time (fw_static_*, minus fw_static_none) | " +
          " | ".join(f"{c} flash / RAM" for c in CORES) + lean_head)
    print("| --- |" + " --- |" * (len(CORES) + (1 if have_lean else 0)))
    for key, label in STATIC:
        cells = []
        for c in CORES:
            f, r = size(rep(c, "fw_static_" + key))
            f0, r0 = size(rep(c, "fw_static_none"))
            cells.append(f"{f - f0} / {r - r0}")
        if have_lean:
            if os.path.exists(os.path.join(lean, f"fw_static_{key}.elf.size.txt")):
                f, r = size(os.path.join(lean, f"fw_static_{key}.elf.size.txt"))
                f0, r0 = size(os.path.join(lean, "fw_static_none.elf.size.txt"))
                cells.append(f"{f - f0} / {r - r0}")
            else:
                cells.append("-")
        print(f"| {label} | " + " | ".join(cells) + " |")
    print()
    print("empty image (vectors, startup, semihosting, the loop): " +
          ", ".join(f"{c} {base[c][0]} / {base[c][1]}" for c in CORES) + " bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
