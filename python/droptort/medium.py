"""Media: disc grains in a box, validated and measured by the C++ library."""
from __future__ import annotations

import json
from typing import Optional

import numpy as np

from . import _core
from ._util import _as_1d, _input_error, _readonly


class Medium:
    """Disc grains in the box [0, width] x [0, height] (periodic in x by default).

    Built from arrays (``Medium(x, y, r)``), from JSON (``Medium.from_json``, ``load``) or by
    ``generate``. Validated by the C++ code, which also measures ``porosity`` (exact area of
    the union of the discs inside the box). ``x``, ``y``, ``r`` are read-only arrays; use
    ``with_positions`` for a moved layout.

    Parameters
    ----------
    x, y, r : array_like
        Grain centres and radii, one value per grain.
    width, height : float
        The box [0, width] x [0, height].
    periodic_x : bool
        Periodic in x (True) or solid walls at x = 0 and x = width.
    overlapping : bool
        Whether the grains may overlap (provenance: how the medium was made).
    generator : dict, optional
        Provenance, as droptort.medium/1's ``generator``.

    Attributes
    ----------
    x, y, r : numpy.ndarray
        Grain centres and radii (read-only).
    width, height : float
        The box.
    periodic_x, overlapping : bool
        As given.
    porosity : float
        The measured porosity.
    generator : dict
        How the medium was made (provenance; ``{}`` when not given).

    Raises
    ------
    InputError
        A grain outside the box, a bad radius, a bad box or more than 20 000 grains.
    """

    def __init__(self, x, y, r, *, width: float = 1.0, height: float = 1.0, periodic_x: bool = True,
                 overlapping: bool = True, generator: Optional[dict] = None):
        x = _as_1d("x", x)
        y = _as_1d("y", y, x.size)
        r = _as_1d("r", r, x.size)
        doc = {
            "schema": "droptort.medium/1",
            "domain": {"width": float(width), "height": float(height), "periodic_x": bool(periodic_x)},
            "overlapping": bool(overlapping),
            "grains": [{"x": float(a), "y": float(b), "r": float(c)} for a, b, c in zip(x, y, r)],
        }
        if generator is not None:
            doc["generator"] = generator
        self._set(json.loads(_core.medium_normalize(json.dumps(doc))))

    def _set(self, doc: dict) -> None:
        self._doc = doc
        g = doc["grains"]
        self._x = _readonly(np.array([q["x"] for q in g], dtype=np.float64))
        self._y = _readonly(np.array([q["y"] for q in g], dtype=np.float64))
        self._r = _readonly(np.array([q["r"] for q in g], dtype=np.float64))

    @classmethod
    def _from_doc(cls, doc: dict) -> "Medium":
        m = cls.__new__(cls)
        m._set(json.loads(_core.medium_normalize(json.dumps(doc))))
        return m

    @classmethod
    def from_json(cls, text_or_doc) -> "Medium":
        """A medium from droptort.medium/1 JSON text or an already parsed dict."""
        if isinstance(text_or_doc, (str, bytes)):
            try:
                text_or_doc = json.loads(text_or_doc)
            except ValueError as e:
                raise _input_error("medium", f"is not valid JSON: {e}") from None
        return cls._from_doc(text_or_doc)

    def to_json(self, indent: Optional[int] = None) -> str:
        """droptort.medium/1 text (doubles written so they read back exactly)."""
        return json.dumps(self._doc, indent=indent)

    def to_dict(self) -> dict:
        """The droptort.medium/1 document as a new dict."""
        return json.loads(json.dumps(self._doc))

    def save(self, path) -> None:
        """Writes the medium to a droptort.medium/1 file."""
        with open(path, "w") as f:
            f.write(self.to_json(indent=1) + "\n")

    x = property(lambda self: self._x, doc="grain centres x (read-only)")
    y = property(lambda self: self._y, doc="grain centres y (read-only)")
    r = property(lambda self: self._r, doc="grain radii (read-only)")
    width = property(lambda self: self._doc["domain"]["width"])
    height = property(lambda self: self._doc["domain"]["height"])
    periodic_x = property(lambda self: self._doc["domain"]["periodic_x"])
    overlapping = property(lambda self: self._doc["overlapping"])
    porosity = property(lambda self: self._doc["porosity"], doc="measured porosity")
    generator = property(lambda self: dict(self._doc.get("generator", {})))

    def arrays(self):
        """(x, y, r) as new writable arrays."""
        return self._x.copy(), self._y.copy(), self._r.copy()

    def with_positions(self, x, y) -> "Medium":
        """The same grains (radii, domain) at new centres."""
        return Medium(x, y, self._r, width=self.width, height=self.height, periodic_x=self.periodic_x,
                      overlapping=self.overlapping)

    def __len__(self) -> int:
        return self._x.size

    def __eq__(self, other) -> bool:
        return isinstance(other, Medium) and self._doc == other._doc

    def __repr__(self) -> str:
        return (f"Medium({len(self)} grains, {self.width:g} x {self.height:g}, porosity {self.porosity:.4f}, "
                f"{'overlapping' if self.overlapping else 'non-overlapping'})")


def generate(porosity: Optional[float] = None, *, radius: float = 0.05, seed: int = 1, count: Optional[int] = None,
             radius_max: float = 0.0, non_overlapping: bool = False, gap: float = 0.13, width: float = 1.0,
             height: float = 1.0, walls: bool = False) -> Medium:
    """A random medium, as ``droptort generate``.

    Overlapping discs (the Boolean model) or, with ``non_overlapping``, random sequential
    addition with a minimum surface gap of ``gap`` x r. Give a target ``porosity`` or a grain
    ``count``, not both.

    Parameters
    ----------
    porosity : float, optional
        Target porosity (default 0.7 when no ``count`` is given).
    radius : float
        Grain radius (the smallest, with ``radius_max``).
    seed : int
        The generator's seed; ``generate(porosity=0.7, seed=1)`` is the embedded default medium.
    count : int, optional
        Number of grains instead of a target porosity.
    radius_max : float
        > 0: radii uniform in [radius, radius_max].
    non_overlapping : bool
        Random sequential addition instead of overlapping discs.
    gap : float
        Non-overlapping: the minimum surface gap, in radii.
    width, height : float
        The box.
    walls : bool
        Solid side walls instead of periodic x.

    Returns
    -------
    Medium
        The medium, its porosity measured.
    """
    if count is not None and porosity is not None:
        raise _input_error("count", "give either porosity or count, not both")
    if seed < 0:
        raise _input_error("seed", "must be >= 0")
    text = _core.generate(float(porosity if porosity is not None else 0.7), -1 if count is None else int(count),
                          float(radius), float(radius_max), bool(non_overlapping), float(gap), float(width),
                          float(height), not walls, int(seed))
    m = Medium.__new__(Medium)
    m._set(json.loads(text))
    return m


def load(path) -> Medium:
    """The medium of a droptort.medium/1 file or of a search's ``best.json`` (droptort.best/1).

    Parameters
    ----------
    path : str
        The file.

    Returns
    -------
    Medium
        The medium (a ``best.json``'s best layout).
    """
    with open(path) as f:
        doc = json.load(f)
    if doc.get("schema") == "droptort.best/1":
        doc = doc["medium"]
    return Medium.from_json(doc)


def default_params() -> dict:
    """The simulation parameters' defaults, as droptort.params/1's fields.

    Returns
    -------
    dict
        Every parameter with its default (the paper's appendix set, :doc:`/model`).
    """
    return json.loads(_core.default_params())


def _params_json(params) -> str:
    if params is None:
        return "{}"
    if isinstance(params, str):
        return params
    if not isinstance(params, dict):
        raise _input_error("params", "must be a dict of simulation parameters (see default_params())")
    return json.dumps(params)
