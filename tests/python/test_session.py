"""The library's search session from Python: user-defined optimizers under droptort's evaluator
(budget, trace, checkpoint, resume after a kill), the problem object for outside optimizers (its
values are the CLI's), held-out levels by name, the one default and the new error messages."""
import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from conftest import ROOT

SMALL = {"objective": {"starts": 3, "inlet_starts": 2}, "robustness": {"starts": 4}}


class Batches:
    """A Python optimizer: random layouts around the start, three per batch, from numpy's
    generator seeded with the search's seed (so a resumed run asks for the same candidates)."""
    name = "py-batches"

    def __init__(self, spread=0.02, delay=0.0):
        self.spread, self.delay = spread, delay  # delay: slower, for a kill to land mid-run
        self.replies = []

    def settings(self):
        return {"spread": self.spread}

    def run(self, evaluator, seed):
        rng = np.random.default_rng(seed)
        evaluator.evaluate_start()
        space = evaluator.space
        while not evaluator.stopped:
            xs = space["start"] + rng.uniform(-self.spread, self.spread, (3, space["start"].size))
            time.sleep(self.delay)
            self.replies.append(evaluator.evaluate(xs))


def _without_wall(best: dict) -> dict:
    best = dict(best)
    assert best.pop("wall_seconds") >= 0
    return best


def test_a_python_optimizer_spends_exactly_its_budget(droptort):
    opt = Batches()
    r = droptort.search(optimizer=opt, config=SMALL, evaluations=20, seed=4)
    assert r.evaluations == 20 and r.stop_reason == "evaluations"
    assert r.trace["evaluation"].tolist() == list(range(1, 21))
    # 1 start + 6 full batches of 3 = 19; the seventh batch gets one evaluation and two Nones.
    assert [sum(e is not None for e in b) for b in opt.replies] == [3] * 6 + [1]
    assert r.best["optimizer"] == {"name": "py-batches", "settings": {"spread": 0.02}}
    assert r.value == np.nanmax(r.trace["best_so_far"])
    assert set(r.held_out) == {"1e-9", "1e-6", "1e-3", "inlet"}


RUN_SCRIPT = textwrap.dedent("""
    import sys
    import droptort
    sys.path.insert(0, {tests!r})
    from test_session import Batches, SMALL
    droptort.search(optimizer=Batches(delay=0.05), config=SMALL, evaluations=60, seed=7, out=sys.argv[1])
""")


def test_a_python_optimizer_resumes_after_a_kill_to_the_uninterrupted_result(droptort, tmp_path):
    whole = droptort.search(optimizer=Batches(), config=SMALL, evaluations=60, seed=7, out=str(tmp_path / "whole"))
    script = tmp_path / "run.py"
    script.write_text(RUN_SCRIPT.format(tests=os.path.dirname(__file__)))
    folder = tmp_path / "killed"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    p = subprocess.Popen([sys.executable, str(script), str(folder)], env=env)
    ckpt = folder / "checkpoint.jsonl"
    deadline = time.time() + 120
    while time.time() < deadline and (not ckpt.exists() or ckpt.read_text().count("\n") < 20):
        time.sleep(0.05)
    p.send_signal(signal.SIGKILL)
    p.wait()
    done = ckpt.read_text().count("\n") - 1
    assert 19 <= done < 60, done  # killed in the middle
    assert not (folder / "best.json").exists()
    r = droptort.search(optimizer=Batches(), config=SMALL, evaluations=60, seed=7, out=str(folder), resume=True)
    assert _without_wall(r.best) == _without_wall(whole.best)
    assert r.trace["value"].tolist() == whole.trace["value"].tolist()
    # a resume with another optimizer is refused, naming it
    with pytest.raises(droptort.InputError) as e:
        droptort.search(optimizer="random-search", config=SMALL, evaluations=60, seed=7, out=str(folder), resume=True)
    assert "optimizer" in str(e.value) and "differs from the saved search" in str(e.value)


def test_the_problem_objects_values_are_the_cli_trace(droptort, cli, tmp_path):
    cfg = dict(SMALL, optimizer="path-guided", optimizer_settings={"batch": 3}, seed=3)
    (tmp_path / "cfg.json").write_text(json.dumps(cfg))
    cli("search", "--quiet", "--config", "cfg.json", "--evaluations", 25, "--out", "cli")
    best = cli.json("cli/best.json")
    with open(tmp_path / "cli" / "trace.csv") as f:
        header, *rows = [line.strip().split(",") for line in f]
    row = {int(r[0]): dict(zip(header, r)) for r in rows}
    problem = droptort.Problem(config=cfg)
    best_x = np.ravel(np.column_stack([[g["x"] for g in best["medium"]["grains"]],
                                       [g["y"] for g in best["medium"]["grains"]]]))
    f = problem.batch(np.stack([problem.start, best_x]))  # both at once, in parallel
    for x, fit, k in ((problem.start, f[0], 1), (best_x, f[1], best["best_evaluation"])):
        e = problem.evaluate(x)
        assert e["value"] == float(row[k]["value"]) and e["fitness"] == float(row[k]["fitness"]) == fit
        assert e["porosity"] == float(row[k]["porosity"]) and e["steps"] == int(row[k]["steps"])
        assert e["tortuosity"] == float(row[k]["tortuosity"]) and e["status"] == row[k]["status"]
    assert problem.evaluate(best_x)["value"] == best["value"]
    assert problem.evaluations == 5  # the batch of 2, then 3 single calls
    assert problem.trace["evaluation"].tolist() == list(range(1, 6))
    assert problem.best[1]["value"] == best["value"]
    held = problem.held_out(best_x, starts=4, seed=3)
    assert held["1e-3"].mean == best["robustness"][2]["mean"]


def test_the_problem_refuses_past_its_budget_and_names_bad_input(droptort):
    p = droptort.Problem(config=SMALL, max_evaluations=2)
    f = p.batch(np.stack([p.start] * 3))
    assert np.isfinite(f[:2]).all() and np.isnan(f[2]) and p.evaluations == 2
    with pytest.raises(droptort.InputError) as e:
        p.batch(np.zeros((2, p.dimension + 1)))
    assert e.value.field == "x"
    with pytest.raises(droptort.InputError) as e:
        droptort.Problem(starts=0)
    assert e.value.field == "starts"


def test_held_out_levels_by_name(droptort):
    r = droptort.search(config=dict(SMALL, optimizer="random-search"), evaluations=5, seed=1)
    levels = r.best["robustness"]
    assert r.held_out["1e-3"].mean == levels[2]["mean"] == r.held_out[1e-3].mean
    assert r.held_out["inlet"].epsilon is None and r.held_out["inlet"].mean == levels[3]["mean"]
    assert list(r.held_out) == ["1e-9", "1e-6", "1e-3", "inlet"]
    with pytest.raises(KeyError):
        r.held_out["1e-2"]


def test_the_default_is_the_clis_printed_config(droptort, cli):
    printed = json.loads(cli("search", "--print-config").stdout)
    assert droptort.default_config() == printed
    with open(os.path.join(ROOT, "experiments", "configs", "search-default.json")) as f:
        main_job = json.load(f)
    assert main_job == printed  # the main job's config is exactly the default


def test_errors_name_the_nearest_valid_name(droptort):
    with pytest.raises(droptort.InputError) as e:
        droptort.search(optimizer="cmaes")
    assert e.value.field == "optimizer" and 'did you mean "pagmo:cmaes"' in str(e.value)
    with pytest.raises(droptort.InputError) as e:
        droptort.search(config={"optimizer_settings": {"sampels": 3}})
    assert 'did you mean "samples"' in str(e.value) and "valid:" in str(e.value)
    with pytest.raises(droptort.InputError) as e:
        droptort.search(objective="single", starts=8)
    assert e.value.field == "starts" and "applies only with kind robust" in str(e.value)
    with pytest.raises(droptort.InputError) as e:
        droptort.search(optimizer=object())
    assert e.value.field == "optimizer" and "run(evaluator, seed)" in str(e.value)


def test_optimizer_settings_tables(droptort):
    table = {s["name"]: s for s in droptort.optimizer_settings("path-guided")}
    assert table["ahead"]["default"] == 0.5 and table["batch"]["range"] == "an integer in [1, 4096]"
    assert table["step"]["doc"]


def test_the_source_trees_package_without_its_module_says_how_to_build_it():
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    p = subprocess.run([sys.executable, "-c", "import droptort"], cwd=os.path.join(ROOT, "python"), env=env,
                       capture_output=True, text=True)
    assert p.returncode != 0
    assert "is not in" in p.stderr and "pip install --no-build-isolation ." in p.stderr, p.stderr
