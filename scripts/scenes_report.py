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
     (and, with two runs or more, its 95 % interval meets 3-8; disagree where the interval lies
     outside; not measurable where the mean lies outside but the interval meets it). "Agree" is
     "consistent with": where the interval reaches outside 3-8 the cell says it is too wide to
     confirm (a qualifier added in the twelfth sitting; the verdicts are unchanged)
  (every threshold below, with two runs or more, is read by the 95 % interval: a side holds
   where the whole interval lies on it, and an interval that holds the threshold is "not
   measurable yet"; this interval reading was added in the eleventh sitting, after the runs)
  5  "the MSD saturates below L^2/12 because the concentration drops at the plates" (L = 60 d_S,
     rotations P-5..P): the MSD against its limit for a uniform spread, ((L - d_S)^2 + l^2)/12, and
     its growth over the 25 rotations before; agree if it grew less than 10 % (saturated), lies
     below the limit, and c(plates)/c(middle) < 0.9 with the middle half holding less than 0.65 of
     the small grains (a drop at the plates, not a band); disagree where a band holds them
  6  "after 150 rotations: nearly uniform, with a drop near the plates": the same two numbers at
     rotations 145-150; agree / disagree by the same rule, "uniform without a drop" if the plates
     hold 0.9 of the middle's or more
  2  (--l420 NAME=FILES) the small grains' profile's excess kurtosis at rotations 100 and 225
     (profiles averaged over the 5 rotations about each), beside what diffusion with a constant D
     from the rotation-100 profile gives at 225 (the fourth cumulant is conserved: kappa_4(100) /
     var(225)^2); agree if the change 100 -> 225 is positive (towards the Gaussian's 0) with its
     95 % interval above 0; disagree if the interval lies at or below 0 while the kurtosis stays
     below -0.3 (a flat top with fronts); with one run, not measurable yet (sixteenth sitting,
     before any 37 % record reached 225: the code had let one run read "disagree", as no rule said).
     Seventeenth sitting, with the 37 % scene's first record read (-0.03 at 100, +0.22 at 225) and
     its second at rotation 60: "positive" meant "towards 0" only from a negative kurtosis, and
     would have read a profile leaving the Gaussian on the positive side as approaching it. Now
     "towards the Gaussian" is the fall of |kurtosis| from 100 to 225 (per run, its interval
     above 0), or the kurtosis at 225 within +-0.3 of 0 by its whole interval (near a Gaussian
     already: nothing left to tend to); disagree also where the 225 interval lies above +0.3
     (peaked, heavy tails). The shipped scene's verdict is the same by either rule
  7  (--msd NAME=FILE: tumble analyze's JSON of the scene's L = 420 d_S records over rotations
     10-225) the MSD's log-log exponent beta: agree if 1 lies inside its 95 % interval, disagree
     if outside; said beside whether 2/3 (x ~ t^1/3) lies inside. Seventeenth sitting, before the
     37 % scene's second record was read (one read: 1.16): an interval that holds both 1 and 2/3
     cannot tell normal from t^1/3 spreading and reads "not measurable yet", not "agree" (two runs
     give a t of 12.7)
  3  (--collapse NAME=FILE: tumble analyze's JSON of the scene's L = 420 d_S records over
     rotations 100-225; rule fixed in the fifteenth sitting, before any 37 % record reached 100)
     per run the relative excess scatter of the t^1/3 collapse over the t^1/2 one,
     (q_1/3 - q_1/2) / q_1/2, on the linear and on the semilog plot (q: analyze's collapse
     quality); agree if, on either plot, its 95 % interval lies above 0.25 (t^1/3 clearly worse,
     as the paper's Fig. 4 shows); disagree if on both plots it lies below 0.25 (they collapse
     alike); otherwise, and with one run, not measurable yet. Said beside: the best collapse's
     exponent alpha_rc_t0 and its interval
  4  (--lengths NAME=FILE: tumble analyze's JSON of the scene at L = 60 and 420 d_S, grouped by
     length, over rotations 3-20, ending before the L = 60 d_S runs' earliest onset of confinement
     (scenes_report.sh); rule fixed in the fifteenth sitting with one 37 % L = 420 d_S record read
     over 3-20 (4.0e-5, no interval, no verdict possible), the window's confinement end added
     after the L = 60 d_S runs showed it at 13.5 rotations, before the other four were run)
     D_c at both lengths, their difference's 95 % interval by Welch (the
     Welch-Satterthwaite dof): disagree if it excludes 0 (D depends on L); agree if it lies
     within +-25 % of the L = 60 d_S mean (the same D within 25 %); otherwise, or with one run at
     a length, not measurable yet
  8 and the L = 420 d_S claims of scenes without such records need the scene at L = 420 d_S or
     its self-diffusion runs (or are quoted with --fixed)

usage: scenes_report.py --band results/scenes-L60/band.json [--analysis NAME=FILE]...
                        [--fixed FILE] [--scenes NAME,NAME...] [--md OUT.md]
"""
import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from band_report import pool as pooled, t975  # noqa: E402  (mean, SE, n, dof, Student's t interval)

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


def q(p, digits=3, scale=1.0, unit=""):
    """'m ± se (n, dof; 95 % [lo, hi])' or 'm (1 run)'; with a unit '(m ± se)unit (n ...)' and
    'munit (1 run)'."""
    if not p or not fin(p.get("mean")):
        return None
    m = p["mean"] * scale
    if p.get("n", 1) >= 2 and fin(p.get("se")):
        lo, hi = (p["lo"], p["hi"]) if "lo" in p else p["ci95"]
        v = f"{m:.{digits}g} ± {p['se'] * scale:.2g}"
        return (f"{'(' + v + ')' + unit if unit else v} (n = {p['n']}, {p['dof']} dof; "
                f"[{lo * scale:.{digits}g}, {hi * scale:.{digits}g}])")
    return f"{m:.{digits}g}{unit} (1 run)"


def side(p, thr):
    """'below' / 'above' thr: the 95 % interval wholly on that side (n >= 2), or the one run's
    value; 'both' where the interval holds thr (the runs cannot tell)."""
    if p.get("n", 1) >= 2 and fin(p.get("se")):
        lo, hi = (p["lo"], p["hi"]) if "lo" in p else p["ci95"]
        return "below" if hi < thr else "above" if lo > thr else "both"
    return "below" if p["mean"] < thr else "above"


def straddle(p, thr, what):
    lo, hi = (p["lo"], p["hi"]) if "lo" in p else p["ci95"]
    return (f"**not measurable yet**: {what}'s 95 % interval [{lo:.3g}, {hi:.3g}] holds {thr:g} "
            f"(n = {p['n']})")


def band_cell(s, share_key, plate_key, when):
    share, plate = s.get(share_key), s.get(plate_key)
    if not share or not fin(share.get("mean")):
        runs = ", ".join(f"{r:.0f}" for r in s.get("rotations", []))
        return (f"not measurable yet: no run of this scene has reached rotation {when:g} "
                f"(runs at {runs or 'none'})")
    ss, ps = side(share, 0.65), side(plate, 0.9)
    if ss == "above":
        verdict = "**disagree**: a central band"
    elif ss == "both":
        verdict = straddle(share, 0.65, "the middle half's share")
    elif ps == "below":
        verdict = "**agree**: nearly uniform, a drop at the plates"
    elif ps == "both":
        verdict = straddle(plate, 0.9, "c plates/middle")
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
    gs = side(g, 0.10) if fin(g.get("mean")) else "above"
    ss, rs, ps = side(share, 0.65), side(r, 1.0), side(plate, 0.9)
    if ss == "above":
        verdict = "**disagree**: the MSD is held below the limit by a central band"
    elif ss == "both":
        verdict = straddle(share, 0.65, "the middle half's share")
    elif gs == "both":
        verdict = straddle(g, 0.10, "the growth")
    elif gs == "above":
        verdict = "**disagree**: not saturated"
    elif rs == "below" and ps == "below":
        verdict = "**agree**"
    elif "both" in (rs, ps):
        verdict = straddle(r if rs == "both" else plate, 1.0 if rs == "both" else 0.9,
                           "MSD / limit" if rs == "both" else "c plates/middle")
    else:
        verdict = "**partly**: saturated, but no drop at the plates"
    if r.get("n", 1) < 2:
        verdict += " (one run)"
    return (f"MSD / its uniform limit {q(r)}, grown {q(g, 2, 100)} % over the 25 rotations "
            f"before; c plates/middle {q(plate)}: {verdict}")


def kurtosis_cell(files, ra=100.0, rb=225.0):
    import h5py
    k_a, k_b, pred = [], [], []
    for path in files:
        with h5py.File(path, "r") as f:
            rot = f["series/rotations"][:]
            c = f["profiles/small"][:len(rot)].astype(float)
            x = f["profiles/centers"][:]
        if rot[-1] < rb - 0.05:
            continue
        mom = []
        for r in (ra, rb):
            k = np.abs(rot - r) <= 2.5
            p = c[k].mean(axis=0)
            w = p / p.sum()
            mu = (w * x).sum()
            m2, m4 = (w * (x - mu) ** 2).sum(), (w * (x - mu) ** 4).sum()
            mom.append((m2, m4 - 3 * m2 * m2))
        k_a.append(mom[0][1] / mom[0][0] ** 2)
        k_b.append(mom[1][1] / mom[1][0] ** 2)
        pred.append(mom[0][1] / mom[1][0] ** 2)
    if not k_a:
        return f"not measurable yet: no record of this scene reaches rotation {rb:g}"
    a, b, p = pooled(k_a), pooled(k_b), pooled(pred)
    d = pooled([y - x for x, y in zip(k_a, k_b)])
    toward = pooled([abs(x) - abs(y) for x, y in zip(k_a, k_b)])  # > 0: nearer the Gaussian's 0
    if d["n"] < 2:
        verdict = "not measurable yet (one run, no interval for the change)"
    elif toward["lo"] > 0:
        verdict = "**agree**: it moves towards the Gaussian's 0"
    elif -0.3 < b["lo"] and b["hi"] < 0.3:
        verdict = "**agree**: near a Gaussian at rotation %g (the interval within +-0.3)" % rb
    elif b["mean"] < -0.3 and (d["hi"] <= 0 or d["mean"] <= 0):
        verdict = "**disagree**: the flat top with fronts stays"
    elif b["lo"] > 0.3:
        verdict = "**disagree**: peaked with heavy tails at rotation %g" % rb
    else:
        verdict = ("not measurable yet: the intervals hold both a move towards 0 and none, "
                   "and the kurtosis at %g reaches beyond +-0.3" % rb)
    return (f"excess kurtosis {q(a)} at rotation {ra:g}, {q(b)} at {rb:g}; constant-D diffusion "
            f"from the {ra:g} profile: {q(p)}; the fall of |kurtosis| {q(toward)}: {verdict}")


def msd_slope_cell(a):
    p = a["groups"][0]["pooled"]["beta"]
    if p.get("measurable") is False:
        return f"not measurable yet ({p['why']})"
    g = a["groups"][0]
    win = f"rotations {g['pooled']['t_a_rotations']['mean']:.0f}-{g['pooled']['t_b_rotations']['mean']:.0f}"
    if p.get("n", 1) < 2:
        return f"MSD log-log slope {q(p)} over {win}: not measurable yet (one run, no interval)"
    lo, hi = p["ci95"]
    if lo <= 1 <= hi and lo <= 2 / 3:
        return (f"MSD log-log slope {q(p)} over {win}: **not measurable yet**: the interval holds "
                f"both 1 and 2/3")
    verdict = "**agree**: 1 inside the interval" if lo <= 1 <= hi else "**disagree**: 1 outside"
    verdict += ", 2/3 " + ("inside" if lo <= 2 / 3 <= hi else "outside")
    return f"MSD log-log slope {q(p)} over {win}: {verdict}"


def seg_cell(a):
    if a is None:
        return "not measured (no analysis of this scene)"
    p = a["groups"][0]["pooled"]["segregation_rotations"]
    if p.get("measurable") is False:
        return f"not measurable yet ({p['why']})"
    m = p["mean"]
    if p.get("n", 1) >= 2 and fin(p.get("se")):
        lo, hi = (p["lo"], p["hi"]) if "lo" in p else p["ci95"]
        meets = lo <= 8 and hi >= 3
        verdict = ("**agree**" if 3 <= m <= 8 and meets else "**disagree**" if not meets else
                   f"**not measurable yet**: the mean lies outside 3-8 but the 95 % interval "
                   f"[{lo:.2g}, {hi:.2g}] (n = {p['n']}) meets it")
        if 3 <= m <= 8 and meets and not (3 <= lo and hi <= 8):
            # the rule's "agree" is "consistent with": say where the interval cannot confirm it
            verdict += (f" (consistent with it: the 95 % interval [{lo:.2g}, {hi:.2g}] reaches "
                        f"outside 3-8, too wide to confirm)")
    else:
        verdict = ("**agree**" if 3 <= m <= 8 else "**disagree**") + " (one run)"
    return f"{q(p, 2)} rotations: {verdict}"


def welch(a, b):
    """b - a with Welch's SE, dof and 95 % interval from two pooled dicts (mean, se, n)."""
    va, vb = a["se"] ** 2, b["se"] ** 2
    se = math.sqrt(va + vb)
    dof = (va + vb) ** 2 / (va ** 2 / (a["n"] - 1) + vb ** 2 / (b["n"] - 1))
    t = t975(max(1, int(math.floor(dof))))
    d = b["mean"] - a["mean"]
    return dict(mean=d, se=se, dof=dof, lo=d - t * se, hi=d + t * se)


def q5(p):
    """a D as '(m ± se)·10⁻⁵ m²/s (n, dof; [lo, hi])' or 'm·10⁻⁵ m²/s (1 run)'."""
    return q(p, 3, 1e5, "·10⁻⁵ m²/s")


def lengths_cell(a, path):
    if a is None:
        return "not measurable yet: the scene at one length only (L = 60 d_S)"
    groups = sorted(a["groups"], key=lambda g: g["length"])
    if len(groups) < 2:
        return "not measurable yet: the scene at one length only (L = 60 d_S)"
    g60, g420 = groups[0], groups[-1]
    p60, p420 = g60["pooled"]["D_c"], g420["pooled"]["D_c"]
    w = g60["pooled"]["t_a_rotations"]["mean"], g60["pooled"]["t_b_rotations"]["mean"]
    text = (f"D_c over rotations {w[0]:.0f}-{w[1]:.0f} (`{path}`): "
            f"L = {g60['length'] / g60['d_small']:.0f} d_S {q5(p60)}, "
            f"L = {g420['length'] / g420['d_small']:.0f} d_S {q5(p420)}")
    if p60.get("n", 1) < 2 or p420.get("n", 1) < 2:
        return text + ": not measurable yet (one run at a length: no interval for the difference)"
    d = welch(p60, p420)
    text += (f"; the difference {1e5 * d['mean']:.2g} ± {1e5 * d['se']:.2g}·10⁻⁵ (Welch, "
             f"{d['dof']:.1f} dof; [{1e5 * d['lo']:.2g}, {1e5 * d['hi']:.2g}]), the ratio "
             f"{p420['mean'] / p60['mean']:.2f}")
    band = 0.25 * p60["mean"]
    if d["lo"] > 0 or d["hi"] < 0:
        verdict = "**disagree**: D depends on L"
    elif -band <= d["lo"] and d["hi"] <= band:
        verdict = "**agree**: the same D within 25 %"
    else:
        verdict = ("**not measurable yet**: the difference's interval holds 0 but reaches beyond "
                   "±25 % of D at L = 60 d_S")
    return f"{text}: {verdict}"


def collapse_cell(a):
    runs = [r for r in a["runs"] if r.get("q_lin") and r.get("q_log")]
    if not runs:
        return "not measurable yet: no record of this scene reaches rotation 225"
    rel = {}
    for key in ("q_lin", "q_log"):
        v = [(r[key][1] - r[key][0]) / r[key][0] for r in runs
             if fin(r[key][0]) and fin(r[key][1]) and r[key][0] > 0]
        rel[key] = pooled(v)
    g = a["groups"][0]["pooled"]
    win = f"rotations {g['t_a_rotations']['mean']:.0f}-{g['t_b_rotations']['mean']:.0f}"
    al = g.get("alpha_rc_t0", {})
    als = (f"; the best collapse's exponent alpha_rc_t0 {q(al)}" if al.get("measurable", True)
           and fin(al.get("mean")) else "")
    text = (f"the t^1/3 collapse's scatter over the t^1/2 one's, less 1, over {win}: linear "
            f"{q(rel['q_lin'])}, semilog {q(rel['q_log'])}{als}")
    if rel["q_lin"]["n"] < 2:
        return text + ": not measurable yet (one run, no interval)"
    sides = [side(rel[k], 0.25) for k in ("q_lin", "q_log")]
    if "above" in sides:
        verdict = "**agree**: t^1/3 collapses clearly worse"
    elif sides == ["below", "below"]:
        verdict = ("**disagree**: both rescalings collapse alike (t^1/3 less than 25 % worse on "
                   "both plots)")
    else:
        verdict = "**not measurable yet**: an interval holds the rule's 25 %"
    return f"{text}: {verdict}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--band", required=True)
    ap.add_argument("--analysis", action="append", default=[])
    ap.add_argument("--fixed")
    ap.add_argument("--scenes", help="the band JSON's sets to show, in order (default: all)")
    ap.add_argument("--msd", action="append", default=[],
                    help="NAME=FILE: analyze's JSON of the scene's L = 420 d_S runs (claim 7)")
    ap.add_argument("--l420", action="append", default=[],
                    help="NAME=FILE[,FILE...]: the scene's L = 420 d_S records (claim 2)")
    ap.add_argument("--collapse", action="append", default=[],
                    help="NAME=FILE: analyze's JSON of the scene's L = 420 d_S runs over 100-225 (claim 3)")
    ap.add_argument("--lengths", action="append", default=[],
                    help="NAME=FILE: analyze's JSON at L = 60 and 420 d_S over the initial window (claim 4)")
    ap.add_argument("--md")
    o = ap.parse_args()
    with open(o.band) as f:
        band = {s["name"]: s for s in json.load(f)}
    def named(items):  # NAME=FILE arguments: {name: (the JSON, its path)}
        out = {}
        for item in items:
            name, path = item.split("=", 1)
            with open(path) as f:
                out[name] = (json.load(f), path)
        return out
    ana = {k: v for k, (v, _) in named(o.analysis).items()}
    fixed = {}
    if o.fixed:
        with open(o.fixed) as f:
            fixed = json.load(f)
    names = o.scenes.split(",") if o.scenes else list(band)
    msd = {k: v for k, (v, _) in named(o.msd).items()}
    coll = {k: v for k, (v, _) in named(o.collapse).items()}
    lens = named(o.lengths)
    l420 = {}
    for item in o.l420:
        name, files = item.split("=", 1)
        l420[name] = [x for x in files.split(",") if x]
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
            elif k == 2 and n in l420:
                cells.append(kurtosis_cell(l420[n]))
            elif k == 3 and n in coll:
                cells.append(collapse_cell(coll[n]))
            elif k == 4 and n in lens:
                cells.append(lengths_cell(*lens[n]))
            elif k == 7 and n in msd:
                cells.append(msd_slope_cell(msd[n]))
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
