#!/usr/bin/env python3
"""Measures the Python layer's cost (README "Python"):
 1. simulate(): a call for N droplets against the time spent inside the C++ simulate_droplets
    of the same call (the rest is the binding: medium JSON, validation, arrays);
 2. search(): the same 1 000-evaluation search (the single objective: one droplet per
    evaluation) from Python in-process and by the droptort executable, alternated;
 3. memory: peak RSS growth of one simulate() call for --memory droplets (a fresh process).

    PYTHONPATH=build/release/python python3 experiments/bench/python_overhead.py [--droplets 1000]
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import droptort

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def rss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # Linux: kB


def memory_child(n):
    m = droptort.generate(porosity=0.7, seed=1)
    x0 = np.random.default_rng(2).uniform(0, 1, n)
    before = rss_mb()
    t = time.perf_counter()
    r = droptort.simulate(m, x0)
    wall = time.perf_counter() - t
    arrays = sum(a.nbytes for a in (r.x0, r.tortuosity, r.status, r.status_code, r.steps, r.sim_time, r.path_length,
                                    r.pressure_clamps)) + sum(t.nbytes for t in r.touched)
    print(json.dumps({"droplets": n, "rss_before_mb": before, "rss_peak_mb": rss_mb(), "wall_s": wall,
                      "result_array_mb": arrays / 2**20, "exited": int(r.exited.sum())}))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--droplets", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--search-repeats", type=int, default=5)
    ap.add_argument("--memory", type=int, default=100_000)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "release", "experiments", "droptort"))
    ap.add_argument("--memory-child", type=int, default=0, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.memory_child:
        return memory_child(a.memory_child)

    m = droptort.generate(porosity=0.7, seed=1)
    x0 = np.random.default_rng(1).uniform(0, 1, a.droplets)
    droptort.simulate(m, x0[:50])  # warm-up (thread pool)
    over = []
    for _ in range(a.repeats):
        t = time.perf_counter()
        r = droptort.simulate(m, x0)
        total = time.perf_counter() - t
        over.append((total, r.kernel_seconds))
    ratios = [(t - k) / k for t, k in over]
    print(f"simulate {a.droplets} droplets: call {statistics.median(t for t, _ in over):.4f} s, "
          f"kernel {statistics.median(k for _, k in over):.4f} s, binding overhead median "
          f"{100 * statistics.median(ratios):.3f}% (min {100 * min(ratios):.3f}%, max {100 * max(ratios):.3f}%)")

    with tempfile.TemporaryDirectory() as d:
        # CPU time (user + system) as well as wall: on a shared machine the wall time mostly
        # measures the other processes.
        def cpu(who):
            r = resource.getrusage(who)
            return r.ru_utime + r.ru_stime

        args = ["--objective", "single", "--optimizer", "random-search", "--evaluations", "1000", "--seed", "1"]
        py, cli = [], []
        for k in range(a.search_repeats):
            t, c = time.perf_counter(), cpu(resource.RUSAGE_CHILDREN)
            subprocess.run([a.exe, "search", "--quiet", *args, "--out", os.path.join(d, f"c{k}")], check=True)
            cli.append((time.perf_counter() - t, cpu(resource.RUSAGE_CHILDREN) - c))
            t, c = time.perf_counter(), cpu(resource.RUSAGE_SELF)
            res = droptort.search(optimizer="random-search", objective="single", evaluations=1000, seed=1)
            py.append((time.perf_counter() - t, cpu(resource.RUSAGE_SELF) - c))
            with open(os.path.join(d, f"c{k}", "best.json")) as f:
                assert json.load(f)["value"] == res.value  # the same search
        for i, what in ((0, "wall"), (1, "CPU")):
            pm, cm = statistics.median(x[i] for x in py), statistics.median(x[i] for x in cli)
            print(f"search 1000 evaluations (single objective, random search), {what}: Python {pm:.3f} s, CLI "
                  f"{cm:.3f} s (medians of {a.search_repeats}), Python - CLI = {100 * (pm - cm) / cm:+.2f}% "
                  f"(py {[round(x[i], 2) for x in py]}, cli {[round(x[i], 2) for x in cli]})")

    if a.memory:
        out = subprocess.run([sys.executable, __file__, "--memory-child", str(a.memory)], capture_output=True,
                             text=True, check=True).stdout
        mem = json.loads(out)
        print(f"memory, simulate {mem['droplets']} droplets: peak RSS {mem['rss_before_mb']:.1f} -> "
              f"{mem['rss_peak_mb']:.1f} MB (+{mem['rss_peak_mb'] - mem['rss_before_mb']:.1f} MB; result arrays "
              f"{mem['result_array_mb']:.1f} MB), {mem['wall_s']:.1f} s, {mem['exited']} exited")


if __name__ == "__main__":
    main()
