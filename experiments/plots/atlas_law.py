#!/usr/bin/env python3
"""The channel law of the atlas, fitted to `droptort atlas`'s table: writes atlas_law.csv and
prints the fit.

In a periodic box W x H the best layouts wind the visible grains (those the porosity floor
phi0 - tol leaves, a solid share S = 1 - phi0 + tol of the box) around the box as ramps of
packed rows, with a channel of height c between one winding and the next that the droplet can
pass. K windings of rows of packing density rho need K c + S H / rho <= H, so the droplet's
path is at most about K W: T <= W (1 - S / rho) / c, the channel bound, besides the grain
count's own bound T_chain (one touching chain of every visible grain). The law to test is
T_max = min(T_chain, T_channel(c)); a cell whose held-out T is under 0.9 T_chain is channel
bound, and there c = W (1 - S / rho) / T. The fitted c is the median of those cells' c; a cell
whose T_channel at that c is still above its T_chain missed T_chain for another reason (the
search fell short), so it leaves the fit, which is repeated until no cell leaves. Every cell's
ratio of held-out T to the law's prediction is tabulated (walls cells too, though their legs obey
other geometry: each costs a channel and a grain layer).

    python3 experiments/plots/atlas_law.py results/atlas [--rho 0.9069] [--tolerance 0.02]
"""
import argparse
import csv
import json
import math
import os
import sys
from statistics import median

from published import published

HEX = math.pi / (2 * math.sqrt(3))  # packing density of hexagonally packed discs


def box_of(folder, cell):
    """(W, H) of a cell's start medium (cells/<cell>/medium.json), the unit box if absent."""
    try:
        with open(os.path.join(folder, "cells", cell, "medium.json")) as f:
            d = json.load(f)["domain"]
        return float(d["width"]), float(d["height"])
    except (OSError, KeyError, ValueError):
        return 1.0, 1.0


def law(rows, folder, rho=HEX, tolerance=0.02):
    """Per cell (held-out T the median over seeds): W (1 - S / rho), which over c is the channel
    bound, and where the cell is channel bound its c. Returns (cells, the fitted c, the number of
    cells it is the median of)."""
    by = {}
    for r in rows:
        by.setdefault(r["cell"], []).append(r)
    cells = []
    for cell, rs in by.items():
        r = rs[0]
        width, _ = box_of(folder, cell)
        solid = 1.0 - (float(r["start_porosity"]) - tolerance)
        room = width * (1.0 - solid / rho)  # W (1 - S / rho): K c = H (1 - S / rho), T ~ K W / H
        t = median(float(x["heldout_mean"]) for x in rs)
        t_chain = float(r["t_chain"])
        bound = t < 0.9 * t_chain and t > 0
        cells.append({"cell": cell, "boundary": r["boundary"], "gap": float(r["gap"] or 0.0),
                      "porosity": float(r["porosity"]), "radius": float(r["radius"]), "heldout": t,
                      "t_chain": t_chain, "room": room, "channel_bound": bound,
                      "c": room / t if bound else float("nan")})
    while True:
        fit = [c for c in cells if c["boundary"] == "periodic" and c["gap"] == 0 and c["channel_bound"]]
        c_fit = median(c["c"] for c in fit) if fit else float("nan")
        short = [c for c in fit if c["room"] / c_fit > c["t_chain"]]  # T_chain binds: a shortfall
        if not short:
            break
        for c in short:
            c["channel_bound"], c["c"] = False, float("nan")
    for c in cells:
        channel = c["room"] / c_fit if c_fit > 0 else float("inf")
        c["t_channel"] = channel
        c["predicted"] = min(c["t_chain"], channel)
        c["ratio"] = c["heldout"] / c["predicted"]
    return cells, c_fit, len(fit)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder")
    ap.add_argument("--rho", type=float, default=HEX, help="packing density of the rows (default: hexagonal)")
    ap.add_argument("--tolerance", type=float, default=0.02, help="the objective's porosity tolerance")
    a = ap.parse_args()
    path = os.path.join(a.folder, "atlas.csv")
    if not os.path.exists(path):
        sys.exit(f"atlas_law: {path} is missing (run droptort atlas --out {a.folder} first)")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    need = {"cell", "porosity", "radius", "boundary", "gap", "start_porosity", "heldout_mean", "t_chain"}
    if rows and not need <= set(rows[0]):
        sys.exit(f"atlas_law: {path} lacks the columns {sorted(need - set(rows[0]))}")
    cells, c_fit, n = law(rows, a.folder, a.rho, a.tolerance)
    out = os.path.join(a.folder, "atlas_law.csv")
    keys = ["cell", "boundary", "gap", "porosity", "radius", "heldout", "t_chain", "t_channel", "predicted", "ratio",
            "channel_bound", "c"]
    with published(out) as tmp, open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for c in sorted(cells, key=lambda c: (c["boundary"], c["gap"], c["radius"], c["porosity"])):
            w.writerow([c[k] if not isinstance(c[k], float) else f"{c[k]:.6g}" for k in keys])
    periodic = [c for c in cells if c["boundary"] == "periodic" and c["gap"] == 0]
    print(f"channel c = {c_fit:.4g} (median over {n} channel-bound periodic cells, rho {a.rho:.4g})")
    if periodic:
        ratios = sorted(c["ratio"] for c in periodic)
        print(f"periodic cells: held-out T / min(T_chain, T_channel) from {ratios[0]:.3f} to {ratios[-1]:.3f}, "
              f"median {median(ratios):.3f} ({len(ratios)} cells)")
    print("wrote", out)


if __name__ == "__main__":
    main()
