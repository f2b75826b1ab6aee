#!/usr/bin/python3
"""D of the pulse from several realisations per setting: <x^2> of the small grains fitted as
2 D t + c over rotations [R0, R1] of each run (output files or compact records), then the mean,
standard deviation and range per setting. Files are grouped by the setting in their name:
NAME-sK.h5 (K the realisation). Also draws <x^2> against t for every run.
usage: bench/diffusion_compare.py [--window 10,30] [--plot PNG] [--json FILE] FILE.h5..."""
import argparse
import collections
import json
import os
import re
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import motion  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--window", default="10,30")
    ap.add_argument("--plot")
    ap.add_argument("--json")
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    r0, r1 = map(float, a.window.split(","))
    groups = collections.OrderedDict()
    recs = {}
    for f in a.files:
        name = os.path.basename(f)[:-3]
        setting = re.sub(r"-s\d+$", "", name)
        rec = motion.load_tumble(f)
        recs[f] = rec
        last = rec["rotations"][-1]
        D = motion.fit_D(rec, r0, min(r1, last)) if last >= r0 + 2 else float("nan")
        groups.setdefault(setting, []).append((name, D, last))
    out = {}
    print(f"| setting | runs | D (m^2/s), fit of <x^2> = 2 D t over rotations {r0:g}-{r1:g} | mean | "
          f"std | range |")
    print("|---|---|---|---|---|---|")
    for setting, runs in groups.items():
        ds = [d for _, d, last in runs if last >= r1 - 1e-3]
        each = ", ".join(f"{d:.3g}" + ("" if last >= r1 - 1e-3 else f" (to {last:.1f} rot.)")
                         for _, d, last in runs)
        mean = statistics.mean(ds) if ds else float("nan")
        sd = statistics.stdev(ds) if len(ds) > 1 else float("nan")
        rng = f"{min(ds):.3g} - {max(ds):.3g}" if ds else "-"
        print(f"| {setting} | {len(ds)} complete of {len(runs)} | {each} | {mean:.3g} | {sd:.2g} | {rng} |")
        out[setting] = {"runs": {n: {"D": d, "rotations": last} for n, d, last in runs},
                        "mean": mean, "std": sd, "complete": len(ds)}
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"window_rotations": [r0, r1], "settings": out}, f, indent=1)
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        colors, labelled = {}, set()
        for f, rec in recs.items():
            setting = re.sub(r"-s\d+$", "", os.path.basename(f)[:-3])
            c = colors.setdefault(setting, f"C{len(colors)}")
            ax.plot(rec["rotations"], 1e4 * rec["msd"], color=c, lw=1,
                    label=None if setting in labelled else setting)
            labelled.add(setting)
        ax.axvspan(r0, r1, color="0.92", zorder=0)
        ax.set_xlabel("rotations")
        ax.set_ylabel("<x^2> of the small grains (cm^2)")
        ax.legend(fontsize=8)
        ax.set_title(f"pulse spreading; D fitted over rotations {r0:g}-{r1:g} (shaded)", fontsize=9)
        fig.tight_layout()
        fig.savefig(a.plot, dpi=110)
        print(f"# figure: {a.plot}")


if __name__ == "__main__":
    main()
