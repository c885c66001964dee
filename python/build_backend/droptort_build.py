"""The droptort package's in-tree build backend (PEP 517): `pip install --no-build-isolation .`
builds the C++ module with the repository's CMake presets and packs it, with the package's
Python files and the `droptort` executable, into a wheel for the interpreter running pip.

No build requirement beyond the Debian packages of scripts/deps.sh: CMake, a compiler and the
libraries. The build folder is the release preset's (build/release) when it was configured for
this interpreter's Python version, else build/wheel-cpXY; DROPTORT_BUILD_DIR names another.
"""
from __future__ import annotations

import base64
import hashlib
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import zipfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
NAME = "droptort"


def _version() -> str:
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        m = re.search(r"project\(droptort VERSION ([0-9.]+)", f.read())
    return m.group(1) if m else "0.0.0"


def _tag() -> str:
    py = f"cp{sys.version_info.major}{sys.version_info.minor}"
    plat = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{py}-{py}-{plat}"


def _metadata() -> str:
    return "\n".join([
        "Metadata-Version: 2.1", f"Name: {NAME}", f"Version: {_version()}",
        "Summary: Droplet tortuosity of 2D porous media, and searches for media of maximum tortuosity",
        "License: MIT", "Requires-Python: >=3.9", "Requires-Dist: numpy",
        "Provides-Extra: plot", "Requires-Dist: matplotlib; extra == \"plot\"", "", ""])


def _wheel_file() -> str:
    return f"Wheel-Version: 1.0\nGenerator: droptort_build\nRoot-Is-Purelib: false\nTag: {_tag()}\n"


def _fail(message: str):
    sys.stderr.write(f"droptort: the C++ module cannot be built: {message}\n"
                     "  install the build's Debian packages first: bash scripts/deps.sh (as root or with sudo)\n")
    raise SystemExit(1)


def _run(cmd: list):
    sys.stderr.write("droptort build: " + " ".join(cmd) + "\n")
    try:
        subprocess.run(cmd, cwd=ROOT, check=True, stdout=sys.stderr)
    except FileNotFoundError:
        _fail(f"'{cmd[0]}' is not installed")
    except subprocess.CalledProcessError as e:
        _fail(f"'{' '.join(cmd)}' failed with exit code {e.returncode} (its output is above)")


def _configured_python(build: str):
    """The interpreter a build folder's CMake cache was configured for, or None."""
    try:
        with open(os.path.join(build, "CMakeCache.txt")) as f:
            m = re.search(r"^Python3_EXECUTABLE:[A-Z]+=(.*)$", f.read(), re.M)
    except OSError:
        return None
    return m.group(1).strip() if m else None


def _same_version(exe: str) -> bool:
    try:
        out = subprocess.run([exe, "-c", "import sys; print(sys.version_info[:2])"], capture_output=True, text=True)
    except OSError:
        return False
    return out.stdout.strip() == str(tuple(sys.version_info[:2]))


def _build() -> str:
    """Builds the module and the executable; returns the build folder."""
    build = os.environ.get("DROPTORT_BUILD_DIR")
    release = os.path.join(ROOT, "build", "release")
    if not build:
        configured = _configured_python(release)
        if configured is None or _same_version(configured):
            build = release
        else:
            build = os.path.join(ROOT, "build", f"wheel-cp{sys.version_info.major}{sys.version_info.minor}")
    if shutil.which("cmake") is None:
        _fail("'cmake' is not installed")
    if not os.path.exists(os.path.join(build, "build.ninja")):
        cmd = ["cmake", "--preset", "release", "-DDROPTORT_BUILD_PYTHON=ON"]
        if os.path.abspath(build) != release:
            cmd += ["-B", build, f"-DPython3_EXECUTABLE={sys.executable}"]
        _run(cmd)
    jobs = os.environ.get("DROPTORT_JOBS", "2")
    _run(["cmake", "--build", build, "-j", jobs, "--target", "_droptort", "droptort"])
    return build


def _record_line(arcname: str, data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{arcname},sha256={digest},{len(data)}"


def _dist_info() -> str:
    return f"{NAME}-{_version()}.dist-info"


# PEP 517 hooks.

def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    d = os.path.join(metadata_directory, _dist_info())
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "METADATA"), "w") as f:
        f.write(_metadata())
    with open(os.path.join(d, "WHEEL"), "w") as f:
        f.write(_wheel_file())
    return _dist_info()


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    build = _build()
    package = os.path.join(build, "python", NAME)
    if not any(n.startswith("_droptort") and n.endswith(".so") for n in os.listdir(package)):
        _fail(f"no _droptort module in {package} (pybind11-dev and python3-dev are needed; see the CMake output)")
    wheel_name = f"{NAME}-{_version()}-{_tag()}.whl"
    records = []
    with zipfile.ZipFile(os.path.join(wheel_directory, wheel_name), "w", zipfile.ZIP_DEFLATED) as z:
        def add(arcname: str, data: bytes, mode: int = 0o644):
            info = zipfile.ZipInfo(arcname, date_time=(2026, 1, 1, 0, 0, 0))
            info.external_attr = (mode | 0o100000) << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, data)
            records.append(_record_line(arcname, data))

        for name in sorted(os.listdir(package)):
            path = os.path.join(package, name)
            if os.path.isfile(path) and (name.endswith(".py") or name.endswith(".so")):
                with open(path, "rb") as f:
                    add(f"{NAME}/{name}", f.read(), 0o755 if name.endswith(".so") else 0o644)
        exe = os.path.join(build, "experiments", "droptort")
        with open(exe, "rb") as f:  # the command line, onto the environment's PATH
            add(f"{NAME}-{_version()}.data/scripts/droptort", f.read(), 0o755)
        add(f"{_dist_info()}/METADATA", _metadata().encode())
        add(f"{_dist_info()}/WHEEL", _wheel_file().encode())
        if os.path.exists(os.path.join(ROOT, "LICENSE")):
            with open(os.path.join(ROOT, "LICENSE"), "rb") as f:
                add(f"{_dist_info()}/LICENSE", f.read())
        record = f"{_dist_info()}/RECORD"
        z.writestr(record, "\n".join(records + [f"{record},,"]) + "\n")
    return wheel_name
