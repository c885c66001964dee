"""docs/generate_reference.py: the reference pages of the documentation, generated from the
listing `droptort reference --json` prints (the executable's, or the committed sample
tests/python/fixtures/reference_sample.json). Every flag of every command and every setting of
every optimizer in the listing must reach the pages, each in its own command's or optimizer's
section: in the generated Markdown, and in the HTML Sphinx builds of it (a build of the generated
pages alone, and the site's own build/docs/html when it was made from the same executable)."""
import json
import os
import stat
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SAMPLE = os.path.join(os.path.dirname(__file__), "fixtures", "reference_sample.json")
sys.path.insert(0, os.path.join(ROOT, "docs"))
import generate_reference as gen  # noqa: E402


def sample():
    with open(SAMPLE) as f:
        return json.load(f)


def sections(text):
    """{heading text: body} of a page's level-2 sections."""
    out, name = {}, None
    for line in text.splitlines():
        if line.startswith("## "):
            name = line[3:].strip()
            out[name] = []
        elif name is not None:
            out[name].append(line)
    return {k: "\n".join(v) for k, v in out.items()}


def table_row(body, key):
    """The table row of `body` whose first cell is `key` in backticks, or None."""
    for line in body.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and cells and cells[0] == f"`{key}`":
            return line
    return None


def missing(listing, pages):
    """Every flag and setting of `listing` that `pages` ({file: text}) lacks, as readable names."""
    lost = []
    cli = sections(pages["cli.md"])
    for o in listing["global_options"]:
        if not table_row(cli.get("Global flags", ""), o["flag"]):
            lost.append(f"global flag {o['flag']}")
    for c in listing["commands"]:
        body = cli.get(f"`droptort {c['name']}`")
        if body is None:
            lost.append(f"command {c['name']}")
            continue
        for o in c["options"]:
            row = table_row(body, o["flag"])
            if not row or o["doc"] not in row:
                lost.append(f"flag {c['name']} {o['flag']}")
    for o in listing["optimizers"]:
        body = sections(pages.get(gen.family_slug(o["family"]) + ".md", "")).get(f"`{o['name']}`")
        if body is None:
            lost.append(f"optimizer {o['name']}")
            continue
        for s in o["settings"]:
            row = table_row(body, s["name"])
            if not row or s["range"] not in row or s["doc"] not in row or gen.cell(s["default"]) not in row:
                lost.append(f"setting {o['name']}.{s['name']}")
    for s in listing["objective"]["settings"]:
        if not table_row(pages["objective.md"], s["name"]):
            lost.append(f"objective setting {s['name']}")
    for f in listing["record"]["fields"]:
        if not table_row(pages["record.md"], f["name"]):
            lost.append(f"record field {f['name']}")
    return lost


def generated(folder):
    return {n: open(os.path.join(folder, n)).read() for n in os.listdir(folder) if n.endswith(".md")}


def test_every_flag_and_setting_of_the_sample_reaches_the_pages(tmp_path):
    assert gen.main(["--json", SAMPLE, "--out", str(tmp_path)]) == 0
    pages = generated(tmp_path)
    assert missing(sample(), pages) == []
    # one page per family, each optimizer with its summary, description and reference
    structure, nlopt = pages["optimizers-structure.md"], pages["optimizers-nlopt.md"]
    assert "## `ramp-search`" in structure and "random layouts of the ramps encoding" in structure
    assert "## `nlopt:LN_COBYLA`" in nlopt and "M. J. D. Powell" in nlopt
    assert "No settings of its own." in nlopt
    for family in ("paper", "baseline", "structure", "nlopt", "pagmo"):
        assert f"optimizers-{family}" in pages["index.md"]
    assert "tests/python/fixtures/reference_sample.json" in pages["cli.md"]  # says where it came from


def test_required_flags_and_positional_arguments_are_marked(tmp_path):
    gen.main(["--json", SAMPLE, "--out", str(tmp_path)])
    cli = sections(generated(tmp_path)["cli.md"])
    out = table_row(cli["`droptort generate`"], "--out")
    assert out is not None and "| required |" in out
    name = table_row(cli["`droptort optimizers`"], "NAME")
    assert name is not None and "| required |" not in name
    assert "| required |" not in table_row(cli["`droptort search`"], "--time")


def test_the_check_catches_a_flag_or_a_setting_the_pages_lost(tmp_path):
    gen.main(["--json", SAMPLE, "--out", str(tmp_path)])
    pages = generated(tmp_path)
    cut = dict(pages, **{"cli.md": pages["cli.md"].replace("`--time`", "`--tim`"),
                         "optimizers-structure.md": pages["optimizers-structure.md"].replace("`samples`", "`sample`")})
    assert missing(sample(), cut) == ["flag search --time", "setting ramp-search.samples"]
    # and a listing that grows is checked against what was generated from the old one
    bigger = sample()
    bigger["commands"][0]["options"].append({"flag": "--seed", "type": "integer", "default": 1, "doc": "Seed"})
    bigger["optimizers"][0]["settings"].append(
        {"name": "elites", "type": "integer", "default": 12, "range": "an integer in [1, 1000]", "doc": "refined"})
    assert missing(bigger, pages) == ["flag search --seed", "setting ramp-search.elites"]


def test_table_cells_keep_their_text_and_escape_pipes():
    assert gen.cell(None) == "–" and gen.cell(True) == "`true`" and gen.cell(3000) == "`3000`"
    assert gen.cell([1e-9, 0.001]) == "`[1e-09, 0.001]`"
    assert gen.cell("a | b\nc") == "a \\| b c"


def fake_droptort(folder, stdout, code=0):
    exe = os.path.join(folder, "droptort")
    with open(exe, "w") as f:
        f.write("#!/bin/sh\n")
        f.write('[ "$1 $2" = "reference --json" ] || { echo "droptort: unknown command" >&2; exit 2; }\n')
        f.write(f"cat <<'JSON'\n{stdout}\nJSON\nexit {code}\n")
    os.chmod(exe, os.stat(exe).st_mode | stat.S_IXUSR)
    return exe


def test_the_listing_comes_from_the_executable_named_by_DROPTORT_EXE(tmp_path, monkeypatch):
    listing = sample()
    listing["version"] = "9.9.9 (f00)"
    monkeypatch.setenv("DROPTORT_EXE", fake_droptort(str(tmp_path), json.dumps(listing)))
    out = tmp_path / "reference"
    assert gen.main(["--out", str(out)]) == 0
    pages = generated(out)
    assert missing(listing, pages) == []
    assert "droptort 9.9.9 (f00)" in pages["cli.md"]


def test_an_executable_without_the_listing_or_a_broken_listing_is_an_error(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("DROPTORT_EXE", fake_droptort(str(tmp_path), "", code=2))
    assert gen.main(["--out", str(tmp_path / "a")]) == 2
    assert "reference --json' exited 2" in capsys.readouterr().err
    broken = sample()
    del broken["optimizers"][0]["settings"][0]["range"]
    path = tmp_path / "broken.json"
    path.write_text(json.dumps(broken))
    assert gen.main(["--json", str(path), "--out", str(tmp_path / "b")]) == 2
    assert "optimizers[0].settings[0]: 'range' is missing" in capsys.readouterr().err
    monkeypatch.delenv("DROPTORT_EXE")
    assert gen.main(["--out", str(tmp_path / "c")]) == 2
    assert not (tmp_path / "c").exists()


def test_pages_of_an_older_listing_do_not_stay(tmp_path):
    (tmp_path / "optimizers-gone.md").write_text("# an optimizer family no longer listed\n")
    (tmp_path / "keep.txt").write_text("not a page\n")
    gen.main(["--json", SAMPLE, "--out", str(tmp_path)])
    assert not (tmp_path / "optimizers-gone.md").exists() and (tmp_path / "keep.txt").exists()


@pytest.mark.parametrize("family", ["paper", "baseline", "structure", "nlopt", "pagmo"])
def test_every_family_has_a_page_even_when_the_listing_has_none_of_it(tmp_path, family):
    listing = sample()
    listing["optimizers"] = [o for o in listing["optimizers"] if o["family"] != family]
    path = tmp_path / "l.json"
    path.write_text(json.dumps(listing))
    gen.main(["--json", str(path), "--out", str(tmp_path / "r")])
    assert (tmp_path / "r" / f"optimizers-{family}.md").exists()


def test_applies_is_optional_and_means_always(tmp_path):
    listing = sample()
    listing["objective"]["settings"].append(
        {"name": "stuck_value", "type": "number", "default": 0.0, "range": "any finite number", "doc": "T of a stuck start"})
    path = tmp_path / "l.json"
    path.write_text(json.dumps(listing))
    assert gen.main(["--json", str(path), "--out", str(tmp_path / "r")]) == 0
    row = table_row(generated(tmp_path / "r")["objective.md"], "stuck_value")
    assert row and "| always |" in row


def test_the_executables_own_listing_reaches_the_pages_when_it_prints_one(tmp_path, monkeypatch):
    """The build's droptort (or $DROPTORT_EXE), once it prints `reference --json`."""
    import subprocess
    from conftest import EXE
    if not os.access(EXE, os.X_OK):
        pytest.skip(f"no executable {EXE}")
    p = subprocess.run([EXE, "reference", "--json"], capture_output=True, text=True)
    if p.returncode != 0:
        pytest.skip("this droptort does not print `reference --json` yet")
    monkeypatch.setenv("DROPTORT_EXE", EXE)
    assert gen.main(["--out", str(tmp_path)]) == 0
    listing = json.loads(p.stdout)
    assert missing(listing, generated(tmp_path)) == []
    # the listing says which flags are required and which arguments positional
    options = {(c["name"], o["flag"]): o for c in listing["commands"] for o in c["options"]}
    assert options[("generate", "--out")]["required"] and not options[("search", "--out")]["required"]
    assert options[("optimizers", "NAME")]["positional"] and not options[("optimizers", "--json")]["positional"]


def html_sections(text):
    """{section id: its HTML} of a built page's innermost sections (the generated pages' level 2)."""
    import re
    out = {}
    for m in re.finditer(r'<section id="([^"]+)">', text):
        end = text.find("</section>", m.end())
        nxt = text.find("<section id=", m.end())
        if nxt != -1 and nxt < end:
            continue  # an outer section: its inner ones are taken on their own
        out[m.group(1)] = text[m.end():end]
    return out


def html_missing(listing, folder):
    """Every flag and setting of `listing` that the built reference pages in `folder` lack."""
    import html
    from docutils.nodes import make_id

    def page(name):
        path = os.path.join(folder, name)
        return html_sections(open(path).read()) if os.path.exists(path) else {}

    def has(section, word):
        return section is not None and f'<span class="pre">{html.escape(word, quote=False)}</span>' in section

    lost = []
    cli = page("cli.html")
    for o in listing["global_options"]:
        if not has(cli.get("global-flags"), o["flag"]):
            lost.append(f"global flag {o['flag']}")
    for c in listing["commands"]:
        section = cli.get(make_id(f"droptort {c['name']}"))
        if section is None:
            lost.append(f"command {c['name']}")
            continue
        lost += [f"flag {c['name']} {o['flag']}" for o in c["options"] if not has(section, o["flag"])]
    for o in listing["optimizers"]:
        section = page(gen.family_slug(o["family"]) + ".html").get(make_id(o["name"]))
        if section is None:
            lost.append(f"optimizer {o['name']}")
            continue
        lost += [f"setting {o['name']}.{s['name']}" for s in o["settings"] if not has(section, s["name"])]
    return lost


def executable_listing():
    """The listing of the conftest's executable, or a skip when it prints none."""
    import subprocess
    from conftest import EXE
    if not os.access(EXE, os.X_OK):
        pytest.skip(f"no executable {EXE}")
    p = subprocess.run([EXE, "reference", "--json"], capture_output=True, text=True)
    if p.returncode != 0:
        pytest.skip("this droptort does not print `reference --json`")
    return EXE, json.loads(p.stdout)


def test_every_flag_and_setting_of_the_executable_reaches_the_built_pages(tmp_path, monkeypatch):
    """The generated pages built by Sphinx (myst-parser) on their own: every command's flags and
    every optimizer's settings are in the HTML of their own section."""
    import subprocess
    exe, listing = executable_listing()
    pytest.importorskip("sphinx")
    pytest.importorskip("myst_parser")
    src = tmp_path / "src"
    monkeypatch.setenv("DROPTORT_EXE", exe)
    assert gen.main(["--out", str(src / "reference")]) == 0
    (src / "conf.py").write_text('extensions = ["myst_parser"]\nsource_suffix = {".md": "markdown"}\n'
                                 'myst_heading_anchors = 3\nroot_doc = "reference/index"\n')
    p = subprocess.run([sys.executable, "-m", "sphinx", "-q", "-b", "html", str(src), str(tmp_path / "html")],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert html_missing(listing, str(tmp_path / "html" / "reference")) == []


def test_the_check_of_the_built_pages_catches_a_lost_flag_or_setting(tmp_path):
    pytest.importorskip("docutils")  # the section ids are docutils' (scripts/deps.sh --docs)
    listing = sample()
    folder = tmp_path / "reference"
    folder.mkdir()
    (folder / "cli.html").write_text(
        '<section id="global-flags"><span class="pre">--threads</span><span class="pre">--quiet</span>'
        '<span class="pre">--version</span></section>'
        + "".join(f'<section id="droptort-{c["name"]}">'
                  + "".join(f'<span class="pre">{o["flag"]}</span>' for o in c["options"] if o["flag"] != "--time")
                  + "</section>" for c in listing["commands"]))
    assert html_missing(listing, str(folder))[:1] == ["flag search --time"]
    assert all(m.startswith(("flag search --time", "optimizer ")) for m in html_missing(listing, str(folder)))


def test_the_sites_own_build_has_every_flag_and_setting_when_it_was_built_from_this_executable():
    """build/docs/html (scripts/docs.sh), when present and generated from this executable."""
    exe, listing = executable_listing()
    folder = os.path.join(ROOT, "build", "docs", "html", "reference")
    if not os.path.exists(os.path.join(folder, "cli.html")):
        pytest.skip("no build/docs/html: scripts/docs.sh has not run")
    v = str(listing["version"])
    if "of " + (v if v.startswith("droptort") else "droptort " + v) not in open(os.path.join(folder, "cli.html")).read():
        pytest.skip("build/docs/html was generated from another listing")
    assert html_missing(listing, folder) == []
