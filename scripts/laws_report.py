#!/usr/bin/python3
"""The paper's open question (issue 11): D and the collapse exponent of the pulse in L = 60 d_S with
four contact laws at matched restitution and friction, from compact records named LAW-sK.h5 (K the
realisation). Runs `tumble analyze` once per law over the same window, then writes the comparison
table (markdown), a JSON of every pooled number, and a figure: the small grains' mean squared
axial displacement and the profile's variance against rotations, per law (mean of realisations,
range shaded), and D and beta per law with their standard errors.
usage: scripts/laws_report.py TUMBLE OUTDIR PNG LAW=FILE,FILE... [LAW=...] [--window 5:15]
       [--speed JSON]  (JSON: {"LAW": {"1": pss, "2": pss}} from bench runs, particle-steps/s)"""
import argparse
import json
import os
import subprocess
import sys

import h5py
import numpy as np

KEYS = [("D", "D (m²/s)", "{:.3g}"), ("beta", "β (MSD exponent)", "{:.3f}"),
        ("beta_a", "β_a (after t_a)", "{:.3f}"), ("D_confined", "D, confined law", "{:.3g}"),
        ("alpha_var", "α from the variance", "{:.3f}"), ("alpha", "α (collapse)", "{:.3f}"),
        ("var_growth", "variance growth", "{:.3f}"), ("filling", "filling", "{:.3f}")]


def series(path):
    with h5py.File(path, "r") as f:
        s = f["series"]
        return s["rotations"][:], s["msd"][:, 0]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("tumble")
    ap.add_argument("outdir")
    ap.add_argument("png")
    ap.add_argument("laws", nargs="+")
    ap.add_argument("--window", default="5:15")
    ap.add_argument("--speed")
    a = ap.parse_args()
    os.makedirs(a.outdir, exist_ok=True)
    laws = []
    for spec in a.laws:
        name, files = spec.split("=", 1)
        laws.append((name, files.split(",")))
    speed = json.load(open(a.speed)) if a.speed else {}
    pooled = {}
    for name, files in laws:
        js = os.path.join(a.outdir, f"analysis-{name}.json")
        txt = subprocess.run([a.tumble, "analyze", *files, "--window", a.window, "--json", js],
                             capture_output=True, text=True)
        if txt.returncode != 0:
            sys.exit(f"analyze {name}: {txt.stderr}")
        open(os.path.join(a.outdir, f"analysis-{name}.txt"), "w").write(txt.stdout)
        g = json.load(open(js))["groups"][0]
        pooled[name] = {"files": files, "pooled": g["pooled"]}
    # table
    lines = [f"| law | runs | " + " | ".join(k[1] for k in KEYS) +
             " | Mps/s 1 thread | Mps/s 2 threads |",
             "|---|---|" + "---|" * len(KEYS) + "---|---|"]
    for name, files in laws:
        p = pooled[name]["pooled"]
        cells = []
        for k, _, fmt in KEYS:
            v = p.get(k)
            if not v or v.get("mean") is None:
                cells.append("–")
                continue
            se = v.get("se")
            cells.append(fmt.format(v["mean"]) + (f" ± {fmt.format(se)}" if se else ""))
        sp = speed.get(name, {})
        cells += [f"{sp['1'] / 1e6:.2f}" if "1" in sp else "–",
                  f"{sp['2'] / 1e6:.2f}" if "2" in sp else "–"]
        lines.append(f"| {name} | {len(files)} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append(f"± the standard error between realisations; window {a.window} rotations "
                 "(`tumble analyze --window`).")
    table = "\n".join(lines)
    open(os.path.join(a.outdir, "table.md"), "w").write(table + "\n")
    json.dump(pooled, open(os.path.join(a.outdir, "laws.json"), "w"), indent=1)
    print(table)
    # figure
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
    colors = ["k", "tab:blue", "tab:red", "tab:purple", "tab:green"]
    for c, (name, files) in zip(colors, laws):
        runs = [series(f) for f in files]
        n = min(len(r[0]) for r in runs)
        rot = runs[0][0][:n]
        m = np.array([r[1][:n] for r in runs]) / 0.005 ** 2
        ax[0].plot(rot, m.mean(0), color=c, label=f"{name} ({len(files)})")
        ax[0].fill_between(rot, m.min(0), m.max(0), color=c, alpha=0.2)
    w0, w1 = map(float, a.window.split(":"))
    for x in (w0, w1):
        ax[0].axvline(x, color="0.6", lw=0.8, ls=":")
    ax[0].set_xlabel("rotations")
    ax[0].set_ylabel("<Δx²> of the small grains / d_S²")
    shortest = min(series(f)[0][-1] for _, files in laws for f in files)
    ax[0].set_xlim(0, shortest)
    ax[0].set_ylim(0, None)
    ax[0].legend(fontsize=8)
    ax[0].set_title("mean squared axial displacement")
    for c, (name, files) in zip(colors, laws):
        runs = [series(f) for f in files]
        n = min(len(r[0]) for r in runs)
        rot = runs[0][0][:n]
        m = np.array([r[1][:n] for r in runs])
        ok = rot > 0.5
        ax[1].loglog(rot[ok], m.mean(0)[ok] / 0.005 ** 2, color=c, label=name)
    rr = np.array([1, 15])
    ax[1].loglog(rr, 3 * rr, "k:", lw=0.8, label="slope 1 (normal)")
    ax[1].loglog(rr, 3 * rr ** (2 / 3), "k--", lw=0.8, label="slope 2/3")
    ax[1].set_xlim(0.5, shortest)
    ax[1].set_xlabel("rotations")
    ax[1].set_title("log-log: the MSD's exponent β")
    ax[1].legend(fontsize=8)
    xs = np.arange(len(laws))
    for key, off, lab, c in (("D", -0.15, "D (slope of the MSD)", "tab:blue"),
                             ("D_confined", 0.15, "D (confined law)", "tab:orange")):
        mean = [pooled[n]["pooled"][key]["mean"] for n, _ in laws]
        se = [pooled[n]["pooled"][key].get("se") or 0 for n, _ in laws]
        ax[2].errorbar(xs + off, np.array(mean) * 1e5, yerr=np.array(se) * 1e5, fmt="o", color=c,
                       capsize=3, label=lab)
    ax[2].set_xticks(xs)
    ax[2].set_xticklabels([n for n, _ in laws], rotation=15, fontsize=8)
    ax[2].set_ylabel("D (1e-5 m²/s)")
    ax[2].set_ylim(0, None)
    ax2 = ax[2].twinx()
    b = [pooled[n]["pooled"]["beta"]["mean"] for n, _ in laws]
    bse = [pooled[n]["pooled"]["beta"].get("se") or 0 for n, _ in laws]
    ax2.errorbar(xs, b, yerr=bse, fmt="s", color="tab:green", capsize=3, label="β")
    ax2.axhline(1, color="tab:green", lw=0.6, ls=":")
    ax2.set_ylim(0, 1.3)
    ax2.set_ylabel("β", color="tab:green")
    ax[2].legend(fontsize=8, loc="lower left")
    ax[2].set_title(f"D ± SE and β, window {a.window} rotations")
    fig.suptitle("pulse in L = 60 d_S: the paper's law, the tangential spring, Hertz, Hertz-Mindlin "
                 "(e = 0.9, μ = 0.3)")
    fig.tight_layout()
    fig.savefig(a.png, dpi=110)
    print(f"figure: {a.png}")


if __name__ == "__main__":
    main()
