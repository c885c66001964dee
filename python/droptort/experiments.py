"""Sweeps and comparisons (``droptort sweep``, ``droptort compare``) run in-process."""
from __future__ import annotations

import json
import os
import shutil
import tempfile
from dataclasses import dataclass
from typing import Any, Callable, Optional

from . import _core
from ._core import InputError
from ._util import _Bar, _input_error, _threads


# CLI flags back to the keyword arguments that set them, for error messages.
_FLAG_FIELDS = {
    "--evaluations": "evaluations", "--time": "seconds", "--cpu-time": "cpu_seconds", "--optimizer": "optimizer", "--objective": "objective",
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
    """Runs ``droptort <args>`` in-process (the executable's code path), the GIL released.

    Parameters
    ----------
    args : list of str
        The command line after ``droptort`` (``["sweep", "--config", "c.json", "--out", "o"]``).
    poll : callable, optional
        Called every ``poll_seconds`` while the command runs.
    poll_seconds : float
        The polling interval.

    Returns
    -------
    tuple
        ``(exit code, interrupted by Ctrl-C)``.

    Raises
    ------
    InputError
        Bad input, naming the field or flag.
    """
    return _core.run_cli([str(a) for a in args], poll, poll_seconds)


@dataclass
class ExperimentResult:
    """A sweep's or comparison's output folder and its ``summary.json``.

    Attributes
    ----------
    out : str
        The output folder.
    summary : dict
        Its ``summary.json``.
    """
    out: str
    summary: dict

    def path(self, name: str) -> str:
        """The path of a file in the output folder (``result.path("runs.csv")``)."""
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
    """``droptort sweep`` in-process: the paper's T(phi) protocol.

    Parameters
    ----------
    config : dict or str
        A droptort.sweep/1 config, or its file.
    out : str, optional
        The output folder (default: a new temporary folder, kept). A folder holding a sweep of
        the same config is resumed.
    threads : int, optional
        Worker threads (default: all cores).
    callback : callable, optional
        ``callback(info)`` with ``info["done"]`` and ``info["total"]`` media as media finish.
    progress : bool
        A progress bar.

    Returns
    -------
    ExperimentResult
        The folder and its ``summary.json``.
    """
    return _experiment("sweep", config, out, threads, callback, progress)


def compare(config, *, out: Optional[str] = None, threads: Optional[int] = None,
            callback: Optional[Callable[[dict], Any]] = None, progress: bool = False) -> ExperimentResult:
    """``droptort compare`` in-process: optimizers x objectives x instances x seeds.

    Parameters
    ----------
    config : dict or str
        A droptort.compare/1 config, or its file.
    out : str, optional
        The output folder (default: a new temporary folder, kept): ``summary.json``,
        ``runs.csv``, ``traces.csv``, ..., and the IOHprofiler data in ``out/ioh``. A folder
        holding the same comparison is resumed.
    threads : int, optional
        Worker threads (default: all cores).
    callback : callable, optional
        ``callback(info)`` with ``info["done"]`` and ``info["total"]`` runs as runs finish.
    progress : bool
        A progress bar.

    Returns
    -------
    ExperimentResult
        The folder and its ``summary.json``.
    """
    return _experiment("compare", config, out, threads, callback, progress)
