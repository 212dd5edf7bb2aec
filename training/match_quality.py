#!/usr/bin/env python3
"""Where a model's matches go wrong, pair by pair: one run of `pare register --json-matches` per
row of a pairs file, then, under the row's ground truth, the share of point matches within
0.1 m (the IR) and of superpoint matches whose centres land within --radius of each other.

A model whose coarse matches are right but whose point matches are not needs its fine matching
trained; one whose coarse matches are wrong needs its features (docs/training-notes.md).

Usage: training/match_quality.py MODEL [--pairs training/validation_pairs.txt] [--radius 0.5]
       [--pare build/app/pare] [--threads 1] [--keep DIR]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile


def rows(pairs_file):
    base = os.path.dirname(os.path.abspath(pairs_file))
    with open(pairs_file) as f:
        for line in f:
            fields = line.split()
            if not fields or fields[0].startswith("#"):
                continue
            if len(fields) < 18:
                sys.exit(f"{pairs_file}: a row needs SRC TGT LABEL and 16 numbers: {line.strip()}")
            values = [float(x) for x in fields[-16:]]
            yield (os.path.join(base, fields[0]), os.path.join(base, fields[1]), fields[2],
                   [values[0:4], values[4:8], values[8:12], values[12:16]])


def apply(T, p):
    return [sum(T[i][j] * p[j] for j in range(3)) + T[i][3] for i in range(3)]


def quality(result, T, radius):
    pm = result["point_matches"]
    inliers = sum(math.dist(apply(T, m["source"]), m["target"]) < 0.1 for m in pm)
    src, tgt = result["source_superpoints"], result["target_superpoints"]
    sm = result["superpoint_matches"]
    near = sum(math.dist(apply(T, src[m["source"]]), tgt[m["target"]]) < radius for m in sm)
    return len(pm), inliers, len(src), len(tgt), len(sm), near


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("model")
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--pairs", default=os.path.join(here, "validation_pairs.txt"))
    ap.add_argument("--radius", type=float, default=0.5,
                    help="superpoint match tolerance in metres (default 0.5: fair to 40 cm cells)")
    ap.add_argument("--pare", default=os.path.join(here, "..", "build", "app", "pare"))
    ap.add_argument("--threads", default="1")
    ap.add_argument("--keep", help="keep each pair's JSON and ground truth in this folder")
    a = ap.parse_args()
    if a.keep:
        os.makedirs(a.keep, exist_ok=True)
        report(a, a.keep)
    else:
        with tempfile.TemporaryDirectory(prefix="match-quality-") as out:
            report(a, out)


def report(a, out):
    print("| pair | set | RE deg | TE m | point inliers | superpoints src/tgt | "
          f"superpoint matches within {a.radius} m |")
    print("|---|---|---|---|---|---|---|")
    for k, (src, tgt, label, T) in enumerate(rows(a.pairs)):
        gt = os.path.join(out, f"{k:02d}.gt.txt")
        js = os.path.join(out, f"{k:02d}.json")
        with open(gt, "w") as f:
            f.write(" ".join(f"{v:.17g}" for r in T for v in r) + "\n")
        cmd = [a.pare, "register", src, tgt, "--gt", gt, "--engine", "parenet", "--weights",
               a.model, "--grid-placements", "1", "--threads", a.threads, "--json", js,
               "--json-matches"]
        run = subprocess.run(cmd, capture_output=True, text=True)
        name = f"{os.path.basename(src)}->{os.path.basename(tgt)}"
        if not os.path.exists(js):
            why = (run.stderr.strip().splitlines() or ["no output"])[-1]
            print(f"| {name} | {label} | failed: {why} |||||")
            continue
        with open(js) as f:
            result = json.load(f)
        errors = result.get("errors") or {}
        n, inl, ns, nt, nm, near = quality(result, T, a.radius)
        print(f"| {name} | {label} | {errors.get('re_deg', float('nan')):.1f} | "
              f"{errors.get('te_m', float('nan')):.2f} | {inl} of {n} ({100 * inl / max(1, n):.1f} %) | "
              f"{ns}/{nt} | {near} of {nm} ({100 * near / max(1, nm):.1f} %) |")


if __name__ == "__main__":
    main()
