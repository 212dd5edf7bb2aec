#!/usr/bin/env python3
"""Compares two training runs pair by pair on their validation passes (validation-pairs.csv).

usage: training/compare_runs.py RUN_A RUN_B [--from ITERATION] [--monitor]

Only the iterations both runs validated at (from ITERATION on) count, so two arms resumed from
one checkpoint are compared on the same passes. Per pair: how many of those passes registered it
and its mean IR in each run; then the totals, with the 3DLoMatch rows apart. One pass of 18 pairs
moves by a pair or two between neighbouring steps, so read the counts over many passes, and the
per-pair IR differences (the same pairs in both runs) rather than one pass's TR.
"""
import csv
import sys
from collections import defaultdict


def read(run, monitor):
    name = "monitor-pairs.csv" if monitor else "validation-pairs.csv"
    rows = defaultdict(dict)  # iteration -> pair -> (benchmark, ok, ir)
    with open(f"{run}/{name}", newline="") as f:
        for r in csv.DictReader(f):
            rows[int(r["iteration"])][r["pair"]] = (r["benchmark"], r["transform_ok"] == "1",
                                                   float(r["ir"]))
    return rows


def main(argv):
    argv = list(argv)
    start = 0
    if "--from" in argv:
        at = argv.index("--from")
        if at + 1 >= len(argv):
            sys.exit(__doc__)
        start = int(argv[at + 1])
        del argv[at:at + 2]
    monitor = "--monitor" in argv
    args = [a for a in argv if not a.startswith("--")]
    if len(args) != 2:
        sys.exit(__doc__)
    a, b = read(args[0], monitor), read(args[1], monitor)
    common = sorted(i for i in set(a) & set(b) if i >= start)
    if not common:
        sys.exit("no iteration validated in both runs" + (f" from {start}" if start else ""))
    pairs = list(a[common[0]])
    print(f"{len(common)} common passes, iterations {common[0]}-{common[-1]}")
    print(f"{'pair':40s} {'set':9s} {'A ok':>5s} {'B ok':>5s} {'A IR':>7s} {'B IR':>7s}")
    totals = defaultdict(lambda: [0, 0, 0.0, 0.0, 0])
    for p in pairs:
        bench = a[common[0]][p][0]
        ok_a = sum(a[i][p][1] for i in common if p in a[i])
        ok_b = sum(b[i][p][1] for i in common if p in b[i])
        ir_a = sum(max(a[i][p][2], 0.0) for i in common if p in a[i]) / len(common)
        ir_b = sum(max(b[i][p][2], 0.0) for i in common if p in b[i]) / len(common)
        print(f"{p:40s} {bench:9s} {ok_a:5d} {ok_b:5d} {100 * ir_a:6.2f}% {100 * ir_b:6.2f}%")
        for key in ("all", "3DLoMatch" if bench == "3DLoMatch" else "other"):
            t = totals[key]
            t[0] += ok_a
            t[1] += ok_b
            t[2] += ir_a
            t[3] += ir_b
            t[4] += 1
    for key in ("all", "other", "3DLoMatch"):
        if key in totals:
            ok_a, ok_b, ir_a, ir_b, n = totals[key]
            m = len(common)
            print(f"{key:9s}: A registered {ok_a / m:.2f} of {n} per pass, B {ok_b / m:.2f}; "
                  f"mean IR A {100 * ir_a / n:.2f}%, B {100 * ir_b / n:.2f}%")


if __name__ == "__main__":
    main(sys.argv[1:])
