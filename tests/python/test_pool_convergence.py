"""experiments/plots/pool_convergence.py: pooling the media of convergence sweeps (issue 15)."""
import csv
import json
import math
import os
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(ROOT, "experiments", "plots", "pool_convergence.py")
sys.path.insert(0, os.path.dirname(SCRIPT))
import pool_convergence  # noqa: E402

DT_RUN = os.path.join(ROOT, "results", "convergence", "dt")


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *map(str, args)], capture_output=True, text=True)


def fake_run(folder, seed, dts, media, t_of, droplets=32):
    """A sweep folder as pool_convergence reads it: T of medium j at dt = t_of(dt, phi) + u_j,
    u_j the medium's own offset, the same at every dt (what pairing removes)."""
    os.makedirs(os.path.join(folder, "variants"))
    names = ["reference" if dt == 2e-5 else f"dt={dt:g}" for dt in dts]
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump({"variants": {"list": [{"name": n, "params": {"dt": dt}} for n, dt in zip(names, dts)]}}, f)
    with open(os.path.join(folder, "variants", "media.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["variant", "target_porosity", "medium", "medium_seed", "porosity", "droplets", "exited",
                    "stuck", "failed", "mean_tortuosity", "mean_steps"])
        for n, dt in zip(names, dts):
            for phi in (0.6, 0.8):
                for j in range(media):
                    u = 0.05 * math.sin(7.0 * j + 100 * seed)
                    w.writerow([n, phi, j, seed * 1000 + j, phi + 0.001, droplets, droplets - 2, 2, 0,
                                t_of(dt, phi) + u, 1000])


def test_one_run_gives_the_sweeps_own_table():
    """On one run, the pooled means, SEs and paired differences are the sweep's variants/table.csv,
    and the first-order limit and the order of its finest triple are its richardson.csv (at the
    porosities where every medium has exits at every dt: the sweep's ladder and the triple then
    hold the same media)."""
    pooled = pool_convergence.pool([DT_RUN])
    levels = pool_convergence.levels_table(pooled)
    summary = json.load(open(os.path.join(DT_RUN, "summary.json")))
    name = {v["params"]["dt"]: v["name"] for v in summary["variants"]["list"]}
    table = {(r["variant"], float(r["target_porosity"])): r for r in rows(os.path.join(DT_RUN, "variants", "table.csv"))}
    assert len(levels) == len(table) == 16
    for r in levels:
        t = table[(name[r["dt"]], r["target_porosity"])]
        for key in ("mean_t", "se_t", "difference", "se_difference", "porosity", "stuck_fraction"):
            assert r[key] == pytest.approx(float(t[key]), rel=1e-12, abs=1e-15), key
        assert r["media_with_exits"] == int(t["media_with_exits"])
    sweep = {float(r["target_porosity"]): r for r in rows(os.path.join(DT_RUN, "variants", "richardson.csv"))}
    finest = [r for r in pool_convergence.richardson_table(pooled, replicates=50) if r["dt_fine"] == 5e-6]
    compared = 0
    for r in finest:
        s = sweep[r["target_porosity"]]
        if r["media"] != int(s["media"]):
            continue  # φ = 0.6: a few media lack exits at 4e-5, which the sweep's 4-level ladder drops
        assert r["limit_first_order"] == pytest.approx(float(s["limit_first_order"]), rel=1e-12)
        assert r["order"] == pytest.approx(float(s["order"]), rel=1e-9)
        compared += 1
    assert compared == 3


@pytest.mark.parametrize("order", [1.0, 2.0])
def test_pooled_runs_recover_a_known_limit_and_order(tmp_path, order):
    t0 = {0.6: 1.53, 0.8: 1.36}
    t_of = lambda dt, phi: t0[phi] - 2e3 * phi * dt ** order * (1e5 ** (order - 1))  # noqa: E731
    fake_run(tmp_path / "a", 1, [4e-5, 2e-5, 1e-5, 5e-6], 30, t_of)
    fake_run(tmp_path / "b", 2, [2e-5, 1e-5, 5e-6, 2.5e-6], 20, t_of)
    p = run(tmp_path / "out", tmp_path / "a", tmp_path / "b")
    assert p.returncode == 0, p.stderr
    levels = rows(tmp_path / "out" / "pooled.csv")
    media = {(float(r["target_porosity"]), float(r["dt"])): int(r["media"]) for r in levels}
    assert media[(0.6, 4e-5)] == 30 and media[(0.6, 2e-5)] == 50 and media[(0.6, 2.5e-6)] == 20
    # The paired difference is exact: each medium's own offset cancels.
    for r in levels:
        phi, dt = float(r["target_porosity"]), float(r["dt"])
        assert float(r["difference"]) == pytest.approx(t_of(dt, phi) - t_of(2e-5, phi), abs=1e-12)
    rich = rows(tmp_path / "out" / "pooled_richardson.csv")
    assert {(r["dt_coarse"], r["dt_fine"]) for r in rich} == {("4e-05", "1e-05"), ("2e-05", "5e-06"), ("1e-05", "2.5e-06")}
    for r in rich:
        assert float(r["order"]) == pytest.approx(order, abs=1e-9)
        assert float(r["se_order"]) < 1e-9  # every resample has the same steps
        fine, mid = float(r["dt_fine"]), float(r["dt_mid"])
        phi = float(r["target_porosity"])
        # first-order limit: exact for order 1; for order 2 it is off by the known amount
        expected = 2 * t_of(fine, phi) - t_of(mid, phi)
        assert float(r["limit_first_order"]) - float(r["t_fine"]) == pytest.approx(expected - t_of(fine, phi), abs=1e-12)
        # T(h) - T0: the true distance at order 1; at order 2 the first-order formula's known excess
        truth = t_of(fine, phi) - t0[phi] if order == 1.0 else t_of(mid, phi) - t_of(fine, phi)
        assert float(r["fine_minus_limit"]) == pytest.approx(truth, abs=1e-12)


def test_runs_that_share_a_medium_are_refused(tmp_path):
    t_of = lambda dt, phi: 1.4 - 1e3 * dt  # noqa: E731
    fake_run(tmp_path / "a", 1, [2e-5, 1e-5, 5e-6], 5, t_of)
    fake_run(tmp_path / "b", 1, [2e-5, 1e-5], 5, t_of)
    p = run(tmp_path / "out", tmp_path / "a", tmp_path / "b")
    assert p.returncode == 2
    assert len(p.stderr.strip().splitlines()) == 1
    assert "also in" in p.stderr and str(tmp_path / "a") in p.stderr
    assert not (tmp_path / "out").exists()


def test_runs_of_different_droplet_counts_and_unreadable_runs_are_refused(tmp_path):
    t_of = lambda dt, phi: 1.4 - 1e3 * dt  # noqa: E731
    fake_run(tmp_path / "a", 1, [2e-5, 1e-5], 5, t_of, droplets=32)
    fake_run(tmp_path / "b", 2, [2e-5, 1e-5], 5, t_of, droplets=64)
    p = run(tmp_path / "out", tmp_path / "a", tmp_path / "b")
    assert p.returncode == 2 and "droplets per medium" in p.stderr
    p = run(tmp_path / "out", tmp_path / "missing")
    assert p.returncode == 2 and "not a sweep with variants" in p.stderr
    assert not (tmp_path / "out").exists()
