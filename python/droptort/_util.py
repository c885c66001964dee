"""Helpers shared by the droptort package's modules (not part of its API)."""
from __future__ import annotations

import sys
from typing import Optional

import numpy as np

from ._core import InputError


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


def _threads(threads: Optional[int]) -> int:
    if threads is None:
        return 0
    if not isinstance(threads, (int, np.integer)) or threads < 1:
        raise _input_error("threads", "must be an integer >= 1 (or None: all cores)")
    return int(threads)
