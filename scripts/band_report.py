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

Issue 29 adds each set's fill (the bed segment over the drum's section, averaged over A..B) and
its end plates (turning or at rest, their friction) read from the records' profiles; --map draws the
criterion against the fill, one marker per plate condition; --profile-png draws c(x) at rotations
P-5..P (--profile-at P, default 150: the paper's Fig. 6) of every set whose runs reach P.

usage: band_report.py --set NAME=FILE[,FILE...] [--set ...] [--window A:B] [--md OUT.md]
                      [--png OUT.png] [--json OUT.json] [--map OUT.png]
                      [--profile-at P] [--profile-png OUT.png]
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


def profile_key(f, key, default=""):
    """A key of the record's profile (the attribute 'profile', as tumble wrote it)."""
    text = f.attrs.get("profile", b"")
    text = text.decode() if isinstance(text, bytes) else str(text)
    for line in text.splitlines():
        k, _, val = line.partition("=")
        if k.strip() == key:
            return val.split(";")[0].strip()
    return default


class _Attrs:
    """The attributes profile_key reads, kept after the file is closed."""
    def __init__(self, f):
        self.attrs = {"profile": f.attrs.get("profile", b"")}


def plates_of(f):
    """'turning, mu 0.3' and the like: the end plates of this record's scene."""
    mode = profile_key(f, "plates", "turning")
    mu = float(profile_key(f, "plate_mu", "-1") or -1)
    if mu < 0:
        mu = float(profile_key(f, "mu", "0.3") or 0.3)
    return mode, mu


def measure(path, a, b, p_at=150.0):
    with open_h5(path) as f:
        plates = plates_of(f)
        f_attrs = _Attrs(f)
        fill_all = f["series/fill_area"][:]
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
    fill_all = fill_all[:n]
    kf = (rot >= a) & (rot <= b)
    fill = float(fill_all[kf].mean()) if kf.any() else float(fill_all[rot >= 1].mean())
    at = (rot >= p_at - 5) & (rot <= p_at + 1e-6)
    prof_at = c[at].mean(axis=0) if rot[-1] >= p_at - 0.05 and at.any() else None
    L0 = float(x[-1] - x[0] + (x[1] - x[0]))
    at_p = dict(plate_ratio_at=math.nan, middle_share_at=math.nan, msd_over_inf_at=math.nan,
                msd_growth_25=math.nan)
    if prof_at is not None and prof_at.sum() > 0:
        mid0 = prof_at[np.abs(x) < 0.25 * L0].mean()
        ends0 = np.concatenate([prof_at[:3], prof_at[-3:]]).mean()
        # the MSD's limit for grains spread uniformly from a uniform slab of length l over the
        # drum's free length L - d_S: ((L - d_S)^2 + l^2) / 12; and its growth over the 25
        # rotations before P (saturated: a few per cent)
        l_p = float(profile_key(f_attrs, "pulse_length", "0.125") or 0.125)
        d_s = float(profile_key(f_attrs, "d_small", "0.005") or 0.005)
        inf = ((L0 - d_s) ** 2 + l_p ** 2) / 12
        before = (rot >= p_at - 30) & (rot <= p_at - 25)
        m_at = float(msd[at].mean())
        at_p = dict(plate_ratio_at=ends0 / mid0 if mid0 > 0 else math.nan,
                    middle_share_at=float(prof_at[np.abs(x) < 0.25 * L0].sum() / prof_at.sum()),
                    msd_over_inf_at=m_at / inf,
                    msd_growth_25=m_at / float(msd[before].mean()) - 1 if before.any()
                    else math.nan)
    w = c / np.maximum(c.sum(axis=1, keepdims=True), 1)
    mu = (w * x).sum(axis=1)
    var = (w * (x - mu[:, None]) ** 2).sum(axis=1)
    msdc = msd - mdx ** 2
    if rot[-1] < b - 0.05:
        return dict(path=path, rot=rot, var=var, rotations=float(rot[-1]), wall=wall,
                    short=True, fill=fill, plates=plates, x=x, prof_at=prof_at, **at_p)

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
                plate_ratio=ends / mid if mid > 0 else math.nan, D_c=D, rotations=float(rot[-1]),
                wall=wall, short=False, fill=fill, plates=plates, x=x, prof_at=prof_at, **at_p)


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
    ap.add_argument("--map", help="the criterion against the fill and the plates (PNG)")
    ap.add_argument("--profile-at", type=float, default=150.0)
    ap.add_argument("--profile-png")
    o = ap.parse_args()
    a, b = (float(s) for s in o.window.split(":"))
    sets = []
    for s in o.set:
        name, files = s.split("=", 1)
        runs = [measure(p, a, b, o.profile_at) for p in files.split(",") if p]
        full = [r for r in runs if not r["short"]]
        pl = sorted({r["plates"] for r in runs})
        sets.append(dict(name=name, runs=runs,
                         ratio=pool([r["ratio"] for r in full]),
                         plates=pool([r["plate_ratio"] for r in full]),
                         fill=pool([r["fill"] for r in runs]),
                         plate_ratio_at=pool([r["plate_ratio_at"] for r in runs]),
                         middle_share_at=pool([r["middle_share_at"] for r in runs]),
                         msd_over_inf_at=pool([r["msd_over_inf_at"] for r in runs]),
                         msd_growth_25=pool([r["msd_growth_25"] for r in runs]),
                         profile_at=o.profile_at,
                         plate_mode=pl[0][0] if len(pl) == 1 else "mixed",
                         plate_mu=pl[0][1] if len(pl) == 1 else math.nan,
                         D_c=pool([r["D_c"] for r in full]),
                         n=len(runs), short=len(runs) - len(full),
                         rotations=[r["rotations"] for r in runs],
                         core_h=float(np.nansum([r["wall"] for r in runs]) / 3600)))
    lines = [f"| ingredient | fill | plates | Δvar/ΔMSD_c, rotations {a:g}–{b:g} | c plates / c "
             f"middle, rotations {b - 5:g}–{b:g} | D_c (10⁻⁵ m²/s) | runs × rotations | "
             "core-hours |",
             "|---|---|---|---|---|---|---|---|"]
    for s in sets:
        rots = ", ".join(f"{r:.0f}" for r in s["rotations"])
        note = f" ({s['short']} short of {b:g})" if s["short"] else ""
        lines.append(f"| {s['name']} | {100 * s['fill']['mean']:.1f} % | {s['plate_mode']}, "
                     f"mu {s['plate_mu']:g} | {fmt(s['ratio'])} | {fmt(s['plates'])} | "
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
                "files": [r["path"] for r in s["runs"]],
                "per_run": [{k: r.get(k) for k in ("ratio", "plate_ratio", "D_c", "fill",
                                                    "rotations", "plate_ratio_at",
                                                    "middle_share_at", "msd_over_inf_at",
                                                    "msd_growth_25")} for r in s["runs"]]}
                for s in sets], fh, indent=1)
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
    if o.map:
        draw_map(sets, a, b, o.map)
    if o.profile_png:
        draw_profiles(sets, o.profile_at, o.profile_png)


def plate_label(mode, mu):
    if mode == "fixed":
        return f"plates at rest, mu {mu:g}"
    return f"plates turning, mu {mu:g}" if mu > 0 else "plates turning, frictionless"


def draw_map(sets, a, b, path):
    """The band criterion (left) and the plates' concentration (right) against the fill, one
    marker per plate condition: each set's mean with its 95 % t interval (a lone run: its value),
    its runs as small dots."""
    marks = {}
    styles = ["o", "s", "^", "D", "v", "P", "X", "*"]
    fig, axs = plt.subplots(1, 2, figsize=(10, 4.2))
    for s in sets:
        key = (s["plate_mode"], s["plate_mu"])
        if key not in marks:
            marks[key] = (styles[len(marks) % len(styles)], plt.cm.tab10(len(marks) % 10))
        m, col = marks[key]
        fx = 100 * s["fill"]["mean"]
        for ax, q, rk in ((axs[0], s["ratio"], "ratio"), (axs[1], s["plates"], "plate_ratio")):
            if not np.isfinite(q["mean"]):
                continue
            err = None
            if q["n"] >= 2:
                err = [[q["mean"] - q["lo"]], [q["hi"] - q["mean"]]]
            ax.errorbar([fx], [q["mean"]], yerr=err, fmt=m, color=col, ms=7, capsize=3,
                        mfc=col if q["n"] >= 2 else "white")
            ax.plot([100 * r["fill"] for r in s["runs"] if not r["short"]],
                    [r[rk] for r in s["runs"] if not r["short"]], ".", color=col, ms=3)
            ax.annotate(s["name"], (fx, q["mean"]), fontsize=6, xytext=(4, 3),
                        textcoords="offset points")
    for key, (m, col) in marks.items():
        axs[1].plot([], [], m, color=col, label=plate_label(*key))
    for ax in axs:
        ax.axhline(1.0, color="grey", lw=0.8, ls="--")
        ax.set_xlabel("fill after compaction (% of the drum's section)")
        ax.set_ylim(bottom=0)
    axs[0].set_ylabel(f"Δvar / ΔMSD_c over rotations {a:g}–{b:g}")
    axs[0].set_title("band criterion: 1 = the pulse spreads as its grains move", fontsize=9)
    axs[1].set_ylabel(f"c near the plates / c in the middle, rotations {b - 5:g}–{b:g}")
    axs[1].set_title("small grains at the plates: 1 = uniform, ≪ 1 = a band", fontsize=9)
    axs[1].legend(fontsize=7, loc="upper right")
    fig.suptitle("pulse-L60: filled markers = mean of the realisations with its 95 % t interval; "
                 "open = one run", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"figure: {path}")


def draw_profiles(sets, p_at, path):
    """c(x) of the small grains over rotations p_at-5..p_at, normalised by its mean over the drum,
    for each set with runs that reach p_at (the paper's Fig. 6: L = 60 d_S at 150 rotations)."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    drawn = 0
    for s, col in zip(sets, plt.cm.tab10(np.arange(len(sets)) % 10)):
        runs = [r for r in s["runs"] if r["prof_at"] is not None]
        if not runs:
            continue
        x = runs[0]["x"] / 0.005
        cs = [r["prof_at"] / max(r["prof_at"].mean(), 1e-12) for r in runs]
        ax.plot(x, np.mean(cs, axis=0), color=col, lw=1.4,
                label=f"{s['name']} ({len(runs)} run{'s' if len(runs) > 1 else ''}, fill "
                      f"{100 * s['fill']['mean']:.1f} %)")
        drawn += 1
    ax.axhline(1.0, color="grey", lw=0.8, ls="--", label="uniform")
    ax.set_xlabel("x (d_S)")
    ax.set_ylabel("c(x) / mean c of the small grains")
    ax.set_title(f"pulse-L60 at rotations {p_at - 5:g}–{p_at:g}" +
                 (" (the paper's Fig. 6: nearly uniform, a drop at the plates)" if p_at == 150
                  else ""), fontsize=8)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"figure: {path} ({drawn} sets reach rotation {p_at:g})")


if __name__ == "__main__":
    main()
