#!/usr/bin/python3
"""The paper's drum at several rotation rates (issue 33): the dynamic angle of repose, the flowing
layer's thickness and the free surface's streamwise velocity against the Froude number
omega^2 R / g, from the runs' records (series angle_deg, flow_thickness, surface_velocity), and where the
records hold it the velocity profile across the surface (series flow_profile: the mean over
rotations 1 to the end, in omega R, against the depth in d_S).

Each quantity is the mean of its per-rotation means over rotations 1 to the run's end (the first
rotation is the grid's collapse), +- the SD of those per-rotation means: n rotations of one run,
n - 1 dof, consecutive rotations of one realisation, so a spread, not an interval.

  regimes_report.py RECORD.h5 [...] --json OUT.json [--plot OUT.png]
"""
import argparse
import json
import math
import sys

import h5py
import numpy as np


def per_rotation(rot, v, first=1.0):
    out = []
    k = math.floor(first)
    while k + 1 <= rot[-1] + 0.01:  # the last sample falls a step short of a whole rotation
        m = (rot >= k) & (rot < k + 1) & np.isfinite(v)
        if m.any():
            out.append(float(v[m].mean()))
        k += 1
    return np.array(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("records", nargs="+")
    ap.add_argument("--json", required=True)
    ap.add_argument("--plot")
    a = ap.parse_args()
    rows = []
    for path in a.records:
        with h5py.File(path, "r") as f:
            R = float(f["drum"].attrs["radius"])
            om = float(f["drum"].attrs["omega"])
            ds = float(f["species/diameter"][0])
            s = f["series"]
            rot = s["rotations"][()]
            row = {"record": path, "rotation_rate": om / (2 * math.pi), "froude": om * om * R / 9.81,
                   "rotations": float(rot[-1]), "d_small": ds, "radius": R}
            if "flow_profile" in s:  # records made since the profile was measured (issue 33)
                fp = s["flow_profile"][()][rot >= 1.0] / (om * R)
                with np.errstate(all="ignore"):
                    row["flow_profile_over_omegaR"] = [None if not np.isfinite(v) else float(v)
                                                       for v in np.nanmean(fp, axis=0)]
                    row["flow_profile_sd"] = [None if not np.isfinite(v) else float(v)
                                              for v in np.nanstd(fp, axis=0, ddof=1)]
                row["flow_profile_depth_dS"] = [(k + 0.5) * 0.5 for k in range(fp.shape[1])]
            for key, name, scale in (("angle_deg", "angle_deg", 1.0),
                                     ("flow_thickness", "flow_thickness_dS", 1.0 / ds),
                                     ("surface_velocity", "surface_velocity_over_omegaR",
                                      1.0 / (om * R))):
                pr = per_rotation(rot, s[key][()] * scale)
                row[name] = {"mean": float(pr.mean()) if len(pr) else None,
                             "sd": float(pr.std(ddof=1)) if len(pr) > 1 else None,
                             "n": len(pr), "dof": max(len(pr) - 1, 0)}
        rows.append(row)
    rows.sort(key=lambda r: r["froude"])
    with open(a.json, "w") as fh:
        json.dump({"what": __doc__.split("\n\n")[1].replace("\n", " "), "rows": rows}, fh, indent=1)
    print(f"{'rev/s':>6} {'Froude':>7}  {'angle (deg)':>16}  {'flowing layer (d_S)':>20}  "
          f"{'surface v / (omega R)':>22}  n")
    for r in rows:
        cell = lambda q: f"{r[q]['mean']:.3g} +- {r[q]['sd']:.2g}" if r[q]["sd"] is not None \
            else "n/a"
        print(f"{r['rotation_rate']:6.3g} {r['froude']:7.3g}  {cell('angle_deg'):>16}  "
              f"{cell('flow_thickness_dS'):>20}  {cell('surface_velocity_over_omegaR'):>22}  "
              f"{r['angle_deg']['n']} rotations ({r['angle_deg']['dof']} dof)")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        plt.rcParams.update({"figure.constrained_layout.use": True})
        prof = [r for r in rows if "flow_profile_over_omegaR" in r]
        fig, axs = plt.subplots(1, 4 if prof else 3, figsize=(14.5 if prof else 11, 3.4))
        fr = [r["froude"] for r in rows]
        for ax, q, lab in zip(axs, ("angle_deg", "flow_thickness_dS", "surface_velocity_over_omegaR"),
                              ("dynamic angle (degrees)", "flowing layer thickness (d_S)",
                               "surface velocity / (omega R)")):
            ax.errorbar(fr, [r[q]["mean"] for r in rows], yerr=[r[q]["sd"] or 0 for r in rows],
                        fmt="o-", capsize=3)
            ax.set_xscale("log")
            ax.set_xlabel("Froude number omega^2 R / g")
            ax.set_ylabel(lab)
        if prof:
            ax = axs[3]
            for r in prof:
                v = np.array([np.nan if x is None else x for x in r["flow_profile_over_omegaR"]])
                ax.plot(v, r["flow_profile_depth_dS"], "o-", ms=2.5, lw=1,
                        label=f"{r['rotation_rate']:.3g} rev/s (Fr {r['froude']:.2g})")
            ax.axvline(0, color="gray", lw=0.6)
            ax.invert_yaxis()
            ax.set_xlabel("streamwise velocity / (omega R)")
            ax.set_ylabel("depth below the surface (d_S)")
            ax.set_title("velocity profiles, rotations 1-4", fontsize=8)
            ax.legend(fontsize=7)
        fig.suptitle("the paper's L = 60 d_S drum at three rotation rates (bars: SD of the "
                     "per-rotation means of one run)", fontsize=9)
        fig.savefig(a.plot, dpi=90, bbox_inches="tight")
        print(f"figure: {a.plot}")


if __name__ == "__main__":
    sys.exit(main())
