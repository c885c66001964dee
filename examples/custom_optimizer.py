#!/usr/bin/env python3
"""A search with an optimizer written in Python: it runs under droptort's evaluator, so it gets
droptort's budget, trace, checkpoint (resume after a kill) and held-out report.

    PYTHONPATH=build/release/python python3 examples/custom_optimizer.py [--evaluations 200]
"""
import argparse

import numpy as np

import droptort


class OneGrainSteps:
    """Moves one random grain by a small random step; keeps the move if the fitness rises."""
    name = "one-grain-steps"

    def run(self, evaluator, seed):
        rng = np.random.default_rng(seed)
        best = evaluator.evaluate_start()
        x = evaluator.space["start"].copy()
        while not evaluator.stopped:
            y = x.copy()
            g = 2 * rng.integers(x.size // 2)
            y[g:g + 2] += rng.uniform(-0.05, 0.05, 2)
            (e,) = evaluator.evaluate(y)
            if e is not None and e["feasible"] and e["fitness"] > best["fitness"]:
                x, best = y, e


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--evaluations", type=int, default=200)
    ap.add_argument("--out", default=None, help="keep the search's folder here")
    args = ap.parse_args()
    result = droptort.search(optimizer=OneGrainSteps(), evaluations=args.evaluations, seed=1, starts=8,
                             inlet_starts=8, out=args.out)
    eps, inlet = result.held_out["1e-3"], result.held_out["inlet"]
    print(f"{result.best['optimizer']['name']}: {result.evaluations} evaluations, value {result.value:.4f}; "
          f"held out: {eps.mean:.4f} at eps 1e-3 (stuck {100 * eps.stuck_fraction:.0f}%), "
          f"{inlet.mean:.4f} across the inlet")


if __name__ == "__main__":
    main()
