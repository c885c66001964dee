"""experiments/plots/: the scripts that draw and tabulate committed results, run on copies of
them, and the one temp-file-and-rename writer (published.py) they all write through."""
import filecmp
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


def test_plot_compare_draws_three_plots_per_objective_of_the_committed_comparison(tmp_path):
    for name in ("summary.json", "curves.csv", "ecdf.csv", "runs.csv"):
        shutil.copy(os.path.join(RESULTS, "compare", name), tmp_path)
    r = run("plot_compare.py", tmp_path)
    assert r.returncode == 0, r.stderr
    # the committed comparison judges two objectives, and plots/ holds what this draws for each
    committed = sorted(os.listdir(os.path.join(RESULTS, "compare", "plots")))
    assert sorted(os.listdir(tmp_path / "plots")) == committed
    assert len(committed) == 6
    assert all(is_png(tmp_path / "plots" / p) for p in committed)
    assert leftovers(tmp_path) == []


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
    for table in ("convergence.csv", "fig4_shifted.csv"):
        assert filecmp.cmp(out / table, os.path.join(source, table), shallow=False), table
    for png in ("dt.png", "variants.png", "fig4.png"):
        assert is_png(out / png), png
    assert leftovers(tmp_path) == []
