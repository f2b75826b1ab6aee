#!/usr/bin/python3
"""Collective motion of several runs of one bed, the first taken as the reference: values at a few
times and the distance of each to the first over the window (bench/motion.py). Files: tumble
output (.h5), LAMMPS series (.txt from bench/in.motion.lmp) or the sweep's compact records (.csv).
usage: motion_compare.py [--plot PNG] [--times 0.166,0.332,0.5,1,2] REF OTHER..."""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import motion  # noqa: E402


def load(path):
    return motion.load_any(path)


def label(path):
    b = os.path.basename(path)
    return "LAMMPS" if b.endswith(".txt") else os.path.splitext(b)[0].replace("tumble-", "tumble ")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--plot")
    ap.add_argument("--times", default="0.166,0.332,0.5,1,2")
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    recs = [load(f) for f in a.files]
    t_end = min(r["time"][-1] for r in recs)
    times = [t for t in map(float, a.times.split(",")) if t <= t_end + 1e-9]
    print("| run | " + " | ".join(f"omega at {t:g} s" for t in times) +
          f" | COM y, z at {times[-1]:g} s (m) | RMS d omega (rad/s) | RMS d COM (mm) | RMS d KE (rel.) |")
    print("|---|" + "---|" * (len(times) + 4))
    ref = recs[0]
    for f, r in zip(a.files, recs):
        d = motion.distance(r, ref, 0.0, t_end)
        om = " | ".join(f"{motion.at(r, 'omega', np.array([t]))[0]:+.2f}" for t in times)
        cy, cz = (motion.at(r, q, np.array([times[-1]]))[0] for q in ("com_y", "com_z"))
        print(f"| {label(f)} | {om} | {cy:.4f}, {cz:.4f} | {d['omega_rms']:.3f} | "
              f"{d['com_rms_mm']:.2f} | {d['ke_rms_rel']:.3f} |")
    print(f"# distances: root mean square over 0 - {t_end:g} s against {label(a.files[0])}")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 3, figsize=(13, 3.6))
        for f, r in zip(a.files, recs):
            ax[0].plot(r["time"], r["omega"], label=label(f), lw=1.2)
            ax[1].plot(r["time"], 1e3 * r["com_y"], lw=1.2)
            ax[2].plot(r["time"], r["ke"], lw=1.2)
        ax[0].set_ylabel("mean orbital angular velocity (rad/s)")
        ax[1].set_ylabel("centre of mass y (mm)")
        ax[2].set_ylabel("kinetic energy (J)")
        for x in ax:
            x.set_xlabel("time (s)")
        ax[0].legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.plot, dpi=110)
        print(f"# figure: {a.plot}")


if __name__ == "__main__":
    main()
