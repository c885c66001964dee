"""The example script runs end to end (with a short search) and draws its pictures."""
import os
import subprocess
import sys

from conftest import BUILD, ROOT


def test_quickstart_example(droptort, tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    p = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "quickstart.py"), "--seconds", "3",
                        "--out", str(tmp_path)], capture_output=True, text=True, env=env, cwd=str(tmp_path))
    assert p.returncode == 0, p.stderr
    assert "100 droplets: mean T" in p.stdout and "search:" in p.stdout
    assert "(time)" in p.stdout  # the wall-time budget stopped it
    png = tmp_path / "quickstart.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
    best = droptort.load(tmp_path / "best_medium.json")
    assert len(best) == 45


def test_cmake_install_component(tmp_path):
    """cmake --install --component python puts an importable package into site-packages."""
    stage = tmp_path / "stage"
    p = subprocess.run(["cmake", "--install", BUILD, "--component", "python"], capture_output=True, text=True,
                       env=dict(os.environ, DESTDIR=str(stage)))
    assert p.returncode == 0, p.stderr
    inits = list(stage.rglob("droptort/__init__.py"))
    assert len(inits) == 1 and list(stage.rglob("droptort/_droptort*.so")) and list(stage.rglob("droptort/plot.py"))
    site = str(inits[0].parent.parent)
    code = ("import droptort, numpy as np; m = droptort.generate(porosity=0.7, seed=1); "
            "r = droptort.simulate(m, np.linspace(0.2, 0.8, 4)); print(droptort.__file__, r.status[0])")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=str(tmp_path),
                       env=dict(os.environ, PYTHONPATH=site))
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith(site) and p.stdout.split()[-1] in ("exited", "stuck", "failed")
