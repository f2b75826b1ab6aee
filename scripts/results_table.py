#!/usr/bin/python3
"""The claims table of docs/results.md from results/analysis-*.json (written by
scripts/results_report.sh): each of the paper's claims beside what tumble measured, with its
uncertainty and where it comes from. Rewrites the block between the markers
<!-- claims:begin --> and <!-- claims:end --> of docs/results.md (or prints it with --print)."""
import glob
import json
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def load():
    groups = []
    for path in sorted(glob.glob(os.path.join(ROOT, "results", "analysis-*.json"))):
        with open(path) as f:
            j = json.load(f)
        name = os.path.basename(path)[len("analysis-"):-len(".json")]
        for g, G in enumerate(j["groups"]):
            runs = [r for r in j["runs"] if r["group"] == g]
            G["set"] = name
            G["rot"] = min(r["rotations"] for r in runs)
            G["rot_max"] = max(r["rotations"] for r in runs)
            G["wall_h"] = sum((r["wall_s"] or 0) for r in runs) / 3600
            groups.append(G)
    return groups


def v(G, key, digits=3, scale=1.0):
    q = G["pooled"][key]
    m, se = q["mean"], q["se"]
    if m is None:
        return "n/a"
    s = f"{m * scale:.{digits}g}"
    if se is not None:
        s += f" ± {se * scale:.2g}"
        s += " (r)" if q["se_from"] == "realisations" else " (b)"
    return s


def name(G):
    L = G["length"] / G["d_small"]
    what = "pulse" if G["kind"] == "pulse" else f"self-{G['species']}"
    return f"{what} L={L:.0f} d_S, {G['realisations']}×{G['rot']:.0f}" + (
        f"-{G['rot_max']:.0f}" if G["rot_max"] > G["rot"] + 0.5 else "") + " rot"


def pick(groups, setname, kind=None, species=None):
    out = [G for G in groups if G["set"] == setname]
    if kind:
        out = [G for G in out if G["kind"] == kind]
    if species:
        out = [G for G in out if G["species"] == species]
    return out


def table(groups):
    rows = []
    main = [G for G in groups if G["set"] in ("L60", "L150", "L420")]
    for G in main:
        rows.append(("α = 1/2 collapse (Fig. 5)", name(G),
                     f"α {v(G, 'alpha')} from t = 0; α {v(G, 'alpha_t0')} with origin; "
                     f"variance exponent α_var {v(G, 'alpha_var')}; variance grows "
                     f"×{G['pooled']['var_growth']['mean']:.2f} over the window"))
    for G in main:
        rows.append(("MSD slope 1 on log-log (Fig. 6, 7)", name(G),
                     f"β {v(G, 'beta')}; after the transient's offset β_a {v(G, 'beta_a')}"))
    for G in pick(groups, "lengths"):
        rows.append(("D independent of L (Fig. 6), rotations 2-20", name(G),
                     f"D {v(G, 'D', 3, 1e5)} ×1e-5 m²/s (slope, t_a–t_b = "
                     f"{G['pooled']['t_a_rotations']['mean']:.0f}–{G['pooled']['t_b_rotations']['mean']:.0f} rot); "
                     f"confined-law fit {v(G, 'D_confined', 3, 1e5)} ×1e-5"))
    for G in pick(groups, "self"):
        rows.append(("D independent of grain size (Fig. 8), rotations 2-20", name(G),
                     f"D {v(G, 'D', 3, 1e5)} ×1e-5 m²/s; β_a {v(G, 'beta_a')}"))
    for G in main:
        rows.append(("saturation below L²/12 (Fig. 6b)", name(G),
                     f"MSD at the end / (L²+l²)/12 = {v(G, 'msd_end_over_inf')}"))
    for G in main:
        rows.append(("drop of the steady profile at the plates (Fig. 7)", name(G),
                     f"c near the plates / c in the middle half = {v(G, 'end_drop')}"))
    for G in main:
        rows.append(("radial segregation within ~5 rotations", name(G),
                     f"90 % of the segregation index's change after {v(G, 'segregation_rotations', 2)} rot"))
    for G in main:
        rows.append(("37 % filling", name(G),
                     f"bed segment / section at the end {v(G, 'filling')}"))
    for G in main:
        rows.append(("beyond: D(c) (Christov & Stone)", name(G),
                     f"m {v(G, 'Dc_m', 2)} in D0 (cL)^m; flux D at m = 0: {v(G, 'Dc_const', 3, 1e5)} ×1e-5; "
                     f"profile-variance D {v(G, 'D_profile', 3, 1e5)} ×1e-5"))
    for G in main:
        rows.append(("beyond: the camera's view (Khan et al.)", name(G),
                     f"collapse α of the camera's profile {v(G, 'alpha_camera')}, of the shadow {v(G, 'alpha_shadow')}"))
    for G in pick(groups, "treatments"):
        rows.append(("(issue 8) D, rotations 10-30, by tangential treatment", name(G) + " " +
                     ("implicit Z=6" if "implicit" in " ".join(G["files"]) else "explicit"),
                     f"D {v(G, 'D', 3, 1e5)} ×1e-5 m²/s; β_a {v(G, 'beta_a')}"))
    out = ["| claim (paper) | run set | tumble measured |", "|---|---|---|"]
    out += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    out.append("")
    out.append("± : standard error; (r) between realisations, (b) block analysis of one run.")
    return "\n".join(out)


def main():
    t = table(load())
    if "--print" in sys.argv:
        print(t)
        return
    p = os.path.join(ROOT, "docs", "results.md")
    s = open(p).read()
    s2 = re.sub(r"<!-- claims:begin -->.*<!-- claims:end -->",
                "<!-- claims:begin -->\n" + t + "\n<!-- claims:end -->", s, flags=re.S)
    open(p, "w").write(s2)
    print(f"{p}: claims table rewritten ({t.count(chr(10)) - 3} rows)")


if __name__ == "__main__":
    main()
