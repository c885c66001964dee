"""Media from and to numpy arrays and JSON, the generators, the measured porosity."""
import json
import math

import numpy as np
import pytest


def test_arrays_round_trip_exactly(droptort):
    rng = np.random.default_rng(7)
    x, y, r = rng.uniform(0, 1, 30), rng.uniform(0, 1, 30), rng.uniform(0.02, 0.06, 30)
    m = droptort.Medium(x, y, r)
    assert np.array_equal(m.x, x) and np.array_equal(m.y, y) and np.array_equal(m.r, r)
    back = droptort.Medium.from_json(m.to_json())
    assert back == m
    for a, b in zip(back.arrays(), (x, y, r)):
        assert a.dtype == np.float64 and np.array_equal(a, b)
    assert not m.x.flags.writeable  # a medium is a value: move grains with with_positions
    moved = m.with_positions(x[::-1], y)
    assert np.array_equal(moved.x, x[::-1]) and np.array_equal(moved.r, r)


def test_measured_porosity_of_one_disc(droptort):
    m = droptort.Medium([0.5], [0.5], [0.1])
    assert m.porosity == pytest.approx(1 - math.pi * 0.01, abs=1e-12)
    # a disc across the periodic side counts once, whole
    wrapped = droptort.Medium([0.02], [0.5], [0.1])
    assert wrapped.porosity == pytest.approx(m.porosity, abs=1e-12)
    walls = droptort.Medium([0.02], [0.5], [0.1], periodic_x=False)
    assert walls.porosity > m.porosity


def test_generate_equals_cli(droptort, cli, tmp_path):
    m = droptort.generate(porosity=0.6, radius=0.04, seed=3)
    cli("generate", "--porosity", 0.6, "--radius", 0.04, "--seed", 3, "--out", "m.json")
    doc = cli.json("m.json")
    assert m.to_dict() == doc
    assert droptort.load(tmp_path / "m.json") == m
    assert abs(m.porosity - 0.6) < 0.05 and m.generator["seed"] == 3
    n = droptort.generate(porosity=0.7, non_overlapping=True, seed=2)
    assert not n.overlapping and n.porosity >= 1 - np.sum(np.pi * n.r**2) - 1e-12  # discs may leave the box in y
    dx = np.abs(n.x[:, None] - n.x[None, :])
    dx = np.minimum(dx, n.width - dx)  # periodic in x
    d = np.hypot(dx, n.y[:, None] - n.y[None, :]) + np.eye(len(n)) * 9
    assert np.all(d >= 2.13 * n.r[0] * (1 - 1e-12))  # the minimum surface gap 0.13 r
    assert len(droptort.generate(count=12, seed=1)) == 12


def test_save_load(droptort, tmp_path):
    m = droptort.generate(porosity=0.8, seed=5)
    m.save(tmp_path / "a.json")
    assert json.loads((tmp_path / "a.json").read_text())["schema"] == "droptort.medium/1"
    assert droptort.load(tmp_path / "a.json") == m


@pytest.mark.parametrize("make, field", [
    (lambda d: d.Medium([0.5, 0.6], [0.5], [0.1, 0.1]), "y"),
    (lambda d: d.Medium([[0.5]], [0.5], [0.1]), "x"),
    (lambda d: d.Medium(["a"], [0.5], [0.1]), "x"),
    (lambda d: d.Medium([0.5], [0.5], [-0.1]), "medium.grains[0].r"),
    (lambda d: d.Medium([0.5], [0.5], [0.1], width=-1), "medium.domain.width"),
    (lambda d: d.generate(porosity=1.5), "porosity"),
    (lambda d: d.generate(porosity=0.5, count=3), "count"),
    (lambda d: d.generate(radius=0), "radius"),
    (lambda d: d.Medium.from_json('{"schema": "droptort.medium/1"'), "medium"),
])
def test_bad_media_raise_value_error_naming_the_field(droptort, make, field):
    with pytest.raises(ValueError) as e:
        make(droptort)
    assert isinstance(e.value, droptort.InputError)
    assert e.value.field == field, str(e.value)
    assert str(e.value).startswith(field)
