#!/usr/bin/python3
"""Plots of a droptort comparison folder (DIR from `droptort compare --out DIR`), from its CSVs,
one set per objective into DIR/plots/:
  best_so_far-<objective>.png  median best-so-far objective value with its IQR band versus
                               evaluations, one line per optimizer (curves.csv);
  ecdf-<objective>.png         COCO-style ECDF: fraction of (run, target) pairs reached versus
                               evaluations, log x (ecdf.csv; targets in summary.json);
  held_out-<objective>.png     the held-out metric of every run per optimizer (runs.csv).
Usage: plot_compare.py DIR"""
import csv
import json
import math
import os
import sys
from collections import OrderedDict, defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from published import save_figure  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def grouped(rs):
    """{objective: {optimizer: [row, ...]}} in file order."""
    g = OrderedDict()
    for r in rs:
        g.setdefault(r["objective"], OrderedDict()).setdefault(r["optimizer"], []).append(r)
    return g


def style(i):
    return {"color": plt.get_cmap("tab10")(i % 10), "linestyle": ["-", "--", ":", "-."][(i // 10) % 4]}


def main(d):
    summary = json.load(open(os.path.join(d, "summary.json")))
    out = os.path.join(d, "plots")
    os.makedirs(out, exist_ok=True)
    info = {o["objective"]: o for o in summary["objectives"]}
    budget = summary["config"]["budget"]["evaluations"]
    headline = summary["headline"]

    for obj, opts in grouped(rows(os.path.join(d, "curves.csv"))).items():
        fig, ax = plt.subplots(figsize=(7.5, 4.8))
        for i, (opt, rs) in enumerate(opts.items()):
            rs = [r for r in rs if r["median"] != "nan"]
            e = [int(r["evaluation"]) for r in rs]
            ax.step(e, [float(r["median"]) for r in rs], where="post", label=opt, lw=1.4, **style(i))
            ax.fill_between(e, [float(r["q1"]) for r in rs], [float(r["q3"]) for r in rs], step="post",
                            color=style(i)["color"], alpha=0.12, lw=0)
        ax.set_xlabel("evaluations")
        ax.set_ylabel(f"best so far ({obj} objective)")
        ax.set_xlim(1, budget)
        ax.set_title(f"{obj}: median best so far, IQR band over instances x seeds")
        ax.legend(fontsize=7, ncol=2)
        save_figure(fig, os.path.join(out, f"best_so_far-{obj}.png"))

    for obj, opts in grouped(rows(os.path.join(d, "ecdf.csv"))).items():
        fig, ax = plt.subplots(figsize=(7.5, 4.8))
        for i, (opt, rs) in enumerate(opts.items()):
            ax.step([int(r["evaluation"]) for r in rs], [float(r["fraction"]) for r in rs], where="post",
                    label=opt, lw=1.4, **style(i))
        ax.set_xscale("log")
        ax.set_xlim(1, budget)
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel("evaluations")
        ax.set_ylabel("fraction of (run, target) pairs reached")
        t = info[obj]["targets"]
        how = "deciles of all final bests" if info[obj]["targets_derived"] else "given"
        ax.set_title(f"{obj}: ECDF over {len(t)} targets {min(t):.3f}...{max(t):.3f} ({how})" if t else obj)
        ax.legend(fontsize=7, ncol=2, loc="upper left")
        save_figure(fig, os.path.join(out, f"ecdf-{obj}.png"))

    by = defaultdict(lambda: OrderedDict())
    for r in rows(os.path.join(d, "runs.csv")):
        by[r["objective"]].setdefault(r["optimizer"], []).append(float(r["heldout"]))
    for obj, opts in by.items():
        order = [o for o in info[obj]["ranking"] if o in opts]
        fig, ax = plt.subplots(figsize=(max(6.0, 0.6 * len(order) + 2), 4.8))
        ax.boxplot([opts[o] for o in order], labels=order, showmeans=True)
        for i, o in enumerate(order):
            ax.scatter([i + 1 + 0.08 * (k % 5 - 2) for k in range(len(opts[o]))], opts[o], s=6, color="0.4", zorder=3)
        ax.set_ylabel(f"held-out mean T, ε = {headline['epsilon']:g} (stuck as 0)")
        ax.set_title(f"{obj}: held-out judgement of each run's best layout ({headline['starts']} fresh starts)")
        plt.setp(ax.get_xticklabels(), rotation=40, ha="right", fontsize=8)
        save_figure(fig, os.path.join(out, f"held_out-{obj}.png"))
    print(f"plot_compare: wrote {out}/")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
