#!/usr/bin/python3
"""tumble's version of each figure of the paper (Taberlet & Richard, Phys. Rev. E, "Diffusion of a
granular pulse in a rotating drum"; numbered in the order of its source's floats: Fig. 3 the
L = 420 d_S profiles at short times, Fig. 4 their collapse by t^1/2 and t^1/3, Fig. 5 the MSD for
L = 60, 150, 420 d_S with the confined-diffusion theory, Fig. 6 the L = 60 d_S profile after 150
rotations, Fig. 7 the L = 420 d_S MSD on linear and log-log axes, Fig. 8 the pulse against the
self-diffusion of small and of large grains), made from the compact records under results/ alone
(/series, /profiles and the attributes; the diffusion coefficients D that the theory curves use
are read from results/analysis-*.json, which scripts/results_report.sh writes from the same
records, and are fitted here from the records where that file is missing). Lengths are in small-
grain diameters d_S (5 mm), times in drum rotations (2 s each), D in m^2/s; concentration is
counted in slices of width d_S (grains per slice, or the fraction of the pulse per slice, or its
ratio to a uniform spread, as each axis says). A figure whose records are missing is skipped with
a note. Writes DIR/fig3.png ... DIR/fig8.png (default docs/results/paper/) and prints each path;
runs in a few seconds. The confined theory is src/analysis/theory.c's series (a finite pulse of
length l between reflecting plates a distance L_eff = L - d apart), reimplemented in numpy.

  /usr/bin/python3 scripts/paper_figures.py [--out DIR] [--centre mean|zero] [--results DIR]
                  [--l420 GLOB --l420-analysis NAME --scene TEXT --figs 3,4,7]
(--l420: another scene's L = 420 d_S records for Figs. 3, 4 and 7, e.g. "pulse-L420-fill37-n/s*.h5",
with the D of results/analysis-NAME.json and TEXT in the titles; --figs: only those figures)
"""
import argparse
import glob
import json
import os
import re
import sys
import time

import numpy as np

try:
    import h5py
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover
    sys.exit(f"paper_figures.py: {e} (Debian: apt-get install python3-matplotlib python3-h5py)")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = ""  # --scene: the scene's name in the L = 420 d_S figures' titles
RES = os.path.join(ROOT, "results")
plt.rcParams.update({"font.size": 9, "axes.titlesize": 9, "legend.fontsize": 7,
                     "axes.labelsize": 9, "savefig.dpi": 150})


# ----------------------------------------------------------------------------------------------
# records

def _num(text, key):
    m = re.search(rf"^\s*{key}\s*=\s*([-+0-9.eE]+)", text, re.M)
    return float(m.group(1)) if m else None


class Record:
    """The series and (optionally) the profiles of one compact record, lengths in metres."""

    def __init__(self, path, profiles=True):
        self.path = path
        self.name = os.path.relpath(path, RES)
        with h5py.File(path, "r") as f:
            prof = f.attrs.get("profile", "")
            prof = prof.decode() if isinstance(prof, bytes) else str(prof)
            self.d_small = _num(prof, "d_small") or 0.005
            self.d_large = _num(prof, "d_large") or 2 * self.d_small
            self.length = float(f["drum"].attrs["length"])
            s = f["series"]
            self.rot = s["rotations"][:]
            self.t = s["time"][:]
            counts = s["tracked_count"][0]
            self.col = 0 if counts[0] > 0 else 1  # which species is tracked
            self.species = ("small", "large")[self.col]
            self.tracked = int(counts[self.col])
            self.msd = s["msd"][:, self.col].astype(float)
            self.mean_dx = s["mean_dx"][:, self.col].astype(float)
            self.x = self.c = None
            if profiles and "profiles/small" in f:
                self.x = f["profiles/centers"][:]
                self.c = f["profiles/small"][:].astype(float)  # small grains per slice
        d = self.d_small if self.col == 0 else self.d_large
        self.L_eff = self.length - d  # where a grain's centre can go
        # the tracked set's initial extent l: the pulse's slab, or |x0| < track_halfwidth for
        # self-diffusion (the profile's [scene])
        m = re.search(r"^\s*kind\s*=\s*(\w+)", prof, re.M)
        self.kind = m.group(1) if m else "pulse"
        if self.kind == "pulse":
            self.l = _num(prof, "pulse_length") or 25 * self.d_small
        else:
            self.l = 2 * (_num(prof, "track_halfwidth") or 10 * self.d_small)

    @property
    def msd_inf(self):
        return (self.L_eff ** 2 + self.l ** 2) / 12.0

    def k_at(self, rot):
        """The sample nearest the given rotation, or None past the record's end."""
        if rot > self.rot[-1] + 0.05:
            return None
        return int(np.argmin(np.abs(self.rot - rot)))


def records(pattern, profiles=True):
    out = []
    for p in sorted(glob.glob(os.path.join(RES, pattern))):
        try:
            out.append(Record(p, profiles))
        except (OSError, KeyError) as e:
            print(f"paper_figures: {p}: not readable ({e}), left out")
    # s1 first (the grid at rest), then the seeds in order
    out.sort(key=lambda r: (not os.path.basename(r.path).startswith("s1"), r.path))
    return out


def json_D(name, length, species="small", kind=None):
    """Pooled D (m^2/s) of the group of results/analysis-NAME.json with that drum length."""
    p = os.path.join(RES, f"analysis-{name}.json")
    try:
        with open(p) as fh:
            J = json.load(fh)
    except (OSError, ValueError):
        return None
    for g in J.get("groups", []):
        if abs(g["length"] - length) < 1e-9 and g["species"] == species and \
                (kind is None or g["kind"] == kind):
            D = (g.get("pooled") or {}).get("D") or {}
            if D.get("mean") is None:
                return None
            run = next((r for r in J["runs"] if r["group"] == J["groups"].index(g)), {})
            return {"D": D["mean"], "se": D.get("se"), "n": D.get("n"),
                    "window": (run.get("t_a_rotations"), run.get("t_b_rotations")),
                    "source": f"analysis-{name}.json"}
    return None


def fit_D(recs, ra, rb):
    """D from the slope of the realisations' mean MSD over rotations [ra, rb] (the fallback)."""
    n = min(len(r.rot) for r in recs)
    rot, t = recs[0].rot[:n], recs[0].t[:n]
    m = np.mean([r.msd[:n] for r in recs], axis=0)
    ok = (rot >= ra) & (rot <= rb)
    slope = np.polyfit(t[ok], m[ok], 1)[0]
    return {"D": slope / 2, "se": None, "n": len(recs), "window": (ra, rb),
            "source": "fitted here"}


def D_for(name, recs, ra, rb, **kw):
    D = json_D(name, recs[0].length, **kw)
    if D is None:
        D = fit_D(recs, ra, rb)
        print(f"paper_figures: results/analysis-{name}.json has no D for L = "
              f"{recs[0].length} m: D fitted here over {ra}-{rb} rotations")
    return D


def D_text(D):
    ra, rb = D["window"]
    w = f", {ra:.0f}-{rb:.0f} rot" if ra is not None and rb is not None else ""
    return f"D = {D['D']:.2e} m^2/s ({D['source']}{w})"


# ----------------------------------------------------------------------------------------------
# the confined theory (src/analysis/theory.c): a box pulse of length l between plates L apart

def _terms(t, D, L):
    a = D * t * np.pi ** 2 / L ** 2
    return int(min(200000, np.ceil(np.sqrt(40.0 / a)) + 4)) if a > 0 else 200000


def confined_var(t, D, L, l):
    s2 = 2 * D * t
    if 0.5 * l + 8 * np.sqrt(s2) < 0.5 * L:
        return l * l / 12 + s2
    n = np.arange(2, _terms(t, D, L) + 1, 2)
    k = n * np.pi / L
    sg = np.where((n // 2) % 2 == 1, -1.0, 1.0)
    a = (2 / L) * 2 * sg * np.sin(0.5 * k * l) / (k * l)
    return L * L / 12 + np.sum(a * 2 * L / k ** 2 * np.exp(-D * k * k * t))


def confined_msd(t, D, L, l):
    """<(x - x0)^2>(t) of a box pulse of length l, reflecting plates at +-L/2 (m^2)."""
    s2 = 2 * D * t
    if 0.5 * l + 8 * np.sqrt(s2) < 0.5 * L:
        return s2
    n = np.arange(1, _terms(t, D, L) + 1, 2)
    k = n * np.pi / L
    X = -2 / k ** 2
    sg = np.where(((n - 1) // 2) % 2 == 1, -1.0, 1.0)
    Y = -sg * (2 / l) * (np.sin(0.5 * k * l) / k ** 2 - 0.5 * l * np.cos(0.5 * k * l) / k)
    xx0 = np.sum((2 / L) * X * Y * np.exp(-D * k * k * t))
    return confined_var(t, D, L, l) + l * l / 12 - 2 * xx0


def confined_msd_curve(ts, D, L, l):
    return np.array([confined_msd(t, D, L, l) for t in ts])


# ----------------------------------------------------------------------------------------------
# helpers

def times_label(rots):
    return ", ".join(f"{r:g}" for r in rots)


def recentred(r, k):
    """Profile k of record r shifted so that its mean is at x = 0 (linear interpolation)."""
    c = r.c[k]
    mu = np.sum(c * r.x) / np.sum(c)
    return np.interp(r.x + mu, r.x, c, left=0.0, right=0.0)


def gauss_fit(x, c):
    """Least-squares Gaussian A exp(-(x - m)^2 / 2 s^2) to the profile c (linear residuals), m
    its mean, s on a fine grid around its standard deviation and A exact for each s. Returns
    (A, m, s)."""
    m = np.sum(c * x) / np.sum(c)
    s0 = np.sqrt(np.sum(c * (x - m) ** 2) / np.sum(c))
    best = None
    for s in np.linspace(0.5 * s0, 1.5 * s0, 2001):
        g = np.exp(-(x - m) ** 2 / (2 * s * s))
        A = np.sum(c * g) / np.sum(g * g)
        r = np.sum((c - A * g) ** 2)
        if best is None or r < best[0]:
            best = (r, A, s)
    return best[1], m, best[2]


def loglog_slope(rot, y, ra, rb):
    ok = (rot >= ra) & (rot <= rb) & (y > 0)
    return np.polyfit(np.log(rot[ok]), np.log(y[ok]), 1)[0]


def mean_common(recs, attr="msd"):
    n = min(len(r.rot) for r in recs)
    return recs[0].rot[:n], np.mean([getattr(r, attr)[:n] for r in recs], axis=0), n


# ----------------------------------------------------------------------------------------------
# the figures

def fig3(save, L420):
    """Profiles of L = 420 d_S at short times, one realisation (s1), about x = 0."""
    r = L420[0]
    d = r.d_small
    rots = [0, 5, 10, 20, 40, 80]
    fig, ax = plt.subplots(figsize=(6.4, 3.8), constrained_layout=True)
    cols = ["k", "C0", "C1", "C2", "C3", "C4"]
    for R, col in zip(rots, cols):
        k = r.k_at(R)
        if k is None:
            continue
        ax.step(r.x / d, r.c[k], where="mid", color=col, lw=1.1 if R else 0.9,
                ls=":" if R == 0 else "-", label=f"{r.rot[k]:.0f} rotations")
    ax.set_xlim(-120, 120)
    ax.set_ylim(bottom=0)
    ax.set_xlabel(r"$x$ ($d_S$; plates at $\pm$210)")
    ax.set_ylabel(r"small grains per slice (slice width $d_S$)")
    ax.set_title(f"Fig. 3 (paper): profiles at short times, L = 420 $d_S${SCENE}, N = {r.tracked}; "
                 f"1 realisation ({r.name}), about x = 0")
    ax.legend(frameon=False)
    save(fig, "fig3.png")


def fig4(save, L420, centre):
    """The collapse by t^1/2 and t^1/3, linear and semilog."""
    d = L420[0].d_small
    rots = [25, 50, 75, 100, 150, 225]
    recs = [r for r in L420 if r.k_at(rots[-1]) is not None]
    if not recs:
        print("paper_figures: Fig. 4: no L = 420 d_S record reaches 225 rotations, skipped")
        return
    rots = [R for R in rots if all(r.k_at(R) is not None for r in recs)]
    x = recs[0].x / d
    prof = {}
    for R in rots:
        cs = []
        for r in recs:
            k = r.k_at(R)
            c = recentred(r, k) if centre == "mean" else r.c[k]
            cs.append(c / c.sum())  # fraction of the small grains per slice (1/d_S)
        prof[R] = np.mean(cs, axis=0)
    fig, axs = plt.subplots(2, 2, figsize=(8.0, 6.2), constrained_layout=True)
    cols = plt.cm.plasma(np.linspace(0, 0.85, len(rots)))
    A, m, s = gauss_fit(x, prof[rots[-1]])
    for j, (alpha, aname) in enumerate(((0.5, "1/2"), (1 / 3, "1/3"))):
        for i, log in enumerate((False, True)):
            ax = axs[i, j]
            for R, col in zip(rots, cols):
                sc = R ** alpha
                y = prof[R] * sc
                ax.plot(x / sc, np.where(y > 0, y, np.nan), color=col, lw=1,
                        label=f"{R} rot")
            if j == 0:  # the paper's Gaussian fit at 225 rotations, on (a) and (b)
                sc = rots[-1] ** alpha
                xf = np.linspace(x[0], x[-1], 2000)
                ax.plot(xf / sc, A * np.exp(-(xf - m) ** 2 / (2 * s * s)) * sc, "k-", lw=1.6,
                        alpha=0.6, label=f"Gaussian fit, {rots[-1]} rot\n"
                                         f"($\\sigma$ = {s:.1f} $d_S$)")
            # the widest profile is the last one; the plates are at +-L/2
            xmax = min(4.5 * s, recs[0].L_eff / d / 2) / rots[-1] ** alpha
            ax.set_xlim(-xmax, xmax)
            if log:
                ax.set_yscale("log")
                top = max(np.nanmax(prof[R] * R ** alpha) for R in rots)
                ax.set_ylim(top * 3e-3, top * 2)
            else:
                ax.set_ylim(bottom=0)
            panel = "abcd"[2 * j + i]
            ax.set_title(f"({panel}) $t^{{{aname}}}$ rescaling, {'semilog' if log else 'linear'}")
            ax.set_xlabel(f"$x\\,/\\,t^{{{aname}}}$  ($d_S$ rot$^{{-{aname}}}$)")
            ax.set_ylabel(f"$c\\;t^{{{aname}}}$  ($d_S^{{-1}}$ rot$^{{{aname}}}$)")
    axs[0, 0].legend(frameon=False, loc="upper left")
    cen = ("each realisation recentred on its own mean <x>(t)" if centre == "mean"
           else "about x = 0 (the paper's)")
    fig.suptitle(f"Fig. 4 (paper): rescaled profiles, L = 420 $d_S${SCENE}, mean of {len(recs)} "
                 f"realisations\n{cen}; c = fraction of the small grains per slice of width "
                 f"$d_S$; t in rotations")
    save(fig, "fig4.png")


def fig5(save, sets):
    """MSD for L = 60, 150, 420 d_S, and rescaled with the confined theory."""
    fig, axs = plt.subplots(1, 2, figsize=(9.0, 3.9), constrained_layout=True)
    cols = {60: "C0", 150: "C2", 420: "C3"}
    nreal = []
    ins = axs[0].inset_axes([0.56, 0.09, 0.41, 0.36])  # the initial slopes, 0-25 rotations
    for Ld, (recs, D) in sets.items():
        d = recs[0].d_small
        col = cols.get(Ld, "k")
        for r in recs:
            for ax, xs, ys in ((axs[0], r.rot, r.msd / d ** 2),
                               (axs[1], r.rot / (r.L_eff / d) ** 2, r.msd / r.msd_inf)):
                ax.plot(xs, ys, color=col, lw=0.6, alpha=0.35)
        rot, m, n = mean_common(recs)
        r0 = recs[0]
        lab = (f"L = {Ld} $d_S$: mean of {len(recs)} (to {rot[-1]:.0f} rot), "
               f"D = {D['D']:.2e} m$^2$/s")
        axs[0].plot(rot, m / d ** 2, color=col, lw=1.6, label=lab)
        o = rot <= 25
        ins.plot(rot[o], m[o] / d ** 2, color=col, lw=1.3)
        axs[1].plot(rot / (r0.L_eff / d) ** 2, m / r0.msd_inf, color=col, lw=1.6,
                    label=f"L = {Ld} $d_S$")
        rend = max(r.rot[-1] for r in recs)
        rt = np.linspace(0, rend, 400)
        th = confined_msd_curve(rt * (r0.t[-1] / r0.rot[-1]), D["D"], r0.L_eff, r0.l)
        axs[0].plot(rt, th / d ** 2, "--", color=col, lw=0.9)
        o = rt <= 25
        ins.plot(rt[o], th[o] / d ** 2, "--", color=col, lw=0.8)
        rt2 = np.geomspace(0.05, rend, 300)
        th2 = confined_msd_curve(rt2 * (r0.t[-1] / r0.rot[-1]), D["D"], r0.L_eff, r0.l)
        axs[1].plot(rt2 / (r0.L_eff / d) ** 2, th2 / r0.msd_inf, "--", color=col, lw=0.9)
        nreal.append(f"{len(recs)}")
    axs[0].plot([], [], "k--", lw=0.9, label="confined theory with that D (dashed)")
    axs[0].set_xlabel("t (rotations)")
    axs[0].set_ylabel(r"$\langle (x - x_0)^2 \rangle$  ($d_S^2$)")
    axs[0].set_title("(a) MSD of the small grains (thin: each realisation)")
    axs[0].set_xlim(0, None), axs[0].set_ylim(0, None)
    ins.set_xlim(0, 25), ins.set_ylim(0, None)
    ins.tick_params(labelsize=6)
    ins.set_title("first 25 rotations (means)", fontsize=6.5, pad=2)
    axs[0].legend(frameon=False, loc="upper left")
    axs[1].set_xscale("log")
    axs[1].axhline(1, color="grey", ls=":", lw=0.8)
    axs[1].set_xlim(1e-5, None)
    axs[1].set_ylim(0, 1.1)
    axs[1].set_xlabel(r"$t / L_{eff}^2$  (rotations / $d_S^2$; $L_{eff} = L - d_S$)")
    axs[1].set_ylabel(r"$\langle (x - x_0)^2 \rangle \,/\, \langle x^2 \rangle_\infty$,"
                      r"  $\langle x^2 \rangle_\infty = (L_{eff}^2 + l^2)/12$")
    ls = sorted({round(recs[0].l / recs[0].d_small) for recs, _ in sets.values()})
    axs[1].set_title("(b) rescaled; dashed: confined theory (pulse l = "
                     f"{', '.join(map(str, ls))} $d_S$)")
    axs[1].legend(frameon=False, loc="upper left")
    fig.suptitle("Fig. 5 (paper): MSD for L = 60, 150, 420 $d_S$ "
                 f"({' + '.join(nreal)} realisations)")
    save(fig, "fig5.png")


def fig6(save, L60, extra):
    """The L = 60 d_S profile after 150 rotations, with the 37 % fill candidates."""
    fig, ax = plt.subplots(figsize=(6.4, 3.6), constrained_layout=True)
    d = L60[0].d_small
    shown = []
    styles = {"pulse-L60": ("C0", "shipped scene (fill 27 %), N = {N}"),
              "fill37-l": ("C1", "37 % fill, l = 25 $d_S$ kept, N = {N}"),
              "fill37-n": ("C2", "37 % fill, N kept (l = 19 $d_S$), N = {N}")}
    for r in [L60[0]] + extra:
        k = r.k_at(150)
        if k is None:
            print(f"paper_figures: Fig. 6: {r.name} ends at {r.rot[-1]:.1f} rotations, left out")
            continue
        key = next((s for s in styles if s in r.name), None)
        col, lab = styles.get(key, ("k", "{N}"))
        N = r.c[k].sum()
        u = N * d / r.L_eff  # grains per slice if uniform over L_eff
        ax.step(r.x / d, r.c[k] / u, where="mid", color=col, lw=1.2,
                label=lab.format(N=int(N)) + f"\n({r.name}, {r.rot[k]:.0f} rot)")
        if r is L60[0]:
            ax.step(r.x / d, r.c[0] / u, where="mid", color=col, lw=0.8, ls=":",
                    label="shipped scene at t = 0")
        shown.append(r)
    ax.axhline(1, color="grey", lw=0.8, ls="--", label="uniform over $L_{eff}$")
    for s in (-1, 1):
        ax.axvline(s * L60[0].length / d / 2, color="k", lw=1.2)
    ax.set_xlim(-31, 31)
    ax.set_ylim(0, None)
    ax.set_xlabel(r"$x$ ($d_S$; end plates at $\pm$30)")
    ax.set_ylabel(r"$c\,/\,c_{uniform}$  (small grains per slice $/\; N d_S / L_{eff}$)")
    ax.set_title(f"Fig. 6 (paper): L = 60 $d_S$ profile after 150 rotations; "
                 f"1 realisation of each of {len(shown)} scenes")
    ax.legend(frameon=False, fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.15),
              ncol=2)
    save(fig, "fig6.png")


def fig7(save, L420, D):
    """The L = 420 d_S MSD, log-log (left, as the paper) and linear (right), from 10 rotations."""
    d = L420[0].d_small
    fig, axs = plt.subplots(1, 2, figsize=(9.0, 3.9), constrained_layout=True)
    rot, m, n = mean_common(L420)
    t = L420[0].t[:n]
    rc = np.mean([r.msd[:n] - r.mean_dx[:n] ** 2 for r in L420], axis=0)
    ok = rot >= 10
    cols = plt.cm.tab10(np.arange(len(L420)))
    for j, ax in enumerate(axs):  # the curves' legend on the left, the fits' on the right
        for r, col in zip(L420, cols):
            o = r.rot >= 10
            ax.plot(r.rot[o], r.msd[o] / d ** 2, color=col, lw=0.7, alpha=0.6,
                    label=None if j else os.path.basename(r.path)[:-3])
        ax.plot(rot[ok], m[ok] / d ** 2, "k-", lw=1.8,
                label=None if j else f"mean of {len(L420)}")
        ax.plot(rot[ok], rc[ok] / d ** 2, "k--", lw=1.0,
                label=None if j else r"mean of MSD $-\langle x - x_0\rangle^2$ (about the "
                                     "pulse's mean)")
        ax.set_xlabel("t (rotations)")
        ax.set_ylabel(r"$\langle (x - x_0)^2 \rangle$  ($d_S^2$)")
    b1 = loglog_slope(rot, m, 10, rot[-1])
    b2 = loglog_slope(rot, m, 100, rot[-1])
    ax = axs[0]
    ax.set_xscale("log"), ax.set_yscale("log")
    # the guides end at 0.45 of the mean's last value, below the data
    xs = np.array([10, rot[-1]])
    y1 = 0.45 * m[-1] / d ** 2
    ax.plot(xs, y1 * (xs / xs[-1]), ":", color="C3", lw=1.4, label="slope 1 (normal)")
    ax.plot(xs, y1 * (xs / xs[-1]) ** (2 / 3), ":", color="C4", lw=1.4,
            label=r"slope 2/3 ($x \sim t^{1/3}$)")
    ax.set_title(f"(left) log-log: the mean's slope {b1:.2f} over 10-{rot[-1]:.0f} rot, "
                 f"{b2:.2f} over 100-{rot[-1]:.0f}")
    ax.set_ylim(3, None)  # room below the data for the legend
    ax.legend(frameon=False, loc="lower right")
    ax = axs[1]
    p = np.polyfit(t[ok], m[ok], 1)
    ax.plot(rot[ok], np.polyval(p, t[ok]) / d ** 2, "-", color="C3", lw=1.0,
            label=f"straight line fitted to the mean, 10-{rot[-1]:.0f} rot:\n"
                  f"D = slope/2 = {p[0] / 2:.2e} m$^2$/s")
    ax.plot(rot[ok], 2 * D["D"] * t[ok] / d ** 2, ":", color="C1", lw=1.2,
            label=f"2 D t, D = {D['D']:.2e} m$^2$/s\n({D['source']}, "
                  f"{D['window'][0]:.0f}-{D['window'][1]:.0f} rot)")
    ax.set_xlim(0, None), ax.set_ylim(0, None)
    ax.set_title("(right) linear")
    ax.legend(frameon=False, loc="upper left")
    fig.suptitle(f"Fig. 7 (paper): MSD of the small grains, L = 420 $d_S${SCENE}, "
                 f"{len(L420)} realisations, from 10 rotations")
    save(fig, "fig7.png")
    c1 = loglog_slope(rot, rc, 10, 40)
    c2 = loglog_slope(rot, rc, 40, rot[-1])
    return b1, b2, p[0] / 2, c1, c2


def fig8(save, pulse, small, large, Ds):
    """The pulse against the self-diffusion of small and of large grains, L = 60 d_S."""
    d = pulse[0].d_small
    fig, ax = plt.subplots(figsize=(6.6, 4.2), constrained_layout=True)
    rot, m, n = mean_common(pulse)
    for r in pulse:
        ax.plot(r.rot, r.msd / d ** 2, color="C0", lw=0.6, alpha=0.4)
    ax.plot(rot, m / d ** 2, color="C0", lw=1.8,
            label=f"pulse (small grains), mean of {len(pulse)} to {rot[-1]:.0f} rot "
                  f"(thin: each; s1 to {pulse[0].rot[-1]:.0f}), D = {Ds['pulse']['D']:.2e}")
    ax.axhline(pulse[0].msd_inf / d ** 2, color="C0", ls=":", lw=0.8)
    for recs, col, what in ((small, "C3", "small"), (large, "k", "large")):
        if not recs:
            continue
        rot_s, ms, _ = mean_common(recs)
        r0 = recs[0]
        ax.plot(rot_s, ms / d ** 2, color=col, lw=1.4,
                label=f"self-diffusion, {what} grains ({len(recs)} run{'s' * (len(recs) > 1)}, "
                      f"{r0.tracked} tracked, $|x_0| < {r0.l / 2 / d:.0f}\\,d_S$), "
                      f"D = {Ds[what]['D']:.2e}")
        ax.axhline(r0.msd_inf / d ** 2, color=col, ls=":", lw=0.8)
    ax.plot([], [], ":", color="grey", label=r"each set's $(L_{eff}^2 + l^2)/12$")
    ax.set_xlim(0, None), ax.set_ylim(0, None)
    ax.set_xlabel("t (rotations)")
    ax.set_ylabel(r"$\langle (x - x_0)^2 \rangle$  ($d_S^2$)")
    src = Ds["pulse"]["source"]
    w = Ds["pulse"]["window"]
    ax.set_title("Fig. 8 (paper): pulse and self-diffusion, L = 60 $d_S$ "
                 f"({len(pulse)} + {len(small)} + {len(large)} realisations)")
    ax.legend(frameon=False, loc="lower right", fontsize=6.5,
              title=f"D in m$^2$/s ({src}, {w[0]:.0f}-{w[1]:.0f} rot)", title_fontsize=6.5)
    save(fig, "fig8.png")


# ----------------------------------------------------------------------------------------------

def main():
    global RES
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0].split(";")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "results", "paper"))
    ap.add_argument("--centre", choices=("mean", "zero"), default="mean",
                    help="Fig. 4: recentre each profile on the pulse's mean (default) or not")
    ap.add_argument("--results", default=RES, help="the records' folder (default results/)")
    ap.add_argument("--l420", default="pulse-L420/*.h5",
                    help="the L = 420 d_S records (a glob under --results) for Figs. 3, 4, 7")
    ap.add_argument("--l420-analysis", default="L420-225",
                    help="results/analysis-NAME.json giving Fig. 7's D for those records")
    ap.add_argument("--scene", default="", help="the scene's name in Figs. 3, 4, 7's titles")
    ap.add_argument("--figs", default=None,
                    help="which figures (default all; with --l420 3,4,7: Fig. 5 would set another "
                         "scene's L = 420 d_S beside the shipped scene's shorter drums)")
    a = ap.parse_args()
    global SCENE
    SCENE = f", {a.scene}" if a.scene else ""
    figs = a.figs or ("3,4,5,6,7,8" if a.l420 == "pulse-L420/*.h5" else "3,4,7")
    want = {int(x) for x in figs.split(",") if x}
    RES = os.path.abspath(a.results)
    t0 = time.time()
    os.makedirs(a.out, exist_ok=True)

    def save(fig, name):
        p = os.path.join(a.out, name)
        fig.savefig(p, bbox_inches="tight")
        plt.close(fig)
        print(f"figure: {os.path.relpath(p, ROOT)}")

    def skip(fig, why):
        print(f"paper_figures: Fig. {fig} skipped: {why}")

    L60 = records("pulse-L60/*.h5")
    L150 = records("pulse-L150/*.h5")
    L420 = records(a.l420)
    if L420:
        if 3 in want:
            fig3(save, L420)
        if 4 in want:
            fig4(save, L420, a.centre)
    else:
        skip("3 and 4", f"no records in results/{a.l420}")
    # the D of each length: the window where each spreads freely (docs/results.md)
    sets = {}
    for Ld, recs, name, ra, rb in ((60, L60, "L60-early", 2, 20), (150, L150, "L150", 3, 60),
                                   (420, L420, a.l420_analysis, 3, 225)):
        if recs:
            sets[Ld] = (recs, D_for(name, recs, ra, rb))
    if 5 in want and sets:
        for Ld, (recs, D) in sets.items():
            print(f"paper_figures: Fig. 5: L = {Ld} d_S: {len(recs)} records, {D_text(D)}, "
                  f"L_eff = {recs[0].L_eff:.4g} m, l = {recs[0].l:.4g} m")
        fig5(save, sets)
    elif 5 in want:
        skip(5, "no records in results/pulse-L60, -L150, -L420/")
    if 6 in want and L60 and L60[0].k_at(150) is not None:
        extra = [r for p in ("scenes-L60/fill37-l/s1.h5", "scenes-L60/fill37-n/s1.h5")
                 for r in records(p)]
        fig6(save, L60, extra)
    elif 6 in want:
        skip(6, "no results/pulse-L60/s1.h5 reaching 150 rotations")
    if 7 in want and L420:
        b1, b2, Dfit, c1, c2 = fig7(save, L420, sets[420][1])
        print(f"paper_figures: Fig. 7: log-log slope of the mean MSD {b1:.3f} (10-225 rot), "
              f"{b2:.3f} (100-225); of the mean MSD - <x - x0>^2 {c1:.3f} (10-40), "
              f"{c2:.3f} (40-225); straight-line D {Dfit:.2e} m^2/s")
    elif 7 in want:
        skip(7, "no records in results/pulse-L420/")
    small = records("self-small-L60/*.h5", profiles=False)
    large = records("self-large-L60/*.h5", profiles=False)
    if 8 in want and L60 and (small or large):
        Ds = {"pulse": D_for("self", L60, 2, 20, kind="pulse")}
        if small:
            Ds["small"] = D_for("self", small, 2, 20, kind="mono")
        if large:
            Ds["large"] = D_for("self", large, 2, 20, species="large", kind="mono")
        fig8(save, L60, small, large, Ds)
    elif 8 in want:
        skip(8, "results/pulse-L60/ or results/self-*-L60/ missing")
    print(f"paper_figures: done in {time.time() - t0:.1f} s")


if __name__ == "__main__":
    main()
