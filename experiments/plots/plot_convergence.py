#!/usr/bin/python3
"""Plots and the combined table of the convergence study (results/convergence/), from sweep
folders with paired variants (`droptort sweep` with "variants", see experiments/configs/
convergence-*.json and fig4-converged.json):
  DIR/dt.png          T against dt per porosity, with the Richardson limits at dt = 0
  DIR/variants.png    paired differences from the reference, ± SE over media, per variant
  DIR/fig4.png        Fig. 4 at the converged preset next to the default, with both fits
  DIR/convergence.csv every (run, variant, porosity): T ± SE and the paired differences
  DIR/fig4_shifted.csv the committed default Fig. 4 (DIR/../summary.json) moved by the paired
                      shift converged - default per porosity, and its fit
Usage: plot_convergence.py DIR   (DIR holds the sweep folders dt/, fine/, variants/, replicate/,
finest/, fig4-dt2.5e-6/, fig4/: whichever exist; pool_convergence.py pools the dt ladders)"""
import csv
import json
import os
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from published import published, save_figure  # noqa: E402


def summary(d):
    p = os.path.join(d, "summary.json")
    return json.load(open(p)) if os.path.exists(p) else None


def val(x):
    return float("nan") if x is None else x


def dt_plot(runs, out):
    """ΔT(dt) = T(dt) - T(2e-5) per porosity, paired on each run's media, with the Richardson
    limits T0 - T(2e-5) at dt = 0; one marker per run (different media sets)."""
    ladders = [(n, r) for n, r in runs if r["variants"]["richardson"]]
    phis = [x["target_porosity"] for x in ladders[0][1]["variants"]["richardson"]]
    fig, axes = plt.subplots(1, len(phis), figsize=(3.3 * len(phis), 3.8), sharey=True)
    styles = {"dt": ("k", "o"), "fine": ("tab:green", "D"), "variants": ("tab:purple", "v"),
              "replicate": ("tab:orange", "s"), "finest": ("tab:red", "P")}
    for k, (name, run) in enumerate(ladders):
        colour, marker = styles.get(name, ("0.4", "x"))
        by_name = {v["name"]: v for v in run["variants"]["list"]}
        media = run["config"]["media"]
        for ax, r in zip(axes, run["variants"]["richardson"]):
            i = phis.index(r["target_porosity"])
            lv = r["levels"]
            ref = next(l for l in lv if l["variant"] == "reference")
            xs, ys, es = [], [], []
            for l in lv:
                p = by_name[l["variant"]]["per_porosity"][i]
                xs.append(l["dt"] * 1e5 * (1 + 0.02 * k))
                ys.append(val(p["difference"]))
                es.append(val(p["se_difference"]))
            ax.errorbar(xs, ys, yerr=es, fmt=marker + "-", color=colour, ms=4, capsize=2, lw=1,
                        label=f"{name}: {media} media, paired ± SE")
            ax.errorbar([-0.05 - 0.1 * k], [val(r["limit_first_order"]) - ref["mean_t"]],
                        yerr=[val(ref["se_t_minus_limit_first_order"])], fmt="s", mfc="none", color=colour,
                        capsize=2, label=f"{name}: T₀ first order (finest two)")
            if r["limit"] is not None and r["se_limit"] is not None and r["se_limit"] < 0.05:
                ax.errorbar([-0.35 - 0.1 * k], [r["limit"] - ref["mean_t"]], yerr=[val(ref["se_t_minus_limit"])],
                            fmt="^", mfc="none", color=colour, capsize=2,
                            label=f"{name}: T₀ at observed order")
            ax.set_title(f"φ = {r['porosity']:.3f}", fontsize=9)
    for ax in axes:
        ax.axhline(0, color="0.7", lw=0.8)
        ax.set_xlabel("dt / 1e-5")
    axes[0].set_ylabel("T(dt) − T(dt = 2e-5)")
    axes[-1].legend(fontsize=6, loc="upper right")
    fig.suptitle("T against the time step (each run: same media and starts at every dt)", fontsize=10)
    save_figure(fig, os.path.join(out, "dt.png"))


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
    save_figure(fig, os.path.join(out, "variants.png"))


def fig4_plot(run, out, shifted=None):
    vs = run["variants"]["list"]
    fig, ax = plt.subplots(figsize=(6.6, 4.8))
    xs = [0.33 + i * (0.99 - 0.33) / 200 for i in range(201)]
    for v, colour in zip(vs, ["b", "k"]):
        per = [p for p in v["per_porosity"] if p["mean_tortuosity"] is not None]
        label = f"{'converged preset' if v['name'] == 'reference' else v['name']} (dt = {v['params']['dt']:g})"
        ax.errorbar([p["porosity"] for p in per], [p["mean_tortuosity"] for p in per],
                    yerr=[val(p["se_tortuosity"]) for p in per], fmt="o", color=colour, ms=4, capsize=3,
                    label=label + ", mean ± SE")
        f = v.get("power_law")
        if f and f["converged"]:
            ax.plot(xs, [f["a"] - f["c"] * x ** f["b"] for x in xs], "-", color=colour, lw=1,
                    label=f"fit: a={f['a']:.3f}, b={f['b']:.2f}, c={f['c']:.3f}")
    if shifted is not None:
        a, b, c = shifted
        ax.plot(xs, [a - c * x ** b for x in xs], ":", color="b", lw=1.5,
                label=f"results/ default 200×200 + paired shift: a={a:.3f}, b={b:.2f}, c={c:.3f}")
    ax.plot(xs, [1.58 - 0.58 * x ** 3.87 for x in xs], "r--", label="paper: a=1.58, b=3.87, c=0.58")
    ax.set_xlabel("porosity φ (measured)")
    ax.set_ylabel("droplet tortuosity T")
    ax.legend(fontsize=7)
    ax.set_title("Fig. 4: converged preset and default on the same media and starts", fontsize=9)
    save_figure(fig, os.path.join(out, "fig4.png"))


def fit_power_law(phi, t):
    """T = a - c phi^b by Gauss-Newton from the paper's values (unweighted, as the sweep's fit);
    returns (a, b, c) and their SEs from s^2 (J^T J)^-1."""
    phi, t = np.asarray(phi), np.asarray(t)
    x = np.array([1.58, 3.87, 0.58])
    for _ in range(200):
        a, b, c = x
        r = t - (a - c * phi ** b)
        jac = np.column_stack([np.ones_like(phi), -c * phi ** b * np.log(phi), -phi ** b])
        step, *_ = np.linalg.lstsq(jac, r, rcond=None)
        x = x + step
        if np.max(np.abs(step)) < 1e-12:
            break
    a, b, c = x
    r = t - (a - c * phi ** b)
    jac = np.column_stack([np.ones_like(phi), -c * phi ** b * np.log(phi), -phi ** b])
    cov = (r @ r) / (len(t) - 3) * np.linalg.inv(jac.T @ jac)
    return x, np.sqrt(np.diag(cov))


def shifted_fig4(fig4_run, full_summary, out):
    """The committed default Fig. 4 (results/summary.json, 200 media x 200 droplets) moved by the
    paired shift converged - default of each porosity (fig4 run: same media and starts), and its fit.
    The shift's SE is over the fig4 run's media; the sum's SE adds the two in quadrature."""
    default = next(v for v in fig4_run["variants"]["list"] if v["name"] == "default")
    rows, phi, t = [], [], []
    for full, p in zip(full_summary["per_porosity"], default["per_porosity"]):
        assert abs(full["target_porosity"] - p["target_porosity"]) < 1e-12
        shift, se_shift = -p["difference"], p["se_difference"]  # difference = default - converged
        est = full["mean_tortuosity"] + shift
        rows.append([full["target_porosity"], full["porosity"], full["mean_tortuosity"], full["se_tortuosity"],
                     shift, se_shift, est, (full["se_tortuosity"] ** 2 + se_shift ** 2) ** 0.5])
        phi.append(full["porosity"])
        t.append(est)
    x, se = fit_power_law(phi, t)
    with published(os.path.join(out, "fig4_shifted.csv")) as tmp, open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["target_porosity", "porosity", "t_default_200x200", "se_default", "shift_converged_minus_default",
                    "se_shift", "t_converged_estimate", "se_estimate"])
        w.writerows(rows)
        w.writerow([])
        w.writerow(["fit of t_converged_estimate: a, b, c", *x])
        w.writerow(["SE", *se])
    return x, se


def table(runs, out):
    with published(os.path.join(out, "convergence.csv")) as tmp, open(tmp, "w", newline="") as f:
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


def main():
    out = sys.argv[1]
    runs = [(n, s) for n in ("dt", "fine", "variants", "replicate", "finest", "fig4-dt2.5e-6", "fig4")
            if (s := summary(os.path.join(out, n))) and "variants" in s]
    table(runs, out)
    named = dict(runs)
    ladders = [(n, s) for n, s in runs if not n.startswith("fig4") and s["variants"]["richardson"]]
    if ladders:
        dt_plot(ladders, out)
    variants_plot([(n, s) for n, s in runs if n in ("dt", "fine", "variants")], out)  # the others: dt only
    if "fig4" in named:
        full = os.path.join(out, "..", "summary.json")  # the committed 200 x 200 default Fig. 4
        x = None
        if os.path.exists(full):
            x, se = shifted_fig4(named["fig4"], json.load(open(full)), out)
            print(f"default 200x200 Fig. 4 + paired shift: a = {x[0]:.4f} +- {se[0]:.4f}, "
                  f"b = {x[1]:.3f} +- {se[1]:.3f}, c = {x[2]:.4f} +- {se[2]:.4f}")
        fig4_plot(named["fig4"], out, x)


if __name__ == "__main__":
    main()
