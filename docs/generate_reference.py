#!/usr/bin/python3
"""Writes the reference pages of the documentation from the listing `droptort reference --json`
prints: the command line (every command and flag), one page per optimizer family (each
optimizer with what it does, its reference and a table of every setting), the objective's
settings and the columns of an evaluation record (trace.csv, checkpoint lines).

The listing comes from a file (--json FILE) or from running the executable named by the
environment variable DROPTORT_EXE (`$DROPTORT_EXE reference --json`). The pages are generated,
never edited or committed: scripts/docs.sh runs this before sphinx-build.

Usage: generate_reference.py [--json FILE] [--out DIR]     (default DIR: docs/reference)"""
import argparse
import json
import os
import subprocess
import sys

# The families in the order the site lists them, with each page's file and title.
FAMILIES = [
    ("paper", "The paper's local search",
     "The search of the paper (Section 4): perturb every grain a little, every 10th iteration "
     "move one grain the droplet touched, keep the layout only if T increased."),
    ("baseline", "Baselines",
     "What any search must beat: layouts drawn at random, with no use of what the simulation "
     "tells."),
    ("structure", "Structure-finding searches",
     "Searches that use what the simulation tells (the droplets' recorded paths, the grains "
     "they touched) or a generative encoding that places many grains coherently."),
    ("nlopt", "NLopt algorithms",
     "The derivative-free algorithms of NLopt behind one wrapper, `nlopt:<NAME>`, with "
     "droptort's budget, best-so-far and restarts."),
    ("pagmo", "pagmo2 algorithms",
     "The population methods of pagmo2 behind one wrapper, `pagmo:<name>`, evaluating through "
     "droptort's evaluator."),
]


class ListingError(Exception):
    pass


def load_listing(json_file, exe):
    """The listing as a dict, and a sentence saying where it came from."""
    if json_file:
        with open(json_file) as f:
            text = f.read()
        where = f"the listing in `{os.path.relpath(json_file)}`"
    elif exe:
        p = subprocess.run([exe, "reference", "--json"], capture_output=True, text=True)
        if p.returncode != 0:
            raise ListingError(f"'{exe} reference --json' exited {p.returncode}: {p.stderr.strip()}")
        text = p.stdout
        where = None  # the version is known once parsed
    else:
        raise ListingError("give --json FILE or set DROPTORT_EXE to a droptort executable")
    try:
        listing = json.loads(text)
    except json.JSONDecodeError as e:
        raise ListingError(f"not a JSON listing: {e}") from None
    check(listing)
    if where is None:
        v = str(listing["version"])
        where = f"`droptort reference --json` of {v if v.startswith('droptort') else 'droptort ' + v}"
    return listing, where


def check(listing):
    """Names the first missing part, so a changed listing fails here and not as a thin page."""
    def need(obj, key, where):
        if not isinstance(obj, dict) or key not in obj:
            raise ListingError(f"{where}: '{key}' is missing")
        return obj[key]

    need(listing, "version", "listing")
    for i, o in enumerate(need(listing, "global_options", "listing")):
        for k in ("flag", "type", "default", "doc"):
            need(o, k, f"global_options[{i}]")
    for i, c in enumerate(need(listing, "commands", "listing")):
        for k in ("name", "doc", "options"):
            need(c, k, f"commands[{i}]")
        for j, o in enumerate(c["options"]):
            for k in ("flag", "type", "default", "doc"):
                need(o, k, f"commands[{i}].options[{j}]")
    for i, o in enumerate(need(listing, "optimizers", "listing")):
        for k in ("name", "family", "summary", "description", "reference", "settings"):
            need(o, k, f"optimizers[{i}]")
        for j, s in enumerate(o["settings"]):
            for k in ("name", "type", "default", "range", "doc"):
                need(s, k, f"optimizers[{i}].settings[{j}]")
    for j, s in enumerate(need(need(listing, "objective", "listing"), "settings", "objective")):
        for k in ("name", "type", "default", "range", "doc"):  # "applies" is optional: absent, always
            need(s, k, f"objective.settings[{j}]")
    for j, f in enumerate(need(need(listing, "record", "listing"), "fields", "record")):
        for k in ("name", "json", "type", "csv", "doc"):
            need(f, k, f"record.fields[{j}]")


def cell(v):
    """A value as the text of one Markdown table cell."""
    if v is None or v == "":
        text = "–"
    elif isinstance(v, bool):
        text = "`true`" if v else "`false`"
    elif isinstance(v, (int, float)):
        text = f"`{json.dumps(v)}`"
    elif isinstance(v, (list, dict)):
        text = f"`{json.dumps(v)}`"
    else:
        text = str(v)
    return text.replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(cell(v) for v in r) + " |" for r in rows]
    return "\n".join(out) + "\n"


def code(s):
    return f"`{s}`"


def note(where):
    return (f"```{{note}}\nThis page is generated by `docs/generate_reference.py` from {where}; "
            "edit the listing's source, not this page.\n```\n")


def options_table(options):
    """Flags and positional arguments (in capitals); a required one says so where its default
    would be ("required" and "positional" are optional in a listing: absent, false)."""
    return table(["flag or argument", "type", "default", "what it does"],
                 [[code(o["flag"]), o["type"], "required" if o.get("required") else o["default"], o["doc"]]
                  for o in options])


def cli_page(listing, where):
    s = ["# Command line reference\n", note(where),
         "Every command of `droptort` and every flag it takes. Global flags are accepted before or "
         "after the command's name.\n",
         "## Global flags\n"]
    s.append(options_table(listing["global_options"]) if listing["global_options"] else "None.\n")
    for c in listing["commands"]:
        s.append(f"## `droptort {c['name']}`\n")
        s.append(f"{c['doc']}\n")
        s.append(options_table(c["options"]) if c["options"] else "No flags of its own.\n")
    return "\n".join(s)


def family_page(title, intro, optimizers, where):
    s = [f"# {title}\n", note(where), f"{intro}\n"]
    if not optimizers:
        s.append("This build of droptort lists no optimizer of this family.\n")
    for o in optimizers:
        s.append(f"## `{o['name']}`\n")
        s.append(f"**{o['summary']}**\n")
        s.append(f"{o['description']}\n")
        if o["reference"]:
            s.append(f"Reference: {o['reference']}\n")
        if o["settings"]:
            s.append(table(["setting", "type", "default", "allowed", "what it does"],
                           [[code(x["name"]), x["type"], x["default"], x["range"], x["doc"]]
                            for x in o["settings"]]))
        else:
            s.append("No settings of its own.\n")
    return "\n".join(s)


def objective_page(listing, where):
    rows = [[code(x["name"]), x["type"], x["default"], x["range"], x.get("applies") or "always", x["doc"]]
            for x in listing["objective"]["settings"]]
    return "\n".join([
        "# Objective settings\n", note(where),
        "The settings of a search's objective (the `objective` object of a `droptort.search/1` "
        "config, and of each entry of a comparison's `objectives`); `applies` says when a setting is "
        "read.\n",
        table(["setting", "type", "default", "allowed", "applies", "what it does"], rows)])


def record_page(listing, where):
    rows = [[code(f["name"]), code(f["json"]), f["type"], f["csv"], f["doc"]]
            for f in listing["record"]["fields"]]
    return "\n".join([
        "# Evaluation record\n", note(where),
        "What the evaluator records of every evaluation: a column of `trace.csv` (where "
        "`in trace.csv` is true) and a key of each `checkpoint.jsonl` line.\n",
        table(["field", "checkpoint key", "type", "in trace.csv", "meaning"], rows)])


def family_slug(family):
    return "optimizers-" + "".join(ch if ch.isalnum() or ch == "-" else "-" for ch in family.lower())


def pages(listing, where):
    """{file name: Markdown text} of every generated page."""
    by_family = {}
    for o in listing["optimizers"]:
        by_family.setdefault(o["family"], []).append(o)
    families = list(FAMILIES)
    known = {f for f, _, _ in FAMILIES}
    for f in by_family:
        if f not in known:
            families.append((f, f"Optimizers: {f}", "Optimizers of the family " + code(f) + "."))
    out = {"cli.md": cli_page(listing, where),
           "objective.md": objective_page(listing, where),
           "record.md": record_page(listing, where)}
    for family, title, intro in families:
        out[family_slug(family) + ".md"] = family_page(title, intro, by_family.get(family, []), where)
    toc = ["cli", "objective", "record"] + [family_slug(f) for f, _, _ in families]
    out["index.md"] = "\n".join([
        "# Reference\n", note(where),
        "Generated from the listing the `droptort` executable prints: the command line, the "
        "objective's settings, the evaluation record and, family by family, every optimizer with "
        "its settings.\n",
        "```{toctree}\n:maxdepth: 2\n\n" + "\n".join(toc) + "\n```\n"])
    return out


def write(out_dir, texts):
    os.makedirs(out_dir, exist_ok=True)
    for name in os.listdir(out_dir):  # the folder is generated whole: no page of an old listing stays
        if name.endswith(".md") and name not in texts:
            os.remove(os.path.join(out_dir, name))
    for name, text in texts.items():
        path = os.path.join(out_dir, name)
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="the listing as a file (default: run $DROPTORT_EXE reference --json)")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference"))
    args = ap.parse_args(argv)
    try:
        listing, where = load_listing(args.json, os.environ.get("DROPTORT_EXE"))
    except (ListingError, OSError) as e:
        print(f"generate_reference: {e}", file=sys.stderr)
        return 2
    texts = pages(listing, where)
    write(args.out, texts)
    print(f"generate_reference: {len(texts)} pages from {where} into {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
