#!/usr/bin/python3
"""Picture of a tumble run: the grains seen along the drum axis (small red, large yellow) with the
free surface at the measured angle, and the time series of the angle and the kinetic energy.
usage: plot_demo.py PREFIX   (reads PREFIX.final.csv and PREFIX.series.csv, writes PREFIX.png)"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import PatchCollection
from matplotlib.patches import Circle

prefix = sys.argv[1] if len(sys.argv) > 1 else "out/demo"
g = np.genfromtxt(prefix + ".final.csv", delimiter=",", names=True)
s = np.genfromtxt(prefix + ".series.csv", delimiter=",", names=True)
R = float(sys.argv[2]) if len(sys.argv) > 2 else 0.1

fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.8))
order = np.argsort(g["x"])  # far grains first
circles = [Circle((g["y"][i], g["z"][i]), g["radius"][i]) for i in order]
colors = ["#d62728" if g["species"][i] == 0 else "#f2c12e" for i in order]
a.add_collection(PatchCollection(circles, facecolors=colors, edgecolors="k", linewidths=0.2))
a.add_patch(Circle((0, 0), R, fill=False, lw=1.5))
ang = np.radians(s["angle_deg"][-1])
# the surface is perpendicular to the direction from the axis to the bed's centre of mass; place it
# at the grains closest to the axis along that direction (2nd percentile, to skip flying grains)
n = np.array([s["com_y_m"][-1], s["com_z_m"][-1]])
n /= np.linalg.norm(n)
p = np.percentile(g["y"] * n[0] + g["z"] * n[1], 2) - g["radius"].max()
t = np.array([-n[1], n[0]])
half = np.sqrt(max(R * R - p * p, 0))
ends = np.array([p * n + half * t, p * n - half * t])
a.plot(ends[:, 0], ends[:, 1], "b--", lw=1.2, label=f"free surface, {s['angle_deg'][-1]:.1f}°")
a.set_xlim(-1.05 * R, 1.05 * R)
a.set_ylim(-1.05 * R, 1.05 * R)
a.set_aspect("equal")
a.set_xlabel("y (m)")
a.set_ylabel("z (m)")
a.set_title(f"{prefix}: {len(g)} grains at t = {s['time_s'][-1]:.2f} s, seen along the axis")
a.legend(loc="upper left", fontsize=8)
b.plot(s["rotations"], s["angle_deg"], "b-", label="free-surface angle (deg)")
b.set_xlabel("rotations")
b.set_ylabel("angle (deg)", color="b")
b2 = b.twinx()
b2.semilogy(s["rotations"], s["ke_trans_J"] + s["ke_rot_J"] + 1e-12, "r-", lw=0.8)
b2.set_ylabel("kinetic energy (J)", color="r")
b.set_title("bed angle and kinetic energy")
fig.tight_layout()
fig.savefig(prefix + ".png", dpi=110)
print(f"plot_demo: wrote {prefix}.png (final angle {s['angle_deg'][-1]:.1f} degrees)")
