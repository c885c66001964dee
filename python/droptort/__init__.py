"""droptort from Python: media as numpy arrays, droplets through the batch kernel, searches
through the library's search session, and droptort's objective as a problem for any optimizer.

A thin layer over the C++ library (the module ``droptort._droptort``): media are validated and
their porosity measured by the C++ code, ``simulate`` runs the batch kernel, ``search`` runs the
library's search session in-process (the same bits as ``droptort search`` for the same config),
``Problem`` hands the objective to outside optimizers, and ``sweep`` and ``compare`` run the
command line's own code in-process. The GIL is released while droptort computes.

Errors in droptort's input raise :class:`InputError` (a ``ValueError``) whose ``field`` names
the bad field. Ctrl-C (KeyboardInterrupt):

- ``simulate`` stops between chunks of droplets and raises ``KeyboardInterrupt``;
- ``search`` stops after the batch in flight, as the CLI does, and raises
  :class:`~droptort.session.SearchInterrupted` (a ``KeyboardInterrupt``) whose ``result`` is the best layout so
  far (``stop_reason == "interrupted"``); with ``out`` its folder is complete and
  ``resume=True`` continues it;
- ``compare`` and ``sweep`` keep every finished run in their folder and raise
  ``KeyboardInterrupt``; calling again with the same ``out`` continues.
"""
from __future__ import annotations

from . import _core
from ._core import InputError
from .experiments import ExperimentResult, compare, run_cli, sweep
from .medium import Medium, default_params, generate, load
from .session import (HeldOut, HeldOutLevel, Problem, SearchInterrupted, SearchResult, default_config, load_result,
                      optimizer_settings, optimizers, search)
from .simulation import STATUS_NAMES, SimResult, simulate

__all__ = [
    "InputError", "Medium", "SimResult", "SearchResult", "SearchInterrupted", "HeldOut", "HeldOutLevel", "Problem",
    "ExperimentResult", "generate", "load", "simulate", "search", "optimizers", "optimizer_settings",
    "default_config", "load_result", "sweep", "compare", "default_params", "run_cli",
]

__version__ = _core.version()
