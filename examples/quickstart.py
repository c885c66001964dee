#!/usr/bin/env python3
"""droptort from Python in a few lines: a medium, 100 droplets, a 30-second search, two pictures.

    PYTHONPATH=build/release/python python3 examples/quickstart.py [--seconds 30] [--out out/example]

(no PYTHONPATH needed once installed: pip install --no-build-isolation . into a venv)."""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files, no display needed
import matplotlib.pyplot as plt
import numpy as np

import droptort
import droptort.plot


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=30.0, help="wall-time budget of the search")
    ap.add_argument("--droplets", type=int, default=100)
    ap.add_argument("--out", default="out/example")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)

    medium = droptort.generate(porosity=0.7, radius=0.05, seed=1)
    print(medium)

    # Droplets from random starts through the batch kernel; then the same starts with their
    # paths recorded (the scalar kernel, for the picture): the same bits.
    x0 = np.random.default_rng(1).uniform(0.0, medium.width, args.droplets)
    res = droptort.simulate(medium, x0)
    with_paths = droptort.simulate(medium, x0, record_path=True)
    assert np.array_equal(res.tortuosity, with_paths.tortuosity)
    counts = {s: int(np.sum(res.status == s)) for s in ("exited", "stuck", "failed")}
    print(f"{len(res)} droplets: mean T {res.mean_tortuosity():.4f} over the exited, {counts}")

    # The default search (the ramp search, robust objective) for a wall-time budget; its best
    # layout is judged on held-out starts, the levels by name.
    best = droptort.search(medium, seconds=args.seconds, seed=1, progress=True)
    eps, inlet = best.held_out["1e-3"], best.held_out["inlet"]
    print(f"search: {best.evaluations} evaluations ({best.stop_reason}), value {best.value:.4f}, "
          f"T(middle) {best.tortuosity:.4f}, held-out mean T {eps.mean:.4f} at eps 1e-3 "
          f"(stuck {100 * eps.stuck_fraction:.0f}%), {inlet.mean:.4f} across the inlet")

    fig, axes = plt.subplots(1, 2, figsize=(11, 5.5))
    droptort.plot.draw(medium, with_paths, ax=axes[0])
    droptort.plot.draw_search(best, ax=axes[1])
    png = os.path.join(args.out, "quickstart.png")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    best.medium.save(os.path.join(args.out, "best_medium.json"))
    print(f"wrote {png} and {os.path.join(args.out, 'best_medium.json')}")


if __name__ == "__main__":
    main()
