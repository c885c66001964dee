#!/usr/bin/python3
"""Plots of a droptort comparison folder (DIR from `droptort compare --out DIR`), from its CSVs,
one set per objective into DIR/plots/:
  best_so_far-<objective>.png  median best-so-far objective value with its IQR band versus
                               evaluations, one line per optimizer (curves.csv);
  ecdf-<objective>.png         COCO-style ECDF: fraction of (run, target) pairs reached versus
                               evaluations, log x (traces.csv); the targets are the objective's
                               own when its config gives them, else ten from the first decile of
                               all runs' final best values up to the best optimizer's median final
                               best, so that the curves separate the methods up to the best one;
  held_out-<objective>.png     the held-out metric of every run per optimizer (runs.csv).
Each optimizer family has its own hue and each optimizer the same look in all three
(optimizer_style.py); every legend names every mark.
Usage: plot_compare.py DIR"""
import bisect
import csv
import json
import os
import sys
from collections import OrderedDict, defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.legend_handler import HandlerTuple  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from optimizer_style import FAMILY_TITLES, PALETTES, by_family, looks  # noqa: E402
from published import save_figure  # noqa: E402

ECDF_TARGETS = 10  # derived targets, evenly spaced


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def grouped(rs):
    """{objective: {optimizer: [row, ...]}} in file order."""
    g = OrderedDict()
    for r in rs:
        g.setdefault(r["objective"], OrderedDict()).setdefault(r["optimizer"], []).append(r)
    return g


def comparison_looks(summary):
    """{label: Look} of every optimizer of the comparison, from its resolved config."""
    entries = summary["config"]["optimizers"]
    return looks([(o["label"], o["name"], o.get("encoding", {}).get("kind", "none") != "none") for o in entries])


def line_style(look, k):
    """Keyword arguments of an optimizer's line; markers spaced along the line, each optimizer's
    shifted so that marks of neighbouring lines do not sit on one another."""
    return {"color": look.color, "linestyle": look.linestyle, "marker": look.marker, "markersize": 4,
            "markevery": (0.013 * (k % 7), 0.09), "lw": 1.4}


def legend_by_family(ax, handles, styles, extra=(), **kwargs):
    """A legend whose entries are grouped under a bold line naming each family, beside the axes."""
    entries, headers = [], set()
    for f, labels in by_family(list(handles), styles):
        headers.add(len(entries))
        entries.append((Line2D([], [], linestyle="none"), f"{FAMILY_TITLES[f]}:"))
        entries += [(handles[x], x) for x in labels]
    entries += list(extra)
    leg = ax.legend([h for h, _ in entries], [t for _, t in entries], fontsize=7, loc="upper left",
                    bbox_to_anchor=(1.01, 1.0), borderaxespad=0, **kwargs)
    for i, text in enumerate(leg.get_texts()):
        if i in headers:
            text.set_fontweight("bold")
    return leg


def best_so_far_figure(obj, opts, styles, budget):
    fig, ax = plt.subplots(figsize=(9.5, 5.2))
    handles = {}
    for k, (opt, rs) in enumerate(sorted(opts.items(), key=lambda kv: list(styles).index(kv[0]))):
        rs = [r for r in rs if r["median"] != "nan"]
        e = [int(r["evaluation"]) for r in rs]
        handles[opt], = ax.step(e, [float(r["median"]) for r in rs], where="post", label=opt,
                                **line_style(styles[opt], k))
        ax.fill_between(e, [float(r["q1"]) for r in rs], [float(r["q3"]) for r in rs], step="post",
                        color=styles[opt].color, alpha=0.08, lw=0)
    ax.set_xlabel("evaluations")
    ax.set_ylabel(f"best so far ({obj} objective)")
    ax.set_xlim(1, budget)
    ax.set_title(f"{obj}: median best so far over instances x seeds, IQR band shaded")
    band = (Patch(color="0.5", alpha=0.25, lw=0), "shaded: IQR over runs")
    legend_by_family(ax, handles, styles, extra=[band], ncol=2)
    return fig


def first_hit(trace, target):
    """The first evaluation whose best so far reaches `target` (None: never); trace is
    [(evaluation, best_so_far), ...] in order, NaN before the first feasible evaluation."""
    for e, best in trace:
        if best >= target:
            return e
    return None


def ecdf(hits, at):
    """Fraction of the (run, target) pairs `hits` (first-hit evaluations, None for never) reached
    by each evaluation of `at`, as droptort compare's ecdf.csv counts them."""
    h = sorted(x for x in hits if x is not None)
    return [bisect.bisect_right(h, e) / len(hits) for e in at] if hits else []


def run_traces(trace_rows):
    """{objective: {optimizer: {run: [(evaluation, best_so_far), ...]}}} from traces.csv rows."""
    out = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    for r in trace_rows:
        out[r["objective"]][r["optimizer"]][r["run"]].append((int(r["evaluation"]), float(r["best_so_far"])))
    return out


def ecdf_targets(info):
    """The targets of one objective's ECDF and a phrase saying where they come from."""
    given = info["targets"]
    if not info["targets_derived"] or not given:
        return given, "given"
    lo = given[0]  # droptort's first decile of all final bests
    hi = max(o["final_best"]["median"] for o in info["optimizers"] if o["final_best"]["median"] is not None)
    if not hi > lo:
        return given, "deciles of all final bests"
    n = ECDF_TARGETS
    return ([lo + (hi - lo) * i / (n - 1) for i in range(n)],
            "first decile of all final bests to the best optimizer's median final best")


def ecdf_figure(obj, traces, styles, budget, targets, how):
    fig, ax = plt.subplots(figsize=(9.5, 5.2))
    handles = {}
    for k, opt in enumerate(o for o in styles if o in traces):
        hits = [first_hit(t, x) for t in traces[opt].values() for x in targets]
        xs = [1] + sorted(h for h in hits if h is not None and h > 1) + [budget]
        handles[opt], = ax.step(xs, ecdf(hits, xs), where="post", label=opt, **line_style(styles[opt], k))
    ax.set_xscale("log")
    ax.set_xlim(1, budget)
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("evaluations")
    ax.set_ylabel("fraction of (run, target) pairs reached")
    ax.set_title(f"{obj}: ECDF over {len(targets)} targets {min(targets):.3f} ... {max(targets):.3f}\n({how})"
                 if targets else obj, fontsize=10)
    legend_by_family(ax, handles, styles, ncol=2)
    return fig


def held_out_figure(obj, values, ranking, styles, headline):
    order = [o for o in ranking if o in values]
    fig, ax = plt.subplots(figsize=(max(6.0, 0.55 * len(order) + 4), 5.2))
    bp = ax.boxplot([values[o] for o in order], labels=order, showmeans=True, showfliers=False,
                    patch_artist=True, medianprops={"color": "black", "lw": 1.5},
                    meanprops={"marker": "^", "markerfacecolor": "white", "markeredgecolor": "black",
                               "markersize": 6})
    for box, o in zip(bp["boxes"], order):
        box.set_facecolor(styles[o].color)
        box.set_alpha(0.45)
        box.set_edgecolor(styles[o].color)
    for i, o in enumerate(order):
        ax.scatter([i + 1 + 0.08 * (k % 5 - 2) for k in range(len(values[o]))], values[o], s=7, color="0.2",
                   zorder=3, lw=0)
    for tick, o in zip(ax.get_xticklabels(), order):
        tick.set_color(PALETTES[styles[o].family][0])  # the family's darkest shade: readable
    ax.set_ylabel(f"held-out mean T, ε = {headline['epsilon']:g} (stuck as 0)")
    ax.set_title(f"{obj}: held-out judgement of each run's best layout ({headline['starts']} fresh starts)")
    plt.setp(ax.get_xticklabels(), rotation=40, ha="right", fontsize=8)
    # A family's entry shows the shades of its optimizers in this plot, one patch each.
    families = [(tuple(Patch(facecolor=c, alpha=0.45, edgecolor=c)
                       for c in dict.fromkeys(styles[x].color for x in labels)), FAMILY_TITLES[f])
                for f, labels in by_family(order, styles)]
    marks = [(Patch(facecolor="white", edgecolor="black"), "box: middle half of the runs (IQR)"),
             (Line2D([], [], color="black", lw=1.5), "line in the box: median"),
             (Line2D([], [], marker="^", linestyle="none", markerfacecolor="white", markeredgecolor="black"), "triangle: mean"),
             (Line2D([], [], color="black", lw=1), "whiskers: runs within 1.5 IQR of the box"),
             (Line2D([], [], marker="o", linestyle="none", color="0.2", markersize=3), "dot: one run")]
    entries = families + marks
    ax.legend([h for h, _ in entries], [t for _, t in entries], fontsize=7, loc="upper right", ncol=2,
              handler_map={tuple: HandlerTuple(ndivide=None, pad=0)}, handlelength=4)
    return fig


def main(d):
    summary = json.load(open(os.path.join(d, "summary.json")))
    out = os.path.join(d, "plots")
    os.makedirs(out, exist_ok=True)
    info = {o["objective"]: o for o in summary["objectives"]}
    budget = summary["config"]["budget"]["evaluations"]
    headline = summary["headline"]
    styles = comparison_looks(summary)

    for obj, opts in grouped(rows(os.path.join(d, "curves.csv"))).items():
        save_figure(best_so_far_figure(obj, opts, styles, budget), os.path.join(out, f"best_so_far-{obj}.png"))

    traces = run_traces(rows(os.path.join(d, "traces.csv")))
    for obj in info:
        if obj in traces:
            targets, how = ecdf_targets(info[obj])
            save_figure(ecdf_figure(obj, traces[obj], styles, budget, targets, how),
                        os.path.join(out, f"ecdf-{obj}.png"))

    by = defaultdict(lambda: OrderedDict())
    for r in rows(os.path.join(d, "runs.csv")):
        by[r["objective"]].setdefault(r["optimizer"], []).append(float(r["heldout"]))
    for obj, values in by.items():
        save_figure(held_out_figure(obj, values, info[obj]["ranking"], styles, headline),
                    os.path.join(out, f"held_out-{obj}.png"))
    print(f"plot_compare: wrote {out}/")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
