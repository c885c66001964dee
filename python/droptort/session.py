"""Searches from Python: the library's search session, user-defined optimizers, and a problem
object that hands droptort's objective to any outside optimizer.

Everything here runs the C++ library in-process (no command line, no temporary files): the same
config and seed give the same best layout, bit for bit, as ``droptort search``.
"""
from __future__ import annotations

import csv
import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator, Optional, Union

import numpy as np

from . import _core
from ._core import InputError
from ._util import _Bar, _input_error, _threads
from .medium import Medium

__all__ = ["search", "SearchResult", "HeldOut", "HeldOutLevel", "SearchInterrupted", "Problem", "optimizers",
           "optimizer_settings", "default_config", "load_result"]


def epsilon_name(epsilon: float) -> str:
    """The name of a held-out epsilon level: 1e-3 -> "1e-3", 2.5e-4 -> "2.5e-4"."""
    return np.format_float_scientific(float(epsilon), trim="-", exp_digits=1).replace("e-0", "e-").replace("e+0", "e+")


@dataclass(frozen=True)
class HeldOutLevel:
    """One level of a held-out report: T over fresh starts the search never saw.

    Attributes
    ----------
    name : str
        ``"1e-9"``, ``"1e-6"``, ``"1e-3"``, ... for the epsilon levels, ``"inlet"`` for the
        level across the top width.
    epsilon : float or None
        The starts' spread around the middle, x0 + epsilon u with u in [-1, 1] (None for the
        inlet level).
    starts : int
        Fresh starts in the level (50 by default).
    mean : float
        Mean T with stuck and failed starts counted as T = 0: the headline.
    mean_exited, median, min : float
        Mean, median and minimum T over the starts that exited.
    stuck_fraction : float
        Fraction of the starts that ended stuck.
    failed : int
        Starts whose simulation failed (NaN, blow-up).
    """
    name: str                  # "1e-3", ..., "inlet"
    epsilon: Optional[float]   # the starts' spread around the middle (None for the inlet level)
    starts: int
    mean: float                # stuck and failed starts counted as T = 0
    mean_exited: float         # over the starts that exited
    median: float
    min: float
    stuck_fraction: float
    failed: int


class HeldOut(Mapping):
    """A held-out report, its levels by name.

    A read-only mapping from level names to :class:`HeldOutLevel`: ``report["1e-3"]`` (an
    epsilon, as a name or as a number: ``report[1e-3]``) and ``report["inlet"]``; iteration gives
    the names in report order (the epsilon levels, then the inlet level).

    Parameters
    ----------
    levels : list of dict
        The levels as ``best.json``'s ``robustness`` stores them.
    """

    def __init__(self, levels: list):
        self._levels = {}
        for l in levels:
            inlet = l.get("level") == "inlet"
            name = "inlet" if inlet else epsilon_name(l["epsilon"])
            self._levels[name] = HeldOutLevel(name=name, epsilon=None if inlet else float(l["epsilon"]),
                                              starts=int(l["starts"]), mean=l["mean"], mean_exited=l["mean_exited"],
                                              median=l["median"], min=l["min"], stuck_fraction=l["stuck_fraction"],
                                              failed=int(l["failed"]))

    def _key(self, key) -> str:
        if isinstance(key, str) and key != "inlet":
            try:
                return epsilon_name(float(key))
            except ValueError:
                return key
        if isinstance(key, (int, float, np.floating)):
            return epsilon_name(float(key))
        return key

    def __getitem__(self, key) -> HeldOutLevel:
        name = self._key(key)
        if name not in self._levels:
            raise KeyError(f"{key!r}: the report's levels are {', '.join(self._levels)}")
        return self._levels[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._levels)

    def __len__(self) -> int:
        return len(self._levels)

    def __repr__(self) -> str:
        rows = ", ".join(f"{n}: {l.mean:.4f} (stuck {100 * l.stuck_fraction:.0f}%)" for n, l in self._levels.items())
        return f"HeldOut({rows})"


@dataclass
class SearchResult:
    """A search's best layout (``best.json``, droptort.best/1) with its held-out report.

    Judge it by ``held_out`` (fresh starts), not by ``value`` (the objective's own starts, which
    the optimizer fitted).

    Attributes
    ----------
    medium : Medium
        The best layout.
    value : float
        The objective's value of the best layout.
    tortuosity : float
        T of one droplet from the middle top of the best layout.
    single_status : str
        How that droplet ended: ``"exited"``, ``"stuck"`` or ``"failed"``.
    held_out : HeldOut
        The held-out report, its levels by name (``held_out["1e-3"]``, ``held_out["inlet"]``).
    evaluations : int
        Evaluations the search made.
    stop_reason : str
        ``"evaluations"``, ``"time"``, ``"target"``, ``"interrupted"`` or ``"error"``.
    best : dict
        The whole ``best.json``.
    trace : dict
        The trace, one numpy array per field of the evaluation record but ``replayed``
        (``trace.csv``'s columns and the checkpoint's other fields); from :func:`load_result`,
        ``trace.csv``'s columns.
    out : str or None
        The search's folder, when one was given.
    config : dict
        The resolved config the search ran (``config.json``).
    """
    medium: Medium              # the best layout
    value: float                # the objective's value of the best layout
    tortuosity: float           # T of one droplet from the middle top
    single_status: str          # exited | stuck | failed: how that droplet ended
    held_out: HeldOut           # the held-out report, by level name
    evaluations: int
    stop_reason: str            # evaluations | time | target | interrupted
    best: dict                  # the whole best.json
    trace: dict = field(repr=False, default_factory=dict)  # one array per trace.csv column
    out: Optional[str] = None   # the output folder, when one was given
    config: dict = field(repr=False, default_factory=dict)  # the resolved config the search ran

    @property
    def params(self) -> dict:
        """The simulation parameters of the search (``best.json``'s ``params``)."""
        return self.best["params"]

    @property
    def robustness(self) -> list:
        """The held-out report as ``best.json`` stores it (a list of levels); ``held_out`` names them."""
        return self.best["robustness"]


class SearchInterrupted(KeyboardInterrupt):
    """Ctrl-C during :func:`search`: ``result`` holds the best layout found so far.

    A ``KeyboardInterrupt``. The search stopped after the batch in flight, as the command line
    does; with ``out`` its folder is complete and ``search(..., out=..., resume=True)`` continues
    it.

    Parameters
    ----------
    result : SearchResult or None
        The best layout so far (``stop_reason == "interrupted"``).
    """

    def __init__(self, result: Optional[SearchResult]):
        super().__init__("search interrupted; the best so far is in .result")
        self.result = result


def _result_of(best: dict, trace: dict, out: Optional[str], config: dict) -> SearchResult:
    return SearchResult(medium=Medium.from_json(best["medium"]), value=best["value"], tortuosity=best["tortuosity"],
                        single_status=best["single_status"], held_out=HeldOut(best["robustness"]),
                        evaluations=best["evaluations"], stop_reason=best["stop_reason"], best=best, trace=trace,
                        out=out, config=config)


def optimizers(describe: bool = False):
    """Every registered optimizer, as ``droptort optimizers`` lists them.

    Parameters
    ----------
    describe : bool
        Return each optimizer's one-line summary too.

    Returns
    -------
    list of str or dict
        The names in listing order; with ``describe``, ``{name: summary}``.
    """
    specs = _core.optimizer_specs()
    return {s["name"]: s["summary"] for s in specs} if describe else [s["name"] for s in specs]


def optimizer_settings(name: str) -> list:
    """An optimizer's settings table, as ``droptort optimizers NAME`` shows it.

    Parameters
    ----------
    name : str
        A registered optimizer's name (``"ramp-search"``, ``"pagmo:cmaes"``, ...).

    Returns
    -------
    list of dict
        One dict per setting: ``name``, ``type``, ``default``, ``range``, ``doc`` and
        ``applies`` (when the setting applies; empty: always).

    Raises
    ------
    InputError
        An unknown name, naming the nearest registered one.
    """
    for s in _core.optimizer_specs():
        if s["name"] == name:
            return s["settings"]
    names = [s["name"] for s in _core.optimizer_specs()]
    raise _input_error("optimizer", f'unknown optimizer "{name}"{_nearest(name, names)}')


def _nearest(name: str, names: list) -> str:
    import difflib
    tails = {n.split(":", 1)[-1]: n for n in names}
    close = difflib.get_close_matches(name, names + list(tails), n=1, cutoff=0.6)
    return f' (did you mean "{tails.get(close[0], close[0])}"?)' if close else ""


def default_config() -> dict:
    """The default search's resolved config, as ``droptort search --print-config`` prints it.

    Returns
    -------
    dict
        A droptort.search/1 document with every default filled in: the config of
        ``search()`` without arguments.
    """
    return json.loads(_core.resolve_config("{}"))


# Keyword arguments as the config fields they set (the CLI's flags), for merging and errors.
_KEYWORDS = {
    "objective": ("objective", "kind"), "starts": ("objective", "starts"), "jitter": ("objective", "jitter"),
    "inlet_starts": ("objective", "inlet_starts"), "held_out_starts": ("robustness", "starts"),
    "evaluations": ("budget", "evaluations"), "seconds": ("budget", "seconds"),
    "cpu_seconds": ("budget", "cpu_seconds"), "seed": (None, "seed"),
}


def _config_doc(config, medium: Optional[Medium], optimizer, keywords: dict) -> tuple:
    """The config document the keywords and the medium make of 'config' (a dict or a file), and
    the fields the keywords set (for naming them in errors)."""
    if config is None:
        doc = {}
    elif isinstance(config, Mapping):
        doc = json.loads(json.dumps(dict(config)))
    elif isinstance(config, (str, os.PathLike)):
        try:
            with open(config) as f:
                doc = json.load(f)
        except OSError as e:
            raise _input_error("config", f"cannot read '{config}': {e.strerror}") from None
        except ValueError as e:
            raise _input_error("config", f"'{config}' is not valid JSON: {e}") from None
    else:
        raise _input_error("config", "must be a droptort.search/1 dict or a file name")
    if not isinstance(doc, dict):
        raise _input_error("config", "must be a JSON object")
    set_by = {}
    if isinstance(optimizer, str):
        doc["optimizer"] = optimizer
        set_by["optimizer"] = "optimizer"
    for kw, value in keywords.items():
        if value is None:
            continue
        section, key = _KEYWORDS[kw]
        target = doc if section is None else doc.setdefault(section, {})
        if not isinstance(target, dict):
            raise _input_error(section, "must be an object")
        if isinstance(value, (np.integer,)):
            value = int(value)
        if isinstance(value, (np.floating,)):
            value = float(value)
        target[key] = value
        set_by[key if section is None else f"{section}.{key}"] = kw
        if kw == "starts" and len(target.get("offsets", [value])) != value:
            target.pop("offsets", None)  # drawn afresh for another K, as the CLI does
        if kw == "inlet_starts" and len(target.get("inlet_offsets", [value])) != value:
            target.pop("inlet_offsets", None)
    if medium is not None:
        if not isinstance(medium, Medium):
            raise _input_error("medium", "must be a droptort.Medium")
        doc["medium"] = medium.to_dict()
    return doc, set_by


def _renamed(e: InputError, set_by: dict) -> InputError:
    f = getattr(e, "field", "") or ""
    for prefix in ("config.", ""):
        name = f[len(prefix):] if f.startswith(prefix) else None
        if name is not None and name in set_by:
            return _input_error(set_by[name], e.problem)
    return e


class _Progress:
    """The progress callback and bar of a running session."""

    def __init__(self, callback, bar: bool):
        self.callback, self.bar, self.last = callback, (_Bar(0, "search") if bar else None), None

    def __call__(self, p: dict):
        state = (p["evaluations"], p["best"])
        if state != self.last:
            self.last = state
            if self.bar is not None:
                unlimited = p["total"] >= 10 ** 9
                self.bar.total = 0 if unlimited else p["total"]
                extra = f"best {p['best']:.4f}" if p["best"] is not None else ""
                if p["max_seconds"] > 0:
                    extra += f", {p['seconds']:.0f}/{p['max_seconds']:.0f} s"
                if p["max_cpu_seconds"] > 0:
                    extra += f", {p['cpu_seconds']:.0f}/{p['max_cpu_seconds']:.0f} CPU s"
                self.bar.update_to(p["evaluations"], extra)
        if self.callback is not None:
            return self.callback(p)
        return None

    def close(self):
        if self.bar is not None:
            self.bar.close()


def search(medium: Optional[Medium] = None, *, optimizer=None, objective: Optional[str] = None,
           evaluations: Optional[int] = None, seconds: Optional[float] = None,
           cpu_seconds: Optional[float] = None, seed: Optional[int] = None,
           starts: Optional[int] = None, jitter: Optional[float] = None, inlet_starts: Optional[int] = None,
           held_out_starts: Optional[int] = None, config=None, threads: Optional[int] = None,
           out: Optional[str] = None, resume: bool = False, callback: Optional[Callable[[dict], Any]] = None,
           progress: bool = False) -> SearchResult:
    """Searches the grain layout of maximum droplet tortuosity: the library's search session, the
    same search as ``droptort search`` with the same config and flags (bit for bit).

    Parameters
    ----------
    medium : Medium, optional
        The start layout (default: the embedded default medium, as the CLI's).
    optimizer : str or object, optional
        A registered optimizer's name (``optimizers()``; default: the ramp search), or a Python
        object with a ``run(evaluator, seed)`` method (see :doc:`the tutorial </tutorial>`),
        optionally ``name`` and ``settings()``; it runs under droptort's evaluator with its
        budget, trace, checkpoint and held-out report.
    objective, starts, jitter, inlet_starts : optional
        The objective's kind (``"robust"`` or ``"single"``) and the robust objective's starts.
    evaluations, seconds, cpu_seconds : optional
        The budget (whichever comes first; a time budget alone: no evaluation limit).
        ``cpu_seconds`` counts the process's CPU time, all threads (5 minutes on 2 cores:
        600), so other work on a shared machine does not shorten the search.
    seed : int, optional
        The search's seed (start offsets, optimizer, held-out starts).
    held_out_starts : int, optional
        Fresh starts per held-out level (default 50).
    config : dict or str, optional
        A droptort.search/1 config (dict or file); the keywords override it as the CLI's flags do.
    threads : int, optional
        Worker threads (default: all cores).
    out : str, optional
        Keep the search's folder here (config.json, checkpoint.jsonl, trace.csv, best.json, the
        pictures), as ``droptort search --out``; default: no files at all.
    resume : bool
        Continue the search saved in ``out`` (a killed run resumes to the uninterrupted result).
    callback : callable, optional
        ``callback(progress)`` about five times a second with a dict (evaluations, total, best,
        seconds, cpu_seconds, failed, ...); returning False stops the search (the result is returned).
    progress : bool
        A progress bar (tqdm when installed).

    Returns
    -------
    SearchResult
        The best layout, judged on held-out starts (``result.held_out["1e-3"]``,
        ``result.held_out["inlet"]``).

    Raises
    ------
    InputError
        A bad setting, naming it (a ``ValueError``).
    SearchInterrupted
        Ctrl-C: its ``result`` is the best layout so far (the folder, if any, is complete).
    """
    keywords = dict(objective=objective, starts=starts, jitter=jitter, inlet_starts=inlet_starts,
                    held_out_starts=held_out_starts, evaluations=evaluations, seconds=seconds,
                    cpu_seconds=cpu_seconds, seed=seed)
    doc, set_by = _config_doc(config, medium, optimizer, keywords)
    plug = None if optimizer is None or isinstance(optimizer, str) else optimizer
    if resume and out is None:
        raise _input_error("resume", "needs out, the folder of the search to continue")
    try:
        session = _core.Session(json.dumps(doc), "", plug, "" if out is None else os.fspath(out), bool(resume))
    except InputError as e:
        raise _renamed(e, set_by) from None
    watcher = _Progress(callback, progress)
    try:
        with _ThreadLimit(threads):
            r = session.run(watcher if (callback is not None or progress) else None, 0.2)
    finally:
        watcher.close()
    cfg = json.loads(session.config_json())
    result = _result_of(r["best"], r["trace"], None if out is None else os.fspath(out), cfg)
    if r["interrupted"]:
        raise SearchInterrupted(result)
    if not r["found"]:
        raise RuntimeError("no feasible layout was evaluated (every evaluation was rejected; "
                           f"{r['best']['failed_evaluations']} of {r['best']['evaluations']} failed)")
    return result


class _ThreadLimit:
    """TBB's thread count for the duration of a call (None: all cores)."""

    def __init__(self, threads):
        self.threads = _threads(threads)

    def __enter__(self):
        self.limit = _core.thread_limit(self.threads) if self.threads else None
        return self

    def __exit__(self, *exc):
        if self.limit is not None:
            self.limit.release()
        return False


class Problem:
    """droptort's objective as a problem for any optimizer (scipy, cma, nevergrad, your own):
    a box, one call and a batch call, counted and traced by droptort's evaluator.

    The values are the evaluations ``droptort search`` makes of the same candidates, bit for bit;
    a batch is evaluated in parallel with the GIL released. Maximise the fitness (what droptort's
    own optimizers maximise: the objective's value where feasible, 0 or a penalty where not);
    minimisers take its negative.

    Parameters
    ----------
    medium : Medium, optional
        The start layout (default: the embedded default medium).
    config : dict or str, optional
        A droptort.search/1 config: its objective, params, encoding or restriction define the
        problem (its optimizer and budget are not used).
    objective, starts, jitter, inlet_starts, seed : optional
        As for :func:`search`.
    max_evaluations : int, optional
        Evaluations served before every further one returns NaN (default: no limit).

    Examples
    --------
    >>> p = droptort.Problem(seed=1)
    >>> lower, upper = p.bounds
    >>> f = p.batch(np.random.default_rng(1).uniform(lower, upper, (8, p.dimension)))
    """

    def __init__(self, medium: Optional[Medium] = None, *, config=None, objective: Optional[str] = None,
                 starts: Optional[int] = None, jitter: Optional[float] = None, inlet_starts: Optional[int] = None,
                 seed: Optional[int] = None, max_evaluations: Optional[int] = None):
        keywords = dict(objective=objective, starts=starts, jitter=jitter, inlet_starts=inlet_starts, seed=seed)
        doc, set_by = _config_doc(config, medium, None, keywords)
        try:
            self._p = _core.Problem(json.dumps(doc), "", int(max_evaluations or 0))
        except InputError as e:
            raise _renamed(e, set_by) from None
        space = self._p.space()
        self.lower, self.upper, self.start = space["lower"], space["upper"], space["start"]
        self.periodic = space["periodic"].astype(bool)

    @property
    def bounds(self) -> tuple:
        """(lower, upper): the box of the coordinates (x periodic, wrapped; y reflected at 0 and H)."""
        return self.lower, self.upper

    @property
    def dimension(self) -> int:
        """The number of coordinates (twice the number of grains, or an encoding's parameters)."""
        return int(self.lower.size)

    @property
    def evaluations(self) -> int:
        """Evaluations made so far."""
        return self._p.count

    @property
    def evaluator_seconds(self) -> float:
        """Wall seconds the C++ evaluator spent in this problem's calls (the rest of a call's time
        is the binding's: converting the arrays, releasing the GIL)."""
        return self._p.evaluator_seconds

    def __call__(self, x) -> float:
        """The fitness of one candidate (NaN past ``max_evaluations``)."""
        return float(self._p.batch(np.asarray(x, dtype=np.float64).reshape(1, -1))[0])

    def batch(self, xs) -> np.ndarray:
        """The fitness of each row of ``xs``, evaluated in parallel with the GIL released.

        Parameters
        ----------
        xs : array_like
            Candidates, shape (n, dimension) (one candidate may be 1-d).

        Returns
        -------
        numpy.ndarray
            n fitness values, NaN for candidates past ``max_evaluations``.
        """
        return self._p.batch(np.atleast_2d(np.asarray(xs, dtype=np.float64)))

    def evaluate(self, x) -> Optional[dict]:
        """One candidate's whole evaluation.

        Returns
        -------
        dict or None
            ``value``, ``fitness``, ``feasible``, ``status``, ``tortuosity``, ``porosity``,
            ``violation``, ``stuck_fraction``, ``failed``, ``steps``, ``touched_grains``; None
            past ``max_evaluations``.
        """
        return self._p.evaluate(np.asarray(x, dtype=np.float64))

    @property
    def trace(self) -> dict:
        """Every evaluation in order, one array per column (as a search's trace.csv)."""
        return self._p.trace()

    @property
    def best(self) -> Optional[tuple]:
        """``(x, evaluation, index)`` of the best feasible evaluation so far, or None."""
        return self._p.best()

    def medium(self, x) -> Medium:
        """The medium of candidate x (its grain layout)."""
        return Medium.from_json(self._p.medium_of(np.asarray(x, dtype=np.float64)))

    def held_out(self, x=None, *, starts: int = 50, seed: Optional[int] = None) -> HeldOut:
        """The held-out report of a candidate on fresh starts, as a search's.

        Parameters
        ----------
        x : array_like, optional
            The candidate (default: the best so far).
        starts : int
            Fresh starts per level.
        seed : int, optional
            The held-out starts' seed (default: the problem's).

        Returns
        -------
        HeldOut
            The report, its levels by name.
        """
        if x is None:
            if self.best is None:
                raise _input_error("x", "no feasible evaluation yet: give a candidate")
            x = self.best[0]
        cfg = json.loads(self._p.config_json())
        robustness = dict(cfg["robustness"], starts=int(starts))
        levels = _core.held_out(self._p.medium_of(np.asarray(x, dtype=np.float64)), json.dumps(cfg["params"]),
                                json.dumps(robustness), int(cfg["seed"] if seed is None else seed))
        return HeldOut(json.loads(levels))


def _trace_from_csv(path: str) -> dict:
    types = {f["name"]: f["type"] for f in _core.record_fields()}
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    cols = {}
    for j, name in enumerate(rows[0]):
        vals = [r[j] for r in rows[1:]]
        t = types.get(name, "text")
        if t == "integer":
            cols[name] = np.array(vals, dtype=np.int64)
        elif t == "number":
            cols[name] = np.array(vals, dtype=np.float64)
        elif t == "boolean":
            cols[name] = np.array(vals, dtype=np.int64).astype(bool)
        else:
            cols[name] = np.array(vals)
    return cols


def load_result(out: str) -> SearchResult:
    """The result a search folder holds, as ``search(out=...)`` or ``droptort search --out`` wrote it.

    Parameters
    ----------
    out : str
        The folder (its ``best.json``, and ``trace.csv`` and ``config.json`` when present).

    Returns
    -------
    SearchResult
        The result, as :func:`search` returns it.
    """
    with open(os.path.join(out, "best.json")) as f:
        best = json.load(f)
    trace_path = os.path.join(out, "trace.csv")
    trace = _trace_from_csv(trace_path) if os.path.exists(trace_path) else {}
    cfg = {}
    if os.path.exists(os.path.join(out, "config.json")):
        with open(os.path.join(out, "config.json")) as f:
            cfg = json.load(f)
    return _result_of(best, trace, out, cfg)
