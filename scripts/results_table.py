#!/usr/bin/python3
"""The per-set claims table from results/analysis-*.json (written by scripts/results_report.sh):
each of the paper's claims beside what tumble measured for every record set, with its
uncertainty and where it comes from. Rewrites the block between the markers
<!-- claims:begin --> and <!-- claims:end --> of docs/results-history.md (or prints it with
--print): docs/results.md keeps a one-line-a-claim table, and this long one sits beside the
page's history."""
import glob
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from doc_block import replace  # noqa: E402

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
    """A pooled value as the report states it: "not measurable yet (why)", the value of one run
    (with its block error, said to be one run's), or the mean ± its SE between realisations with
    n, the degrees of freedom and the 95 % t interval."""
    q = G["pooled"][key]
    if q.get("measurable") is False:
        return f"not measurable yet ({q['why']})"
    m, se = q["mean"], q["se"]
    if m is None:
        return "not measured"
    s = f"{m * scale:.{digits}g}"
    n = q.get("n", 1)
    if n >= 2 and se is not None:
        lo, hi = q["ci95"]
        s += (f" ± {se * scale:.2g} (SE, n = {n}, {q['dof']} dof; 95 % "
              f"[{lo * scale:.{digits}g}, {hi * scale:.{digits}g}])")
    elif se is not None:
        s += f" (one run; its block SE {se * scale:.2g} is a lower bound)"
    else:
        s += " (one run)"
    return s


# the L = 420 d_S sets, named with their windows: all four realisations (3-26, 3-100, 50-100) and
# the two at the paper's 225 rotations, s1 and seed 2 (3-225, 100-225; n = 2, 1 dof; s1's own
# analyses, analysis-L420-s1-*.txt, stay in results/ for the page's one-run numbers)
LONG = ("L420", "L420-long", "L420-late", "L420-225", "L420-100-225")


def name(G):
    L = G["length"] / G["d_small"]
    what = "pulse" if G["kind"] == "pulse" else f"self-{G['species']}"
    win = ""
    P = G.get("pooled", {})
    if G["set"] in LONG and "t_a_rotations" in P and "t_b_rotations" in P:
        win = f", window {P['t_a_rotations']['mean']:.0f}-{P['t_b_rotations']['mean']:.0f} rot"
    return f"{what} L={L:.0f} d_S, {G['realisations']}×{G['rot']:.0f}" + (
        f"-{G['rot_max']:.0f}" if G["rot_max"] > G["rot"] + 0.5 else "") + " rot" + win


def pick(groups, setname, kind=None, species=None):
    out = [G for G in groups if G["set"] == setname]
    if kind:
        out = [G for G in out if G["kind"] == kind]
    if species:
        out = [G for G in out if G["species"] == species]
    return out


def table(groups):
    rows = []
    # L420: the window every realisation covers (3-26), then, for the spreading and the drift, the
    # realisations that reached 100 rotations over the whole run and over its second half, and the
    # two at 225 (their whole runs and their last 125 rotations)
    main = [G for G in groups if G["set"] in ("L60", "L150", "L420", "L420-225")]
    spread = [G for G in groups if G["set"] in ("L60", "L150") + LONG]
    for G in spread:
        verdict = G.get("verdict", {}).get("text", "not measured")
        rows.append(("α = 1/2 (Fig. 5): the spreading law", name(G),
                     f"verdict: {verdict}; recentred collapse with a "
                     f"virtual origin α {v(G, 'alpha_rc_t0')}; about x = 0 from t = 0 (the "
                     f"paper's) α {v(G, 'alpha')}"))
    for G in spread:
        rows.append(("the pulse's mean position (the paper's instability)", name(G),
                     G.get("drift", {}).get("text", "not measured")))
    for G in spread:
        rows.append(("MSD slope 1 on log-log (Fig. 6, 7)", name(G),
                     f"about the pulse's mean, MSD_c = b + A t^β: β_c {v(G, 'beta_c')}; "
                     f"about x0 (the paper's) β {v(G, 'beta')}"))
    for G in pick(groups, "lengths"):
        rows.append(("D independent of L (Fig. 6), rotations 2-20", name(G),
                     f"D_c {v(G, 'D_c', 3, 1e5)} ×1e-5 m²/s about the pulse's mean; D about x0 "
                     f"{v(G, 'D', 3, 1e5)} ×1e-5"))
    for G in pick(groups, "self"):
        rows.append(("D independent of grain size (Fig. 8)", name(G),
                     f"D {v(G, 'D', 3, 1e5)} ×1e-5 m²/s over rotations "
                     f"{G['pooled']['t_a_rotations']['mean']:.0f}–{G['pooled']['t_b_rotations']['mean']:.0f}"))
    for G in main:
        rows.append(("saturation below L²/12 (Fig. 6b)", name(G),
                     f"MSD at the end / (L²+l²)/12: {v(G, 'msd_end_over_inf')}"))
    for G in main:
        rows.append(("drop of the steady profile at the plates (Fig. 7)", name(G),
                     f"{v(G, 'end_drop')}; at the run's end, whatever its state: c plates / c "
                     f"middle {v(G, 'plate_ratio_end')}"))
    for G in main:
        rows.append(("radial segregation within ~5 rotations", name(G),
                     f"{v(G, 'segregation_rotations', 2)} rotations to 90 % of the index's change"))
    for G in main:
        rows.append(("37 % filling", name(G), f"bed segment / section at the end {v(G, 'filling')}"))
    for G in main:
        rows.append(("beyond: D(c) (Christov & Stone)", name(G),
                     f"m {v(G, 'Dc_m', 2)}; the exponent explains {v(G, 'Dc_gain', 2)} of the "
                     f"fluxes' variance beyond a constant D"))
    for G in main:
        rows.append(("beyond: the camera's view (Khan et al.)", name(G),
                     f"collapse α of the camera's profile {v(G, 'alpha_camera')}, of the shadow "
                     f"{v(G, 'alpha_shadow')}"))
    out = ["| claim (paper) | run set | tumble measured |", "|---|---|---|"]
    out += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    out.append("")
    out.append("± : standard error between realisations, with n (realisations), the degrees of "
               "freedom (n − 1) and the 95 % interval from Student's t; a single run's block "
               "error is said to be one, and is a lower bound (its blocks are correlated). "
               "\"Not measurable yet\" gives the reason.")
    return "\n".join(out)


def main():
    t = table(load())
    if "--print" in sys.argv:
        print(t)
        return
    p = os.path.join(ROOT, "docs", "results-history.md")
    replace(p, "claims", t)
    print(f"{p}: claims table rewritten ({t.count(chr(10)) - 3} rows)")


if __name__ == "__main__":
    main()
