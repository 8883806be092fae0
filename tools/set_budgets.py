#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Write a kernel's budget lines in bench/budgets.csv from its measured counts.

  tools/set_budgets.py RESULTS KERNEL [KERNEL ...] [--replace]

RESULTS is a build's fw-counts directory (build/<preset>/fw-counts): each firmware.count test
writes RESULTS/<core>-<compiler>/<kernel>.txt before it checks the budget, so a new kernel's
count tests fail once ("no budget"), this writes its lines, and they pass. A line is the measured
mean and worst instructions plus 3 % (rounded up) and the stack plus 16 B, as a kernel's lines are
set when it is added (a line may later be lowered to a faster kernel's figures). An existing line is
kept unless --replace is given: a budget is lowered or raised on purpose, never by accident.
Exit 0 when every kernel had results, 2 otherwise.
"""
import math
import os
import sys

BUDGETS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bench", "budgets.csv")


def measured(results, kernel):
    """{(core, compiler): (mean, worst, stack)} of the kernel's result files."""
    out = {}
    for d in sorted(os.listdir(results)):
        path = os.path.join(results, d, kernel + ".txt")
        if not os.path.isfile(path):
            continue
        with open(path) as f:
            name, core, compiler, _mn, mean, worst, _regime, stack, _frame = f.read().strip().split(",")
        if name == kernel:
            out[(core, compiler)] = (float(mean), int(worst), int(stack))
    return out


def budget_line(kernel, core, compiler, mean, worst, stack):
    # the 3 % is computed on the rounded figures as the tests print them (one decimal for the mean)
    return "%s,%s,%s,%d,%d,%d" % (kernel, core, compiler, math.ceil(round(mean * 1.03, 6)),
                                  math.ceil(round(worst * 1.03, 6)), stack + 16)


def main(argv):
    replace = "--replace" in argv
    args = [a for a in argv if a != "--replace"]
    if len(args) < 2 or not os.path.isdir(args[0]):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    results, kernels = args[0], args[1:]
    with open(BUDGETS) as f:
        lines = f.read().splitlines()
    missing = []
    for kernel in kernels:
        got = measured(results, kernel)
        if not got:
            missing.append(kernel)
            continue
        for (core, compiler), (mean, worst, stack) in sorted(got.items()):
            new = budget_line(kernel, core, compiler, mean, worst, stack)
            key = "%s,%s,%s," % (kernel, core, compiler)
            at = next((i for i, l in enumerate(lines) if l.startswith(key)), None)
            if at is None:
                lines.append(new)
                print("added    " + new)
            elif replace and lines[at] != new:
                print("replaced %s -> %s" % (lines[at], new))
                lines[at] = new
            else:
                print("kept     " + lines[at] + ("" if lines[at] == new else "   (measured: %s)" % new))
    with open(BUDGETS, "w") as f:
        f.write("\n".join(lines) + "\n")
    if missing:
        print("set_budgets: no results for %s in %s (run ctest -R 'firmware.count.<kernel>' first)"
              % (", ".join(missing), results), file=sys.stderr)
        return 2
    print("set_budgets: %s written" % os.path.relpath(BUDGETS))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
