"""The documentation's hand-written pages against the executable: every `droptort` command line
in README.md, CHANGELOG.md and docs/*.md (code blocks and inline code) uses only commands and
flags that `droptort reference --json` lists, and every optimizer it names (after --optimizer,
as a config's "optimizer" or a comparison entry's "name", or written nlopt:NAME / pagmo:name) is
registered. The generated reference pages are checked by test_docs_reference.py."""
import glob
import json
import os
import re
import subprocess

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
GLOBAL = {"--threads": True, "--quiet": False, "--version": False, "--help": False}  # flag: takes a value
SHELL_END = {"&&", "||", "|", ";", ">", ">>", "2>", "2>&1", "&", "#"}


def pages():
    names = [os.path.join(ROOT, "README.md"), os.path.join(ROOT, "CHANGELOG.md")]
    names += sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))
    return {os.path.relpath(n, ROOT): open(n).read() for n in names}


def command_lines(text):
    """(line number, command line) of every droptort command in fenced shell/text blocks and in
    inline code; continuation lines (a trailing backslash) are joined."""
    out = []
    fence = None
    lines = text.split("\n")
    rest = []  # the text outside fenced blocks, line by line (blank inside them)
    i = 0
    while i < len(lines):
        line = lines[i]
        m = re.match(r"^\s*(```+|~~~+)\s*\{?([\w-]*)", line)
        if fence is None and m:
            fence = (m.group(1), m.group(2))
            rest.append("")
            i += 1
            continue
        if fence is not None:
            if line.strip().startswith(fence[0]) and line.strip().strip("`~") == "":
                fence = None
            elif fence[1] not in ("python", "json", "cmake", "cpp", "eval-rst", "toctree", "note", "doxygenclass",
                                  "doxygenstruct", "doxygenfunction", "doxygenfile", "doxygenenum", "math"):
                start = i
                while line.endswith("\\") and i + 1 < len(lines):
                    i += 1
                    line = line[:-1] + " " + lines[i]
                out.append((start + 1, line))
            rest.append("")
            i += 1
            continue
        rest.append(line)
        i += 1
    joined = "\n".join(rest)
    for m in re.finditer(r"(?<!`)`([^`]+)`(?!`)", joined):
        code = " ".join(m.group(1).split())
        if re.match(r"^(\S*/)?droptort\s", code):
            out.append((joined.count("\n", 0, m.start()) + 1, code))
    return out


def invocations(line):
    """Each droptort invocation of a shell line: (its tokens after `droptort`), skipping output
    such as `droptort: error: ...` and Python such as `import droptort`."""
    tokens = line.replace("$ ", " ", 1).split() if line.lstrip().startswith("$ ") else line.split()
    for k, t in enumerate(tokens):  # a shell comment is not a command
        if t.startswith("#"):
            tokens = tokens[:k]
            break
    for k, t in enumerate(tokens):
        if re.fullmatch(r"(\S*/)?droptort", t) and k + 1 < len(tokens):
            if k > 0 and tokens[k - 1] in ("import", "from", "install", "-m"):
                continue
            args = []
            for a in tokens[k + 1:]:
                if a in SHELL_END or a.startswith("#"):
                    break
                args.append(a)
            yield args


def check_invocation(args, listing, names):
    """The problems of one invocation (empty: it is valid)."""
    commands = {c["name"]: {o["flag"] for o in c["options"]} for c in listing["commands"]}
    problems, k, command = [], 0, None
    while k < len(args):
        a = args[k]
        flag = a.split("=", 1)[0]
        if flag in GLOBAL:
            k += 2 if GLOBAL[flag] and "=" not in a else 1
            continue
        if command is None:
            if a.startswith("-"):
                problems.append(f"unknown global flag {flag}")
            elif re.fullmatch(r"[a-z]+", a):
                if a not in commands:
                    problems.append(f"unknown command {a}")
                    return problems
                command = a
            else:
                return problems  # not a command line (a version line, output)
        elif a.startswith("--"):
            if flag not in commands[command]:
                problems.append(f"{command}: unknown flag {flag}")
            elif flag == "--optimizer" and k + 1 < len(args):
                name = args[k + 1].strip("'\"")
                if not any(ch in name for ch in "<>$[]") and not name.isupper() and name not in names:
                    problems.append(f"unknown optimizer {name}")
        elif command == "optimizers" and not a.isupper() and "<" not in a and a not in names:
            problems.append(f"optimizers: unknown optimizer {a}")
        k += 1
    return problems


def mentioned_optimizers(text):
    """{(line number, name)} of every optimizer a page names: a config's "optimizer", a comparison
    entry's "name" when it looks like an optimizer's (family:NAME or hyphenated words), and every
    nlopt:NAME or pagmo:name written anywhere."""
    out = set()
    for m in re.finditer(r'"optimizer":\s*"([^"]+)"', text):
        out.add((text.count("\n", 0, m.start()) + 1, m.group(1)))
    for m in re.finditer(r'"name":\s*"([^"]+)"', text):
        if re.fullmatch(r"[a-z]+:\w+|[a-z]+(-[a-z]+)+", m.group(1)):
            out.add((text.count("\n", 0, m.start()) + 1, m.group(1)))
    for m in re.finditer(r"(?<![\w:])((?:nlopt|pagmo):[A-Za-z0-9_]+)(?![\w<])", text):
        out.add((text.count("\n", 0, m.start()) + 1, m.group(1)))
    return sorted(out)


@pytest.fixture(scope="module")
def listing():
    from conftest import EXE
    if not os.access(EXE, os.X_OK):
        pytest.skip(f"no executable {EXE}")
    p = subprocess.run([EXE, "reference", "--json"], capture_output=True, text=True)
    if p.returncode != 0:
        pytest.skip("this droptort does not print `reference --json`")
    return json.loads(p.stdout)


def problems_of(texts, listing):
    names = {o["name"] for o in listing["optimizers"]}
    found, count = [], 0
    for page, text in texts.items():
        for line_no, line in command_lines(text):
            for args in invocations(line):
                count += 1
                found += [f"{page}:{line_no}: {p} in: droptort {' '.join(args)}"
                          for p in check_invocation(args, listing, names)]
        for line_no, name in mentioned_optimizers(text):
            if name not in names:
                found.append(f"{page}:{line_no}: unknown optimizer {name}")
    return found, count


def test_every_command_line_in_the_pages_uses_commands_flags_and_optimizers_that_exist(listing):
    found, count = problems_of(pages(), listing)
    assert count > 50  # the pages do show command lines, and the parser sees them
    assert found == []


def test_the_check_catches_a_wrong_flag_command_or_optimizer(listing):
    page = "\n".join([
        "```sh",
        "droptort search --medium m.json --evaluation 300 --out s1   # a typo",
        "droptort --threads 2 serch --out s1",
        "droptort search --optimizer ramp-serch",
        "build/release/experiments/droptort optimizers pagmo:cmaes-x",
        "```",
        "Inline: `droptort simulate --medium best.json --replayy`, a config",
        '`{"optimizer": "nlopt:LN_COBYLAX"}` and the good `droptort sweep --config c.json --out o`.',
        "```text",
        "droptort: error: --seed: differs (output, not a command)",
        "droptort 0.1.0 (abc)",
        "```",
    ])
    found, count = problems_of({"page.md": page}, listing)
    assert count == 7
    assert [f.split(": ", 1)[1].split(" in: ")[0] for f in found] == [
        "search: unknown flag --evaluation", "unknown command serch", "unknown optimizer ramp-serch",
        "optimizers: unknown optimizer pagmo:cmaes-x", "simulate: unknown flag --replayy",
        "unknown optimizer nlopt:LN_COBYLAX"]
