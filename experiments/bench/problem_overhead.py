#!/usr/bin/env python3
"""The cost of droptort.Problem's batch call over the evaluator's own work: batches of random
layouts of the default medium (numpy's generator, uniform in the problem's box) evaluated by
Problem.batch, whose wall time (Python side, conversions and GIL release included) is compared
with the time the C++ evaluator spent in the same calls (Problem.evaluator_seconds).

    PYTHONPATH=build/release/python python3 experiments/bench/problem_overhead.py [--batches 10] [--batch 64]

--cli-equivalent runs the same workload shape as `droptort search --optimizer random-search` with
that batch (for a side-by-side farm-bench run against the executable): N batches of random layouts.
"""
import argparse
import time

import numpy as np

import droptort


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batches", type=int, default=10)
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--starts", type=int, default=16)
    ap.add_argument("--inlet-starts", type=int, default=16)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    p = droptort.Problem(starts=args.starts, inlet_starts=args.inlet_starts, seed=args.seed)
    rng = np.random.default_rng(args.seed)
    lower, upper = p.bounds
    p.batch(np.atleast_2d(p.start))  # evaluation 1, as a search's
    begin_eval = p.evaluator_seconds
    wall = 0.0
    for _ in range(args.batches):
        xs = rng.uniform(lower, upper, (args.batch, p.dimension))
        t0 = time.perf_counter()
        p.batch(xs)
        wall += time.perf_counter() - t0
    inside = p.evaluator_seconds - begin_eval
    print(f"{args.batches} batches of {args.batch}: {wall:.3f} s in Problem.batch, {inside:.3f} s in the evaluator, "
          f"overhead {100 * (wall - inside) / inside:.3f}% ({p.evaluations} evaluations)")


if __name__ == "__main__":
    main()
