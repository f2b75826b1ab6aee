"""Collective motion of a drum bed, from tumble's output or LAMMPS's series (bench/in.motion.lmp),
and distances between two such records over a window. Used by bench/lammps_accuracy.sh and
bench/accuracy_sweep.py.

The quantities (SPEC §2 (c), issue 8): omega, the grains' mean orbital angular velocity about the
drum axis, <(y v_z - z v_y)/(y^2 + z^2)> (rad/s); the bed's centre of mass (y, z) (m); the kinetic
energy, translational + rotational (J); and, in steady rotation, the dynamic angle (degrees)."""
import math

import numpy as np

QUANTITIES = ("omega", "com_y", "com_z", "ke", "angle")


def load_tumble(path):
    import h5py
    with h5py.File(path, "r", swmr=True) as f:
        s = f["series"]
        t = s["time"][:]
        com = s["com"][:]
        rec = {
            "time": t,
            "omega": s["omega_orbit"][:] if "omega_orbit" in s else np.full_like(t, np.nan),
            "com_y": com[:, 1],
            "com_z": com[:, 2],
            "ke": s["ke_trans"][:] + s["ke_rot"][:],
            "angle": s["angle_deg"][:],
            "inside": s["inside"][:],
            "msd": s["msd"][:, 0],
            "rotations": s["rotations"][:],
        }
        rec["grains"] = int(f.attrs.get("grains", 0)) if "grains" in f.attrs else None
    return rec


# the columns of a compact record of bench/accuracy_sweep.py (results/accuracy/series/NAME.csv)
RECORD_COLS = ("time", "omega", "com_y", "com_z", "ke", "angle", "msd", "inside")


def load_record(path):
    """A compact record of bench/accuracy_sweep.py."""
    a = np.loadtxt(path, delimiter=",", comments="#", ndmin=2)
    return {q: a[:, k] for k, q in enumerate(RECORD_COLS[:a.shape[1]])}


def load_any(path):
    if path.endswith(".h5"):
        return load_tumble(path)
    if path.endswith(".csv"):
        return load_record(path)
    return load_lammps(path)


def load_lammps(path):
    a = np.loadtxt(path, comments="#")
    a = a[np.argsort(a[:, 0], kind="stable")]
    return {
        "time": a[:, 0],
        "omega": a[:, 1],
        "com_y": a[:, 2],
        "com_z": a[:, 3],
        "ke": a[:, 4] + a[:, 5],
        "angle": np.degrees(np.arctan2(a[:, 2], -a[:, 3])),
        "inside": a[:, 6],
    }


def at(rec, q, times):
    """rec's quantity q interpolated at times (NaN outside rec's range)."""
    t = rec["time"]
    v = np.interp(times, t, rec[q], left=np.nan, right=np.nan)
    return v


def distance(rec, ref, t0, t1, n=200):
    """Root mean square difference to ref over [t0, t1] for omega (rad/s), the centre of mass
    (|d com_yz|, mm), and the kinetic energy relative to ref's mean over the window; plus the
    difference of the window means of the angle (degrees) and of the kinetic energy (relative)."""
    times = np.linspace(t0, t1, n)
    out = {}
    d = at(rec, "omega", times) - at(ref, "omega", times)
    out["omega_rms"] = float(np.sqrt(np.nanmean(d * d)))
    dy = at(rec, "com_y", times) - at(ref, "com_y", times)
    dz = at(rec, "com_z", times) - at(ref, "com_z", times)
    out["com_rms_mm"] = float(1e3 * np.sqrt(np.nanmean(dy * dy + dz * dz)))
    kr = at(ref, "ke", times)
    dk = at(rec, "ke", times) - kr
    out["ke_rms_rel"] = float(np.sqrt(np.nanmean(dk * dk)) / np.nanmean(kr))
    out["angle_mean_diff"] = float(np.nanmean(at(rec, "angle", times)) - np.nanmean(at(ref, "angle", times)))
    out["ke_mean_rel"] = float(np.nanmean(at(rec, "ke", times)) / np.nanmean(kr) - 1.0)
    return out


def window_mean(rec, q, t0, t1):
    m = (rec["time"] >= t0) & (rec["time"] <= t1)
    return float(np.mean(rec[q][m])) if m.any() else math.nan


def fit_D(rec, r0, r1):
    """D from <x^2> = 2 D t + c, least squares over rotations [r0, r1] (m^2/s)."""
    m = (rec["rotations"] >= r0) & (rec["rotations"] <= r1) & np.isfinite(rec["msd"])
    if m.sum() < 3:
        return math.nan
    slope = np.polyfit(rec["time"][m], rec["msd"][m], 1)[0]
    return float(slope / 2.0)
