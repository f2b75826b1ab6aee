#!/usr/bin/python3
"""Issue 18: which ingredient makes the L = 60 d_S pulse band. For each set of records (one
ingredient, its realisations) the band criterion fixed before the runs:

  ratio   growth of the small grains' profile variance over rotations A..B (default 10..50)
          against the growth of their MSD about the pulse's own mean over the same rotations,
          dvar / dMSD_c; free diffusion of the pulse (the grains spreading as the profile does)
          gives about 1, the shipped scene 0.1-0.3
  plates  c near the plates (3 slices at each end) / c in the middle half (|x| < L/4), averaged
          over rotations B-5..B; a uniform drum gives 1, a band << 1
  D_c     slope of MSD_c = MSD - <x - x0>^2 over A..B (2 D t): how fast the grains move

each pooled over the realisations with its 95 % t interval and degrees of freedom (n - 1), the
runs x rotations and the core-hours (record_wall_s, or the .log's summary). Writes a markdown
table and a figure of the profile variance against rotations for every set (its realisations'
mean, the shipped scene beside).

usage: band_report.py --set NAME=FILE[,FILE...] [--set ...] [--window A:B] [--md OUT.md]
                      [--png OUT.png] [--json OUT.json]
"""
import argparse
import json
import math
import os
import re
import sys

import numpy as np

try:
    import h5py
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover
    sys.exit(f"band_report.py: {e} (Debian: apt-get install python3-matplotlib python3-h5py)")

T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262,
        10: 2.228, 15: 2.131, 20: 2.086, 30: 2.042}


def t975(dof):
    if dof in T975:
        return T975[dof]
    keys = sorted(T975)
    for a, b in zip(keys, keys[1:]):
        if a < dof < b:  # linear in 1/dof between table entries
            wa, wb = 1 / a, 1 / b
            return T975[a] + (T975[b] - T975[a]) * (1 / dof - wa) / (wb - wa)
    return 1.96


def open_h5(path):
    try:
        return h5py.File(path, "r", swmr=True)
    except (OSError, ValueError):
        return h5py.File(path, "r")


def wall_seconds(path, f):
    w = f.attrs.get("record_wall_s")
    if w is not None:
        return float(w)
    log = os.path.splitext(path)[0] + ".log"
    if os.path.exists(log):
        m = re.findall(r"summary: \d+ steps, .* in ([0-9.]+) s", open(log, errors="replace").read())
        if m:
            return sum(float(x) for x in m)
    return math.nan


def measure(path, a, b):
    with open_h5(path) as f:
        rot = f["series/rotations"][:]
        n = len(rot)
        msd = f["series/msd"][:n, 0]
        mdx = f["series/mean_dx"][:n, 0] if "series/mean_dx" in f else np.zeros(n)
        t = f["series/time"][:n]
        x = f["profiles/centers"][:]
        c = f["profiles/small"][:n].astype(float)
        L = float(x[-1] - x[0] + (x[1] - x[0]))
        wall = wall_seconds(path, f)
    n = min(len(rot), len(c))
    rot, msd, mdx, t, c = rot[:n], msd[:n], mdx[:n], t[:n], c[:n]
    w = c / np.maximum(c.sum(axis=1, keepdims=True), 1)
    mu = (w * x).sum(axis=1)
    var = (w * (x - mu[:, None]) ** 2).sum(axis=1)
    msdc = msd - mdx ** 2
    if rot[-1] < b - 0.05:
        return dict(path=path, rot=rot, var=var, rotations=float(rot[-1]), wall=wall,
                    short=True)

    def around(y, r):  # mean over +-0.5 rotation
        k = np.abs(rot - r) <= 0.5
        return float(np.mean(y[k]))

    dv = around(var, b) - around(var, a)
    dm = around(msdc, b) - around(msdc, a)
    k = (rot >= a) & (rot <= b)
    D = 0.5 * np.polyfit(t[k], msdc[k], 1)[0]
    late = (rot >= b - 5) & (rot <= b)
    prof = c[late].mean(axis=0)
    mid = prof[np.abs(x) < 0.25 * L].mean()
    ends = np.concatenate([prof[:3], prof[-3:]]).mean()
    return dict(path=path, rot=rot, var=var, ratio=dv / dm if dm > 0 else math.nan,
                plates=ends / mid if mid > 0 else math.nan, D_c=D, rotations=float(rot[-1]),
                wall=wall, short=False)


def pool(v):
    v = np.array([x for x in v if np.isfinite(x)], dtype=float)
    n = len(v)
    if n == 0:
        return dict(mean=math.nan, se=math.nan, n=0, dof=0, lo=math.nan, hi=math.nan)
    m = float(v.mean())
    if n < 2:
        return dict(mean=m, se=math.nan, n=1, dof=0, lo=math.nan, hi=math.nan)
    se = float(v.std(ddof=1) / math.sqrt(n))
    t = t975(n - 1)
    return dict(mean=m, se=se, n=n, dof=n - 1, lo=m - t * se, hi=m + t * se)


def fmt(p, digits=3, scale=1.0):
    if not np.isfinite(p["mean"]):
        return "not measured"
    m = p["mean"] * scale
    if p["n"] < 2:
        return f"{m:.{digits}g} (1 run: no interval)"
    return (f"{m:.{digits}g} ± {p['se'] * scale:.2g} [{p['lo'] * scale:.{digits}g}, "
            f"{p['hi'] * scale:.{digits}g}] (n = {p['n']}, {p['dof']} dof)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--set", action="append", required=True, help="NAME=FILE[,FILE...]")
    ap.add_argument("--window", default="10:50")
    ap.add_argument("--md")
    ap.add_argument("--png")
    ap.add_argument("--json")
    o = ap.parse_args()
    a, b = (float(s) for s in o.window.split(":"))
    sets = []
    for s in o.set:
        name, files = s.split("=", 1)
        runs = [measure(p, a, b) for p in files.split(",") if p]
        full = [r for r in runs if not r["short"]]
        sets.append(dict(name=name, runs=runs,
                         ratio=pool([r["ratio"] for r in full]),
                         plates=pool([r["plates"] for r in full]),
                         D_c=pool([r["D_c"] for r in full]),
                         n=len(runs), short=len(runs) - len(full),
                         rotations=[r["rotations"] for r in runs],
                         core_h=float(np.nansum([r["wall"] for r in runs]) / 3600)))
    lines = [f"| ingredient | Δvar/ΔMSD_c, rotations {a:g}–{b:g} | c plates / c middle, "
             f"rotations {b - 5:g}–{b:g} | D_c (10⁻⁵ m²/s) | runs × rotations | core-hours |",
             "|---|---|---|---|---|---|"]
    for s in sets:
        rots = ", ".join(f"{r:.0f}" for r in s["rotations"])
        note = f" ({s['short']} short of {b:g})" if s["short"] else ""
        lines.append(f"| {s['name']} | {fmt(s['ratio'])} | {fmt(s['plates'])} | "
                     f"{fmt(s['D_c'], 3, 1e5)} | {s['n']} × ({rots}){note} | {s['core_h']:.2f} |")
    lines.append("")
    lines.append("± : standard error between realisations; [ ]: the 95 % interval from Student's t "
                 "for the degrees of freedom given. Free diffusion of the pulse gives a ratio of "
                 "about 1 and plates/middle → 1; a band gives both well below.")
    text = "\n".join(lines)
    print(text)
    if o.md:
        with open(o.md, "w") as fh:
            fh.write(text + "\n")
    if o.json:
        with open(o.json, "w") as fh:
            json.dump([{k: v for k, v in s.items() if k != "runs"} | {
                "files": [r["path"] for r in s["runs"]]} for s in sets], fh, indent=1)
    if o.png:
        fig, ax = plt.subplots(figsize=(7, 4.2))
        for s, col in zip(sets, plt.cm.tab10(np.arange(len(sets)) % 10)):
            n = min(len(r["rot"]) for r in s["runs"])
            rot = s["runs"][0]["rot"][:n]
            v = np.mean([r["var"][:n] for r in s["runs"]], axis=0) / 0.005 ** 2
            ax.plot(rot, v, color=col, lw=1.6 if s is sets[0] else 1.1,
                    label=f"{s['name']} ({s['n']} runs)")
            for r in s["runs"]:
                ax.plot(r["rot"], r["var"] / 0.005 ** 2, color=col, lw=0.4, alpha=0.5)
        ax.axvspan(a, b, color="grey", alpha=0.08, label=f"criterion window {a:g}-{b:g}")
        ax.set_xlabel("rotations")
        ax.set_ylabel("profile variance of the small grains (d_S²)")
        ax.set_title("pulse-L60: the pulse's spreading, one change at a time (thin: each run)",
                     fontsize=9)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(o.png, dpi=100)
        print(f"figure: {o.png}")


if __name__ == "__main__":
    main()
