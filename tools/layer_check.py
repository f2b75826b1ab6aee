#!/usr/bin/python3
"""The house's rules, checked on the built objects and the sources (issue 19):

  1. no call circle among the source files: file A calls file B when A's object file uses a
     symbol that B's defines (nm); the graph of those calls must have no cycle (Tarjan);
  2. no include circle among the headers (the #include "tumble/..." lines);
  3. layers only call and include downwards (nm's symbols, and every #include "tumble/..." of
     include/ and src/), in a strict order:
     sys < model < contact < engine < io < analysis < run < cli
     (io writes what it is given through a schema, io/schema.h, and knows nothing of the
     measurements; analysis measures and reads records through io), so that a kernel of the
     engine never reaches up into the output or the CLI.

usage: layer_check.py BUILD_DIR [SOURCE_DIR]   (exit 1 with every violation printed)
"""
import os
import re
import subprocess
import sys

RANK = {"sys": 0, "model": 1, "contact": 2, "engine": 3, "io": 4, "analysis": 5, "run": 6,
        "cli": 7}


def objects(build, src):
    """The object files of src/'s current sources (a stale object of a moved file is skipped)."""
    out = []
    for root, _, files in os.walk(build):
        for f in files:
            rel_root = "/" + os.path.relpath(root, build) + "/"
            if f.endswith(".c.o") and "CMakeFiles" in rel_root and "/tests/" not in rel_root:
                p = os.path.join(root, f)
                # the path inside the build tree: the source tree itself may sit under a /src/
                m = re.search(r"^.*(?:^|/)src/(.+)\.c\.o$", os.path.relpath(p, build))
                if m and os.path.exists(os.path.join(src, "src", m.group(1) + ".c")):
                    out.append((m.group(1), p))
    return out


def symbols(path):
    txt = subprocess.run(["nm", path], capture_output=True, text=True, check=True).stdout
    defined, used = set(), set()
    for line in txt.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] in "TDBR":
            defined.add(parts[2])
        elif len(parts) == 2 and parts[0] == "U":
            used.add(parts[1])
    return defined, used


def cycles(graph):
    """Strongly connected components with more than one node (Tarjan, iterative enough)."""
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = [0]
    sys.setrecursionlimit(10000)

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    src = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), "..")
    objs = objects(build, src)
    if not objs:
        sys.exit(f"layer_check: no object files of src/ under {build}")
    owner, uses = {}, {}
    for name, p in objs:
        d, u = symbols(p)
        for s in d:
            owner.setdefault(s, name)
        uses[name] = u
    calls = {n: {owner[s] for s in u if s in owner and owner[s] != n} for n, u in uses.items()}
    bad = []
    for comp in cycles(calls):
        bad.append("call circle among " + ", ".join(f"src/{c}.c" for c in comp))
    for a, bs in sorted(calls.items()):
        la = a.split("/")[0]
        for b in sorted(bs):
            lb = b.split("/")[0]
            if la in RANK and lb in RANK and RANK[lb] > RANK[la]:
                bad.append(f"src/{a}.c ({la}) calls up into src/{b}.c ({lb})")
    inc = {}
    root = os.path.join(src, "include", "tumble")
    for dp, _, files in os.walk(root):
        for f in files:
            if f.endswith(".h"):
                p = os.path.join(dp, f)
                rel = os.path.relpath(p, root)
                inc[rel] = set(re.findall(r'#include "tumble/([^"]+)"', open(p).read()))
    for comp in cycles(inc):
        bad.append("include circle among " + ", ".join(comp))
    # includes go downwards too: a header or a source of layer A names no header of a layer above
    srcs = {}
    for dp, _, files in os.walk(os.path.join(src, "src")):
        for f in files:
            if f.endswith((".c", ".inc", ".h")):
                p = os.path.join(dp, f)
                srcs["src/" + os.path.relpath(p, os.path.join(src, "src"))] = set(
                    re.findall(r'#include "tumble/([^"]+)"', open(p).read()))
    for who, names in sorted(list(inc.items()) + list(srcs.items())):
        la = who.split("/")[1] if who.startswith("src/") else who.split("/")[0]
        for h in sorted(names):
            lb = h.split("/")[0]
            if la in RANK and lb in RANK and RANK[lb] > RANK[la]:
                shown = who if who.startswith("src/") else "include/tumble/" + who
                bad.append(f"{shown} ({la}) includes tumble/{h} ({lb}), a layer above")
    edges = sum(len(v) for v in calls.values())
    print(f"layer_check: {len(objs)} source files, {edges} file-to-file calls, {len(inc)} headers")
    for b in bad:
        print("  " + b)
    if bad:
        sys.exit(1)
    print("layer_check: no call or include circle; every layer calls only the layers below it")


if __name__ == "__main__":
    main()
