#!/usr/bin/python3
"""Axial banding of a mixture (issue 33's worked example, profiles/banding-L120.ini): what the
record says about radial segregation, axial bands and their coarsening, from its series and
profiles alone.

Measured (each says what it is; one realisation, so every spread is that of one run's samples):
* the radial core index (series/segregation_core, small / large grains' mean distance from the
  bed's centre): its plateau (mean over the run's last half) and the rotations it takes to cover
  90 % of the way from its start to the plateau;
* the axial profile: the small grains' share of the grain volume in bins of output.band_bin d_S;
  its variance over a random mixture's counting noise, with and without the plates' bins (the binomial variance of each
  bin's grains, volume-weighted), which Lacey's index folds in, against rotations; the ends' share
  (the bins at the plates) against the middle half's; the bins' pattern kept over time (the
  correlation of the deviation profile at rotation r with that at the end, against the null
  model's: two independent random mixtures correlate at 0 +- 1/sqrt(bins));
* the in-situ band count (3-sigma rule, series/bands) and its wavelength, per tens of rotations;
* the late profile: each bin's share over the run's last 100 rotations (or half), in four blocks
  (3 dof): the bins whose 95 % interval lies above or below the interior's mean.

  banding_report.py RECORD.h5 --json OUT.json --md OUT.md [--plot OUT.png]
"""
import argparse
import json
import math

import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from analyze_plots import band_bin  # noqa: E402  (output.band_bin from a file's profile)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("record")
    ap.add_argument("--json", required=True)
    ap.add_argument("--md", required=True)
    ap.add_argument("--plot")
    a = ap.parse_args()
    with h5py.File(a.record, "r") as f:
        S = f["series"]
        rot = S["rotations"][()]
        n = len(rot)
        core = S["segregation_core"][()] if "segregation_core" in S else None
        lacey, bands = S["mixing_axial"][()], S["bands"][()]
        wl = S["band_wavelength"][()]
        angle, flow = S["angle_deg"][()], S["flow_thickness"][()]
        ns, nl = f["profiles/small"][()].astype(float), f["profiles/large"][()].astype(float)
        d = f["species/diameter"][()]
        counts = f["species/count"][()]
        m = band_bin(f)
        R = float(f["drum"].attrs["radius"])
        om = float(f["drum"].attrs["omega"])
        L = float(f["drum"].attrs["length"]) if "length" in f["drum"].attrs else None
        wall = float(f.attrs.get("record_wall_s", float("nan")))
        command = f.attrs.get("record_command", "")
    ds = float(d[0])
    q = (float(d[-1]) / ds) ** 3  # a large grain's volume in small grains'
    nb = ns.shape[1] // m
    bs = ns[:, : nb * m].reshape(n, nb, m).sum(axis=2)
    bl = nl[:, : nb * m].reshape(n, nb, m).sum(axis=2)
    vol = bs + q * bl
    share = np.where(vol > 0, bs / np.maximum(vol, 1e-300), np.nan)
    p = counts[0] / (counts[0] + q * counts[1])  # the bed's small volume share
    # a random mixture's variance of a bin's share: its grains drawn at random with the bed's
    # number fraction, each small grain 1 volume unit and each large q (delta method)
    fn = counts[0] / (counts[0] + counts[1])
    ng = bs + bl
    # var(share) = var(number fraction) x (d share / d number fraction)^2, the derivative of
    # f / (f + q (1 - f)) being q / (f + q (1 - f))^2, var(number fraction) = f (1 - f) / grains
    var0 = np.where(ng > 0, fn * (1 - fn) / np.maximum(ng, 1) * (q / (fn + q * (1 - fn)) ** 2) ** 2,
                    np.nan)
    dev = share - p
    excess = np.nanmean(dev ** 2, axis=1) / np.nanmean(var0, axis=1)  # 1: a random mixture
    inner = slice(2, nb - 2)  # without two bins at each plate (their large-rich zones)
    excess_in = (np.nanmean((share[:, inner] - np.nanmean(share[:, inner], axis=1, keepdims=True))
                            ** 2, axis=1) / np.nanmean(var0[:, inner], axis=1))
    ends = np.nanmean(share[:, [0, -1]], axis=1)
    mid = np.nanmean(share[:, nb // 4: nb - nb // 4], axis=1)
    # the pattern kept: the correlation of each sample's deviations with the last sample's, over
    # the interior (without two bins at each plate, whose large-rich zones would dominate it)
    dev = dev[:, 2: nb - 2]
    last = dev[-1] - np.nanmean(dev[-1])
    corr = np.array([np.nansum((r - np.nanmean(r)) * last) /
                     math.sqrt(np.nansum((r - np.nanmean(r)) ** 2) * np.nansum(last ** 2))
                     for r in dev])
    first = dev[0] - np.nanmean(dev[0])
    corr0 = np.array([np.nansum((r - np.nanmean(r)) * first) /
                      math.sqrt(np.nansum((r - np.nanmean(r)) ** 2) * np.nansum(first ** 2))
                      for r in dev])
    # the pattern's memory: each sample's deviations against those LAG rotations before
    lag = 50
    klag = int(round(lag / max(rot[1] - rot[0], 1e-9))) if n > 1 else 0
    corr_lag = np.full(n, np.nan)
    for k in range(klag, n):
        a0 = dev[k] - np.nanmean(dev[k]); b0 = dev[k - klag] - np.nanmean(dev[k - klag])
        corr_lag[k] = np.nansum(a0 * b0) / math.sqrt(np.nansum(a0 ** 2) * np.nansum(b0 ** 2))
    null_sd = 1 / math.sqrt(nb - 4)
    # the late profile: the share per bin averaged over the run's last LATE rotations, in four
    # blocks of a quarter each (their spread: the SE of the mean, 3 dof, Student's t); a bin is
    # small-rich (large-rich) where its interval lies above (below) the interior bins' mean
    late_rot = min(100.0, rot[-1] / 2)
    kl = rot > rot[-1] - late_rot
    blocks = np.array_split(np.flatnonzero(kl), 4)
    bm = np.array([np.nanmean(share[b], axis=0) for b in blocks])
    late_mean, late_se = bm.mean(axis=0), bm.std(axis=0, ddof=1) / 2
    t3 = 3.182  # Student's t, 97.5 %, 3 dof
    ref = float(np.nanmean(late_mean[2: nb - 2]))
    xc = (np.arange(nb) + 0.5) * m - nb * m / 2  # bin centres, d_S
    late_rows = [{"x_dS": float(xc[k]), "share": float(late_mean[k]), "se": float(late_se[k]),
                  "lo": float(late_mean[k] - t3 * late_se[k]), "hi": float(late_mean[k] + t3 * late_se[k])}
                 for k in range(nb)]
    rich = [r for r in late_rows if r["lo"] > ref]
    poor = [r for r in late_rows if r["hi"] < ref]
    half = rot >= rot[-1] / 2
    out = {"record": a.record, "command": command, "record_wall_s": wall,
           "rotations": float(rot[-1]), "samples": int(n), "bins": int(nb), "bin_dS": m,
           "small_share": float(p), "counts": [int(c) for c in counts],
           "froude": om * om * R / 9.81, "radius_dS": R / ds}
    if core is not None:
        plateau = float(np.nanmean(core[half]))
        c0 = float(core[0])
        target = c0 + 0.9 * (plateau - c0)
        k90 = next((k for k in range(n) if (core[k] - target) * np.sign(plateau - c0) >= 0), None)
        out["core"] = {"start": c0, "plateau": plateau,
                       "plateau_sd": float(np.nanstd(core[half], ddof=1)),
                       "rotations_90": float(rot[k90]) if k90 is not None else None}
    out["angle_deg"] = {"mean": float(np.nanmean(angle[half])), "sd": float(np.nanstd(angle[half], ddof=1))}
    out["flow_thickness_dS"] = {"mean": float(np.nanmean(flow[half]) / ds),
                                "sd": float(np.nanstd(flow[half], ddof=1) / ds)}
    marks = sorted(set([1, 5, 10, 25, 50] + list(range(100, int(rot[-1]) + 1, 50)) + [int(rot[-1])]))
    rows = []
    for r in marks:
        if r > rot[-1] + 1e-9:
            continue
        w = (rot > r - 2.5) & (rot <= r + 1e-9) if r >= 5 else (np.abs(rot - r) < 0.3)
        rows.append({"rotation": r,
                     "excess_variance": float(np.nanmean(excess[w])),
                     "excess_variance_inner": float(np.nanmean(excess_in[w])),
                     "corr_with_start": float(np.nanmean(corr0[w])),
                     "lacey": float(np.nanmean(lacey[w])),
                     "bands": float(np.nanmean(bands[w])),
                     "ends_share": float(np.nanmean(ends[w])),
                     "middle_share": float(np.nanmean(mid[w])),
                     "corr_with_end": float(np.nanmean(corr[w])),
                     "corr_lag50": (float(np.nanmean(corr_lag[w])) if np.isfinite(corr_lag[w]).any()
                                    else None),
                     "core": float(np.nanmean(core[w])) if core is not None else None})
    out["rows"] = rows
    out["null_corr_sd"] = null_sd
    out["late_profile"] = {"rotations": [float(rot[-1] - late_rot), float(rot[-1])],
                           "interior_mean": ref, "bins": late_rows,
                           "small_rich_dS": [r["x_dS"] for r in rich],
                           "large_rich_dS": [r["x_dS"] for r in poor]}
    fin = np.isfinite(wl[half])
    out["band_samples_late"] = int((bands[half] > 0).sum())
    out["samples_late"] = int(half.sum())
    out["wavelength_late_dS"] = float(np.nanmean(wl[half][fin]) / ds) if fin.any() else None
    with open(a.json, "w") as fh:
        json.dump(out, fh, indent=1)
    lines = [f"# Axial banding: {a.record}", "",
             f"{counts[0]} small and {counts[1]} large grains ({p:.3f} of the grain volume small), "
             f"R = {R / ds:.3g} d_S, Froude {out['froude']:.3g}, {rot[-1]:.1f} rotations, {n} samples; "
             f"bins of {m} d_S ({nb} bins). One realisation: every spread is that of one run's samples.",
             ""]
    if core is not None:
        c = out["core"]
        lines.append(f"Radial core index: {c['start']:.3f} at the start, plateau {c['plateau']:.3f} "
                     f"(SD {c['plateau_sd']:.3f} over the last half's samples), 90 % of the way in "
                     f"{c['rotations_90']:.3g} rotations." if c["rotations_90"] is not None else
                     "Radial core index: no plateau reached.")
        lines.append("")
    lines.append(f"Dynamic angle {out['angle_deg']['mean']:.1f} deg (SD {out['angle_deg']['sd']:.1f}), "
                 f"flowing layer {out['flow_thickness_dS']['mean']:.2f} d_S "
                 f"(SD {out['flow_thickness_dS']['sd']:.2f}) over the last half.")
    lines += ["", "| rotations | axial variance / random mixture's: all bins, interior (without two at each plate) | "
              "Lacey | bands (3 sigma) | share at the plates | share, middle half | pattern's "
              "correlation with the start's, the end's, 50 rotations before | core index |",
              "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['rotation']} | {r['excess_variance']:.2f}, {r['excess_variance_inner']:.2f} | "
                     f"{r['lacey']:.4f} | {r['bands']:.2f} | "
                     f"{r['ends_share']:.3f} | {r['middle_share']:.3f} | {r['corr_with_start']:.2f}, "
                     f"{r['corr_with_end']:.2f}, "
                     + (f"{r['corr_lag50']:.2f}" if r["corr_lag50"] is not None else "n/a") + " | "
                     + (f"{r['core']:.3f}" if r["core"] is not None else "n/a") + " |")
    lines += ["", f"Rows: means over the 2.5 rotations up to each mark (the first, the sample at "
              f"rotation 1). The patterns' correlations are over the {nb - 4} interior bins (without two at "
              f"each plate); the null model: two independent random mixtures over them correlate at "
              f"0 +- {null_sd:.2f}. Samples of the last half with a "
              f"band: {out['band_samples_late']} of {int(half.sum())}."]
    fmtx = lambda rows: ", ".join(f"{r['x_dS']:+.0f} ({r['share']:.2f} [{r['lo']:.2f}, {r['hi']:.2f}])"
                                  for r in rows) or "none"
    lines += ["", f"The late profile (rotations {rot[-1] - late_rot:.0f}-{rot[-1]:.0f}, four blocks, "
              f"3 dof, 95 % intervals from Student's t; the interior bins' mean {ref:.3f}): small-rich "
              f"bins at x = {fmtx(rich)} d_S; large-rich bins at x = {fmtx(poor)} d_S."]
    with open(a.md, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axs = plt.subplots(2, 3, figsize=(16, 6.5), constrained_layout=True)
        ax = axs[0, 0]
        xe = np.arange(nb + 1) * m - nb * m / 2
        re = np.concatenate([[rot[0]], 0.5 * (rot[1:] + rot[:-1]), [rot[-1]]])
        span = max(float(np.nanmax(np.abs(share - p))), 1e-3)
        im = ax.pcolormesh(xe, re, share, cmap="RdBu_r", vmin=p - span, vmax=p + span,
                           shading="flat", rasterized=True)
        fig.colorbar(im, ax=ax, label="small grains' volume share")
        ax.set_xlabel(f"x (d_S), bins of {m} d_S")
        ax.set_ylabel("rotations")
        ax.set_title("the axial profile against time (red: small-rich)", fontsize=9)
        ax = axs[0, 1]
        ax.plot(rot, excess, lw=0.7, label="all bins")
        ax.plot(rot, excess_in, lw=0.7, label="interior (without two bins at each plate)")
        ax.legend(fontsize=7, loc="upper left")
        ax.axhline(1, color="gray", ls=":", lw=0.8)
        ax.set_xlabel("rotations")
        ax.set_ylabel("axial variance / a random mixture's")
        ax2 = ax.twinx()
        ax2.plot(rot, bands, color="C3", lw=0.6, alpha=0.7)
        ax2.set_ylabel("bands (3-sigma rule)", color="C3")
        ax.set_title("axial segregation against a random mixture, and the band count", fontsize=9)
        ax = axs[1, 0]
        if core is not None:
            ax.plot(rot, core, lw=0.7, label="radial core index")
        ax.plot(rot, ends / p, lw=0.7, label="share at the plates / bed's")
        ax.plot(rot, mid / p, lw=0.7, label="share, middle half / bed's")
        ax.axhline(1, color="gray", ls=":", lw=0.8)
        ax.set_xlabel("rotations")
        ax.set_ylabel("ratio")
        ax.legend(fontsize=7)
        ax.set_title("radial core, the plates' and the middle's shares", fontsize=9)
        ax = axs[1, 1]
        ax.plot(rot, corr0, lw=0.7, label="with the start's")
        ax.plot(rot, corr, lw=0.7, label="with the end's")
        ax.plot(rot, corr_lag, lw=0.7, label=f"with the pattern {lag} rotations before")
        ax.axhspan(-2 * null_sd, 2 * null_sd, color="gray", alpha=0.25,
                   label="two random mixtures, +-2 SD")
        ax.set_xlabel("rotations")
        ax.set_ylabel("correlation of the axial patterns")
        ax.legend(fontsize=7)
        ax.set_title("does the start's random pattern persist, and when is the end's set?", fontsize=9)
        ax = axs[0, 2]
        ax.errorbar(xc, late_mean, yerr=t3 * late_se, fmt="o", ms=3, capsize=2,
                    label="mean over 4 blocks, 95 % (3 dof)")
        ax.axhline(ref, color="gray", ls=":", lw=0.8, label=f"interior mean {ref:.3f}")
        ax.axhline(p, color="C3", ls="--", lw=0.6, label=f"bed's share {p:.2f}")
        ax.set_xlabel("x (d_S)")
        ax.set_ylabel("small grains' volume share")
        ax.set_title(f"the late profile, rotations {rot[-1] - late_rot:.0f}-{rot[-1]:.0f}", fontsize=9)
        ax.legend(fontsize=7)
        axs[1, 2].axis("off")
        fig.savefig(a.plot, dpi=100)
        print(f"figure: {a.plot}")


if __name__ == "__main__":
    main()
