"""A reader of IOHprofiler data written from the format's documentation, IOHanalyzer's
"Supported Data Format" page (inst/shiny-server/markdown/dataformat.md,
https://rdrr.io/cran/IOHanalyzer/f/inst/shiny-server/markdown/dataformat.md), checking every rule
it states, independently of droptort's writer (experiments/output/ioh_output.cpp)."""
import csv
import glob
import io
import os
import re

SEPARATION = re.compile(r'^"function evaluation"( "[^"]*")+$')


def _header(line):
    # First line: (name, value) pairs separated by commas; funcId, DIM and algId mandatory
    # (case-sensitive). Values may be quoted. IOHanalyzer reads it with read.csv.
    fields = next(csv.reader(io.StringIO(line), skipinitialspace=True))
    out = {}
    for f in fields:
        name, sep, value = f.partition("=")
        assert sep, f"header field without '=': {f!r}"
        value = value.strip().strip("\"'")
        out[name.strip()] = value
    for mandatory in ("funcId", "DIM", "algId"):
        assert mandatory in out, f"header lacks {mandatory}: {line}"
    return out


def read_dat(path):
    """Runs of a raw-data file: lists of rows (evaluation, *values) per separation block."""
    with open(path) as f:
        lines = f.read().splitlines()
    assert lines and SEPARATION.match(lines[0]), f"{path} must start with a separation line"
    columns = None
    runs = []
    for line in lines:
        if line.startswith('"'):
            assert SEPARATION.match(line), line  # double quotes kept, a single space between
            cols = re.findall(r'"([^"]*)"', line)
            assert cols[0] == "function evaluation" and "best-so-far f(x)" in cols
            columns = cols
            runs.append([])
            continue
        parts = line.split(" ")
        assert "\t" not in line and len(parts) == len(columns), f"incomplete record {line!r} in {path}"
        row = {"function evaluation": int(parts[0])}
        for name, v in zip(columns[1:], parts[1:]):
            row[name] = float(v)
        runs[-1].append(row)
    return runs


def read_folder(root):
    """Every .info file under root (IOHanalyzer scans recursively) with its blocks and data."""
    infos = sorted(glob.glob(os.path.join(root, "**", "*.info"), recursive=True))
    blocks = []
    for path in infos:
        assert re.match(r"IOHprofiler_f\d+_i\d+\.info$", os.path.basename(path)), path
        with open(path) as f:
            lines = f.read().splitlines()
        assert len(lines) % 3 == 0, f"{path}: blocks of three lines"
        for i in range(0, len(lines), 3):
            head = _header(lines[i])
            assert lines[i + 1].startswith("%"), "the second line starts with a single %"
            record = [s.strip() for s in lines[i + 2].split(",")]
            datafile = os.path.join(os.path.dirname(path), record[0])
            assert os.path.exists(datafile), datafile
            assert re.search(r"IOHprofiler_f%s_DIM%s(_i\d+)?\.dat$" % (head["funcId"], head["DIM"]), record[0])
            runs_meta = []
            for entry in record[1:]:
                m = re.match(r"^(\d+):(\d+)\|(\S+)$", entry)  # instance:running time|best-so-far f(x)
                assert m, f"bad run entry {entry!r}"
                runs_meta.append((int(m.group(1)), int(m.group(2)), float(m.group(3))))
            data = read_dat(datafile)
            assert len(data) == len(runs_meta), "one data block per run listed"
            for (inst, rt, final), rows in zip(runs_meta, data):
                assert rows, "a block has records"
                assert rows[-1]["function evaluation"] == rt, "a block ends with the last evaluation"
                assert rows[-1]["best-so-far f(x)"] == final
                evals = [r["function evaluation"] for r in rows]
                assert evals == sorted(set(evals))
            blocks.append({"info": path, "header": head, "runs": runs_meta, "data": data})
    return blocks
