#!/usr/bin/env python3
"""Summary of scripts/search_results.sh: per medium and method the held-out reports of every
seed's best.json (mean T with stuck starts as 0 and stuck fraction at eps = 1e-3 and across the
inlet), the objective's own value beside them, and a picture grid of the best layouts.

Usage: summarize_search.py DIR   (writes DIR/summary.csv, DIR/summary.md, DIR/summary.png)"""
import csv
import json
import os
import statistics
import sys

from published import published, save_figure


def level(b, name, eps=None):
    for l in b["robustness"]:
        if l.get("level", "epsilon") == name and (eps is None or l["epsilon"] == eps):
            return l
    return None


def fail(message):
    """Bad input: one line on stderr, exit code 2, nothing written."""
    print("summarize_search: " + message, file=sys.stderr)
    sys.exit(2)


def main(root):
    if not os.path.isdir(root):
        fail("cannot read folder '%s'" % root)
    rows, failures = [], []
    for medium in sorted(os.listdir(root)):
        mdir = os.path.join(root, medium)
        if medium == "media" or not os.path.isdir(mdir):
            continue
        for method in sorted(os.listdir(mdir)):
            for run in sorted(os.listdir(os.path.join(mdir, method))):
                f = os.path.join(mdir, method, run, "best.json")
                failed = os.path.join(mdir, method, run, "FAILED")
                if os.path.exists(failed):
                    failures.append("%s / %s / %s: %s" % (medium, method, run, open(failed).read().strip()))
                if not os.path.exists(f):
                    continue
                b = json.load(open(f))
                e3, inlet = level(b, "epsilon", 1e-3), level(b, "inlet")
                rows.append({"medium": medium, "method": method, "seed": b["seed"], "evaluations": b["evaluations"],
                             "wall_seconds": round(b["wall_seconds"], 1), "value": b["value"],
                             "porosity": b["porosity"], "start_porosity": b["start_porosity"],
                             "heldout_1e-3": e3["mean"], "stuck_1e-3": e3["stuck_fraction"],
                             "heldout_inlet": inlet["mean"] if inlet else float("nan"),
                             "stuck_inlet": inlet["stuck_fraction"] if inlet else float("nan"),
                             "png": os.path.join(medium, method, run, "best.png")})
    if not rows:
        fail("no best.json under " + root)
    with published(os.path.join(root, "summary.csv")) as tmp, open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=[k for k in rows[0] if k != "png"], extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    groups = {}
    for r in rows:
        groups.setdefault((r["medium"], r["method"]), []).append(r)
    lines = ["| medium | method | runs | wall s (median) | held-out T, eps 1e-3 (median, best) | stuck | inlet T (median, best) | objective value (median) | evaluations (median) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for (medium, method), g in sorted(groups.items()):
        h = [r["heldout_1e-3"] for r in g]
        i = [r["heldout_inlet"] for r in g]
        lines.append("| %s | %s | %d | %.0f | %.3f, %.3f | %.0f%% | %.3f, %.3f | %.3f | %d |" % (
            medium, method, len(g), statistics.median([r["wall_seconds"] for r in g]), statistics.median(h), max(h),
            100 * statistics.median([r["stuck_1e-3"] for r in g]), statistics.median(i), max(i),
            statistics.median([r["value"] for r in g]), statistics.median([r["evaluations"] for r in g])))
    if failures:
        lines += ["", "Runs that ended without a feasible layout (exit 1, their trace.csv kept):", ""]
        lines += ["- " + f for f in failures]
    with published(os.path.join(root, "summary.md")) as tmp, open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.image as mpimg
        import matplotlib.pyplot as plt
    except ImportError:
        return
    media = sorted({r["medium"] for r in rows})
    methods = sorted({r["method"] for r in rows})
    fig, axes = plt.subplots(len(media), len(methods), figsize=(3.2 * len(methods), 3.6 * len(media)), squeeze=False)
    for a, medium in enumerate(media):
        for m, method in enumerate(methods):
            ax = axes[a][m]
            ax.axis("off")
            g = groups.get((medium, method))
            if not g:
                continue
            top = max(g, key=lambda r: r["heldout_1e-3"])
            ax.imshow(mpimg.imread(os.path.join(root, top["png"])))
            ax.set_title("%s / %s\nheld-out %.2f (inlet %.2f)" % (medium, method, top["heldout_1e-3"], top["heldout_inlet"]),
                         fontsize=8)
    fig.tight_layout()
    save_figure(fig, os.path.join(root, "summary.png"), dpi=110, bbox_inches=None)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/search")
