"""The example scripts and the documentation's first commands print what the tutorial and the
README quote of them; the quickstart draws its pictures."""
import os
import re
import subprocess
import sys

import pytest

from conftest import BUILD, ROOT

PNG = b"\x89PNG\r\n\x1a\n"


def run_python(args, cwd):
    """sys.executable with `args` in `cwd`, seeing the package under test; no display."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p), MPLBACKEND="Agg")
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env, cwd=str(cwd))


def page(*path):
    return open(os.path.join(ROOT, *path)).read()


def test_quickstart_example(droptort, tmp_path):
    p = run_python([os.path.join(ROOT, "examples", "quickstart.py"), "--seconds", "3", "--out", str(tmp_path)],
                   tmp_path)
    assert p.returncode == 0, p.stderr
    assert "100 droplets: mean T" in p.stdout and "search:" in p.stdout
    assert "(time)" in p.stdout  # the wall-time budget stopped it
    png = tmp_path / "quickstart.png"
    assert png.read_bytes()[:8] == PNG and png.stat().st_size > 20_000
    best = droptort.load(tmp_path / "best_medium.json")
    assert len(best) == 45


def tutorial_example_runs():
    """(command, quoted output) of every `python3 examples/NAME.py ...` the tutorial says printed
    a ```text block."""
    text = page("docs", "tutorial.md")
    pattern = r"`python3 (examples/\w+\.py[^`]*)`[^`]*?printed\s*```text\n(.*?)```"
    return [(m.group(1).split(), m.group(2)) for m in re.finditer(pattern, text, re.S)]


RUNS = tutorial_example_runs()


def test_the_tutorial_quotes_both_example_scripts():
    assert sorted(c[0] for c, _ in RUNS) == ["examples/custom_optimizer.py", "examples/scipy_differential_evolution.py"]


@pytest.mark.parametrize("command,quoted", RUNS, ids=[c[0] for c, _ in RUNS])
def test_an_example_script_prints_what_the_tutorial_quotes(droptort, tmp_path, command, quoted):
    p = run_python([os.path.join(ROOT, command[0]), *command[1:]], tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip().splitlines() == quoted.strip().splitlines()


def test_the_readme_python_block_prints_what_its_comment_says(droptort, tmp_path):
    """README.md's "Python in five lines", run as written: the two held-out means are the values
    its comment quotes, rounded."""
    block = re.search(r"## Python in five lines\s*```python\n(.*?)```", page("README.md"), re.S).group(1)
    quoted = re.search(r"print\(.*#\s*([0-9.]+)\.\.\.\s+([0-9.]+)\.\.\.", block).groups()
    p = run_python(["-c", block], tmp_path)
    assert p.returncode == 0, p.stderr
    printed = p.stdout.split()
    assert len(printed) == 2, p.stdout
    for v, q in zip(printed, quoted):  # the comment's digits are the value rounded
        assert abs(float(v) - float(q)) <= 0.5 * 10.0 ** -len(q.split(".")[1]), (printed, quoted)
    assert (tmp_path / "best.png").read_bytes()[:8] == PNG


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


def tutorial_cli_runs():
    """(command, quoted stdout) of the tutorial's sections 1 and 2: each ```sh block of one
    `droptort` command followed, with only prose between, by the ```text block it printed."""
    text = page("docs", "tutorial.md")
    text = text[:text.index("## 3.")] if "## 3." in text else text
    pattern = r"```sh\n(droptort [^\n]+)\n```\n(?:(?!```).)*?```text\n(.*?)```"
    return [(m.group(1).split()[1:], m.group(2)) for m in re.finditer(pattern, text, re.S)]


def test_the_tutorial_commands_print_what_it_quotes(cli):
    """Run in order in one folder (the search reads the generated medium), as a reader would."""
    runs = tutorial_cli_runs()
    assert [r[0][0] for r in runs] == ["generate", "simulate", "search"]
    for args, quoted in runs:
        p = cli(*args)
        assert p.stdout.strip().splitlines() == quoted.strip().splitlines(), args
