"""search: the CLI's best.json for the same config and seed, Ctrl-C, callbacks, errors."""
import json
import os
import signal

import numpy as np
import pytest

CONFIG = {"schema": "droptort.search/1", "optimizer": "local-search", "optimizer_settings": {"batch": 2},
          "objective": {"kind": "robust", "starts": 4, "jitter": 1e-3, "inlet_starts": 0}, "budget": {"evaluations": 24},
          "robustness": {"starts": 6}, "seed": 5}


def _same_except_wall(a: dict, b: dict):
    a, b = dict(a), dict(b)
    assert a.pop("wall_seconds") >= 0 and b.pop("wall_seconds") >= 0
    assert a == b


def test_equals_cli_best_json(droptort, cli, tmp_path):
    (tmp_path / "cfg.json").write_text(json.dumps(CONFIG))
    cli("search", "--quiet", "--config", "cfg.json", "--out", "cli")
    res = droptort.search(config=CONFIG, out=str(tmp_path / "py"))
    expected = cli.json("cli/best.json")
    _same_except_wall(res.best, expected)
    assert res.value == expected["value"] and res.tortuosity == expected["tortuosity"]
    assert res.evaluations == 24 and res.stop_reason == "evaluations"
    assert res.medium == droptort.Medium.from_json(expected["medium"])
    assert [lvl["epsilon"] for lvl in res.robustness] == [lvl["epsilon"] for lvl in expected["robustness"]]
    assert res.trace["evaluation"].tolist() == list(range(1, 25))
    assert os.path.exists(tmp_path / "py" / "best.png")
    # the best layout replays: one droplet from the middle gives the stored T bit for bit
    again = droptort.simulate(res.medium, [0.5 * res.medium.width], res.params)
    assert again.tortuosity[0] == res.tortuosity


def test_keywords_and_medium_equal_cli_flags(droptort, cli, tmp_path):
    m = droptort.generate(porosity=0.75, seed=4)
    m.save(tmp_path / "m.json")
    cli("search", "--quiet", "--medium", "m.json", "--optimizer", "random-search", "--objective", "single",
        "--evaluations", 16, "--seed", 9, "--threads", 1, "--out", "cli")
    res = droptort.search(m, optimizer="random-search", objective="single", evaluations=16, seed=9, threads=1)
    _same_except_wall(res.best, cli.json("cli/best.json"))
    assert res.out is None  # the temporary folder is gone


def test_optimizers_equal_cli(droptort, cli):
    listing = cli("optimizers").stdout.split("\n\n")[0]  # the names, then a note after a blank line
    names = [line.split()[0] for line in listing.splitlines() if line.strip()]
    assert droptort.optimizers() == names and "local-search" in names
    assert set(droptort.optimizers(describe=True)) == set(names)


def test_ctrl_c_stops_with_the_best_so_far(droptort):
    sent = []

    def callback(info):
        if not sent and info["evaluations"] >= 3:
            sent.append(info["evaluations"])
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(droptort.SearchInterrupted) as e:
        droptort.search(optimizer="random-search", objective="single", evaluations=1_000_000, seconds=120, seed=1,
                        callback=callback)
    assert isinstance(e.value, KeyboardInterrupt)
    r = e.value.result
    assert sent and r is not None and r.stop_reason == "interrupted"
    assert sent[0] <= r.evaluations < 1_000_000
    assert r.value == np.max(r.trace["best_so_far"])
    # Python's own Ctrl-C handling is back
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_ctrl_c_from_another_thread_while_the_search_runs(droptort):
    """SIGINT arriving while the C++ search runs (not inside a Python callback)."""
    import threading
    timers = []

    def callback(info):
        if not timers:
            timers.append(threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT)))
            timers[0].start()

    with pytest.raises(droptort.SearchInterrupted) as e:
        droptort.search(optimizer="random-search", objective="single", evaluations=1_000_000, seconds=120, seed=3,
                        callback=callback)
    assert e.value.result.stop_reason == "interrupted" and e.value.result.evaluations < 1_000_000


def test_callback_false_stops_and_returns(droptort):
    infos = []

    def callback(info):
        infos.append(info)
        return info["evaluations"] < 4

    r = droptort.search(optimizer="random-search", objective="single", evaluations=1_000_000, seconds=120, seed=2,
                        callback=callback)
    assert r.stop_reason == "interrupted" and 4 <= r.evaluations < 1_000_000
    assert infos[0]["total"] == 1_000_000
    assert all(i["best"] is None or i["best"] <= r.value for i in infos)


@pytest.mark.parametrize("kwargs, field", [
    ({"evaluations": 0}, "evaluations"),
    ({"seconds": -1.0}, "seconds"),
    ({"cpu_seconds": -1.0}, "cpu_seconds"),
    ({"optimizer": "no-such"}, "optimizer"),
    ({"objective": "no-such"}, "objective"),
    ({"starts": 0}, "starts"),
    ({"threads": 0}, "threads"),
    ({"medium": "m.json"}, "medium"),
    ({"config": {"schema": "droptort.search/1", "budget": {"evaluations": -3}}}, "config.budget.evaluations"),
])
def test_bad_arguments(droptort, kwargs, field):
    with pytest.raises(ValueError) as e:
        droptort.search(**kwargs)
    assert e.value.field == field, str(e.value)


def test_gil_is_released_while_searching(droptort):
    import threading
    import time
    stamps = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            stamps.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    begin = time.perf_counter()
    droptort.search(optimizer="random-search", objective="single", evaluations=150, seed=4)
    end = time.perf_counter()
    stop.set()
    t.join()
    inside = [begin] + [s for s in stamps if begin <= s <= end] + [end]
    assert end - begin > 0.2
    assert max(b - a for a, b in zip(inside, inside[1:])) < 0.5 * (end - begin)
