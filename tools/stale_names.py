#!/usr/bin/python3
"""Mentions of source files that no longer exist: every name like `measure.c`, `engine/state.c`
or `scripts/foo.py` in the code's comments (src/, include/, tests/, scripts/, tools/, bench/) and
in the documents that describe the code as it is (README.md, docs/*.md but the history pages:
docs/history.md, docs/results-history.md, CHANGELOG.md), checked against the files in the tree
(by path where one is given, else by file name anywhere). Exit 1 with each stale mention.

usage: tools/stale_names.py [ROOT]"""
import os
import re
import sys

EXT = r"(?:c|h|inc|py|sh|md|ini|cmake)"
NAME = re.compile(r"(?<![\w./$<{-])((?:\w[\w-]*/)*\w[\w-]*\." + EXT + r")(?![\w/(])")
HISTORY = {"docs/history.md", "docs/results-history.md", "CHANGELOG.md"}
CODE_DIRS = ("src", "include", "tests", "scripts", "tools", "bench", ".ci")
# names that are not files of this tree: other codes' files, generated or user files, examples
ALLOW = {"granular_model.cpp", "mydrum.ini", "profile.ini", "my.ini", "mix.ini", "run.sh", "job.sh",
         "fuzz.ini", "s/analyze_plots.py", "s/scripts/analyze_plots.py",
         # this file's own examples
         "measure.c", "engine/state.c", "scripts/foo.py"}


def tree_files(root):
    out = set()
    for d, subs, files in os.walk(root):
        subs[:] = [s for s in subs if not s.startswith(".") and not s.startswith("build")
                   and s != "__pycache__"]
        for f in files:
            out.add(os.path.relpath(os.path.join(d, f), root))
    return out


def scanned(root):
    for d in CODE_DIRS:
        for base, subs, files in os.walk(os.path.join(root, d)):
            subs[:] = [s for s in subs if s != "__pycache__"]
            for f in files:
                if re.search(r"\.(c|h|inc|py|sh|txt)$", f) or f == "run":
                    yield os.path.relpath(os.path.join(base, f), root)
    yield "README.md"
    for f in sorted(os.listdir(os.path.join(root, "docs"))):
        p = "docs/" + f
        if f.endswith(".md") and p not in HISTORY:
            yield p


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    files = tree_files(root)
    names = {os.path.basename(f) for f in files}
    suffixes = set()
    for f in files:
        parts = f.split("/")
        for k in range(len(parts)):
            suffixes.add("/".join(parts[k:]))
    bad = []
    for rel in scanned(root):
        try:
            text = open(os.path.join(root, rel), encoding="utf-8").read()
        except (UnicodeDecodeError, FileNotFoundError):
            continue
        for ln, line in enumerate(text.splitlines(), 1):
            for m in NAME.finditer(line):
                n = m.group(1)
                stem = os.path.basename(n).split(".")[0]
                if (n in ALLOW or re.match(r"^\d", n) or len(stem) <= 2 or stem == "self"
                        or any(re.search(r"[A-Z]{3,}", part) for part in n.split("/"))):
                    continue  # placeholders (OUT.md, PROFILE.ini), variables (r.c, a.md)
                ok = n in suffixes if "/" in n else n in names
                if not ok:
                    bad.append(f"{rel}:{ln}: {n}")
    for b in bad:
        print(b)
    print(f"stale_names: {len(bad)} mention(s) of files not in the tree" if bad else
          "stale_names: every file the code and the current documents name exists")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
