#!/usr/bin/env python3
"""Summary of scripts/search_results.sh: per medium and method the held-out reports of every
seed's best.json (mean T with stuck starts as 0 and stuck fraction at eps = 1e-3 and across the
inlet), the objective's own value beside them, every seed of the methods run more than once, the
runs that ended at the identical layout, the runs that retraced another's improvements, and a
picture grid of the best layouts.

Usage: summarize_search.py DIR   (writes DIR/summary.csv, DIR/summary.md, DIR/summary.png)"""
import csv
import itertools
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


def cell(r):
    return "%.3f (%.0f%%), %.3f (%.0f%%)" % (r["heldout_1e-3"], 100 * r["stuck_1e-3"],
                                            r["heldout_inlet"], 100 * r["stuck_inlet"])


def seed_tables(groups):
    """Per medium, every method with more than one run, seed by seed: the spread over the
    search's seeds is what tells a method's result from its luck (one-run methods are in the
    table above)."""
    lines = []
    for medium in sorted({m for m, _ in groups}):
        multi = {method: g for (m, method), g in groups.items() if m == medium and len(g) > 1}
        if not multi:
            continue
        seeds = sorted({r["seed"] for g in multi.values() for r in g})
        lines += ["", "Seed by seed on %s (held-out T at eps 1e-3 (stuck), then across the inlet (stuck); "
                  "the methods run more than once, the others are in the table above):" % medium, "",
                  "| method | " + " | ".join("seed %d" % s for s in seeds) + " | median, eps 1e-3 | median, inlet |",
                  "|---|" + "---|" * (len(seeds) + 2)]
        for method, g in sorted(multi.items()):
            by_seed = {r["seed"]: r for r in g}
            lines.append("| %s | %s | %.3f | %.3f |" % (
                method, " | ".join(cell(by_seed[s]) if s in by_seed else "" for s in seeds),
                statistics.median(r["heldout_1e-3"] for r in g), statistics.median(r["heldout_inlet"] for r in g)))
    return lines


def identical_layouts(rows):
    """Runs whose best layouts are the same grains to the last bit: different methods (beam's
    polish is path-guided's) can end at one medium, and then they are one result, not two."""
    by_layout = {}
    for r in rows:
        by_layout.setdefault(r["layout"], []).append(r)
    same = [g for g in by_layout.values() if len(g) > 1]
    if not same:
        return []
    lines = ["", "Runs that ended at the identical layout (the same grains in best.json):", ""]
    for g in sorted(same, key=lambda g: [(r["medium"], r["method"], r["seed"]) for r in g]):
        lines.append("- " + ", ".join("%s / %s / seed %d" % (r["medium"], r["method"], r["seed"]) for r in g))
    return lines


def improvements(folder):
    """(evaluation, best so far) each time the best rose, after the start's row, from a run's
    improvements.csv (or trace.csv); [] if it has neither."""
    for name in ("improvements.csv", "trace.csv"):
        f = os.path.join(folder, name)
        if os.path.exists(f):
            out, last = [], None
            with open(f, newline="") as fh:
                reader = csv.DictReader(fh)
                if not {"evaluation", "best_so_far"} <= set(reader.fieldnames or []):
                    fail("%s: no 'evaluation' and 'best_so_far' columns" % f)
                for r in reader:
                    if r["best_so_far"] != last:
                        out.append((int(r["evaluation"]), r["best_so_far"]))
                        last = r["best_so_far"]
            return out[1:]
    return []


def retraces(rows):
    """Pairs of runs on one medium with one seed where the later run's best rose through the same
    values (compared as written, to the last digit) as the earlier one's, each a fixed number of
    evaluations later: beam's polish is path-guided's with path-guided's streams, so when its
    construction finds nothing feasible above the start layout, it repeats path-guided's run after
    the construction's evaluations, and may end before path-guided's last improvement (a different
    layout, the same run). Only runs of about the same wall time (within 10%) are paired, and a
    shift of 0 is not listed: a 60-s run of one method is the start of its 600-s run, not a retrace."""
    by_start = {}
    for r in rows:
        by_start.setdefault((r["medium"], r["seed"]), []).append(r)
    lines = []
    for a, b in (p for g in by_start.values() for p in itertools.permutations(g, 2)):
        if abs(a["wall_seconds"] - b["wall_seconds"]) > 0.1 * max(a["wall_seconds"], b["wall_seconds"]):
            continue
        ia, ib = a["improvements"], b["improvements"]
        n = min(len(ia), len(ib))
        if n < 2 or [v for _, v in ia[:n]] != [v for _, v in ib[:n]]:
            continue
        shifts = {ea - eb for (ea, _), (eb, _) in zip(ia[:n], ib[:n])}
        if len(shifts) != 1 or min(shifts) <= 0:
            continue
        if len(ia) < len(ib):
            how = "the first %d of its %d rises" % (n, len(ib))
        else:
            how = "all %d of its rises" % n + (", then %d more" % (len(ia) - n) if len(ia) > n else "")
        if a["layout"] == b["layout"]:
            how += ", to the identical layout"
        lines.append("- %s / %s / seed %d retraced %s / seed %d, %d evaluations later: %s" % (
            a["medium"], a["method"], a["seed"], b["method"], b["seed"], min(shifts), how))
    if not lines:
        return []
    return ["", "Runs that retraced another run (the same rises of the best so far, a fixed number of evaluations later):", ""] + sorted(lines)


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
                             "png": os.path.join(medium, method, run, "best.png"),
                             "layout": json.dumps(b["medium"]["grains"], sort_keys=True),
                             "improvements": improvements(os.path.join(mdir, method, run))})
    if not rows:
        fail("no best.json under " + root)
    with published(os.path.join(root, "summary.csv")) as tmp, open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=[k for k in rows[0] if k not in ("png", "layout", "improvements")], extrasaction="ignore")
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
    lines += seed_tables(groups)
    lines += identical_layouts(rows)
    lines += retraces(rows)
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
