"""experiments/plots/summarize_search.py: the summary of results/search/ (issue 12), on copies
of committed runs."""
import csv
import json
import os
import shutil
import statistics
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(ROOT, "experiments", "plots", "summarize_search.py")
RUNS = os.path.join(ROOT, "results", "search", "default")


def run(folder):
    return subprocess.run([sys.executable, SCRIPT, str(folder)], capture_output=True, text=True)


def held_out(best, level, eps=None):
    for l in best["robustness"]:
        if l.get("level", "epsilon") == level and (eps is None or l["epsilon"] == eps):
            return l
    raise KeyError(level)


def test_summary_holds_every_run_its_medians_and_the_failures(tmp_path):
    for method in ("ramp-search", "map-elites"):
        shutil.copytree(os.path.join(RUNS, method), tmp_path / "default" / method)
    (tmp_path / "walls" / "beam" / "seed-1").mkdir(parents=True)
    (tmp_path / "walls" / "beam" / "seed-1" / "FAILED").write_text("droptort: failed: no feasible layout\n")
    (tmp_path / "media").mkdir()  # the media folder is not a medium's results
    r = run(tmp_path)
    assert r.returncode == 0, r.stderr

    with open(tmp_path / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    bests = {}
    for method in ("ramp-search", "map-elites"):
        for seed_dir in sorted(os.listdir(tmp_path / "default" / method)):
            with open(tmp_path / "default" / method / seed_dir / "best.json") as f:
                bests[(method, seed_dir)] = json.load(f)
    assert len(rows) == len(bests)
    by_method = {}
    for row in rows:
        b = bests[(row["method"], "seed-" + row["seed"])]
        assert row["medium"] == "default"
        assert float(row["heldout_1e-3"]) == held_out(b, "epsilon", 1e-3)["mean"]
        assert float(row["stuck_1e-3"]) == held_out(b, "epsilon", 1e-3)["stuck_fraction"]
        assert float(row["heldout_inlet"]) == held_out(b, "inlet")["mean"]
        assert int(row["evaluations"]) == b["evaluations"]
        by_method.setdefault(row["method"], []).append(float(row["heldout_1e-3"]))

    md = (tmp_path / "summary.md").read_text()
    h = by_method["ramp-search"]
    assert len(h) >= 2  # the committed runs: several seeds, so the median is not the best
    line = next(l for l in md.splitlines() if l.startswith("| default | ramp-search |"))
    assert "| %d |" % len(h) in line
    assert "%.3f, %.3f" % (statistics.median(h), max(h)) in line
    assert "walls / beam / seed-1: droptort: failed: no feasible layout" in md
    assert not [p for p in tmp_path.iterdir() if ".tmp" in p.name]  # written whole, then renamed


def test_seed_tables_and_identical_layouts(tmp_path):
    shutil.copytree(os.path.join(RUNS, "ramp-search"), tmp_path / "default" / "ramp-search")
    # beam's seed 5 retraced path-guided's seed 5 (beam's polish is path-guided's); map-elites's
    # seed 5 is a different layout and the only map-elites run, so it has no seed-table row
    for method in ("beam", "path-guided", "map-elites"):
        shutil.copytree(os.path.join(RUNS, method, "seed-5"), tmp_path / "default" / method / "seed-5")
    r = run(tmp_path)
    assert r.returncode == 0, r.stderr
    md = (tmp_path / "summary.md").read_text().splitlines()

    start = md.index("Seed by seed on default (held-out T at eps 1e-3 (stuck), then across the inlet (stuck); "
                     "the methods run more than once, the others are in the table above):")
    seeds = sorted(int(d.split("-")[1]) for d in os.listdir(tmp_path / "default" / "ramp-search"))
    assert md[start + 2] == "| method | " + " | ".join("seed %d" % s for s in seeds) + " | median, eps 1e-3 | median, inlet |"
    table = [l for l in md[start + 4:] if l.startswith("| ")]
    row = next(l for l in table if l.startswith("| ramp-search |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    t = []
    for s, c in zip(seeds, cells[1:]):
        with open(tmp_path / "default" / "ramp-search" / ("seed-%d" % s) / "best.json") as f:
            b = json.load(f)
        e, i = held_out(b, "epsilon", 1e-3), held_out(b, "inlet")
        assert c == "%.3f (%.0f%%), %.3f (%.0f%%)" % (e["mean"], 100 * e["stuck_fraction"], i["mean"], 100 * i["stuck_fraction"])
        t.append(e["mean"])
    assert cells[-2] == "%.3f" % statistics.median(t)
    assert not [l for l in table if l.startswith("| map-elites |") or l.startswith("| beam |")]

    same = md[md.index("Runs that ended at the identical layout (the same grains in best.json):") + 2:]
    assert same[:same.index("")] == ["- default / beam / seed 5, default / path-guided / seed 5"]


def rises(folder):
    with open(os.path.join(folder, "improvements.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    out = [(int(r["evaluation"]), r["best_so_far"]) for i, r in enumerate(rows)
           if i == 0 or r["best_so_far"] != rows[i - 1]["best_so_far"]]
    return out[1:]  # after the start's row


def test_retraces_are_listed_with_their_shift_and_how_far_they_got(tmp_path):
    # beam's polish is path-guided's: on the default medium (seed 5) beam retraced all of
    # path-guided's run to the identical layout; between walls (seed 3) it ran out of time
    # before path-guided's last rises, so its best.json differs, yet the run is the same
    walls = os.path.join(ROOT, "results", "search", "walls")
    for medium, src, seed in (("default", RUNS, 5), ("walls", walls, 3)):
        for method in ("beam", "path-guided"):
            shutil.copytree(os.path.join(src, method, "seed-%d" % seed), tmp_path / medium / method / ("seed-%d" % seed))
    # the same run under another name has a shift of 0: one run, not a retrace
    shutil.copytree(os.path.join(RUNS, "path-guided", "seed-5"), tmp_path / "default" / "path-guided-copy" / "seed-5")
    r = run(tmp_path)
    assert r.returncode == 0, r.stderr
    md = (tmp_path / "summary.md").read_text().splitlines()
    listed = md[md.index("Runs that retraced another run (the same rises of the best so far, "
                         "a fixed number of evaluations later):") + 2:]
    expected = []
    for medium, src, seed in (("default", RUNS, 5), ("walls", walls, 3)):
        b = rises(os.path.join(src, "beam", "seed-%d" % seed))
        p = rises(os.path.join(src, "path-guided", "seed-%d" % seed))
        n = min(len(b), len(p))
        assert [v for _, v in b[:n]] == [v for _, v in p[:n]]
        shift = b[0][0] - p[0][0]
        assert shift > 0
        with open(os.path.join(src, "beam", "seed-%d" % seed, "best.json")) as f:
            gb = json.load(f)["medium"]["grains"]
        with open(os.path.join(src, "path-guided", "seed-%d" % seed, "best.json")) as f:
            gp = json.load(f)["medium"]["grains"]
        if medium == "default":
            assert len(b) == len(p) and gb == gp
            how = "all %d of its rises, to the identical layout" % n
        else:
            assert len(b) < len(p) and gb != gp
            how = "the first %d of its %d rises" % (n, len(p))
        for target in ("path-guided", "path-guided-copy") if medium == "default" else ("path-guided",):
            expected.append("- %s / beam / seed %d retraced %s / seed %d, %d evaluations later: %s" % (
                medium, seed, target, seed, shift, how))
    assert listed == sorted(expected)


def test_no_runs_is_an_error_and_writes_nothing(tmp_path):
    (tmp_path / "media").mkdir()
    r = run(tmp_path)
    assert r.returncode == 2
    assert r.stderr.strip() == "summarize_search: no best.json under %s" % tmp_path
    assert sorted(p.name for p in tmp_path.iterdir()) == ["media"]
    r = run(tmp_path / "missing")
    assert r.returncode == 2
    assert "cannot read folder" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_an_improvements_file_without_its_columns_is_an_error_and_writes_nothing(tmp_path):
    shutil.copytree(os.path.join(RUNS, "beam", "seed-5"), tmp_path / "default" / "beam" / "seed-5")
    bad = tmp_path / "default" / "beam" / "seed-5" / "improvements.csv"
    bad.write_text("evaluation,value\n1,2.5\n")
    r = run(tmp_path)
    assert r.returncode == 2
    assert r.stderr.strip() == "summarize_search: %s: no 'evaluation' and 'best_so_far' columns" % bad
    assert sorted(p.name for p in tmp_path.iterdir()) == ["default"]
