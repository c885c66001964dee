"""droptort from Python: media as numpy arrays, droplets through the batch kernel, searches.

A thin layer over the C++ library (the module ``droptort._droptort``): media are validated and
their porosity measured by the C++ code, ``simulate`` runs the batch kernel, and ``search``,
``sweep`` and ``compare`` run the command line's own code in-process (the same bits as
``droptort search`` etc. for the same config), with the GIL released.

Errors in droptort's input raise :class:`InputError` (a ``ValueError``) whose ``field`` names
the bad field. Ctrl-C (KeyboardInterrupt):

- ``simulate`` stops between chunks of droplets and raises ``KeyboardInterrupt``;
- ``search`` stops after the batch in flight, as the CLI does, writes the best layout so far
  and raises :class:`SearchInterrupted` (a ``KeyboardInterrupt``) whose ``result`` is that
  layout's :class:`SearchResult` (``stop_reason == "interrupted"``);
- ``compare`` and ``sweep`` keep every finished run in their folder and raise
  ``KeyboardInterrupt``; calling again with the same ``out`` continues.
"""
from __future__ import annotations

import csv
import json
import math
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass, field
from typing import Any, Callable, Optional

import numpy as np

from . import _droptort as _core
from ._droptort import InputError

__all__ = [
    "InputError", "Medium", "SimResult", "SearchResult", "SearchInterrupted", "ExperimentResult",
    "generate", "load", "simulate", "search", "optimizers", "sweep", "compare", "default_params",
    "run_cli",
]

__version__ = _core.version()

STATUS_NAMES = np.array(["exited", "stuck", "failed"])  # droptort::Status, in its order


def _input_error(field_name: str, problem: str) -> InputError:
    e = InputError(f"{field_name}: {problem}")
    e.field = field_name
    e.problem = problem
    return e


def _as_1d(name: str, values, n: Optional[int] = None) -> np.ndarray:
    try:
        a = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise _input_error(name, f"must be an array of numbers ({e})") from None
    if a.ndim == 0:
        a = a.reshape(1)
    if a.ndim != 1:
        raise _input_error(name, f"must be 1-d (got shape {a.shape})")
    if n is not None and a.size != n:
        raise _input_error(name, f"must have {n} values like x (got {a.size})")
    return a


def _readonly(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


class Medium:
    """Disc grains in the box [0, width] x [0, height] (periodic in x by default).

    Built from arrays (``Medium(x, y, r)``), from JSON (``Medium.from_json``, ``load``) or by
    ``generate``. Validated by the C++ code, which also measures ``porosity`` (exact area of
    the union of the discs inside the box). ``x``, ``y``, ``r`` are read-only arrays; use
    ``with_positions`` for a moved layout.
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
        return json.loads(json.dumps(self._doc))

    def save(self, path) -> None:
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
    """A random medium, as ``droptort generate``: overlapping discs (Boolean model) or, with
    ``non_overlapping``, random sequential addition with a minimum surface gap ``gap`` x r.
    Give a target ``porosity`` (default 0.7) or a grain ``count``."""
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
    """The medium of a droptort.medium/1 file or of a search's best.json (droptort.best/1)."""
    with open(path) as f:
        doc = json.load(f)
    if doc.get("schema") == "droptort.best/1":
        doc = doc["medium"]
    return Medium.from_json(doc)


def default_params() -> dict:
    """The simulation parameters' defaults (DESIGN §1), as the params JSON's fields."""
    return json.loads(_core.default_params())


def _params_json(params) -> str:
    if params is None:
        return "{}"
    if isinstance(params, str):
        return params
    if not isinstance(params, dict):
        raise _input_error("params", "must be a dict of simulation parameters (see default_params())")
    return json.dumps(params)


@dataclass
class SimResult:
    """Droplets through one medium, one entry per start (arrays in the order of x0)."""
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
        return self.status_code == 0

    def mean_tortuosity(self) -> float:
        """Mean T of the droplets that exited (stuck and failed ones excluded, DESIGN §3)."""
        return float(self.tortuosity[self.exited].mean()) if self.exited.any() else math.nan


class _Bar:
    """tqdm when installed, else one line on stderr."""

    def __init__(self, total: int, desc: str):
        try:
            from tqdm import tqdm  # optional
            self._t = tqdm(total=total, desc=desc)
        except ImportError:
            self._t = None
        self.total, self.desc, self.n = total, desc, 0

    def update_to(self, n: int, extra: str = "") -> None:
        if self._t is not None:
            self._t.update(n - self._t.n)
            if extra:
                self._t.set_postfix_str(extra)
        else:
            sys.stderr.write(f"\r{self.desc}: {n}/{self.total} {extra}   ")
            sys.stderr.flush()
        self.n = n

    def close(self) -> None:
        if self._t is not None:
            self._t.close()
        else:
            sys.stderr.write("\n")


def simulate(medium: Medium, x0=None, params=None, *, record_path: bool = False, threads: Optional[int] = None,
             progress: bool | Callable[[int, int], Any] = False, chunk: Optional[int] = None) -> SimResult:
    """Droplets from the starts ``x0`` (array; default the middle, W/2) at rest at the default
    start height, through the batch kernel (simulate_droplets: the scalar kernel's bits, any
    thread count). ``params``: a dict of simulation parameters (missing fields keep their
    defaults). ``record_path`` adds each droplet's centre-of-mass path and final ring (these
    droplets run the scalar kernel, which records). ``progress``: True for a bar, or a
    callable(done, total) called between chunks of ``chunk`` droplets; Ctrl-C is seen there
    too and raises KeyboardInterrupt."""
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


def _threads(threads: Optional[int]) -> int:
    if threads is None:
        return 0
    if not isinstance(threads, (int, np.integer)) or threads < 1:
        raise _input_error("threads", "must be an integer >= 1 (or None: all cores)")
    return int(threads)


def optimizers(describe: bool = False):
    """Every optimizer name (``droptort optimizers``); with describe, {name: description}."""
    pairs = _core.optimizers()
    return dict(pairs) if describe else [name for name, _ in pairs]


# CLI flags back to the keyword arguments that set them, for error messages.
_FLAG_FIELDS = {
    "--evaluations": "evaluations", "--time": "seconds", "--optimizer": "optimizer", "--objective": "objective",
    "--starts": "starts", "--jitter": "jitter", "--seed": "seed", "--threads": "threads", "--medium": "medium",
    "--config": "config", "--out": "out",
}


def _renamed(e: InputError, files: Optional[dict] = None) -> InputError:
    msg = str(e)
    name = getattr(e, "field", "") or ""
    # Fields inside the temporary files this module wrote are named after the argument.
    for path, kw in (files or {}).items():
        if name == path or name.startswith(path + "."):
            problem = getattr(e, "problem", "") or msg
            return _input_error(kw + name[len(path):], problem)
    for flag, kw in _FLAG_FIELDS.items():
        if name == flag:
            return _input_error(kw, getattr(e, "problem", "") or msg)
        if not name and msg.startswith(flag):  # a CLI11 message: "--flag: problem"
            return _input_error(kw, msg[len(flag):].lstrip(": "))
    return e


def run_cli(args, *, poll: Optional[Callable[[], Any]] = None, poll_seconds: float = 0.2):
    """Runs ``droptort <args>`` in-process (the executable's code path), GIL released.
    Returns (exit code, interrupted by Ctrl-C). Input errors raise InputError."""
    return _core.run_cli([str(a) for a in args], poll, poll_seconds)


class _StopRequested(Exception):
    pass


class _CheckpointWatcher:
    """Follows a search's checkpoint.jsonl (one flushed line per evaluation) for progress."""

    def __init__(self, folder: str, callback, bar_desc: Optional[str]):
        self.path = os.path.join(folder, "checkpoint.jsonl")
        self.folder = folder
        self.callback = callback
        self.bar_desc = bar_desc
        self.bar = None
        self.pos = 0
        self.evaluations = 0
        self.best = -math.inf
        self.total = None
        self.seconds = 0.0
        self.wall = 0.0
        self.last_reported = None

    def _read_total(self):
        try:
            with open(os.path.join(self.folder, "config.json")) as f:
                budget = json.load(f).get("budget", {})
            self.total = budget.get("evaluations")
            self.seconds = budget.get("seconds") or 0.0
        except (OSError, ValueError):
            pass

    def __call__(self):
        if self.total is None:
            self._read_total()
        try:
            with open(self.path, "rb") as f:
                f.seek(self.pos)
                data = f.read()
        except OSError:
            return
        end = data.rfind(b"\n")
        if end < 0:
            return
        self.pos += end + 1
        for line in data[:end].splitlines():
            rec = json.loads(line)
            if "i" not in rec:
                continue
            self.evaluations = max(self.evaluations, rec["i"])
            self.wall = max(self.wall, rec.get("w", 0.0))
            if rec.get("best") is not None:
                self.best = max(self.best, rec["best"])
        state = (self.evaluations, self.best)
        if state == self.last_reported:
            return
        self.last_reported = state
        if self.bar_desc is not None:
            if self.bar is None:
                self.bar = _Bar(self.total or 0, self.bar_desc)
            extra = f"best {self.best:.4f}" if self.best > -math.inf else ""
            if self.seconds > 0:
                extra += f", {self.wall:.0f}/{self.seconds:.0f} s"
            self.bar.update_to(self.evaluations, extra)
        if self.callback is not None:
            info = {"evaluations": self.evaluations, "total": self.total, "seconds": self.wall,
                    "best": self.best if self.best > -math.inf else None}
            if self.callback(info) is False:
                raise _StopRequested()

    def close(self):
        if self.bar is not None:
            self.bar.close()


@dataclass
class SearchResult:
    """A search's best layout (best.json, droptort.best/1) with its held-out report."""
    medium: Medium
    value: float                # the objective's value of the best layout
    tortuosity: float           # T of one droplet from the middle top
    single_status: str
    robustness: list            # held-out report: per level {epsilon, mean, median, min, ...}
    evaluations: int
    stop_reason: str            # evaluations | time | target | interrupted
    best: dict                  # the whole best.json
    trace: dict = field(repr=False, default_factory=dict)  # trace.csv as column arrays
    out: Optional[str] = None   # the output folder, when kept

    @property
    def params(self) -> dict:
        return self.best["params"]


class SearchInterrupted(KeyboardInterrupt):
    """Ctrl-C during search: ``result`` holds the best layout found so far."""

    def __init__(self, result: Optional[SearchResult]):
        super().__init__("search interrupted; the best so far is in .result")
        self.result = result


def _read_trace(path: str) -> dict:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    cols = {}
    for j, name in enumerate(rows[0]):
        vals = [r[j] for r in rows[1:]]
        try:
            cols[name] = np.array(vals, dtype=np.int64 if name in ("evaluation", "stream", "feasible", "steps")
                                  else np.float64)
        except ValueError:
            cols[name] = np.array(vals)
    return cols


def _read_search(out: str, keep: bool) -> Optional[SearchResult]:
    path = os.path.join(out, "best.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        best = json.load(f)
    trace_path = os.path.join(out, "trace.csv")
    trace = _read_trace(trace_path) if os.path.exists(trace_path) else {}
    return SearchResult(medium=Medium.from_json(best["medium"]), value=best["value"], tortuosity=best["tortuosity"],
                        single_status=best["single_status"], robustness=best["robustness"],
                        evaluations=best["evaluations"], stop_reason=best["stop_reason"], best=best, trace=trace,
                        out=out if keep else None)


def search(medium: Optional[Medium] = None, *, optimizer: Optional[str] = None, objective: Optional[str] = None,
           evaluations: Optional[int] = None, seconds: Optional[float] = None, seed: Optional[int] = None,
           starts: Optional[int] = None, jitter: Optional[float] = None, config: Optional[dict | str] = None,
           threads: Optional[int] = None, out: Optional[str] = None,
           callback: Optional[Callable[[dict], Any]] = None, progress: bool = False) -> SearchResult:
    """Searches the grain layout of maximum tortuosity: exactly ``droptort search`` with the
    same config and flags (run in-process), so the result equals the CLI's best.json bit for
    bit. ``medium``: the start layout (default: the CLI's embedded default medium);
    ``config``: a droptort.search/1 dict or file (optimizer_settings, robustness, restrict,
    params, ...), the keyword arguments override it as the CLI's flags do. ``seconds``: wall-time
    budget. ``out``: keep the outputs (best.json, trace.csv, best.png, checkpoint) in this folder
    (default: a temporary one, removed). ``callback(info)`` is called as evaluations come in
    (info: evaluations, total, best); returning False stops the search like Ctrl-C (the result
    is returned). Ctrl-C raises SearchInterrupted with ``.result``, the best so far."""
    args = ["search", "--quiet"]
    work = tempfile.mkdtemp(prefix="droptort_search_")
    keep = out is not None
    out_dir = str(out) if keep else os.path.join(work, "out")
    files = {}  # temporary file -> the argument it holds
    try:
        if medium is not None:
            if not isinstance(medium, Medium):
                raise _input_error("medium", "must be a droptort.Medium")
            mpath = os.path.join(work, "medium.json")
            medium.save(mpath)
            args += ["--medium", mpath]
            files[mpath] = "medium"
        if config is not None:
            if isinstance(config, dict):
                cpath = os.path.join(work, "config.json")
                with open(cpath, "w") as f:
                    json.dump(config, f)
            else:
                cpath = str(config)
            args += ["--config", cpath]
            files[cpath] = "config"
        for flag, value in (("--optimizer", optimizer), ("--objective", objective), ("--evaluations", evaluations),
                            ("--time", seconds), ("--seed", seed), ("--starts", starts), ("--jitter", jitter)):
            if value is not None:
                args += [flag, repr(value) if isinstance(value, float) else str(value)]
        if threads is not None:
            args += ["--threads", str(_threads(threads))]
        args += ["--out", out_dir]
        watcher = _CheckpointWatcher(out_dir, callback, "search" if progress else None)
        try:
            code, interrupted = _core.run_cli(args, watcher if (callback or progress) else None, 0.2)
        except InputError as e:
            raise _renamed(e, files) from None
        except _StopRequested:  # the callback returned False: stopped like Ctrl-C, but returns
            code, interrupted = 130, False
        finally:
            watcher.close()
        result = _read_search(out_dir, keep)
        if interrupted:
            raise SearchInterrupted(result)
        if code not in (0, 130) or result is None:
            raise RuntimeError(f"droptort search failed with exit code {code}")
        return result
    finally:
        shutil.rmtree(work, ignore_errors=True)


@dataclass
class ExperimentResult:
    """A sweep's or comparison's output folder and its summary.json."""
    out: str
    summary: dict

    def path(self, name: str) -> str:
        return os.path.join(self.out, name)


class _RunsWatcher:
    """Follows a sweep's or comparison's checkpoint.jsonl (one flushed line per finished medium
    or run) for progress; the total comes from the resolved config the command saves."""

    def __init__(self, command: str, folder: str, callback, progress: bool):
        self.command, self.folder, self.callback = command, folder, callback
        self.bar = _Bar(0, command) if progress else None
        self.pos, self.done, self.total, self.reported = 0, 0, None, None

    def _read_total(self):
        try:
            with open(os.path.join(self.folder, "config.json")) as f:
                c = json.load(f)
        except (OSError, ValueError):
            return
        if self.command == "sweep":
            self.total = len(c["porosities"]) * c["media"]
        else:
            self.total = len(c["optimizers"]) * len(c["objectives"]) * c["instances"]["count"] * len(c["seeds"])
        if self.bar is not None:
            self.bar.total = self.total
            if self.bar._t is not None:
                self.bar._t.total = self.total

    def __call__(self):
        if self.total is None:
            self._read_total()
        try:
            with open(os.path.join(self.folder, "checkpoint.jsonl"), "rb") as f:
                f.seek(self.pos)
                data = f.read()
        except OSError:
            return
        end = data.rfind(b"\n")
        if end >= 0:
            self.pos += end + 1
            self.done += sum(1 for line in data[:end].splitlines() if line.strip() and b'"schema"' not in line[:12])
        if (self.done, self.total) == self.reported:
            return
        self.reported = (self.done, self.total)
        if self.bar is not None:
            self.bar.update_to(self.done, "media" if self.command == "sweep" else "runs")
        if self.callback is not None:
            self.callback({"done": self.done, "total": self.total})

    def close(self):
        if self.bar is not None:
            self.bar.close()


def _experiment(command: str, config, out: Optional[str], threads: Optional[int], callback, progress) -> ExperimentResult:
    work = tempfile.mkdtemp(prefix=f"droptort_{command}_cfg_")
    try:
        if isinstance(config, dict):
            cpath = os.path.join(work, "config.json")
            with open(cpath, "w") as f:
                json.dump(config, f)
        elif isinstance(config, (str, os.PathLike)):
            cpath = str(config)
        else:
            raise _input_error("config", f"must be a droptort.{command}/1 dict or a file name")
        out_dir = str(out) if out is not None else tempfile.mkdtemp(prefix=f"droptort_{command}_")
        args = [command, "--quiet", "--config", cpath, "--out", out_dir]
        if threads is not None:
            args += ["--threads", str(_threads(threads))]
        watcher = _RunsWatcher(command, out_dir, callback, progress) if (callback or progress) else None
        try:
            code, interrupted = _core.run_cli(args, watcher, 0.2)
        except InputError as e:
            raise _renamed(e, {cpath: "config"} if isinstance(config, dict) else None) from None
        finally:
            if watcher is not None:
                watcher.close()
        if interrupted:
            raise KeyboardInterrupt(f"{command} interrupted; finished work kept in {out_dir} (call again to continue)")
        if code != 0:
            raise RuntimeError(f"droptort {command} failed with exit code {code}")
        with open(os.path.join(out_dir, "summary.json")) as f:
            return ExperimentResult(out=out_dir, summary=json.load(f))
    finally:
        shutil.rmtree(work, ignore_errors=True)


def sweep(config, *, out: Optional[str] = None, threads: Optional[int] = None,
          callback: Optional[Callable[[dict], Any]] = None, progress: bool = False) -> ExperimentResult:
    """``droptort sweep``: the paper's T(phi) protocol from a droptort.sweep/1 config (dict or
    file) into ``out`` (default: a new temporary folder, kept). Resumes a folder it finds.
    ``callback(info)`` (info: done, total media) and ``progress`` report finished media."""
    return _experiment("sweep", config, out, threads, callback, progress)


def compare(config, *, out: Optional[str] = None, threads: Optional[int] = None,
            callback: Optional[Callable[[dict], Any]] = None, progress: bool = False) -> ExperimentResult:
    """``droptort compare``: optimizers x objectives x instances x seeds from a
    droptort.compare/1 config (dict or file) into ``out`` (default: a new temporary folder,
    kept): summary.json, runs.csv, traces.csv, ..., and the IOHprofiler data in ``out/ioh``.
    ``callback(info)`` (info: done, total runs) and ``progress`` report finished runs."""
    return _experiment("compare", config, out, threads, callback, progress)
