#!/usr/bin/python3
"""Figures of `tumble analyze` (called by it with --plots DIR): the numbers and theory curves come
from the JSON that tumble analyze wrote, the profiles and snapshots from the files themselves (read
with h5py, SWMR, so a file still being written works). Prints the path of every figure written.

  analyze_plots.py --json DIR/analysis.json --out DIR
"""
import argparse
import json
import math
import os
import sys

import numpy as np

try:
    import h5py
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover
    sys.exit(f"analyze_plots.py: {e} (Debian: apt-get install python3-matplotlib python3-h5py)")

# One unit system in every figure: lengths in small-grain diameters d_S, time in drum rotations
# (D in d_S^2 per rotation on its axis, in m^2/s where a legend quotes the analysis' value);
# the layout engine keeps every label inside the figure.
plt.rcParams.update({"figure.constrained_layout.use": True})



def fmt(v, spec):
    """v formatted, or 'n/a' where the analysis wrote null (not measurable)."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return format(v, spec)

def open_h5(path):
    try:
        return h5py.File(path, "r", swmr=True)
    except (OSError, ValueError):
        return h5py.File(path, "r")


def profiles(run):
    """Normalised small-grain profiles c (1/m), slice centres, and the camera/shadow ones."""
    with open_h5(run["path"]) as f:
        x = f["profiles/centers"][:]
        n = len(run["t"])
        small = f["profiles/small"][:n].astype(float)
        large = f["profiles/large"][:n].astype(float)
        cam = shadow = None
        if "profiles/shadow" in f:
            vs = f["profiles/surface_small"][:n] + f["profiles/wall_small"][:n]
            va = vs + f["profiles/surface_large"][:n] + f["profiles/wall_large"][:n]
            cam = np.where(va > 0, vs / np.maximum(va, 1), 0.0)
            shadow = f["profiles/shadow"][:n]
        snap = None
        if "snapshots/position" in f and f["snapshots/position"].shape[0] > 0:
            sp = f["snapshots/species"][:]
            pos = f["snapshots/position"][-1]
            x0 = f["snapshots/initial_position"][:, 0] if "snapshots/initial_position" in f else None
            snap = (pos[sp == 0], float(f["snapshots/time"][-1]),
                    None if x0 is None else x0[sp == 0])
    w = x[1] - x[0]
    tracked = small if run["species"] == "small" else large
    c = tracked / np.maximum(tracked.sum(axis=1, keepdims=True), 1) / w
    return x, c, cam, shadow, snap


def label(run):
    """The file's name with its folder (realisations of several sets share names like s1.h5)."""
    parts = os.path.normpath(run["path"]).split(os.sep)
    return os.path.join(*parts[-2:]) if len(parts) > 1 else parts[-1]


def pick_times(run, k0, k1, m=6):
    return sorted(set(int(round(k)) for k in np.linspace(k0, k1 - 1, m)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    with open(a.json) as fh:
        J = json.load(fh)
    os.makedirs(a.out, exist_ok=True)
    runs, groups = J["runs"], J["groups"]
    for r in runs:  # each run's d_S (m), for the figures' unit
        r["_ds"] = groups[r["group"]]["d_small"]
    written = []

    def save(fig, name):
        p = os.path.join(a.out, name)
        fig.savefig(p, dpi=90, bbox_inches="tight")
        plt.close(fig)
        written.append(p)

    ipulse = next((i for i, r in enumerate(runs) if r["kind"] == "pulse"), None)
    first = runs[ipulse if ipulse is not None else 0]
    P = {i: profiles(r) for i, r in enumerate(runs)}
    pulse_figures(first, P[ipulse] if ipulse is not None else None, save)
    mean_figures(runs, groups, P, J, save)
    for r in runs:
        if r["kind"] in ("mixture", "mixed"):
            mixture_figures(r, save, len(runs) > 1)
        flow_figure(r, save, len(runs) > 1)
    for p in written:
        print(f"figure: {p}")


def pulse_figures(first, prof, save):
    """The figures of a pulse's profiles: Fig. 4, 5, the camera's view and Fig. 9."""
    if prof is None:
        return
    # 1. profiles at several times with the confined law (Fig. 4)
    fig, ax = plt.subplots(figsize=(6, 4))
    x, c, cam, shadow, snap = prof
    ds, per = first["_ds"], first["period"]
    cols = plt.cm.viridis(np.linspace(0, 1, len(first["profile_theory"])))
    for pt, col in zip(first["profile_theory"], cols):
        k = pt["k"]
        ax.plot(x / ds, c[k] * ds, "o", ms=3, color=col,
                label=f"{first['rot'][k]:.3g} rotations")
        ax.plot(x / ds, np.array(pt["c"], dtype=float) * ds, "-", color=col, lw=1)
    ax.set_xlabel("x (d_S)")
    ax.set_ylabel("c (per d_S), small grains")
    ax.set_title(f"profiles of {label(first)}; lines: confined law, "
                 f"D = {fmt(first['D_confined'], '.3g')} m^2/s", fontsize=9)
    ax.legend(fontsize=7)
    save(fig, "profiles.png")
    # 2. the collapse at 1/2 and 1/3, linear and semilog (Fig. 5)
    fig, axs = plt.subplots(2, 2, figsize=(8, 6))
    ks = pick_times(first, first["k_a"], first["k_b"], 8)
    t = np.array(first["t"])
    for col, alpha in enumerate((0.5, 1 / 3)):
        for row, log in enumerate((False, True)):
            axx = axs[row, col]
            for k, cc in zip(ks, plt.cm.plasma(np.linspace(0, 0.9, len(ks)))):
                s = (t[k] / per) ** alpha
                axx.plot(x / ds / s, c[k] * ds * s, "-", color=cc, lw=1,
                         label=f"{first['rot'][k]:.3g}")
            if log:
                axx.set_yscale("log")
                axx.set_ylim(bottom=max(1e-3, axx.get_ylim()[0]))
            axx.set_title(f"alpha = {alpha:.3g}, {'semilog' if log else 'linear'}, "
                          f"q = {fmt(first['q_log' if log else 'q_lin'][col], '.3g')}", fontsize=9)
            axx.set_xlabel(f"x / t^{alpha:.2g} (d_S, t in rotations)")
            axx.set_ylabel(f"c t^{alpha:.2g} (per d_S)")
    axs[0, 0].legend(fontsize=6, title="rotations")
    fig.suptitle(f"{label(first)}: best alpha {fmt(first['alpha'], '.3f')} (window "
                 f"{fmt(first['t_a_rotations'], '.3g')}-{fmt(first['t_b_rotations'], '.3g')} "
                 f"rotations, variance x{fmt(first['var_growth'], '.2f')})", fontsize=9)
    save(fig, "collapse.png")
    # 9. the camera's view and the shadow against the true profile
    if cam is not None:
        fig, ax = plt.subplots(figsize=(6, 3.8))
        for k, cc in zip(pick_times(first, first["k_a"], len(c), 3), ("C0", "C1", "C2")):
            ax.plot(x / ds, c[k] / c[k].max(), "-", color=cc,
                    label=f"true, {first['rot'][k]:.3g} rotations")
            ax.plot(x / ds, cam[k] / max(cam[k].max(), 1e-9), "--", color=cc,
                    label="camera (surface + wall)")
            ax.plot(x / ds, shadow[k] / max(shadow[k].max(), 1e-9), ":", color=cc,
                    label="shadow (projection)")
        ax.set_xlabel("x (d_S)")
        ax.set_ylabel("normalised to its peak")
        ax.set_title(f"what a camera sees: alpha camera {fmt(first['alpha_camera'], '.3g')}, "
                     f"shadow {fmt(first['alpha_shadow'], '.3g')}", fontsize=8)
        ax.legend(fontsize=6)
        save(fig, "camera.png")
    # 10. the small grains projected perpendicular to the free surface (Fig. 9)
    if snap is not None and snap[2] is not None:
        # 10b. where each small grain went from where it began: the drift sign(x0) <x - x0> in
        # bins of |x0| (outward > 0); a pulse that spreads by diffusion has none
        pos, ts, x0 = snap
        dx = pos[:, 0] - x0
        edges = np.linspace(0, np.abs(x0).max() + 1e-9, 13)
        idx = np.digitize(np.abs(x0), edges) - 1
        mid = 0.5 * (edges[:-1] + edges[1:])
        drift = [np.mean(np.sign(x0[idx == b]) * dx[idx == b]) if np.any(idx == b) else np.nan
                 for b in range(len(mid))]
        spread = [np.sqrt(np.mean(dx[idx == b] ** 2)) if np.any(idx == b) else np.nan
                  for b in range(len(mid))]
        fig, ax = plt.subplots(figsize=(6, 3.5))
        ax.plot(mid / ds, np.array(drift) / ds, "o-", label="sign(x0) <x - x0> (drift outward)")
        ax.plot(mid / ds, np.array(spread) / ds, "s--", label="rms of x - x0")
        ax.axhline(0, color="k", lw=0.8)
        ax.set_xlabel("|x0| (d_S), where the small grain began")
        ax.set_ylabel("d_S")
        ax.set_title(f"{label(first)}, {ts / per:.3g} rotations: where the pulse's grains went",
                     fontsize=9)
        ax.legend(fontsize=7)
        save(fig, "drift.png")
    if snap is not None:
        pos, ts = snap[0], snap[1]
        yc, zc = pos[:, 1].mean(), pos[:, 2].mean()
        n = np.array([yc, zc]) / max(np.hypot(yc, zc), 1e-12)
        tdir = np.array([-n[1], n[0]])
        fig, ax = plt.subplots(figsize=(8, 2.6))
        ax.scatter(pos[:, 0] / ds, (pos[:, 1] * tdir[0] + pos[:, 2] * tdir[1]) / ds, s=1, c="k")
        ax.set_aspect("equal")
        ax.set_xlabel("x (d_S)")
        ax.set_ylabel("across the surface (d_S)")
        ax.set_title(f"small grains projected perpendicular to the free surface, "
                     f"{ts / per:.3g} rotations", fontsize=9)
        save(fig, "core.png")


def band_bin(f):
    """output.band_bin (d_S) from the file's resolved profile, 4 if it does not say."""
    text = f.attrs.get("profile", "")
    text = text.decode() if isinstance(text, bytes) else str(text)
    section = ""
    for line in text.splitlines():
        line = line.split(";")[0].strip()
        if line.startswith("["):
            section = line.strip("[]")
        elif section == "output" and line.startswith("band_bin") and "=" in line:
            return max(1, int(round(float(line.split("=")[1]))))
    return 4


def flow_figure(run, save, several):
    """The velocity profile across the free surface (series/flow_profile: the mean streamwise
    velocity in depth bins of d_S/2), averaged over the run's last half, in units of the wall's
    speed omega R against the depth in d_S, with the flowing layer's thickness (series
    flow_thickness, the same samples' mean) marked."""
    with open_h5(run["path"]) as f:
        S = f["series"]
        if "flow_profile" not in S:
            return
        n = len(S["rotations"])
        rot = S["rotations"][:n]
        prof = S["flow_profile"][:n]
        thick = S["flow_thickness"][:n]
        om, R = float(f["drum"].attrs["omega"]), float(f["drum"].attrs["radius"])
    ds = run["_ds"]
    late = rot >= 0.5 * rot[-1] if rot[-1] >= 1.5 else rot >= 0
    if late.sum() < 1 or not (om > 0):
        return
    with np.errstate(all="ignore"):
        v = np.nanmean(prof[late], axis=0) / (om * R)
        sd = np.nanstd(prof[late], axis=0) / (om * R)
    depth = (np.arange(prof.shape[1]) + 0.5) * 0.5  # bin centres, d_S
    ok = np.isfinite(v)
    if not ok.any():
        return
    stem = os.path.splitext(os.path.basename(run["path"]))[0] + "-" if several else ""
    fig, ax = plt.subplots(figsize=(5, 4.2))
    ax.errorbar(v[ok], depth[ok], xerr=sd[ok], fmt="o-", ms=3, lw=1, capsize=2,
                label="mean over the samples (bars: their SD)")
    ax.axvline(0, color="gray", lw=0.6)
    h = float(np.nanmean(thick[late])) / ds
    if math.isfinite(h):
        ax.axhline(h, color="C3", ls="--", lw=1, label=f"flowing layer {h:.2f} d_S")
    ax.invert_yaxis()
    ax.set_xlabel("streamwise velocity / omega R (< 0: down-slope)")
    ax.set_ylabel("depth below the free surface (d_S)")
    ax.set_title(f"{label(run)}: the velocity profile across the surface, rotations "
                 f"{rot[late][0]:.3g}-{rot[-1]:.3g}", fontsize=8)
    ax.legend(fontsize=7)
    save(fig, f"{stem}flow_profile.png")


def mixture_figures(run, save, several):
    """A mixture's segregation: the small grains' share of the grain volume along the axis against
    time (an image, bins of output.band_bin d_S), and the radial core index, Lacey's axial index
    and the band count against rotations; a cross-section of the last snapshot, species apart."""
    stem = os.path.splitext(os.path.basename(run["path"]))[0] + "-" if several else ""
    with open_h5(run["path"]) as f:
        S = f["series"]
        n = len(S["rotations"])
        rot = S["rotations"][:n]
        ns, nl = f["profiles/small"][:n].astype(float), f["profiles/large"][:n].astype(float)
        d = f["species/diameter"][()] if "species" in f else np.array([run["_ds"], 2 * run["_ds"]])
        vs, vl = (d[0] / d[0]) ** 3, (d[-1] / d[0]) ** 3
        m = band_bin(f)
        get = lambda k: S[k][:n] if k in S else None
        core, lacey, bands = get("segregation_core"), get("mixing_axial"), get("bands")
        com, sdist = S["com"][:n], S["surface_dist"][:n]
        x_edges = f["profiles/edges"][()]
        snap = None
        if "snapshots/position" in f and f["snapshots/position"].shape[0] > 0:
            sp_ = f["snapshots/species"][()]
            rad_ = (f["snapshots/radius"][()] if "snapshots/radius" in f  # older records: none
                    else 0.5 * np.asarray(d)[np.minimum(sp_, len(d) - 1)])
            snap = (f["snapshots/position"][-1].astype(float), sp_, rad_,
                    float(f["snapshots/time"][-1]))
        R = float(f["drum"].attrs["radius"])
    ds = run["_ds"]
    nb = ns.shape[1] // m
    bs = ns[:, : nb * m].reshape(n, nb, m).sum(axis=2) * vs
    bl = nl[:, : nb * m].reshape(n, nb, m).sum(axis=2) * vl
    share = np.where(bs + bl > 0, bs / np.maximum(bs + bl, 1e-300), np.nan)
    mean = (ns.sum() * vs) / max(ns.sum() * vs + nl.sum() * vl, 1e-300)
    xe = x_edges[: nb * m + 1 : m] / ds
    fig, ax = plt.subplots(figsize=(7, 4.2))
    re = np.concatenate([[rot[0]], 0.5 * (rot[1:] + rot[:-1]), [rot[-1]]])
    span = max(np.nanmax(np.abs(share - mean)), 1e-3)
    im = ax.pcolormesh(xe, re, share, cmap="RdBu_r", vmin=mean - span, vmax=mean + span,
                       shading="flat", rasterized=True)
    fig.colorbar(im, ax=ax, label=f"small grains' share of the grain volume (bed: {mean:.2f})")
    ax.set_xlabel(f"x (d_S), bins of {m} d_S")
    ax.set_ylabel("rotations")
    ax.set_title(f"{label(run)}: the axial profile against time (red: small-rich)", fontsize=9)
    save(fig, f"{stem}axial_image.png")
    rows = [(core, "radial core index\n(small / large distance\nfrom the bed's centre)", 1.0),
            (lacey, "Lacey's axial index\n(1 random, 0 segregated)", 1.0),
            (bands, "small-rich bands\n(3-sigma rule)", None)]
    rows = [r for r in rows if r[0] is not None]
    if rows:
        fig, axs = plt.subplots(len(rows), 1, figsize=(6.5, 1.9 * len(rows) + 0.6), sharex=True,
                                squeeze=False)
        for axx, (y, name, ref) in zip(axs[:, 0], rows):
            axx.plot(rot, y, "-", lw=0.8)
            if ref is not None:
                axx.axhline(ref, color="gray", lw=0.6, ls=":")
            axx.set_ylabel(name, fontsize=8)
        axs[-1, 0].set_xlabel("rotations")
        axs[0, 0].set_title(f"{label(run)}: radial and axial segregation", fontsize=9)
        save(fig, f"{stem}segregation.png")
    if snap is not None:
        pos, sp, rad, ts = snap
        from matplotlib.collections import PatchCollection
        from matplotlib.patches import Circle
        fig, axs = plt.subplots(1, 2, figsize=(11, 4.4), gridspec_kw={"width_ratios": [1, 2.2]})
        # an end view of a slab (|x| < 1.5 d_L), far to near, and the surface from above:
        # neither species hides the other
        cut = np.abs(pos[:, 0]) < 1.5 * d[-1]
        order = [j for j in np.argsort(pos[:, 0]) if cut[j]]
        cols = np.where(sp == 0, "#d62728", "#f2c12e")
        axs[0].add_collection(PatchCollection([Circle((pos[j, 1] / ds, pos[j, 2] / ds), rad[j] / ds)
                                               for j in order], facecolors=cols[order],
                                              edgecolors="k", linewidths=0.2))
        axs[0].add_patch(Circle((0, 0), R / ds, fill=False, lw=1.2))
        axs[0].set_xlim(-1.05 * R / ds, 1.05 * R / ds)
        axs[0].set_ylim(-1.05 * R / ds, 1.05 * R / ds)
        axs[0].set_aspect("equal")
        axs[0].set_xlabel("y (d_S)")
        axs[0].set_ylabel("z (d_S)")
        axs[0].set_title(f"|x| < {1.5 * d[-1] / ds:.3g} d_S at {ts / run['period']:.3g} rotations "
                         "(red small, yellow large)", fontsize=8)
        # the free surface seen from above (what a camera over the drum photographs): the grains
        # whose top lies within d_S of the chord at the snapshot's sample, along x and across
        i = int(np.argmin(np.abs(rot * run["period"] - ts)))
        c = com[i, 1:] / max(np.linalg.norm(com[i, 1:]), 1e-300)
        dep = pos[:, 1] * c[0] + pos[:, 2] * c[1] - sdist[i]
        across = -pos[:, 1] * c[1] + pos[:, 2] * c[0]
        top = dep - rad < ds
        k = np.flatnonzero(top)[np.argsort(-dep[top])]  # deepest first: the top layer drawn last
        axs[1].add_collection(PatchCollection([Circle((pos[j, 0] / ds, across[j] / ds), rad[j] / ds)
                                               for j in k], facecolors=cols[k], edgecolors="k",
                                              linewidths=0.15))
        hl = float(np.abs(pos[:, 0]).max() + rad.max()) / ds
        half = float(np.abs(across[top]).max() + rad.max()) / ds if top.any() else R / ds
        axs[1].set_xlim(-hl, hl)
        axs[1].set_ylim(-half, half)
        axs[1].set_aspect("equal")
        axs[1].set_xlabel("x (d_S)")
        axs[1].set_ylabel("across the surface (d_S)")
        axs[1].set_title("the free surface from above (grains within d_S of it)", fontsize=8)
        save(fig, f"{stem}mixture_view.png")


def mean_figures(runs, groups, P, J, save):
    """The figures of every run's MSD, profile ends, variance and D(c)."""
    first = runs[0]
    # 3. MSD, linear and log-log, with 2 D t and the confined law (Fig. 6a, paper's Fig. for L420)
    fig, axs = plt.subplots(1, 2, figsize=(9, 3.8))
    for r in runs:
        tt, m = np.array(r["t"]), np.array(r["msd"], dtype=float)
        for axx in axs:
            axx.plot(tt / r["period"], m / r["_ds"] ** 2, lw=1, label=label(r))
    r = first
    tt, d2 = np.array(r["t"]), r["_ds"] ** 2
    for axx in axs:
        axx.plot(tt / r["period"], np.array(r["msd_theory"], dtype=float) / d2, "k--", lw=1,
                 label="confined law (fit)")
        axx.axhline(r["msd_inf"] / d2, color="grey", ls=":", lw=1, label="(L^2+l^2)/12")
        axx.set_xlabel("rotations")
        axx.set_ylabel("<(x - x0)^2> (d_S^2)")
    axs[1].set_xscale("log"), axs[1].set_yscale("log")
    tl = np.logspace(np.log10(max(tt[1], 1e-3)), np.log10(tt[-1]), 20)
    axs[1].plot(tl / r["period"], 2 * r["D"] * tl / d2, "r:",
                label=f"slope 1: 2 D t, D = {fmt(r['D'], '.3g')} m^2/s")
    axs[0].legend(fontsize=6)
    axs[1].legend(fontsize=6)
    save(fig, "msd.png")
    # 4. local exponent over the whole run
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for r in runs:
        ax.plot(np.array(r["rot"]), np.array(r["local_exponent"], dtype=float), lw=1,
                label=label(r))
    ax.axhline(1, color="k", lw=0.8)
    ax.axhline(2 / 3, color="grey", ls="--", lw=0.8, label="2/3 (x ~ t^1/3)")
    ax.set_ylim(0, 2)
    ax.set_xscale("log")
    ax.set_xlabel("rotations")
    ax.set_ylabel("d ln <x^2> / d ln t")
    ax.legend(fontsize=6)
    save(fig, "local_exponent.png")
    # 5. MSD / MSD_inf against t / L^2 across drum lengths (Fig. 6b)
    fig, ax = plt.subplots(figsize=(6, 4))
    for r in runs:
        L = r["L_eff"] / r["_ds"]
        tt = np.array(r["t"]) / r["period"]
        ax.plot(tt / L ** 2, np.array(r["msd"], dtype=float) / r["msd_inf"], lw=1,
                label=f"L = {r['length'] / r['_ds']:.0f} d_S {label(r)}")
        ax.plot(tt / L ** 2, np.array(r["msd_theory"], dtype=float) / r["msd_inf"], "k--", lw=0.7)
    ax.axhline(1, color="grey", ls=":")
    ax.set_xlabel("t / L_eff^2 (rotations / d_S^2)")
    ax.set_ylabel("<x^2> / <x^2>_inf")
    ax.legend(fontsize=6)
    save(fig, "msd_scaled.png")
    # 6. steady profile (Fig. 7): the mean over the last 10 % of each run
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for i, r in enumerate(runs):
        x, c, *_ = P[i]
        n = len(c)
        ax.plot(x / r["_ds"], c[n - max(n // 10, 1):].mean(axis=0) * r["L_eff"], "-o", ms=2,
                lw=1, label=f"{label(r)} ({fmt(r['rotations'], '.3g')} rotations)")
    ax.axhline(1, color="grey", ls=":")
    ax.set_xlabel("x (d_S)")
    ax.set_ylabel("c L (1 = uniform)")
    ax.set_title("the profile at the end of each run (last 10 %)")
    ax.legend(fontsize=6)
    save(fig, "steady_profile.png")
    # 7. MSD of every group (Fig. 8: pulse against self-diffusion of small and large)
    fig, ax = plt.subplots(figsize=(6, 4))
    for g, G in enumerate(groups):
        rs = [r for r in runs if r["group"] == g]
        n = min(len(r["t"]) for r in rs)
        m = np.mean([np.array(r["msd"][:n], dtype=float) for r in rs], axis=0)
        ax.plot(np.array(rs[0]["rot"][:n]), m / G["d_small"] ** 2, lw=1.2,
                label=f"{G['kind']} {G['species']} L = {G['length'] / G['d_small']:.0f} d_S "
                      f"(D = {fmt(G['pooled']['D']['mean'], '.3g')} m^2/s, "
                      f"{G['realisations']} runs)")
    ax.set_xlabel("rotations")
    ax.set_ylabel("<(x - x0)^2> (d_S^2)")
    ax.legend(fontsize=6)
    save(fig, "msd_groups.png")
    # 8. the profile's variance against the MSD: the pulse against its grains
    if not any(r["kind"] == "pulse" for r in runs):
        return
    fig, ax = plt.subplots(figsize=(6, 3.8))
    for r in runs:
        if r["kind"] != "pulse":
            continue
        v = np.array(r["profile_var"], dtype=float) / r["_ds"] ** 2
        ax.plot(np.array(r["rot"]), v - v[r["k_a"]], lw=1, label=f"var - var(t_a) {label(r)}")
        m = np.array(r["msd"], dtype=float) / r["_ds"] ** 2
        ax.plot(np.array(r["rot"]), m - m[r["k_a"]], "--", lw=1, label="MSD - MSD(t_a)")
    ax.set_xlabel("rotations")
    ax.set_ylabel("d_S^2")
    ax.set_title("spreading of the pulse (profile) and of its grains (MSD)", fontsize=9)
    ax.legend(fontsize=6)
    save(fig, "variance_vs_msd.png")
    # 12. the drift: <x - x0> of every realisation, against the scale that independent diffusion
    # of the tracked grains would give (3 sqrt(MSD_c / N))
    dr = [r for r in runs if r["kind"] == "pulse" and r.get("mean_dx") is not None]
    if dr:
        d = J["groups"][dr[0]["group"]]["d_small"]
        fig, ax = plt.subplots(figsize=(6.5, 3.8))
        seen = {}  # a run's place in its group (the group's drift lists its files in order)
        for r in dr:
            rot = np.array(r["rot"])
            line, = ax.plot(rot, np.array(r["mean_dx"], dtype=float) / d, lw=1, label=label(r))
            g = r["group"]
            k = seen[g] = seen.get(g, -1) + 1
            tp = (J["groups"][g].get("drift") or {}).get("turning_points") or []
            if k < len(tp) and tp[k]:
                t = np.array(tp[k], dtype=float)
                ax.plot(t[:, 0], t[:, 1] / d, "o", ms=4, mfc="none", color=line.get_color())
        r = dr[0]
        noise = 3 * np.sqrt(np.maximum(np.array(r["msd_c"], dtype=float), 0) / max(r["tracked"], 1))
        ax.fill_between(np.array(r["rot"]), -noise / d, noise / d, color="grey", alpha=0.3,
                        label="3 sqrt(MSD_c / N): independent grains")
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xlabel("rotations")
        ax.set_ylabel("<x - x0> of the pulse (d_S)")
        ax.set_title("the pulse's mean position, per realisation (o: its turning points)",
                     fontsize=9)
        ax.legend(fontsize=6)
        save(fig, "drift_series.png")
        # 13. the spreading about the pulse's own mean, raw: the profile variance and
        # MSD_c = MSD - <x - x0>^2 on log-log, each run's window marked, slopes 1 and 2/3 beside
        fig, axs = plt.subplots(1, 2, figsize=(10, 3.8))
        for r, col in zip(dr, plt.cm.tab10(np.arange(len(dr)) % 10)):
            rot = np.array(r["rot"])
            ok = rot > 0
            for axx, key, fit in ((axs[0], "profile_var", "alpha_v"), (axs[1], "msd_c", "beta_c")):
                y = np.array(r[key], dtype=float) / d ** 2
                f = r.get(fit)
                axx.plot(rot[ok], np.where(y[ok] > 0, y[ok], np.nan), lw=1, color=col,
                         label=f"{label(r)} ({fit} {f:.3f})" if f is not None else label(r))
                kb = min(r["k_b"], len(rot)) - 1
                axx.plot([rot[r["k_a"]], rot[kb]], [y[r["k_a"]], y[kb]], "|", ms=12, color=col)
        for axx, what in zip(axs, ("profile variance about its mean", "MSD - <x - x0>^2")):
            axx.set_xscale("log"), axx.set_yscale("log")
            lo, hi = axx.get_xlim()
            xs = np.array([max(lo, 1.0), hi])
            yl = axx.get_ylim()
            y0 = np.sqrt(yl[0] * yl[1])
            axx.plot(xs, y0 * xs / xs[0], "k--", lw=0.8, label="slope 1 (t^1/2)")
            axx.plot(xs, y0 * (xs / xs[0]) ** (2 / 3), "k:", lw=0.8, label="slope 2/3 (t^1/3)")
            axx.set_xlabel("rotations")
            axx.set_ylabel(f"{what} (d_S^2)")
            axx.legend(fontsize=6)
        fig.suptitle("the pulse's spreading about its own mean (| : each run's window)", fontsize=9)
        save(fig, "spreading.png")
    # 11. D(c) from the fluxes, against the constant D of the MSD and of the profile's variance
    pr = [r for r in runs if r["kind"] == "pulse"
          and np.isfinite(np.array(r.get("dc_bin") or [], dtype=float)).any()]
    if pr:
        fig, ax = plt.subplots(figsize=(6, 4))
        for r in pr:
            e = np.array(r["dc_edges"], dtype=float)
            cb = np.sqrt(e[:-1] * e[1:])
            Db = np.array(r["dc_bin"], dtype=float) * r["period"] / r["_ds"] ** 2
            ax.plot(cb, Db, "o-", ms=4, lw=1, label=f"fluxes, {label(r)}")
        r = pr[0]
        u = r["period"] / r["_ds"] ** 2  # m^2/s -> d_S^2 per rotation
        e = np.array(r["dc_edges"], dtype=float)
        ok = np.isfinite(np.array(r["dc_bin"], dtype=float))
        lo, hi = (e[:-1][ok].min(), e[1:][ok].max()) if ok.any() else (0.05, 20)
        cc = np.logspace(np.log10(lo), np.log10(hi), 50)
        if r.get("Dc_D0") is not None and r.get("Dc_m") is not None:
            ax.plot(cc, r["Dc_D0"] * cc ** r["Dc_m"] * u, "k--", lw=1,
                    label=f"fit D0 (cL)^m, m = {fmt(r['Dc_m'], '.2f')}")
        if r.get("D") is not None:
            ax.axhline(r["D"] * u, color="C3", ls=":",
                       label=f"MSD slope D = {fmt(r['D'], '.3g')} m^2/s")
        if r.get("D_profile") is not None:
            ax.axhline(r["D_profile"] * u, color="C4", ls="-.",
                       label=f"profile variance D = {fmt(r['D_profile'], '.3g')} m^2/s")
        ax.set_xscale("log")
        ax.set_xlabel("c L (1 = uniform)")
        ax.set_ylabel("D (d_S^2 per rotation)")
        ax.set_title("does D depend on the concentration? (flux estimate, over the window)",
                     fontsize=9)
        ax.legend(fontsize=6)
        save(fig, "diffusivity_c.png")
    # 15. the profile's shape against time (issue 30 (c)): excess kurtosis of every realisation,
    # their mean +- SE where they share the time axis, and what constant-D diffusion from the
    # window's first profile gives
    kr = [r for r in runs if r["kind"] == "pulse" and r.get("kurtosis") is not None]
    if kr:
        fig, ax = plt.subplots(figsize=(6.5, 3.8))
        for r, col in zip(kr, plt.cm.tab10(np.arange(len(kr)) % 10)):
            rot = np.array(r["rot"])
            ax.plot(rot, np.array(r["kurtosis"], dtype=float), lw=0.8, color=col, label=label(r))
            ax.plot(rot, np.array(r["kurtosis_constant_D"], dtype=float), lw=0.8, ls="--",
                    color=col)
        n = min(len(r["rot"]) for r in kr)
        if len(kr) >= 2:
            K = np.array([np.array(r["kurtosis"][:n], dtype=float) for r in kr])
            m, se = np.nanmean(K, 0), np.nanstd(K, 0, ddof=1) / np.sqrt(len(kr))
            rot = np.array(kr[0]["rot"][:n])
            ax.fill_between(rot, m - se, m + se, color="k", alpha=0.25,
                            label=f"mean +- SE (n = {len(kr)}, {len(kr) - 1} dof)")
        ax.axhline(0, color="k", lw=0.6)
        ax.axhline(-1.2, color="grey", lw=0.6, ls=":")
        ax.set_xlabel("rotations")
        ax.set_ylabel("excess kurtosis of c(x)")
        ax.set_ylim(-1.4, 1.0)
        ax.set_title("the profile's shape (0 Gaussian, -1.2 flat top; dashed: constant D from t_a)",
                     fontsize=8)
        ax.legend(fontsize=6)
        save(fig, "shape.png")
    # 14. the exponent over a grid of sub-windows (issue 30 (a)): each cell the pooled alpha
    # (half the log-log slope of var - var(0)) with its 95 % interval; the laws' gap beside
    for g, G in enumerate(groups):
        W = G.get("window_grid") or {}
        A = W.get("alpha") or []
        if not A or not W.get("cells"):
            continue
        s, e = np.array(W["starts_rot"], dtype=float), np.array(W["ends_rot"], dtype=float)
        M = np.array([row["mean"] for row in A], dtype=float)
        lo = np.array([row["lo"] for row in A], dtype=float)
        hi = np.array([row["hi"] for row in A], dtype=float)
        e, M, lo, hi = e[::-1], M[:, ::-1], lo[:, ::-1], hi[:, ::-1]  # ends upwards
        fig, ax = plt.subplots(figsize=(6.2, 4.6))
        im = ax.imshow(M.T, origin="lower", cmap="coolwarm", vmin=1 / 3 - 1 / 12, vmax=0.5 + 1 / 12,
                       aspect="auto")
        for i in range(len(s)):
            for j in range(len(e)):
                if np.isfinite(M[i, j]):
                    ax.text(i, j, f"{M[i, j]:.3f}\n[{lo[i, j]:.2f}, {hi[i, j]:.2f}]",
                            ha="center", va="center", fontsize=7)
        ax.set_xticks(range(len(s)), [f"{v:.3g}" for v in s])
        ax.set_yticks(range(len(e)), [f"{v:.3g}" for v in e])
        ax.set_xlabel("sub-window start (rotations)")
        ax.set_ylabel("sub-window end (rotations)")
        cb = fig.colorbar(im, ax=ax)
        cb.set_label("alpha (1/3 blue, 1/2 red)")
        n = W.get("n", 0)
        kind = {"both": "cannot tell 1/2 from 1/3"}.get(W.get("kind"), W.get("kind"))
        ax.set_title(f"width ~ t^alpha over sub-windows: {kind} "
                     f"(range {W.get('min', float('nan')):.3f}-{W.get('max', float('nan')):.3f}; "
                     f"n = {n}, {max(n - 1, 0)} dof, 95 % intervals)", fontsize=8)
        save(fig, "window_grid.png" if len(groups) == 1 else f"window_grid_{g}.png")


if __name__ == "__main__":
    main()
