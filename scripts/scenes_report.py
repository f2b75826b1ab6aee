#!/usr/bin/python3
"""Issue 29: the paper's eight observations x the scenes run, one cell each: the measurement with
its interval, n and dof, and agree / disagree / not measurable yet (why). Reads what was measured
already, nothing else:

  --band FILE     scripts/band_report.py's JSON for the L = 60 d_S scenes (fill, band criterion,
                  c at the plates, the profile at rotation P)
  --analysis NAME=FILE   tumble analyze's JSON for scene NAME (segregation time, D), repeatable
  --fixed FILE    the cells measured once for the shipped scene's other drums (L = 420 d_S, the
                  self-diffusion runs), as JSON {claim: {scene: text}}; they are quoted, not redone

The verdicts follow rules fixed before the new scenes' runs (docs/results.md, § Which scene):
  1  radial segregation "in about 5 rotations": agree if the pooled time lies in 3-8 rotations
  5  "the MSD saturates below L^2/12 because the concentration drops at the plates" (L = 60 d_S,
     rotations P-5..P): the MSD against its limit for a uniform spread, ((L - d_S)^2 + l^2)/12, and
     its growth over the 25 rotations before; agree if it grew less than 10 % (saturated), lies
     below the limit, and c(plates)/c(middle) < 0.9 with the middle half holding less than 0.65 of
     the small grains (a drop at the plates, not a band); disagree where a band holds them
  6  "after 150 rotations: nearly uniform, with a drop near the plates": the same two numbers at
     rotations 145-150; agree / disagree by the same rule, "uniform without a drop" if the plates
     hold 0.9 of the middle's or more
  2, 3, 4, 7, 8 need the scene at L = 420 d_S, at a second length, or its self-diffusion runs

usage: scenes_report.py --band results/scenes-L60/band.json [--analysis NAME=FILE]...
                        [--fixed FILE] [--scenes NAME,NAME...] [--md OUT.md]
"""
import argparse
import json
import math

CLAIMS = [
    (1, "radial segregation in about 5 rotations"),
    (2, "L = 420 d_S: short-time profiles tend toward Gaussians (Fig. 3)"),
    (3, "t^1/2 rescaling collapses the profiles, t^1/3 does not (Fig. 4)"),
    (4, "the MSD's initial slope does not depend on L (Fig. 5): D independent of L"),
    (5, "L = 60 d_S: the MSD saturates below L²/12, the concentration drops at the plates (Fig. 5b, 6)"),
    (6, "L = 60 d_S after 150 rotations: nearly uniform, a drop near the plates (Fig. 6)"),
    (7, "L = 420 d_S: after a transient the MSD is linear in t (Fig. 7)"),
    (8, "pulse, self-diffusion of small and of large grains: one D (Fig. 8)"),
]
WHY = {
    2: "no L = 420 d_S run of this scene yet",
    3: "no L = 420 d_S run of this scene yet",
    4: "the scene at one length only (L = 60 d_S)",
    7: "no L = 420 d_S run of this scene yet",
    8: "no self-diffusion run in this scene's fill yet",
}


def fin(x):
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x)


def q(p, digits=3, scale=1.0):
    """'m ± se (n, dof; 95 % [lo, hi])' or 'm (1 run)'."""
    if not p or not fin(p.get("mean")):
        return None
    m = p["mean"] * scale
    if p.get("n", 1) >= 2 and fin(p.get("se")):
        lo, hi = (p["lo"], p["hi"]) if "lo" in p else p["ci95"]
        return (f"{m:.{digits}g} ± {p['se'] * scale:.2g} (n = {p['n']}, {p['dof']} dof; "
                f"[{lo * scale:.{digits}g}, {hi * scale:.{digits}g}])")
    return f"{m:.{digits}g} (1 run)"


def band_cell(s, share_key, plate_key, when):
    share, plate = s.get(share_key), s.get(plate_key)
    if not share or not fin(share.get("mean")):
        runs = ", ".join(f"{r:.0f}" for r in s.get("rotations", []))
        return (f"not measurable yet: no run of this scene has reached rotation {when:g} "
                f"(runs at {runs or 'none'})")
    sh, pr = share["mean"], plate["mean"]
    if sh > 0.65:
        verdict = "**disagree**: a central band"
    elif pr < 0.9:
        verdict = "**agree**: nearly uniform, a drop at the plates"
    else:
        verdict = "**partly**: uniform, no drop at the plates"
    if share.get("n", 1) < 2:
        verdict += " (one run)"
    return f"middle half holds {q(share)}; c plates/middle {q(plate)}: {verdict}"


def msd_cell(s, when):
    r, g = s.get("msd_over_inf_at"), s.get("msd_growth_25")
    share, plate = s.get("middle_share_at"), s.get("plate_ratio_at")
    if not r or not fin(r.get("mean")):
        return band_cell(s, "middle_share_at", "plate_ratio_at", when)
    sat = fin(g.get("mean")) and g["mean"] < 0.10
    band = share["mean"] > 0.65
    if band:
        verdict = "**disagree**: the MSD is held below the limit by a central band"
    elif sat and r["mean"] < 1 and plate["mean"] < 0.9:
        verdict = "**agree**"
    elif not sat:
        verdict = "**disagree**: not saturated"
    else:
        verdict = "**partly**: saturated, but no drop at the plates"
    if r.get("n", 1) < 2:
        verdict += " (one run)"
    return (f"MSD / its uniform limit {q(r)}, grown {q(g, 2, 100)} % over the 25 rotations "
            f"before; c plates/middle {q(plate)}: {verdict}")


def seg_cell(a):
    if a is None:
        return "not measured (no analysis of this scene)"
    p = a["groups"][0]["pooled"]["segregation_rotations"]
    if p.get("measurable") is False:
        return f"not measurable yet ({p['why']})"
    m = p["mean"]
    verdict = "**agree**" if 3 <= m <= 8 else "**disagree**"
    return f"{q(p, 2)} rotations: {verdict}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--band", required=True)
    ap.add_argument("--analysis", action="append", default=[])
    ap.add_argument("--fixed")
    ap.add_argument("--scenes", help="the band JSON's sets to show, in order (default: all)")
    ap.add_argument("--md")
    o = ap.parse_args()
    with open(o.band) as f:
        band = {s["name"]: s for s in json.load(f)}
    ana = {}
    for item in o.analysis:
        name, path = item.split("=", 1)
        with open(path) as f:
            ana[name] = json.load(f)
    fixed = {}
    if o.fixed:
        with open(o.fixed) as f:
            fixed = json.load(f)
    names = o.scenes.split(",") if o.scenes else list(band)
    head = "| # | the paper | " + " | ".join(
        f"{n} (fill {100 * band[n]['fill']['mean']:.1f} %, plates {band[n]['plate_mode']}"
        f"{'' if band[n]['plate_mode'] == 'fixed' else ', mu %g' % band[n]['plate_mu']})"
        for n in names) + " |"
    lines = [head, "|---|---|" + "---|" * len(names)]
    for k, text in CLAIMS:
        cells = []
        for n in names:
            s = band[n]
            if str(k) in fixed and n in fixed[str(k)]:
                cells.append(fixed[str(k)][n])
            elif k == 1:
                cells.append(seg_cell(ana.get(n)))
            elif k == 5:
                cells.append(msd_cell(s, s.get("profile_at", 150)))
            elif k == 6:
                cells.append(band_cell(s, "middle_share_at", "plate_ratio_at",
                                       s.get("profile_at", 150)))
            else:
                cells.append(f"not measurable yet: {WHY[k]}")
        lines.append(f"| {k} | {text} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append("Each ± is the standard error between realisations, n the realisations, dof = n − 1, "
                 "[ ] the 95 % interval from Student's t; \"(1 run)\": one realisation, no interval. "
                 "Claims 5 and 6 are read at the same rotations here (the last five before the "
                 "profile time, the paper's Fig. 6 at 150); the rules are in the script's header.")
    text = "\n".join(lines)
    print(text)
    if o.md:
        with open(o.md, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
