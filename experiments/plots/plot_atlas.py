#!/usr/bin/env python3
"""The atlas's figures from `droptort atlas`'s folder: atlas.png (the held-out T of each cell's
best layout against porosity, one line per grain radius, periodic sides and walls side by side,
with T_chain dotted above and the random media's T dashed beneath) and atlas_grid.png (every
cell's best layout, rows by radius, columns by porosity).

    python3 experiments/plots/plot_atlas.py results/atlas
"""
import argparse
import csv
import os
import sys
from collections import defaultdict
from statistics import median

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from published import save_figure  # noqa: E402


def rows_of(folder):
    path = os.path.join(folder, "atlas.csv")
    if not os.path.exists(path):
        sys.exit(f"plot_atlas: {path} is missing (run droptort atlas --out {folder} first)")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    need = {"cell", "porosity", "radius", "boundary", "gap", "heldout_mean", "t_chain", "random_mean_t", "seed"}
    if rows and not need <= set(rows[0]):
        sys.exit(f"plot_atlas: {path} lacks the columns {sorted(need - set(rows[0]))}")
    return rows


def value(s):
    return float(s) if s not in ("", "nan") else float("nan")


def cells_of(rows):
    """Per cell: its keys and the median over seeds of the held-out T, with the yardsticks."""
    by = defaultdict(list)
    for r in rows:
        by[r["cell"]].append(r)
    cells = []
    for cell, rs in by.items():
        r = rs[0]
        cells.append({"cell": cell, "porosity": value(r["porosity"]), "radius": value(r["radius"]),
                      "boundary": r["boundary"], "gap": value(r["gap"]),
                      "heldout": median(value(x["heldout_mean"]) for x in rs),
                      "t_chain": value(r["t_chain"]), "random": value(r["random_mean_t"]),
                      "seeds": sorted(int(x["seed"]) for x in rs)})
    return cells


def plot(folder, cells):
    radii = sorted({c["radius"] for c in cells})
    colours = dict(zip(radii, plt.get_cmap("viridis")(
        [0.1 + 0.8 * i / max(1, len(radii) - 1) for i in range(len(radii))])))
    boundaries = [b for b in ("periodic", "walls") if any(c["boundary"] == b for c in cells)]
    fig, axes = plt.subplots(1, len(boundaries), figsize=(6.2 * len(boundaries), 5.2), sharey=True, squeeze=False)
    for ax, b in zip(axes[0], boundaries):
        for gap in sorted({c["gap"] for c in cells if c["boundary"] == b}):
            for r in radii:
                cs = sorted((c for c in cells if c["boundary"] == b and c["radius"] == r and c["gap"] == gap),
                            key=lambda c: c["porosity"])
                if not cs:
                    continue
                phi = [c["porosity"] for c in cs]
                label = f"r = {r:g}" + (f", gap {gap:g} r" if gap > 0 else "")
                style = dict(color=colours[r], marker="s" if gap > 0 else "o")
                ax.plot(phi, [c["heldout"] for c in cs], "-" if gap == 0 else "-.", label=label + ": best layout, held out",
                        **style)
                ax.plot(phi, [c["t_chain"] for c in cs], ":", color=colours[r], linewidth=1,
                        label=label + ": T_chain" if gap == 0 else None)
                ax.plot(phi, [c["random"] for c in cs], "--", color=colours[r], linewidth=1, alpha=0.7,
                        label=label + ": random media" if gap == 0 else None)
        ax.set_title(f"{b} sides" if b == "periodic" else "side walls")
        ax.set_xlabel("porosity")
        ax.set_yscale("log")
        ax.grid(alpha=0.3, which="both")
    axes[0][0].set_ylabel("T: held-out mean at eps 1e-3, stuck as 0")
    # One legend for both panels: every label once, whichever panel drew it (the gap cells are
    # periodic only, the walls panel may lack a radius).
    legend = {}
    for ax in axes[0]:
        for h, label in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(label, h)
    rows = -(-len(legend) // 3)
    fig.legend(list(legend.values()), list(legend.keys()), loc="lower center", ncol=3, fontsize=7, frameon=False)
    fig.suptitle("Maximum droplet tortuosity found per cell (solid)\n"
                 "with T_chain (dotted) and the random media's T (dashed)", fontsize=11)
    fig.tight_layout(rect=(0, min(0.4, 0.035 * rows + 0.02), 1, 0.93))
    out = os.path.join(folder, "atlas.png")
    save_figure(fig, out, bbox_inches=None)
    return out


def grid(folder, cells):
    outs = []
    for b in ("periodic", "walls"):
        for gap in sorted({c["gap"] for c in cells if c["boundary"] == b}):
            cs = [c for c in cells if c["boundary"] == b and c["gap"] == gap]
            if not cs:
                continue
            radii = sorted({c["radius"] for c in cs})
            phis = sorted({c["porosity"] for c in cs})
            fig, axes = plt.subplots(len(radii), len(phis), figsize=(2.6 * len(phis), 2.9 * len(radii)), squeeze=False)
            for ax in axes.flat:
                ax.axis("off")
            for c in cs:
                png = os.path.join(folder, "cells", c["cell"], f"seed-{c['seeds'][0]}", "best.png")
                ax = axes[radii.index(c["radius"])][phis.index(c["porosity"])]
                if os.path.exists(png):
                    ax.imshow(plt.imread(png))
                ax.set_title(f"phi {c['porosity']:g}, r {c['radius']:g}: T {c['heldout']:.2f} / {c['t_chain']:.2f}",
                             fontsize=7)
            tag = b + (f"-gap{gap:g}" if gap > 0 else "")
            fig.suptitle(f"best layouts, {tag}: held-out T / T_chain (seed {min(min(c['seeds']) for c in cs)})")
            fig.tight_layout()
            out = os.path.join(folder, f"atlas_grid_{tag}.png")
            save_figure(fig, out, dpi=110, bbox_inches=None)
            outs.append(out)
    return outs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder")
    args = ap.parse_args()
    cells = cells_of(rows_of(args.folder))
    print("wrote", plot(args.folder, cells), *grid(args.folder, cells))


if __name__ == "__main__":
    main()
