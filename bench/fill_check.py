#!/usr/bin/python3
"""The filling fraction a scene compacts to: the bed's circular segment (from its centre of mass,
series/fill_area) as a fraction of the drum's cross-section, averaged over rotations [A, B] of a
run, with its range over that window, against a target and a tolerance (issue 29: 37 % +- 1 point).

Each argument is a profile (run here for B rotations on one thread, in a temporary folder; the grid
at rest unless --set scene.seed=K) or an output file / compact record of a run already made (read
as it is; its profile and realisation are printed from its attributes). Exit 1 if any is outside
the tolerance.

usage: bench/fill_check.py [--window 1,2] [--target 0.37] [--tol 0.01] [--tumble build/tumble]
                           [--set section.key=value]... PROFILE.ini | RUN.h5 ...
"""
import argparse
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np


def attr(f, name, default="?"):
    v = f.attrs.get(name, default)
    return v.decode() if isinstance(v, bytes) else str(v)


def fill_of(path, a, b):
    with h5py.File(path, "r", swmr=True) as f:
        rot = f["series/rotations"][:]
        fill = f["series/fill_area"][:]
        m = (rot >= a) & (rot <= b)
        if not m.any():
            raise SystemExit(f"{path}: no sample in rotations [{a:g}, {b:g}] (it ends at "
                             f"{rot[-1]:.2f})")
        prof = attr(f, "profile_path")
        seed = "?"
        if "profile" in f.attrs:
            for line in attr(f, "profile").splitlines():
                if line.strip().startswith("seed"):
                    seed = line.split("=")[1].split(";")[0].strip()
        return fill[m].mean(), fill[m].min(), fill[m].max(), int(m.sum()), prof, seed, rot[-1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--window", default="1,2", help="rotations A,B to average over")
    ap.add_argument("--target", type=float, default=0.37)
    ap.add_argument("--tol", type=float, default=0.01, help="allowed |fill - target|")
    ap.add_argument("--tumble", default="build/tumble")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("items", nargs="+")
    o = ap.parse_args()
    a, b = map(float, o.window.split(","))
    bad = 0
    print(f"| scene | source | samples in rotations {a:g}-{b:g} | fill (mean) | range | "
          f"target | verdict |")
    print("|---|---|---|---|---|---|---|")
    for item in o.items:
        if item.endswith(".ini"):
            tmp = tempfile.mkdtemp(prefix="fill_check.")
            out = os.path.join(tmp, "run.h5")
            cmd = [o.tumble, "run", item, "--rotations", f"{b:g}", "--threads", "1", "-o", out]
            for s in o.set:
                cmd += ["--set", s]
            print(f"# {' '.join(cmd)}", file=sys.stderr)
            r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if r.returncode != 0:
                print(r.stderr[-2000:], file=sys.stderr)
                raise SystemExit(f"{item}: tumble run failed (exit {r.returncode})")
            path, source = out, "run here " + " ".join(["--set " + s for s in o.set] or
                                                       ["(scene.seed from the profile)"])
        else:
            path, source = item, "record"
        mean, lo, hi, n, prof, seed, last = fill_of(path, a, b)
        ok = abs(mean - o.target) <= o.tol and abs(lo - o.target) <= o.tol and \
            abs(hi - o.target) <= o.tol
        bad += not ok
        name = os.path.basename(prof) if prof != "?" else os.path.basename(item)
        print(f"| {name} (seed {seed}) | {source}: {item} (to rotation {last:.1f}) | {n} | "
              f"{100 * mean:.2f} % | {100 * lo:.2f}-{100 * hi:.2f} % | {100 * o.target:.0f} +- "
              f"{100 * o.tol:.0f} | {'within' if ok else 'OUTSIDE'} |")
    print(f"\n{len(o.items) - bad} within, {bad} outside "
          f"(fill = bed segment / drum section, from the centre of mass; docs/output.md)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
