#!/usr/bin/env python3
"""Two droptort executables side by side on one search: today's and a new one.

    experiments/bench/compare_binaries.py OLD NEW [--rounds 5] [-- SEARCH ARGS ...]

Runs `OLD search ARGS --out DIR` and `NEW search ARGS --out DIR` in turn (OLD NEW OLD NEW ...,
the first pair not counted: it warms the caches), each a whole process timed from outside
(wall: a monotonic clock around it; cpu: the finished child's user + system time), and
prints the medians, the NEW / OLD ratios pair by pair (median and range: pairing keeps a ratio
meaningful when the machine's speed drifts) and evaluations per second. Then it checks the
claim of the exact savings (docs/contributing.md#exact-savings): best.json identical but for
wall_seconds and provenance, and trace.csv identical in OLD's columns for every feasible row;
and from NEW's shortcut column, the steps each shortcut did not simulate. The default search
arguments: --evaluations 300 --seed 1 (the default search, cut to 300 evaluations).
Exit status 1 when the check fails.
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time


def run(exe, args, out):
    t0 = time.monotonic()
    p = subprocess.Popen([exe, "search", "--quiet", *args, "--out", out],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, err = p.communicate()
    wall = time.monotonic() - t0
    if p.returncode != 0:
        sys.exit(f"{exe} failed ({p.returncode}): {err.decode().strip()}")
    return wall


def timed(exe, args, out):
    """(wall, cpu) of one run; cpu from the children's rusage before and after."""
    before = os.times()
    wall = run(exe, args, out)
    after = os.times()
    cpu = (after.children_user - before.children_user) + (after.children_system - before.children_system)
    return wall, cpu


def best_without_wall(folder):
    with open(os.path.join(folder, "best.json")) as f:
        b = json.load(f)
    b.pop("wall_seconds", None)
    b.pop("provenance", None)
    return b


def trace(folder):
    with open(os.path.join(folder, "trace.csv")) as f:
        return list(csv.DictReader(f))


def spread(v):
    return f"{statistics.median(v):.3f} [{min(v):.3f}, {max(v):.3f}]"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--rounds", type=int, default=5)
    argv = sys.argv[1:]
    search = argv[argv.index("--") + 1:] if "--" in argv else []
    a = ap.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    args = search or ["--evaluations", "300", "--seed", "1"]
    work = tempfile.mkdtemp(prefix="droptort-compare-")
    times = {"old": [], "new": []}
    for r in range(a.rounds + 1):
        for side in ("old", "new"):
            out = os.path.join(work, f"{side}-{r}")
            w, c = timed(getattr(a, side), args, out)
            if r > 0:
                times[side].append((w, c))
    last = a.rounds
    old_dir, new_dir = os.path.join(work, f"old-{last}"), os.path.join(work, f"new-{last}")
    evaluations = len(trace(new_dir))
    print(f"search {' '.join(args)}: {evaluations} evaluations, {a.rounds} pairs (after one warm-up pair)")
    for side in ("old", "new"):
        w = [x[0] for x in times[side]]
        c = [x[1] for x in times[side]]
        print(f"  {side:3s} wall {statistics.median(w):8.2f} s  cpu {statistics.median(c):8.2f} s  "
              f"{evaluations / statistics.median(w):8.2f} evaluations/s (median)")
    for k, name in ((0, "wall"), (1, "cpu")):
        ratio = [n[k] / o[k] for o, n in zip(times["old"], times["new"])]
        print(f"  new / old {name}: {spread(ratio)} (pair by pair)")
    ok = best_without_wall(old_dir) == best_without_wall(new_dir)
    print(f"  best.json identical (but wall_seconds, provenance): {'yes' if ok else 'NO'}")
    told, tnew = trace(old_dir), trace(new_dir)
    columns = [c for c in told[0] if c != "wall_seconds"]
    same = len(told) == len(tnew) and all(
        all(o[c] == n[c] for c in columns) for o, n in zip(told, tnew) if o["feasible"] == "1" or n["feasible"] == "1")
    print(f"  trace.csv identical in today's columns for every feasible row: {'yes' if same else 'NO'}")
    saved = {}
    for o, n in zip(told, tnew):
        k = n.get("shortcut", "")
        rows, steps = saved.get(k, (0, 0))
        saved[k] = (rows + 1, steps + int(o["steps"]) - int(n["steps"]))
    total = sum(int(o["steps"]) for o in told)
    for k, (rows, steps) in sorted(saved.items()):
        print(f"  shortcut {k or '(none)':8s} {rows:6d} rows, steps not simulated {steps:12d} "
              f"({100.0 * steps / total:.1f}% of today's {total})")
    sys.exit(0 if ok and same else 1)


if __name__ == "__main__":
    main()
