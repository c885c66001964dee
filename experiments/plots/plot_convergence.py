#!/usr/bin/python3
"""Plots and the combined table of the convergence study (results/convergence/), from sweep
folders with paired variants (`droptort sweep` with "variants", see experiments/configs/
convergence-*.json and fig4-converged.json):
  DIR/dt.png          T against dt per porosity, with the Richardson limits at dt = 0
  DIR/variants.png    paired differences from the reference, ± SE over media, per variant
  DIR/fig4.png        Fig. 4 at the converged preset next to the default, with both fits
  DIR/convergence.csv every (run, variant, porosity): T ± SE and the paired differences
Usage: plot_convergence.py DIR   (DIR holds dt/, variants/ and, if run, fig4/: sweep folders)"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    os.replace(tmp, path)  # atomic: no half-written picture
    plt.close(fig)


def summary(d):
    p = os.path.join(d, "summary.json")
    return json.load(open(p)) if os.path.exists(p) else None


def val(x):
    return float("nan") if x is None else x


def dt_plot(run, out):
    rich = run["variants"]["richardson"]
    fig, axes = plt.subplots(1, len(rich), figsize=(3.2 * len(rich), 3.6), sharey=False)
    for ax, r in zip(axes, rich):
        lv = r["levels"]
        dts = [l["dt"] * 1e5 for l in lv]
        ax.errorbar(dts, [val(l["mean_t"]) for l in lv], yerr=[val(l["se_t_minus_limit_first_order"]) for l in lv],
                    fmt="o-", color="k", ms=4, capsize=3, label="T(dt) ± SE of T − T₀ (paired)")
        t1, s1 = val(r["limit_first_order"]), val(r["se_limit_first_order"])
        ax.errorbar([0], [t1], yerr=[s1], fmt="s", color="b", capsize=3, label="T₀, first order")
        if r["limit"] is not None:
            ax.errorbar([0.02 * max(dts)], [r["limit"]], yerr=[val(r["se_limit"])], fmt="^", color="r", capsize=3,
                        label=f"T₀, observed order {r['order']:.2f}")
        ax.set_title(f"φ = {r['porosity']:.3f}")
        ax.set_xlabel("dt / 1e-5")
        ax.set_xlim(left=-0.2)
    axes[0].set_ylabel("mean T over media")
    axes[0].legend(fontsize=7, loc="lower left")
    fig.suptitle("T against the time step (same media and starts at every dt)", fontsize=10)
    save(fig, os.path.join(out, "dt.png"))


def variants_plot(runs, out):
    items = []  # (label, phi, diff, se)
    for name, run in runs:
        for v in run["variants"]["list"][1:]:
            for p in v["per_porosity"]:
                items.append((f"{v['name']} [{name}]", p["target_porosity"], val(p["difference"]), val(p["se_difference"])))
    labels = list(dict.fromkeys(i[0] for i in items))
    phis = sorted(set(i[1] for i in items))
    fig, ax = plt.subplots(figsize=(7.5, 0.42 * len(labels) + 1.2))
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]
    for k, phi in enumerate(phis):
        ys, xs, es = [], [], []
        for lab, ph, d, se in items:
            if ph == phi:
                ys.append(labels.index(lab) + (k - (len(phis) - 1) / 2) * 0.18)
                xs.append(d)
                es.append(se)
        ax.errorbar(xs, ys, xerr=es, fmt="o", ms=3, capsize=2, color=colours[k % len(colours)], label=f"φ = {phi}")
    ax.axvline(0, color="0.5", lw=0.8)
    for x in (-0.005, 0.005):
        ax.axvline(x, color="0.8", lw=0.8, ls="--")
    ax.set_yticks(range(len(labels)))
    ax.set_yticklabels(labels, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("ΔT = T(variant) − T(reference), paired by medium, ± SE over media")
    ax.legend(fontsize=8)
    save(fig, os.path.join(out, "variants.png"))


def fig4_plot(run, out):
    vs = run["variants"]["list"]
    fig, ax = plt.subplots(figsize=(6.6, 4.8))
    xs = [0.33 + i * (0.99 - 0.33) / 200 for i in range(201)]
    for v, colour in zip(vs, ["b", "k"]):
        per = [p for p in v["per_porosity"] if p["mean_tortuosity"] is not None]
        label = f"{v['name']} (dt = {v['params']['dt']:g})"
        ax.errorbar([p["porosity"] for p in per], [p["mean_tortuosity"] for p in per],
                    yerr=[val(p["se_tortuosity"]) for p in per], fmt="o", color=colour, ms=4, capsize=3,
                    label=label + ", mean ± SE")
        f = v.get("power_law")
        if f and f["converged"]:
            ax.plot(xs, [f["a"] - f["c"] * x ** f["b"] for x in xs], "-", color=colour, lw=1,
                    label=f"fit: a={f['a']:.3f}, b={f['b']:.2f}, c={f['c']:.3f}")
    ax.plot(xs, [1.58 - 0.58 * x ** 3.87 for x in xs], "r--", label="paper: a=1.58, b=3.87, c=0.58")
    ax.set_xlabel("porosity φ (measured)")
    ax.set_ylabel("droplet tortuosity T")
    ax.legend(fontsize=7)
    ax.set_title("Fig. 4: converged preset and default on the same media and starts", fontsize=9)
    save(fig, os.path.join(out, "fig4.png"))


def table(runs, out):
    tmp = os.path.join(out, "convergence.csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "variant", "dt", "target_porosity", "porosity", "media", "droplets", "stuck_fraction",
                    "mean_t", "se_t", "difference", "se_difference", "difference_both_exited",
                    "se_difference_both_exited", "both_exited_pairs", "exited_only_in_reference",
                    "exited_only_in_variant", "mean_steps"])
        for name, run in runs:
            for v in run["variants"]["list"]:
                for p in v["per_porosity"]:
                    w.writerow([name, v["name"], v["params"]["dt"], p["target_porosity"], p["porosity"], p["media"],
                                p["droplets"], p["stuck_fraction"], p["mean_tortuosity"], p["se_tortuosity"],
                                p["difference"], p["se_difference"], p["difference_both_exited"],
                                p["se_difference_both_exited"], p["both_exited_pairs"],
                                p["exited_only_in_reference"], p["exited_only_in_variant"], p["mean_steps"]])
    os.replace(tmp, os.path.join(out, "convergence.csv"))


def main():
    out = sys.argv[1]
    runs = [(n, s) for n in ("dt", "variants", "fig4") if (s := summary(os.path.join(out, n))) and "variants" in s]
    table(runs, out)
    named = dict(runs)
    if "dt" in named and named["dt"]["variants"]["richardson"]:
        dt_plot(named["dt"], out)
    variants_plot([(n, s) for n, s in runs if n != "fig4"], out)
    if "fig4" in named:
        fig4_plot(named["fig4"], out)


if __name__ == "__main__":
    main()
