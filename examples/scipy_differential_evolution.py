#!/usr/bin/env python3
"""droptort's objective handed to an outside optimizer: scipy's differential evolution over the
grain layout, each generation evaluated by droptort as one parallel batch (GIL released), then
its best layout judged on held-out starts as droptort's own searches are.

    PYTHONPATH=build/release/python python3 examples/scipy_differential_evolution.py [--generations 10]
"""
import argparse

import numpy as np
from scipy.optimize import differential_evolution

import droptort


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--generations", type=int, default=10)
    ap.add_argument("--population", type=int, default=2, help="scipy's popsize (x the dimension)")
    args = ap.parse_args()
    problem = droptort.Problem(starts=8, inlet_starts=8, seed=1)  # the default medium's 45 grains
    lower, upper = problem.bounds

    # scipy minimises, column-wise when vectorized: x has shape (dimension, candidates).
    def cost(x):
        return -problem.batch(np.asarray(x).T)

    r = differential_evolution(cost, list(zip(lower, upper)), vectorized=True, updating="deferred",
                               popsize=args.population, maxiter=args.generations, seed=1, polish=False,
                               x0=problem.start)
    print(f"differential evolution: {problem.evaluations} evaluations, best fitness {-r.fun:.4f}")
    held = problem.held_out(r.x)
    print(f"held out: {held['1e-3'].mean:.4f} at eps 1e-3 (stuck {100 * held['1e-3'].stuck_fraction:.0f}%), "
          f"{held['inlet'].mean:.4f} across the inlet")


if __name__ == "__main__":
    main()
