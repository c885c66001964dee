#!/usr/bin/python3
"""Plots of a droptort sweep folder (DIR from `droptort sweep --out DIR`), from its CSVs:
fig4/fig4.png (T versus porosity with both fits and the paper's), fig7/fig7.png (the two
averagings), fig5/fig5.png (area change with the medium's interfaces), sensitivity/sensitivity.png.
Usage: plot_sweep.py DIR"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from published import save_figure  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fig4(d, s):
    per = [p for p in s["per_porosity"] if p["mean_tortuosity"] is not None]
    phi = [p["porosity"] for p in per]
    t = [p["mean_tortuosity"] for p in per]
    se = [p["se_tortuosity"] or 0.0 for p in per]
    media = rows(os.path.join(d, "fig4", "media.csv"))
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    ax.scatter([float(m["porosity"]) for m in media if m["mean_tortuosity"] != "nan"],
               [float(m["mean_tortuosity"]) for m in media if m["mean_tortuosity"] != "nan"],
               s=4, color="0.75", label="media", zorder=1)
    ax.errorbar(phi, t, yerr=se, fmt="o", color="k", ms=4, capsize=3, label="mean ± SE over media", zorder=3)
    xs = [0.33 + i * (0.99 - 0.33) / 200 for i in range(201)]
    pw = s["fits"]["power_law"]
    if pw["converged"]:
        ax.plot(xs, [pw["a"] - pw["c"] * x ** pw["b"] for x in xs], "b-",
                label=f"fit a - c φ^b: a={pw['a']:.2f}, b={pw['b']:.2f}, c={pw['c']:.2f}")
    ax.plot(xs, [1.58 - 0.58 * x ** 3.87 for x in xs], "r--", label="paper: a=1.58, b=3.87, c=0.58")
    lg = s["fits"]["log_law"]
    ax.plot(xs, [1 - lg["p"] * math.log(x) for x in xs], "g:", label=f"fit 1 - p ln φ: p={lg['p']:.2f}")
    ax.set_xlabel("porosity φ (measured)")
    ax.set_ylabel("droplet tortuosity T")
    ax.legend(fontsize=8)
    ax.set_title("Fig. 4: tortuosity versus porosity, overlapping grains")
    save_figure(fig, os.path.join(d, "fig4", "fig4.png"))


def fig7(d):
    media = [m for m in rows(os.path.join(d, "fig4", "media.csv")) if m["mean_tortuosity"] != "nan"]
    av = rows(os.path.join(d, "fig7", "averages.csv"))
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    ax.scatter([float(m["porosity"]) for m in media], [float(m["mean_tortuosity"]) for m in media],
               s=3, color="k", label="media")
    for by, color, label in (("tortuosity", "tab:red", "average 1: binned by tortuosity"),
                             ("porosity", "tab:blue", "average 2: binned by porosity")):
        pts = [a for a in av if a["binned_by"] == by]
        ax.errorbar([float(a["porosity"]) for a in pts], [float(a["tortuosity"]) for a in pts],
                    xerr=[float(a["se_porosity"]) for a in pts], yerr=[float(a["se_tortuosity"]) for a in pts],
                    fmt="o-", color=color, ms=4, capsize=2, label=label)
    ax.set_xlabel("porosity φ")
    ax.set_ylabel("tortuosity T")
    ax.legend(fontsize=8)
    ax.set_title("Fig. 7: two ways of averaging the same data")
    save_figure(fig, os.path.join(d, "fig7", "fig7.png"))


def fig5(d, s):
    path = os.path.join(d, "fig5", "area.csv")
    if not os.path.exists(path):
        return
    r = rows(path)
    info = s["fig5"]
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    ax.plot([float(x["t"]) for x in r], [float(x["area_ratio"]) for x in r], "k-", lw=0.8)
    for key, label in (("enters_medium_at", "upper interface"), ("leaves_medium_at", "lower interface")):
        if info.get(key) is not None:
            ax.axvline(info[key], color="tab:red", ls="--", lw=1)
            ax.annotate(label, (info[key], 1.0), rotation=90, fontsize=8, color="tab:red",
                        xytext=(3, 0), textcoords="offset points", va="top")
    ax.set_xlabel("time")
    ax.set_ylabel("ΔS = S(t) / S0")
    ax.set_title(f"Fig. 5: non-overlapping grains, φ = {info['porosity']:.3f}, gap {info['gap']} r")
    save_figure(fig, os.path.join(d, "fig5", "fig5.png"))


def sensitivity(d, s):
    if "sensitivity" not in s:
        return
    v = s["sensitivity"]["variants"]
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    names = [x["variant"] for x in v]
    ax.errorbar(range(len(v)), [x["mean_difference"] or 0 for x in v],
                yerr=[x["se_difference"] or 0 for x in v], fmt="o", color="k", capsize=3)
    ax.axhline(0, color="0.6", lw=0.8)
    ax.set_xticks(range(len(v)))
    ax.set_xticklabels(names, rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("paired ΔT against dt=2e-5, every step")
    ax.set_title(f"Sensitivity at φ = {s['sensitivity']['porosity']}")
    save_figure(fig, os.path.join(d, "sensitivity", "sensitivity.png"))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    fig4(d, s)
    fig7(d)
    fig5(d, s)
    sensitivity(d, s)
    print(f"plots written under {d}")


if __name__ == "__main__":
    main()
