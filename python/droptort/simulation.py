"""Droplets through a medium: the batch kernel behind ``simulate``."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Optional

import numpy as np

from . import _core
from ._util import _Bar, _as_1d, _input_error, _threads
from .medium import Medium, _params_json

STATUS_NAMES = np.array(["exited", "stuck", "failed"])  # droptort::Status, in its order


@dataclass
class SimResult:
    """Droplets through one medium, one entry per start (arrays in the order of ``x0``).

    Attributes
    ----------
    x0 : numpy.ndarray
        The start x of each droplet.
    tortuosity : numpy.ndarray
        T (Eq. 1).
    status : numpy.ndarray
        ``"exited"``, ``"stuck"`` or ``"failed"``.
    status_code : numpy.ndarray
        0 exited, 1 stuck, 2 failed.
    steps, sim_time, path_length, pressure_clamps : numpy.ndarray
        Time steps taken, simulated time, path length inside the medium, and steps whose
        pressure used the area clamp.
    touched : list
        Per droplet, the grains it touched (ascending int32 indices).
    reason : list
        Per droplet, why it stuck or failed (``""`` when it exited).
    porosity : float
        The medium's measured porosity.
    paths : list or None
        With ``record_path``: per droplet an (n, 3) array of t, x, y (x unwrapped).
    rings : list or None
        With ``record_path``: per droplet its final ring, an (np, 2) array.
    kernel_seconds : float
        Wall time inside the C++ ``simulate_droplets`` (the rest is the binding's overhead).
    """
    x0: np.ndarray
    tortuosity: np.ndarray      # T (Eq. 1)
    status: np.ndarray          # "exited" | "stuck" | "failed"
    status_code: np.ndarray     # 0 exited, 1 stuck, 2 failed
    steps: np.ndarray
    sim_time: np.ndarray
    path_length: np.ndarray
    pressure_clamps: np.ndarray
    touched: list               # per droplet: the grains it touched (ascending int32 indices)
    reason: list                # why stuck or failed ("" when exited)
    porosity: float
    paths: Optional[list] = None  # per droplet: (n, 3) array of t, x, y (x unwrapped); record_path only
    rings: Optional[list] = None  # per droplet: (np, 2) final ring; record_path only
    kernel_seconds: float = 0.0   # wall time inside the C++ simulate_droplets (the rest is overhead)

    def __len__(self) -> int:
        return self.x0.size

    @property
    def exited(self) -> np.ndarray:
        """A boolean array: which droplets exited."""
        return self.status_code == 0

    def mean_tortuosity(self) -> float:
        """Mean T of the droplets that exited (stuck and failed ones excluded, docs/model.md#measurements)."""
        return float(self.tortuosity[self.exited].mean()) if self.exited.any() else math.nan


def simulate(medium: Medium, x0=None, params=None, *, record_path: bool = False, threads: Optional[int] = None,
             progress: bool | Callable[[int, int], Any] = False, chunk: Optional[int] = None) -> SimResult:
    """Droplets through a medium, as ``droptort simulate`` runs them.

    Each droplet starts at rest at the default start height above the medium and runs on the
    batch kernel (``simulate_droplets``: the scalar kernel's bits, for any thread count).

    Parameters
    ----------
    medium : Medium
        The medium.
    x0 : array_like, optional
        The start x of each droplet (default: one droplet at the middle, W/2).
    params : dict, optional
        Simulation parameters; missing fields keep their defaults
        (:func:`~droptort.medium.default_params`).
    record_path : bool
        Keep each droplet's centre-of-mass path and final ring (these droplets run the scalar
        kernel, which records; the same bits).
    threads : int, optional
        Worker threads (default: all cores).
    progress : bool or callable
        True for a progress bar, or ``callable(done, total)`` called between chunks of
        ``chunk`` droplets. Ctrl-C is seen there too and raises ``KeyboardInterrupt``.
    chunk : int, optional
        Droplets per chunk between progress calls.

    Returns
    -------
    SimResult
        One entry per start, in the order of ``x0``.
    """
    if not isinstance(medium, Medium):
        raise _input_error("medium", "must be a droptort.Medium")
    xs = np.array([0.5 * medium.width]) if x0 is None else _as_1d("x0", x0)
    n = xs.size
    if chunk is None:
        chunk = max(2048, -(-n // 20))
    bar = None
    cb = None
    if callable(progress):
        cb = progress
    elif progress:
        bar = _Bar(n, "simulate")
        cb = lambda done, total: bar.update_to(done)
    try:
        d = _core.simulate(medium.to_json(), xs, _params_json(params), bool(record_path),
                           _threads(threads), int(chunk), cb)
    finally:
        if bar is not None:
            bar.close()
    offsets = d["touched_offsets"]
    flat = d["touched_flat"]
    touched = [flat[offsets[i]:offsets[i + 1]] for i in range(n)]
    return SimResult(x0=d["x0"], tortuosity=d["tortuosity"], status=STATUS_NAMES[d["status_code"]],
                     status_code=d["status_code"], steps=d["steps"], sim_time=d["sim_time"],
                     path_length=d["path_length"], pressure_clamps=d["pressure_clamps"], touched=touched,
                     reason=d["reason"], porosity=d["porosity"], paths=d.get("paths"), rings=d.get("rings"),
                     kernel_seconds=d["kernel_seconds"])
