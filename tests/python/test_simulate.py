"""simulate: arrays through the batch kernel, the CLI's bits, errors, Ctrl-C."""
import json
import os
import signal

import numpy as np
import pytest


@pytest.fixture(scope="module")
def medium(droptort):
    return droptort.generate(porosity=0.7, seed=1)


def test_equals_cli_bit_for_bit(droptort, medium, cli, tmp_path):
    medium.save(tmp_path / "m.json")
    xs = np.linspace(0.05, 0.95, 16)  # 16 starts: the batch kernel
    params = {"dt": 4e-5}
    (tmp_path / "p.json").write_text(json.dumps(params))
    r = droptort.simulate(medium, xs, params)
    assert r.x0.tolist() == xs.tolist()
    for k in (0, 5, 11):
        cli("simulate", "--medium", "m.json", "--x0", repr(float(xs[k])), "--params", "p.json", "--out", f"r{k}.json",
            check=False)
        doc = cli.json(f"r{k}.json")
        assert doc["tortuosity"] == r.tortuosity[k]  # exact, not approx
        assert doc["steps"] == r.steps[k] and doc["status"] == r.status[k]
        assert doc["path_length"] == r.path_length[k]
        assert doc["touched_grains"] == r.touched[k].tolist()


def test_shapes_paths_threads(droptort, medium):
    xs = np.random.default_rng(3).uniform(0, 1, 24)
    r = droptort.simulate(medium, xs)
    assert len(r) == 24 and r.tortuosity.dtype == np.float64 and r.steps.dtype == np.int64
    assert set(r.status) <= {"exited", "stuck", "failed"}
    assert np.all(r.tortuosity[r.exited] >= 1.0)
    one = droptort.simulate(medium, xs, threads=1, chunk=5)
    assert np.array_equal(one.tortuosity, r.tortuosity) and np.array_equal(one.steps, r.steps)
    p = droptort.simulate(medium, xs[:6], record_path=True)  # recorded: the scalar kernel
    assert np.array_equal(p.tortuosity, r.tortuosity[:6])
    for k, path in enumerate(p.paths):
        assert path.shape[1] == 3 and path.shape[0] > 10
        assert path[0, 2] > medium.height  # starts above the medium
        assert p.rings[k].shape == (20, 2)
    assert droptort.simulate(medium).x0.tolist() == [0.5]  # default: the middle


def test_progress_callback(droptort, medium):
    calls = []
    droptort.simulate(medium, np.linspace(0.1, 0.9, 10), progress=lambda done, total: calls.append((done, total)),
                      chunk=4)
    assert calls == [(4, 10), (8, 10), (10, 10)]


@pytest.mark.parametrize("kwargs, field", [
    ({"x0": [0.5, 1.5]}, "x0"),
    ({"x0": [float("nan")]}, "x0"),
    ({"x0": np.zeros((2, 2))}, "x0"),
    ({"params": {"dt": -1}}, "params.dt"),
    ({"params": {"no_such": 1}}, "params.no_such"),
    ({"params": 3}, "params"),
    ({"threads": 0}, "threads"),
])
def test_bad_arguments(droptort, medium, kwargs, field):
    with pytest.raises(ValueError) as e:
        droptort.simulate(medium, **kwargs)
    assert e.value.field == field, str(e.value)


def test_ctrl_c_raises_keyboard_interrupt(droptort, medium):
    def interrupt(done, total):
        os.kill(os.getpid(), signal.SIGINT)

    seen = []
    with pytest.raises(KeyboardInterrupt):
        droptort.simulate(medium, np.linspace(0.1, 0.9, 40), chunk=4,
                          progress=lambda d, t: (seen.append(d), interrupt(d, t)))
    assert seen == [4]  # stopped after the first chunk
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_gil_is_released_while_simulating(droptort, medium):
    """Another Python thread keeps running while the C++ kernel simulates: with the GIL held,
    its timeline would have a gap as long as the kernel's time."""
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
    r = droptort.simulate(medium, np.linspace(0.05, 0.95, 1500), chunk=1500)
    end = time.perf_counter()
    stop.set()
    t.join()
    inside = [begin] + [s for s in stamps if begin <= s <= end] + [end]
    largest_gap = max(b - a for a, b in zip(inside, inside[1:]))
    assert r.kernel_seconds > 0.1
    assert largest_gap < 0.5 * r.kernel_seconds, (largest_gap, r.kernel_seconds)
