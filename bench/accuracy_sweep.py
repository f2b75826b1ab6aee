#!/usr/bin/python3
"""Speed against error of every numerical choice for the paper's model (issue 8, SPEC §2 (c), §5).

Stages, each resumable (a run whose output is complete is not run again):
  reference  the paper's law with the explicit dashpot at dt = t_c/900 and t_c/1800 (stable for a
             single contact of every pair present: gamma_t dt/m_t < 2), over WINDOW seconds from the
             profile's bed at rest; their distance to each other is the convergence evidence.
  floor      the same law at the paper's dt from beds perturbed by 1e-4 d (scene.jitter, 3 seeds):
             the distance between runs that differ only by chaos, the floor of every distance.
  fixed      every treatment x dt from the same bed at rest: distance to the finest reference.
  steady     every treatment at a few dt, WINDOW seconds from a rotating bed (a checkpoint of a
             long run at the paper's dt, --steady-bed): the dynamic angle and kinetic energy in
             steady rotation against the reference from the same bed.
  rest       a bed of small grains in a drum at rest, 6 s from the grid, four treatments at the
             paper's dt and the explicit one at t_c/100: the kinetic energy its chattering leaves
             (the grid's collapse takes a few seconds, hence the length).
  models     the paper's printed stiffness law and the clamped damping at the paper's dt (model
             changes, measured on the same scale as the numerical errors).
Writes OUT/sweep.json, OUT/table.md and OUT/speed_vs_error.png.

usage: bench/accuracy_sweep.py [--quick] [--tumble build/tumble] [--out DIR] [--threads N]
                               [--steady-bed CKPT] [--stages reference,floor,fixed,steady,rest,models]
  --records: run nothing, rebuild table and figure from the compact records in OUT/series
  (e.g. bench/accuracy_sweep.py --records --out results/accuracy --steady-bed x).
  --quick: the demo scene, a 0.5 s window, four treatments at two dt (about 3 minutes on 1 core);
  the full sweep (pulse-L60, 2 s windows, 8 treatments x 5 dt) takes about 2 hours of one core.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import motion  # noqa: E402

FULL = {
    "profile": "profiles/pulse-L60.ini",
    "window": 2.0,
    "ref_spc": [900, 1800],
    "spc": [10, 20, 30, 50, 100],
    # limited:Z and implicit:Z differ by 1-2 % in g_t at the paper's dt (gamma_t dt/m_t >> 1), so
    # limited is swept at Z = 1 and 6 only, implicit at every Z
    "treatments": (["explicit"] + [f"implicit:{z}" for z in (1, 2, 3, 6, 12)] +
                   [f"limited:{z}" for z in (1, 6)]),
    "steady_spc": [10, 30],
    "steady_ref_spc": 900,
    "floor_seeds": [1, 2, 3],
    "rest_spc": [100],
    "rest_s": 6.0,
    "rest_treatments": ["explicit", "implicit:1", "implicit:6", "limited:6"],
}
QUICK = {
    "profile": "profiles/demo.ini",
    "window": 0.5,
    "ref_spc": [300, 600],
    "spc": [10, 30],
    "treatments": ["explicit", "implicit:1", "implicit:6", "limited:6"],
    "steady_spc": [30],
    "steady_ref_spc": 300,
    "floor_seeds": [1, 2],
    "rest_spc": [100],
    "rest_s": 2.0,
    "rest_treatments": ["explicit", "implicit:1", "implicit:6", "limited:6"],
}


def sets_of(treatment):
    t, _, z = treatment.partition(":")
    s = ["contact.tangential=" + t]
    if z:
        s.append("contact.coordination=" + z)
    return s


class Runner:
    def __init__(self, a, cfg):
        self.a, self.cfg = a, cfg
        os.makedirs(a.out, exist_ok=True)
        self.rate = None

    def run(self, name, sets, seconds, bed=None, rate=None):
        """One tumble run (skipped if its output is complete); returns (record, speed info).
        rate: rotation rate (rev/s) of the run when a --set changes it (0: a drum at rest)."""
        h5 = os.path.join(self.a.out, name + ".h5")
        log = os.path.join(self.a.out, name + ".log")
        if self.a.records:  # regenerate from the compact records alone (results/accuracy)
            return self.load_compact(name)
        done = os.path.exists(h5) and os.path.exists(log) and "summary:" in open(log).read()
        if done:  # a run stopped by a signal also prints its summary: check that it got to the end
            rec = motion.load_tumble(h5)
            done = rec["time"][-1] >= seconds - 1e-3  # the last step is within dt/2 of it
        if done:
            if not os.path.exists(os.path.join(self.a.out, "series", name + ".csv")):
                self.compact(name, open(log).readline()[2:].strip(), rec, self.speed(log))
            return rec, self.speed(log)
        if rate is None:
            rate = 0.5
            for line in open(self.cfg["profile"]):
                m = re.match(r"\s*rotation_rate\s*=\s*([0-9.eE+-]+)", line)
                if m:
                    rate = float(m.group(1))
        per = rate if rate > 0 else 1.0  # tumble's period of a drum at rest is 1 s
        cmd = [self.a.tumble, "run", self.cfg["profile"], "--rotations", repr(seconds * per),
               "--threads", str(self.a.threads), "-o", h5, "--force",
               "--set", "run.sample_interval=" + repr(0.01 * per),
               "--set", "output.snapshot_interval=0", "--set", "output.checkpoint_interval=0",
               "--set", "output.checkpoint_wall=0"]
        if bed:
            cmd += ["--from", bed]
        for s in sets:
            cmd += ["--set", s]
        t0 = time.time()
        with open(log, "w") as f:
            f.write("# " + " ".join(cmd) + "\n")
            f.flush()
            rc = subprocess.call(cmd, stdout=f, stderr=f)
        print(f"  {name}: rc {rc}, {time.time() - t0:.0f} s", flush=True)
        if rc != 0:
            return None, self.speed(log)
        rec = motion.load_tumble(h5)
        self.compact(name, " ".join(cmd), rec, self.speed(log))
        return rec, self.speed(log)

    def compact(self, name, cmd, rec, speed):
        """The run's compact record (OUT/series/NAME.csv): the command, its speed, the series."""
        d = os.path.join(self.a.out, "series")
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, name + ".csv"), "w") as f:
            f.write("# " + cmd + "\n# speed " + json.dumps(speed) + "\n")
            f.write("# time_s,omega_orbit_rad_s,com_y_m,com_z_m,ke_J,angle_deg,msd_small_m2,inside\n")
            for k in range(len(rec["time"])):
                f.write(",".join(f"{rec[q][k]:.9g}" for q in motion.RECORD_COLS) + "\n")

    def load_compact(self, name):
        path = os.path.join(self.a.out, "series", name + ".csv")
        if not os.path.exists(path):
            print(f"  {name}: no record {path}", flush=True)
            return None, {}
        speed = {}
        with open(path) as f:
            for line in f:
                if line.startswith("# speed "):
                    speed = json.loads(line[8:])
                    break
        rec = motion.load_record(path)
        return rec, speed

    @staticmethod
    def speed(log):
        txt = open(log).read()
        m = re.search(r"summary: (\d+) steps, t = ([0-9.eE+-]+) s .* in ([0-9.eE+-]+) s: "
                      r"([0-9.eE+-]+) steps/s, ([0-9.eE+-]+) particle-steps/s", txt)
        if not m:
            return {}
        return {"steps": int(m.group(1)), "wall_s": float(m.group(3)),
                "pss": float(m.group(5)),
                "core_s_per_sim_s": float(m.group(3)) / float(m.group(2))}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--tumble", default="build/tumble")
    ap.add_argument("--out", default=None)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--steady-bed", default=None)
    ap.add_argument("--stages", default="reference,floor,fixed,steady,rest,models")
    ap.add_argument("--records", action="store_true",
                    help="run nothing: rebuild the table and figure from OUT/series/*.csv")
    a = ap.parse_args()
    cfg = QUICK if a.quick else FULL
    a.out = a.out or ("out/accuracy-quick" if a.quick else "out/accuracy")
    stages = a.stages.split(",")
    R = Runner(a, cfg)
    W = cfg["window"]
    res = {"profile": cfg["profile"], "window_s": W, "threads": a.threads, "fixed": {}, "steady": {},
           "models": {}, "floor": {}, "reference": {}, "rest": {}}
    print(f"# accuracy sweep: {cfg['profile']}, window {W} s, {a.threads} thread(s), out {a.out}")

    pending = []  # (result entry, record): distances to the reference, computed at the end

    # the chaos floor
    if "floor" in stages:
        base, _ = R.run("explicit-tc30", ["contact.tangential=explicit"], W)
        pert = []
        for seed in cfg["floor_seeds"]:
            rec, _ = R.run(f"floor-explicit-tc30-seed{seed}", ["contact.tangential=explicit",
                                                               "scene.jitter=0.0001",
                                                               f"scene.seed={seed}"], W)
            if rec is not None:
                pert.append(rec)
        ds = [motion.distance(p, base, 0, W) for p in pert]
        ds += [motion.distance(pert[i], pert[j], 0, W) for i in range(len(pert)) for j in range(i)]
        if ds:
            res["floor"] = {k: max(d[k] for d in ds) for k in ds[0]}
            print(f"# realisation spread (largest distance between runs of beds 1e-4 d apart): {res['floor']}")

    # every treatment x dt from the bed at rest
    if "fixed" in stages:
        for tr in cfg["treatments"]:
            for spc in cfg["spc"]:
                name = f"{tr.replace(':', '-Z')}-tc{spc}"
                sets = sets_of(tr) + [f"time.steps_per_contact={spc}"]
                rec, sp = (R.run("explicit-tc30", sets, W) if (tr, spc) == ("explicit", 30)
                           else R.run(name, sets, W))
                if rec is None:
                    res["fixed"][f"{tr}@{spc}"] = {"failed": True, "speed": sp}
                    continue
                res["fixed"][f"{tr}@{spc}"] = {"speed": sp}
                pending.append((res["fixed"][f"{tr}@{spc}"], rec))

    # steady rotation from a rotating bed
    if "steady" in stages and (a.steady_bed or a.records):
        sref, _ = R.run(f"steady-ref-explicit-tc{cfg['steady_ref_spc']}",
                        ["contact.tangential=explicit",
                         f"time.steps_per_contact={cfg['steady_ref_spc']}"], W, bed=a.steady_bed)
        t0 = 0.25 * W
        if sref is not None:
            res["steady"]["reference"] = {"angle": motion.window_mean(sref, "angle", t0, W),
                                          "ke": motion.window_mean(sref, "ke", t0, W),
                                          "omega": motion.window_mean(sref, "omega", t0, W)}
            for tr in cfg["treatments"]:
                for spc in cfg["steady_spc"]:
                    name = f"steady-{tr.replace(':', '-Z')}-tc{spc}"
                    rec, sp = R.run(name, sets_of(tr) + [f"time.steps_per_contact={spc}"], W,
                                    bed=a.steady_bed)
                    if rec is None:
                        res["steady"][f"{tr}@{spc}"] = {"failed": True}
                        continue
                    res["steady"][f"{tr}@{spc}"] = {
                        "angle": motion.window_mean(rec, "angle", t0, W),
                        "ke": motion.window_mean(rec, "ke", t0, W),
                        "omega": motion.window_mean(rec, "omega", t0, W),
                        "d": motion.distance(rec, sref, t0, W), "speed": sp}

    # a bed at rest in a drum at rest: what the chattering of each treatment leaves moving
    if "rest" in stages:
        rest_sets = ["scene.kind=mono", "scene.species=small", "drum.length=0.03",
                     "drum.rotation_rate=0", "run.max_overlap=0.3"]
        for tr, spc in [(t, 30) for t in cfg["rest_treatments"]] + [("explicit", x) for x in cfg["rest_spc"]]:
            name = f"rest-{tr.replace(':', '-Z')}-tc{spc}-{cfg['rest_s']:g}s"
            rec, sp = R.run(name, rest_sets + sets_of(tr) + [f"time.steps_per_contact={spc}"],
                            cfg["rest_s"], rate=0)
            if rec is None:
                res["rest"][f"{tr}@{spc}"] = {"failed": True}
                continue
            n = rec["inside"][-1]
            unit = 3.927e-5 * 9.81 * 0.005  # m g d of a small grain (J)
            tail = rec["time"] >= cfg["rest_s"] - 1.0  # the last second
            ke = float(rec["ke"][tail].mean()) / n
            T = cfg["rest_s"]
            m2 = [float(np.interp(x, rec["time"], rec["msd"])) for x in (T - 2.0, T)]
            res["rest"][f"{tr}@{spc}"] = {"ke_per_grain_mgd": ke / unit,
                                           "v_rms_mm_s": 1e3 * math.sqrt(2 * ke / 3.927e-5),
                                           "drift_D": (m2[1] - m2[0]) / 4.0}

    # model changes at the paper's dt
    if "models" in stages:
        for name, sets in (("model-printed-stiffness", ["contact.stiffness_law=printed"]),
                           ("model-clamped-damping", ["contact.damping=clamped"])):
            rec, sp = R.run(name + "-explicit-tc30", ["contact.tangential=explicit"] + sets, W)
            if rec is not None:
                res["models"][name] = {"speed": sp}
                pending.append((res["models"][name], rec))

    # reference and its convergence (run last: the longest runs, often made beforehand)
    refs = {}
    for spc in cfg["ref_spc"]:
        rec, sp = R.run(f"ref-explicit-tc{spc}", ["contact.tangential=explicit",
                                                  f"time.steps_per_contact={spc}"], W)
        if rec is not None:
            refs[spc] = rec
            res["reference"][spc] = {"speed": sp}
    if len(refs) < 1:
        sys.exit("no reference run")
    fine = max(refs)
    ref = refs[fine]
    if len(refs) == 2:
        coarse = min(refs)
        res["reference"]["convergence"] = motion.distance(refs[coarse], ref, 0, W)
        print(f"# reference t_c/{coarse} against t_c/{fine}: {res['reference']['convergence']}")

    for into, rec in pending:
        into["d"] = motion.distance(rec, ref, 0, W)

    with open(os.path.join(a.out, "sweep.json"), "w") as f:
        json.dump(res, f, indent=1, default=str)
    write_table(res, cfg, a.out)
    plot(res, cfg, a.out)


def fmt(x, p=3):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{p}f}"


def write_table(res, cfg, out):
    L = []
    fl = res.get("floor") or {}
    conv = res["reference"].get("convergence") or {}
    L.append(f"Scene {res['profile']}, {res['window_s']} s from the bed at rest, {res['threads']} "
             f"thread(s). Distances are root mean squares over the window against the reference "
             f"(explicit dashpot at t_c/{max(cfg['ref_spc'])}).\n")
    L.append("| | RMS d omega (rad/s) | RMS d COM (mm) | RMS d KE (rel.) |")
    L.append("|---|---|---|---|")
    if conv:
        L.append(f"| reference t_c/{min(cfg['ref_spc'])} vs t_c/{max(cfg['ref_spc'])} (convergence) | "
                 f"{fmt(conv['omega_rms'])} | {fmt(conv['com_rms_mm'], 2)} | {fmt(conv['ke_rms_rel'])} |")
    if fl:
        L.append(f"| realisation spread (beds 1e-4 d apart, largest of the pairs) | {fmt(fl['omega_rms'])} | "
                 f"{fmt(fl['com_rms_mm'], 2)} | {fmt(fl['ke_rms_rel'])} |")
    L.append("")
    L.append("| treatment | dt | RMS d omega (rad/s) | RMS d COM (mm) | RMS d KE (rel.) | "
             "M particle-steps/s | core-s per simulated s |")
    L.append("|---|---|---|---|---|---|---|")
    for tr in cfg["treatments"]:
        for spc in cfg["spc"]:
            r = res["fixed"].get(f"{tr}@{spc}")
            if not r:
                continue
            sp = r.get("speed") or {}
            if r.get("failed"):
                L.append(f"| {tr} | t_c/{spc} | failed | | | | |")
                continue
            d = r["d"]
            L.append(f"| {tr} | t_c/{spc} | {fmt(d['omega_rms'])} | {fmt(d['com_rms_mm'], 2)} | "
                     f"{fmt(d['ke_rms_rel'])} | {fmt(sp.get('pss', math.nan) / 1e6, 1)} | "
                     f"{fmt(sp.get('core_s_per_sim_s'), 1)} |")
    for name, r in res["models"].items():
        d = r["d"]
        L.append(f"| {name} (explicit) | t_c/30 | {fmt(d['omega_rms'])} | {fmt(d['com_rms_mm'], 2)} | "
                 f"{fmt(d['ke_rms_rel'])} | {fmt(r['speed'].get('pss', math.nan) / 1e6, 1)} | "
                 f"{fmt(r['speed'].get('core_s_per_sim_s'), 1)} |")
    st = res.get("steady") or {}
    if "reference" in st:
        sr = st["reference"]
        L.append("")
        L.append(f"Steady rotation: {res['window_s']} s from a rotating bed, means over the last "
                 f"75 % of the window. Reference (explicit, t_c/{cfg['steady_ref_spc']}): angle "
                 f"{sr['angle']:.2f} deg, KE {sr['ke'] * 1e3:.3f} mJ, omega {sr['omega']:+.3f} rad/s.\n")
        L.append("| treatment | dt | angle - ref (deg) | KE / ref - 1 | omega - ref (rad/s) | RMS d COM (mm) |")
        L.append("|---|---|---|---|---|---|")
        for tr in cfg["treatments"]:
            for spc in cfg["steady_spc"]:
                r = st.get(f"{tr}@{spc}")
                if not r:
                    continue
                if r.get("failed"):
                    L.append(f"| {tr} | t_c/{spc} | failed | | | |")
                    continue
                L.append(f"| {tr} | t_c/{spc} | {r['angle'] - sr['angle']:+.2f} | "
                         f"{r['ke'] / sr['ke'] - 1:+.3f} | {r['omega'] - sr['omega']:+.3f} | "
                         f"{fmt(r['d']['com_rms_mm'], 2)} |")
    rs = res.get("rest") or {}
    if rs:
        L.append("")
        L.append(f"A bed of small grains in a drum at rest (3 cm long, {cfg['rest_s']:g} s from the grid): "
                 "the kinetic energy the treatment leaves in the last second (per grain, in m g d of a "
                 "small grain), its rms speed, and the axial drift of the grains near x = 0 over the "
                 "last 2 s as a diffusivity, d<x^2>/dt / 2.\n")
        L.append("| treatment | dt | KE per grain / (m g d) | rms speed (mm/s) | axial drift (m^2/s) |")
        L.append("|---|---|---|---|---|")
        for k, r in rs.items():
            tr, spc = k.split("@")
            if r.get("failed"):
                L.append(f"| {tr} | t_c/{spc} | failed | | |")
            else:
                L.append(f"| {tr} | t_c/{spc} | {r['ke_per_grain_mgd']:.2e} | {r['v_rms_mm_s']:.3g} | "
                         f"{r.get('drift_D', math.nan):.2g} |")
    text = "\n".join(L) + "\n"
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(text)
    print(text)


def plot(res, cfg, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    marks = {"explicit": "o", "implicit": "s", "limited": "^"}
    # the cost of a dt: the median over the treatments at that dt (they run one kernel, so their
    # own timings differ only by the noise of the shared machine)
    cost = {}
    for spc in cfg["spc"]:
        v = sorted(r["speed"]["core_s_per_sim_s"] for k, r in res["fixed"].items()
                   if k.endswith(f"@{spc}") and r.get("speed"))
        if v:
            cost[spc] = v[len(v) // 2]
    for tr in cfg["treatments"]:
        xs, ys, zs = [], [], []
        for spc in cfg["spc"]:
            r = res["fixed"].get(f"{tr}@{spc}")
            if not r or r.get("failed") or spc not in cost or "d" not in r:
                continue
            xs.append(cost[spc])
            ys.append(r["d"]["omega_rms"])
            zs.append(r["d"]["com_rms_mm"])
        if xs:
            m = marks[tr.split(":")[0]]
            ax[0].plot(xs, ys, marker=m, label=tr, lw=1)
            ax[1].plot(xs, zs, marker=m, lw=1)
    fl = res.get("floor") or {}
    conv = res["reference"].get("convergence") or {}
    for k, axis in (("omega_rms", ax[0]), ("com_rms_mm", ax[1])):
        if fl:
            axis.axhline(fl[k], color="k", ls=":", lw=1,
                         label="realisation spread" if axis is ax[0] else None)
        if conv:
            axis.axhline(conv[k], color="grey", ls="--", lw=1,
                         label="reference convergence" if axis is ax[0] else None)
        axis.set_xscale("log")
        axis.set_yscale("log")
        for a_ in (axis.xaxis, axis.yaxis):
            a_.set_major_locator(matplotlib.ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
            a_.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            a_.set_minor_formatter(matplotlib.ticker.NullFormatter())
        axis.set_xlabel("cost: core-seconds per simulated second (median at each dt)")
    ax[0].set_ylabel("RMS error of the mean orbital angular velocity (rad/s)")
    ax[1].set_ylabel("RMS error of the bed's centre of mass (mm)")
    ax[0].legend(fontsize=7, ncol=2)
    fig.suptitle(f"{res['profile']}: speed against error ({res['window_s']} s from the bed at rest; "
                 f"points are dt = t_c/{', /'.join(map(str, cfg['spc']))})", fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "speed_vs_error.png")
    fig.savefig(path, dpi=110)
    print(f"# figure: {path}")


if __name__ == "__main__":
    main()
