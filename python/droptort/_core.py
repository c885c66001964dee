"""The compiled library, droptort._droptort, with a clear message when it is missing. Every
binding is reached through this module (droptort._core.simulate, ...)."""
import os as _os

try:
    from . import _droptort as _lib
except ImportError as _e:  # the package's Python files without the module built beside them
    _here = _os.path.dirname(_os.path.abspath(__file__))
    raise ImportError(
        "droptort's C++ module (droptort/_droptort*.so) is not in " + _here + ": install the package "
        "(pip install --no-build-isolation . from the repository, see docs/installation.md) or build it "
        "(bash scripts/build.sh release) and put build/release/python first on PYTHONPATH"
        f" ({_e})") from None


def __getattr__(name):
    return getattr(_lib, name)
