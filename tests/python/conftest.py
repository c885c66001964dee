"""Shared fixtures of the Python tests: the package under test (from the build tree unless it
is already importable, e.g. installed) and the CLI executable the results are compared with."""
import json
import os
import signal
import subprocess
import sys

import pytest

# A run started in the background of a non-interactive shell inherits SIGINT ignored, and Python
# then installs no KeyboardInterrupt handler; the Ctrl-C tests need Python's own, as an
# interactive session or a notebook has it.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD = os.environ.get("DROPTORT_BUILD_DIR", os.path.join(ROOT, "build", "release"))
if os.environ.get("DROPTORT_TEST_INSTALLED") != "1":
    sys.path.insert(0, os.path.join(BUILD, "python"))
EXE = os.environ.get("DROPTORT_EXE", os.path.join(BUILD, "experiments", "droptort"))


class Cli:
    """Runs the droptort executable as a user would."""

    def __init__(self, folder):
        self.folder = folder

    def __call__(self, *args, check=True):
        p = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True, cwd=self.folder)
        if check and p.returncode != 0:
            raise AssertionError(f"droptort {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
        return p

    def json(self, name):
        with open(os.path.join(self.folder, name)) as f:
            return json.load(f)


@pytest.fixture
def cli(tmp_path):
    return Cli(str(tmp_path))


@pytest.fixture(scope="session")
def droptort():
    import droptort as d
    return d
