"""experiments/plots/: the scripts that draw and tabulate committed results, run on copies of
them, and the one temp-file-and-rename writer (published.py) they all write through."""
import filecmp
import json
import os
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PLOTS = os.path.join(ROOT, "experiments", "plots")
RESULTS = os.path.join(ROOT, "results")
sys.path.insert(0, PLOTS)
import published  # noqa: E402

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def run(script, *args):
    return subprocess.run([sys.executable, os.path.join(PLOTS, script), *map(str, args)],
                          capture_output=True, text=True)


def leftovers(folder):
    """Temporary files published() would have left behind."""
    return [os.path.join(d, f) for d, _, fs in os.walk(folder) for f in fs if ".tmp" in f]


def same_table(a, b, rel):
    """Two CSV files with the same cells, numbers equal to a relative `rel`."""
    import csv
    with open(a, newline="") as fa, open(b, newline="") as fb:
        ra, rb = list(csv.reader(fa)), list(csv.reader(fb))
    if [len(r) for r in ra] != [len(r) for r in rb]:
        return False
    for x, y in zip((c for r in ra for c in r), (c for r in rb for c in r)):
        try:
            fx, fy = float(x), float(y)
        except ValueError:
            if x != y:
                return False
            continue
        if not (fx == fy or abs(fx - fy) <= rel * max(abs(fx), abs(fy))):
            return False
    return True


def is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == PNG_MAGIC


def test_published_replaces_the_file_whole_and_leaves_no_temporary(tmp_path):
    path = tmp_path / "table.csv"
    path.write_text("old\n")
    with published.published(str(path)) as tmp:
        assert tmp == str(path) + ".tmp.csv"  # the extension is kept, for matplotlib
        with open(tmp, "w") as f:
            f.write("new\n")
        assert path.read_text() == "old\n"  # nothing is seen before the block ends
    assert path.read_text() == "new\n"
    assert leftovers(tmp_path) == []


def test_a_failed_write_keeps_the_old_file_and_removes_the_temporary(tmp_path):
    path = tmp_path / "table.csv"
    path.write_text("old\n")
    with pytest.raises(RuntimeError, match="disk full"):
        with published.published(str(path)) as tmp:
            with open(tmp, "w") as f:
                f.write("half a ta")
            raise RuntimeError("disk full")
    assert path.read_text() == "old\n"
    assert leftovers(tmp_path) == []
    # a failure before anything was written (no temporary yet) is passed on as it is
    with pytest.raises(KeyError):
        with published.published(str(tmp_path / "never.csv")):
            raise KeyError("x")
    assert sorted(os.listdir(tmp_path)) == ["table.csv"]


def test_save_figure_writes_a_png_and_closes_the_figure_even_when_saving_fails(tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    path = tmp_path / "fig.png"
    fig, ax = plt.subplots()
    ax.plot([0, 1], [1, 0])
    published.save_figure(fig, str(path), dpi=50)
    assert is_png(path) and not plt.fignum_exists(fig.number)
    before = path.read_bytes()
    fig, _ = plt.subplots()
    with pytest.raises(ValueError):
        published.save_figure(fig, str(path), format="no-such-format")
    assert path.read_bytes() == before and not plt.fignum_exists(fig.number)
    assert leftovers(tmp_path) == []


def test_plot_sweep_draws_the_four_figures_of_the_committed_sweep(tmp_path):
    shutil.copy(os.path.join(RESULTS, "summary.json"), tmp_path)
    figures = {"fig4": "fig4.png", "fig5": "fig5.png", "fig7": "fig7.png", "sensitivity": "sensitivity.png"}
    for folder in figures:
        shutil.copytree(os.path.join(RESULTS, folder), tmp_path / folder,
                        ignore=shutil.ignore_patterns("*.png"))  # every picture must be drawn anew
    r = run("plot_sweep.py", tmp_path)
    assert r.returncode == 0, r.stderr
    for folder, png in figures.items():
        assert is_png(tmp_path / folder / png), folder
    assert leftovers(tmp_path) == []


COMPARE_FILES = ("summary.json", "curves.csv", "ecdf.csv", "runs.csv", "traces.csv")


def test_plot_compare_draws_three_plots_per_objective_of_the_committed_comparison(tmp_path):
    for name in COMPARE_FILES:
        shutil.copy(os.path.join(RESULTS, "compare", name), tmp_path)
    r = run("plot_compare.py", tmp_path)
    assert r.returncode == 0, r.stderr
    # the committed comparison judges two objectives, and plots/ holds what this draws for each
    committed = sorted(os.listdir(os.path.join(RESULTS, "compare", "plots")))
    assert sorted(os.listdir(tmp_path / "plots")) == committed
    assert len(committed) == 6
    assert all(is_png(tmp_path / "plots" / p) for p in committed)
    assert leftovers(tmp_path) == []


def committed_comparison():
    import plot_compare
    d = os.path.join(RESULTS, "compare")
    summary = json.load(open(os.path.join(d, "summary.json")))
    return plot_compare, d, summary, plot_compare.comparison_looks(summary)


def test_one_hue_per_family_and_one_look_per_optimizer_whatever_the_order():
    import optimizer_style as st
    _, _, summary, looks = committed_comparison()
    entries = [(o["label"], o["name"], "encoding" in o) for o in summary["config"]["optimizers"]]
    assert set(looks) == {e[0] for e in entries}
    for label, name, _ in entries:
        assert looks[label].family == st.family(name) and looks[label].color in st.PALETTES[looks[label].family]
    assert {looks[x].family for x in ("chains-cmaes", "ramps-cmaes", "pagmo:cmaes")} == {"pagmo"}
    assert looks["local-search"].family == "paper" and looks["random-search"].family == "baseline"
    assert {looks[x].family for x in ("ramp-search", "path-guided", "beam", "map-elites")} == {"structure"}
    # no two optimizers look alike, and no colour is shared across families
    assert len({(v.color, v.linestyle, v.marker) for v in looks.values()}) == len(looks)
    for a, b in zip(st.FAMILIES, st.FAMILIES[1:]):
        assert not set(st.PALETTES[a]) & set(st.PALETTES[b])
    # the look follows the set of optimizers compared, not the config's order
    assert st.looks(list(reversed(entries))) == looks


def test_the_ecdf_from_the_traces_is_the_one_droptort_compare_wrote():
    """With the objective's own targets, the plot's ECDF equals ecdf.csv at every evaluation."""
    pc, d, summary, _ = committed_comparison()
    traces = pc.run_traces(pc.rows(os.path.join(d, "traces.csv")))
    written = pc.grouped(pc.rows(os.path.join(d, "ecdf.csv")))
    for info in summary["objectives"]:
        obj = info["objective"]
        for opt, rs in written[obj].items():
            hits = [pc.first_hit(t, x) for t in traces[obj][opt].values() for x in info["targets"]]
            at = [int(r["evaluation"]) for r in rs]
            assert pc.ecdf(hits, at) == [float(r["fraction"]) for r in rs], (obj, opt)


def test_derived_ecdf_targets_reach_the_best_optimizers_level():
    pc, _, summary, _ = committed_comparison()
    for info in summary["objectives"]:
        targets, how = pc.ecdf_targets(info)
        best = max(o["final_best"]["median"] for o in info["optimizers"])
        ramp = next(o for o in info["optimizers"] if o["optimizer"] == "ramp-search")
        assert targets[0] == info["targets"][0] and targets[-1] == best == ramp["final_best"]["median"]
        assert len(targets) == 10 and targets == sorted(targets) and "best optimizer" in how
        assert max(info["targets"]) < 2.6 < targets[-1]  # droptort's deciles stop far below it
    given = dict(summary["objectives"][0], targets=[1.5, 2.0], targets_derived=False)
    assert pc.ecdf_targets(given) == ([1.5, 2.0], "given")


def legend_texts(fig):
    return [t.get_text() for ax in fig.axes for t in (ax.get_legend().get_texts() if ax.get_legend() else [])]


def test_every_plot_gives_an_optimizer_its_look_and_every_legend_names_every_mark():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.colors as mc
    import matplotlib.pyplot as plt
    pc, d, summary, looks = committed_comparison()
    info = {o["objective"]: o for o in summary["objectives"]}
    budget = summary["config"]["budget"]["evaluations"]
    obj = "robust"
    curves = pc.grouped(pc.rows(os.path.join(d, "curves.csv")))[obj]
    traces = pc.run_traces(pc.rows(os.path.join(d, "traces.csv")))[obj]
    targets, how = pc.ecdf_targets(info[obj])
    held = {}
    for r in pc.rows(os.path.join(d, "runs.csv")):
        if r["objective"] == obj:
            held.setdefault(r["optimizer"], []).append(float(r["heldout"]))
    figures = [pc.best_so_far_figure(obj, curves, looks, budget),
               pc.ecdf_figure(obj, traces, looks, budget, targets, how)]
    for fig in figures:
        lines = {l.get_label(): l for l in fig.axes[0].get_lines() if not l.get_label().startswith("_")}
        assert set(lines) == set(looks)
        for label, line in lines.items():
            assert mc.to_hex(line.get_color()) == mc.to_hex(looks[label].color), label
            assert (line.get_linestyle(), line.get_marker()) == (mc_style(looks[label].linestyle), looks[label].marker)
        texts = legend_texts(fig)
        assert set(looks) <= set(texts)
        assert {"the paper's local search:", "baseline:", "structure-finding:", "NLopt:", "pagmo2:"} <= set(texts)
        plt.close(fig)
    fig = pc.held_out_figure(obj, held, info[obj]["ranking"], looks, summary["headline"])
    ax = fig.axes[0]
    order = [t.get_text() for t in ax.get_xticklabels()]
    assert set(order) == set(looks)
    boxes = [p for p in ax.patches]
    assert [mc.to_hex(b.get_facecolor()) for b in boxes] == [mc.to_hex(looks[o].color) for o in order]
    texts = legend_texts(fig)
    for mark in ("box: middle half of the runs (IQR)", "line in the box: median", "triangle: mean",
                 "whiskers: runs within 1.5 IQR of the box", "dot: one run", "structure-finding", "NLopt", "pagmo2"):
        assert mark in texts
    plt.close(fig)


def mc_style(linestyle):
    """matplotlib's name of a line style as Line2D.get_linestyle() returns it."""
    return {"-": "-", "--": "--", "-.": "-.", ":": ":"}[linestyle]


def test_plot_convergence_rebuilds_the_committed_tables_from_the_sweep_summaries(tmp_path):
    out = tmp_path / "convergence"
    source = os.path.join(RESULTS, "convergence")
    for d in sorted(os.listdir(source)):
        if os.path.exists(os.path.join(source, d, "summary.json")):
            (out / d).mkdir(parents=True)
            shutil.copy(os.path.join(source, d, "summary.json"), out / d)
    shutil.copy(os.path.join(RESULTS, "summary.json"), tmp_path)  # the default Fig. 4 it shifts
    r = run("plot_convergence.py", out)
    assert r.returncode == 0, r.stderr
    assert filecmp.cmp(out / "convergence.csv", os.path.join(source, "convergence.csv"), shallow=False)
    # The shifted fit goes through numpy's least squares, whose last bits depend on the BLAS build
    # and the CPU: the same text, and the numbers to 1e-12.
    assert same_table(out / "fig4_shifted.csv", os.path.join(source, "fig4_shifted.csv"), rel=1e-12)
    for png in ("dt.png", "variants.png", "fig4.png"):
        assert is_png(out / png), png
    assert leftovers(tmp_path) == []


# A grid small enough for the test suite: one porosity and radius, both boundaries, one cell with
# three seeds and one with a minimum gap; cheap searches (as tests/test_atlas.cpp's).
SMALL_ATLAS = {
    "porosities": [0.85], "radii": [0.08], "boundaries": ["periodic", "walls"],
    "cells": [{"porosity": 0.85, "radius": 0.08, "boundary": "periodic", "seeds": [1, 2, 3]},
              {"porosity": 0.85, "radius": 0.05, "gap": 0.13}],
    "budget": {"evaluations": 10},
    "search": {"objective": {"starts": 2, "inlet_starts": 2},
               "optimizer_settings": {"samples": 6, "elites": 1, "refine": 4, "batch": 2}},
    "held_out": {"starts": 3}, "reference": {"media": 2, "droplets": 3}}


def test_plot_atlas_draws_the_figure_and_one_picture_grid_per_boundary_and_gap(cli, tmp_path):
    (tmp_path / "atlas.json").write_text(json.dumps(SMALL_ATLAS))
    cli("atlas", "--quiet", "--config", "atlas.json", "--out", "a")
    folder = tmp_path / "a"
    r = run("plot_atlas.py", folder)
    assert r.returncode == 0, r.stderr
    drawn = sorted(f for f in os.listdir(folder) if f.endswith(".png"))
    assert drawn == ["atlas.png", "atlas_grid_periodic-gap0.13.png", "atlas_grid_periodic.png",
                     "atlas_grid_walls.png"]
    assert all(is_png(folder / f) for f in drawn)
    assert leftovers(folder) == []
    # Each cell once, its held-out T the median over its seeds' rows of atlas.csv.
    import csv
    import plot_atlas
    with open(folder / "atlas.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    cells = {c["cell"]: c for c in plot_atlas.cells_of(rows)}
    assert sorted(cells) == ["phi0.85-r0.050-periodic-gap0.13", "phi0.85-r0.080-periodic", "phi0.85-r0.080-walls"]
    three = sorted(float(x["heldout_mean"]) for x in rows if x["cell"] == "phi0.85-r0.080-periodic")
    assert len(three) == 3 and cells["phi0.85-r0.080-periodic"]["seeds"] == [1, 2, 3]
    assert cells["phi0.85-r0.080-periodic"]["heldout"] == three[1]
    assert cells["phi0.85-r0.050-periodic-gap0.13"]["gap"] == pytest.approx(0.13)


def test_plot_atlas_names_what_is_missing(tmp_path):
    r = run("plot_atlas.py", tmp_path)
    assert r.returncode != 0 and "atlas.csv is missing" in r.stderr
    (tmp_path / "atlas.csv").write_text("cell,porosity,radius\nx,0.5,0.02\n")
    r = run("plot_atlas.py", tmp_path)
    assert r.returncode != 0 and "lacks the columns" in r.stderr and "heldout_mean" in r.stderr
    assert sorted(os.listdir(tmp_path)) == ["atlas.csv"]  # nothing drawn


def test_atlas_law_recovers_the_channel_of_a_table_that_follows_it(tmp_path):
    import csv
    import atlas_law
    c, rho = 0.07, atlas_law.HEX
    header = ["cell", "porosity", "radius", "boundary", "gap", "start_porosity", "seed", "heldout_mean", "t_chain"]
    rows = []
    for phi in (0.5, 0.6, 0.7):  # channel bound: T_chain far above
        room = 1.0 - (1.0 - (phi - 0.02)) / rho
        for seed, t in ((1, room / c), (2, room / c * 0.8), (3, room / c * 1.1)):  # the median is the law's
            rows.append([f"phi{phi}-periodic", phi, 0.02, "periodic", 0, phi, seed, t, 30.0])
    rows.append(["phi0.9-periodic", 0.9, 0.08, "periodic", 0, 0.9, 1, 2.5, 2.5])  # grain bound: T = T_chain
    # Under 0.9 T_chain, but its T_channel at the fitted c (room 0.7: 0.7 / c = 10) is far above its
    # T_chain of 3: the search fell short, so the cell leaves the fit.
    rows.append(["phi0.8-periodic", 0.8, 0.05, "periodic", 0, 1.02 - 0.3 * rho, 1, 2.0, 3.0])
    rows.append(["phi0.7-walls", 0.7, 0.05, "walls", 0, 0.7, 1, 3.0, 4.0])
    with open(tmp_path / "atlas.csv", "w", newline="") as f:
        csv.writer(f).writerows([header] + rows)
    r = run("atlas_law.py", tmp_path)
    assert r.returncode == 0, r.stderr
    assert "channel c = 0.07 (median over 3 channel-bound periodic cells" in r.stdout
    with open(tmp_path / "atlas_law.csv", newline="") as f:
        law = {x["cell"]: x for x in csv.DictReader(f)}
    assert sorted(law) == ["phi0.5-periodic", "phi0.6-periodic", "phi0.7-periodic", "phi0.7-walls", "phi0.8-periodic",
                           "phi0.9-periodic"]
    assert law["phi0.8-periodic"]["channel_bound"] == "False"
    assert float(law["phi0.8-periodic"]["predicted"]) == pytest.approx(3.0)  # T_chain binds
    assert float(law["phi0.8-periodic"]["t_channel"]) == pytest.approx(0.7 / c, rel=1e-5)
    for cell in ("phi0.5-periodic", "phi0.6-periodic", "phi0.7-periodic", "phi0.9-periodic"):
        assert float(law[cell]["ratio"]) == pytest.approx(1.0, rel=1e-5), cell
    assert law["phi0.9-periodic"]["channel_bound"] == "False"
    assert float(law["phi0.9-periodic"]["predicted"]) == pytest.approx(2.5)
    assert float(law["phi0.7-walls"]["ratio"]) == pytest.approx(0.75, rel=1e-5)  # T_chain 4 binds: 3 / 4
    assert leftovers(tmp_path) == []
    # Without the table, or without a column the law needs, one line says what is missing.
    (tmp_path / "atlas.csv").write_text("cell,porosity\nx,0.5\n")
    r = run("atlas_law.py", tmp_path)
    assert r.returncode != 0 and "lacks the columns" in r.stderr and "start_porosity" in r.stderr
