"""compare and sweep from Python, and the IOHprofiler data of compare."""
import csv
import json
import os

import pytest

import ioh_reader

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TINY = os.path.join(ROOT, "experiments", "configs", "compare-tiny.json")


@pytest.fixture(scope="module")
def comparison(droptort, tmp_path_factory):
    out = tmp_path_factory.mktemp("cmp") / "out"
    infos = []
    res = droptort.compare(TINY, out=str(out), callback=infos.append)
    assert infos[-1] == {"done": 16, "total": 16}  # 2 optimizers x 2 objectives x 2 instances x 2 seeds
    return res


def test_compare_equals_cli(comparison, cli):
    cli("compare", "--quiet", "--config", TINY, "--out", "cli")
    def runs(path):
        with open(path) as f:
            return [{k: v for k, v in row.items() if not k.startswith("wall")} for row in csv.DictReader(f)]
    assert runs(comparison.path("runs.csv")) == runs(os.path.join(cli.folder, "cli", "runs.csv"))
    assert comparison.summary["objectives"]


def test_ioh_layout_follows_the_format(comparison):
    with open(TINY) as f:
        config = json.load(f)
    blocks = ioh_reader.read_folder(comparison.path("ioh"))
    optimizers = {o["label"] for o in config["optimizers"]}
    n_obj, n_inst, n_seeds = len(config["objectives"]), config["instances"]["count"], config["seeds"]
    assert {b["header"]["algId"] for b in blocks} == optimizers  # one algorithm per optimizer
    assert len({b["header"]["funcId"] for b in blocks}) == n_obj * n_inst  # a function per objective x instance
    assert len(blocks) == len(optimizers) * n_obj * n_inst
    for b in blocks:
        assert b["header"]["maximization"] == "T" and b["header"]["suite"] == "droptort"
        assert len(b["runs"]) == n_seeds
        for (_, rt, final), rows in zip(b["runs"], b["data"]):
            assert rt == config["budget"]["evaluations"]
            best = [r["best-so-far f(x)"] for r in rows]
            assert best == sorted(best), "best-so-far never decreases when maximising"
    # the final bests are the comparison's runs.csv values, run by run
    with open(comparison.path("runs.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(comparison.path("ioh/functions.csv")) as f:
        funcs = {r["funcId"]: r for r in csv.DictReader(f)}
    value_col = "best_value"
    assert value_col in rows[0], rows[0].keys()
    for b in blocks:
        fn = funcs[b["header"]["funcId"]]
        mine = sorted(float(r[value_col]) for r in rows if r["optimizer"] == b["header"]["algId"]
                      and r["objective"] == fn["objective"] and r["instance"] == fn["instance"])
        assert mine == sorted(final for _, _, final in b["runs"])


def test_sweep(droptort, tmp_path):
    infos = []
    res = droptort.sweep(os.path.join(ROOT, "experiments", "configs", "fig4-tiny.json"), out=str(tmp_path / "s"),
                         callback=infos.append)
    assert infos[-1] == {"done": 9, "total": 9}  # 3 porosities x 3 media
    assert [i["done"] for i in infos] == sorted(i["done"] for i in infos)
    assert os.path.exists(res.path("fig4/droplets.csv"))
    assert len(res.summary["per_porosity"]) == 3  # fig4-tiny: porosities 0.5, 0.7, 0.9


def test_bad_config(droptort, tmp_path):
    with pytest.raises(ValueError) as e:
        droptort.compare({"schema": "droptort.compare/1", "budget": {"evaluations": 0}}, out=str(tmp_path / "c"))
    assert "budget.evaluations" in str(e.value)


def test_sweep_ctrl_c_keeps_finished_media_and_continues(droptort, tmp_path):
    """Ctrl-C during sweep (sent when the first media are reported done): KeyboardInterrupt,
    the finished media stay in the checkpoint, and the same call again completes the sweep."""
    import signal
    config = {"schema": "droptort.sweep/1", "porosities": [0.5, 0.7, 0.9], "media": 40, "droplets": 20, "seed": 1,
              "averaging_chunk": 5, "fig3": {"droplets": 0}, "fig5": {"porosity": 0}, "sensitivity": {"media": 0}}
    out = str(tmp_path / "s")
    sent = []

    def callback(info):
        if not sent and info["done"] >= 1:
            sent.append(info["done"])
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        droptort.sweep(config, out=out, callback=callback)
    with open(os.path.join(out, "checkpoint.jsonl")) as f:
        kept = sum(1 for line in f if '"droplets"' in line)
    assert sent and sent[0] <= kept < 120
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    res = droptort.sweep(config, out=out)
    assert sum(p["droplets"] for p in res.summary["per_porosity"]) == 120 * 20
