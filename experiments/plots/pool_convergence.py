#!/usr/bin/python3
"""Pools the media of several convergence sweeps (results/convergence/dt/, fine/, replicate/) into
one sample per porosity, for SEs no single run reaches. Each run holds its own media (a different
"seed"), every one run at each of its dt levels from the same starts; a medium is the
independent unit, so the pooled sample is the union of the runs' media, and a paired difference or
an extrapolation uses, per medium, only the levels that medium was run at.

Per (dt, porosity), over every medium run at that dt:
  mean T ± SE over media (a medium's T: the mean over its exited droplets, as in the sweep),
  the paired difference from dt = 2e-5 ± SE (the media run at both).
Per porosity and every triple of consecutive dt levels (ratio 2) that some media share:
  the observed order p = log2[(T(4h) - T(2h)) / (T(2h) - T(h))], the first-order limit
  T0 = 2 T(h) - T(2h), and each level's paired distance T - T0, with SEs from a bootstrap over
  those media (the same resample at every level, so the pairing is kept). The definitions are
  the sweep's (experiments/sweep/convergence.cpp); on one run the point estimates equal its
  variants/table.csv, and its variants/richardson.csv wherever the sweep's whole ladder and the
  triple hold the same media (the sweep drops a medium without exits at any of its levels, this
  script only at the triple's).

Usage: pool_convergence.py OUT RUN [RUN ...]
  RUN: a sweep folder with variants (its summary.json and variants/media.csv). Writes
  OUT/pooled.csv and OUT/pooled_richardson.csv (atomically) and prints both as Markdown.
  Exit 2 with a one-line error if a run is unreadable, two runs share a medium, or the runs
  differ in droplets per medium."""
import csv
import json
import math
import os
import sys

import numpy as np

from published import published

REFERENCE_DT = 2e-5
REPLICATES = 1000
BOOTSTRAP_SEED = 15


class PoolError(Exception):
    pass


def read_run(folder):
    """{(dt, target_phi): {medium_key: (mean_t or nan, porosity, droplets, stuck)}}, droplets per medium."""
    try:
        with open(os.path.join(folder, "summary.json")) as f:
            variants = json.load(f)["variants"]["list"]
        with open(os.path.join(folder, "variants", "media.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise PoolError(f"{folder}: not a sweep with variants ({e})")
    dt_of = {v["name"]: float(v["params"]["dt"]) for v in variants}
    data, droplets = {}, set()
    for r in rows:
        if r["variant"] not in dt_of:
            raise PoolError(f"{folder}/variants/media.csv: variant {r['variant']!r} is not in summary.json")
        key = (dt_of[r["variant"]], float(r["target_porosity"]))
        medium = (float(r["target_porosity"]), int(r["medium_seed"]))
        data.setdefault(key, {})[medium] = (float(r["mean_tortuosity"]), float(r["porosity"]),
                                            int(r["droplets"]), int(r["stuck"]))
        droplets.add(int(r["droplets"]))
    return data, droplets


def pool(folders):
    pooled, droplets, owner = {}, set(), {}
    for folder in folders:
        data, d = read_run(folder)
        droplets |= d
        media = {m for level in data.values() for m in level}
        for m in media:
            if m in owner:
                raise PoolError(f"{folder}: medium seed {m[1]} at porosity {m[0]} is also in {owner[m]}; "
                                "pooled runs need disjoint media (different seeds)")
            owner[m] = folder
        for key, level in data.items():
            pooled.setdefault(key, {}).update(level)
    if len(droplets) > 1:
        raise PoolError(f"the runs differ in droplets per medium ({sorted(droplets)}); pool runs of one size")
    return pooled


def mean_se(x):
    x = np.asarray(x, dtype=float)
    if len(x) == 0:
        return math.nan, math.nan
    return float(x.mean()), float(x.std(ddof=1) / math.sqrt(len(x))) if len(x) > 1 else math.nan


def sd(x):
    return float(np.std(x, ddof=1)) if len(x) > 1 else math.nan


def order_and_limit(tc, tm, tf):
    """The sweep's rules: order from three levels of ratio 2 (NaN when the steps differ in sign),
    first-order limit from the two finest."""
    coarse, fine = tc - tm, tm - tf
    order = math.log(coarse / fine) / math.log(2.0) if coarse * fine > 0 else math.nan
    return order, 2.0 * tf - tm


def levels_table(pooled):
    rows = []
    for (dt, phi) in sorted(pooled, key=lambda k: (k[1], -k[0])):
        level = pooled[(dt, phi)]
        t = [v[0] for v in level.values() if math.isfinite(v[0])]
        m, se = mean_se(t)
        ref = pooled.get((REFERENCE_DT, phi), {})
        diffs = [level[k][0] - ref[k][0] for k in level if k in ref and math.isfinite(level[k][0])
                 and math.isfinite(ref[k][0])]
        d, se_d = mean_se(diffs)
        drops = sum(v[2] for v in level.values())
        rows.append({"target_porosity": phi, "dt": dt, "media": len(level), "media_with_exits": len(t),
                     "porosity": float(np.mean([v[1] for v in level.values()])),
                     "stuck_fraction": sum(v[3] for v in level.values()) / drops if drops else math.nan,
                     "mean_t": m, "se_t": se, "paired_media": len(diffs),
                     "difference": d if dt != REFERENCE_DT else 0.0,
                     "se_difference": se_d if dt != REFERENCE_DT else 0.0})
    return rows


def richardson_table(pooled, replicates=REPLICATES, seed=BOOTSTRAP_SEED):
    rng = np.random.default_rng(seed)
    rows = []
    for phi in sorted({k[1] for k in pooled}):
        dts = sorted((k[0] for k in pooled if k[1] == phi), reverse=True)
        for c in range(len(dts) - 2):
            triple = dts[c:c + 3]
            if any(abs(triple[i] / triple[i + 1] - 2.0) > 1e-9 for i in range(2)):
                continue
            levels = [pooled[(h, phi)] for h in triple]
            common = sorted(k for k in levels[0] if all(k in lv and math.isfinite(lv[k][0]) for lv in levels))
            if len(common) < 2:
                continue
            v = np.array([[lv[k][0] for k in common] for lv in levels])  # levels x media
            means = v.mean(axis=1)
            order, limit = order_and_limit(*means)
            picks = rng.integers(0, len(common), size=(replicates, len(common)))
            bm = v[:, picks].mean(axis=2)  # levels x replicates
            b_order, b_limit = np.array([order_and_limit(*bm[:, b]) for b in range(replicates)]).T
            defined = np.isfinite(b_order)
            rows.append({"target_porosity": phi, "dt_coarse": triple[0], "dt_mid": triple[1], "dt_fine": triple[2],
                         "media": len(common), "t_coarse": means[0], "t_mid": means[1], "t_fine": means[2],
                         "order": order, "se_order": sd(b_order[defined]),
                         "undefined_order_fraction": 1.0 - defined.mean(),
                         "limit_first_order": limit, "se_limit_first_order": sd(b_limit),
                         "coarse_minus_limit": means[0] - limit, "se_coarse_minus_limit": sd(bm[0] - b_limit),
                         "mid_minus_limit": means[1] - limit, "se_mid_minus_limit": sd(bm[1] - b_limit),
                         "fine_minus_limit": means[2] - limit, "se_fine_minus_limit": sd(bm[2] - b_limit)})
    return rows


def write_csv(path, rows):
    with published(path) as tmp, open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: ("nan" if isinstance(x, float) and not math.isfinite(x) else x) for k, x in r.items()})


def pm(x, se, digits=4):
    return "–" if not math.isfinite(x) else f"{x:+.{digits}f} ± {se:.{digits}f}" if math.isfinite(se) else f"{x:+.{digits}f}"


def main(argv):
    if len(argv) < 3:
        print(__doc__.split("Usage: ")[1].split("\n")[0], file=sys.stderr)
        return 2
    out, folders = argv[1], argv[2:]
    try:
        pooled = pool(folders)
    except PoolError as e:
        print(f"pool_convergence: {e}", file=sys.stderr)
        return 2
    levels, rich = levels_table(pooled), richardson_table(pooled)
    os.makedirs(out, exist_ok=True)
    write_csv(os.path.join(out, "pooled.csv"), levels)
    if rich:
        write_csv(os.path.join(out, "pooled_richardson.csv"), rich)
    print(f"pooled: {', '.join(folders)}\n\n| φ | dt | media | T ± SE | T − T(2e-5), paired |\n|---|---|---|---|---|")
    for r in levels:
        print(f"| {r['target_porosity']:g} | {r['dt']:g} | {r['media_with_exits']} | {r['mean_t']:.4f} ± "
              f"{r['se_t']:.4f} | {pm(r['difference'], r['se_difference'])} |")
    print("\n| φ | triple | media | order p | T0 first order | T(fine) − T0 | T(2e-5) − T0 |\n|---|---|---|---|---|---|---|")
    for r in rich:
        ref = next((pm(r[f"{n}_minus_limit"], r[f"se_{n}_minus_limit"]) for n, h in
                    (("coarse", r["dt_coarse"]), ("mid", r["dt_mid"]), ("fine", r["dt_fine"])) if h == REFERENCE_DT), "")
        order = ("(none)" if not math.isfinite(r["order"]) else f"{r['order']:.2f} ± {r['se_order']:.2f}")
        print(f"| {r['target_porosity']:g} | {r['dt_coarse']:g}, {r['dt_mid']:g}, {r['dt_fine']:g} | {r['media']} | "
              f"{order} | {r['limit_first_order']:.4f} ± {r['se_limit_first_order']:.4f} | "
              f"{pm(r['fine_minus_limit'], r['se_fine_minus_limit'])} | {ref} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
