#!/usr/bin/python3
"""scripts/scenes_report.py's verdict rules for the L = 420 d_S claims (2, 3, 7) on inputs whose
answer is known: profiles of generalised-normal shape exp(-|x/s|^b), whose excess kurtosis is
G(5/b) G(1/b) / G(3/b)^2 - 3 (0 at b = 2, a flat top below 0 for b > 2, heavy tails above 0 for
b < 2), written as records with the fields the report reads; and analyze-like JSON for the
collapse and the MSD slope. Each case asserts the measured kurtosis against the analytic one and
the verdict the rule must give.

usage: report_rules.py SOURCE_DIR"""
import math
import os
import sys
import tempfile

try:
    import h5py
    import numpy as np
except ImportError as e:
    sys.exit(f"report_rules.py: {e} (Debian: apt-get install python3-numpy python3-h5py)")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pychecks import check, done  # noqa: E402
import scenes_report as sr  # noqa: E402


def kurt(b):
    return math.gamma(5 / b) * math.gamma(1 / b) / math.gamma(3 / b) ** 2 - 3


def record(path, b100, b225, last=225.0):
    """A record whose small grains' profile has shape b100 at rotations 95-105 and b225 at
    220-225 (1 000 slices of a 2 m drum, the pulse's scale 0.1 m)."""
    x = np.linspace(-1, 1, 1000)
    rot = np.concatenate([np.arange(95, 105.5, 0.5), np.arange(220, last + 0.25, 0.5)])
    rot = rot[rot <= last + 1e-9]
    prof = np.array([np.exp(-np.abs(x / 0.1) ** (b100 if r < 150 else b225)) * 1000 for r in rot])
    with h5py.File(path, "w") as f:
        f["series/rotations"] = rot
        f["profiles/small"] = prof
        f["profiles/centers"] = x


def runs(tmp, name, b100, b225, n=3, last=225.0):
    out = []
    for i in range(n):
        p = os.path.join(tmp, f"{name}{i}.h5")
        record(p, b100 + 0.04 * i, b225 + 0.04 * i, last)  # the realisations' spread
        out.append(p)
    return out


with tempfile.TemporaryDirectory() as tmp:
    # the estimator itself: one run of b = 4 at 100 and 2 at 225
    cell = sr.kurtosis_cell(runs(tmp, "one", 4.0, 2.0, n=1))
    check(f"{kurt(4.0):.3g}" in cell and "not measurable yet (one run" in cell,
          f"claim 2, one run: kurtosis {kurt(4.0):.3g} measured, no verdict ({cell[:60]}...)")
    cases = [
        ("a flat top that deepens", 5.0, 6.0, "**disagree**: the flat top"),
        ("a flat top that rounds", 6.0, 2.5, "**agree**: it moves towards"),
        ("a Gaussian throughout", 2.0, 2.0, "**agree**: near a Gaussian"),
        ("a Gaussian that grows heavy tails", 2.0, 1.2, "**disagree**: peaked"),
        # kurtosis +0.23 -> +0.55 (leaving 0), but with n = 2 the 225 interval reaches below +0.3
        ("two runs that cannot tell", 1.8, 1.6, "not measurable yet: the intervals"),
    ]
    for what, b1, b2, want in cases:
        n = 2 if "cannot tell" in what else 3
        cell = sr.kurtosis_cell(runs(tmp, what.replace(" ", "_"), b1, b2, n=n))
        check(want in cell, f"claim 2, {what} (b {b1} -> {b2}, kurtosis {kurt(b1):+.2f} -> "
              f"{kurt(b2):+.2f}, n = {n}): {want}")
    cell = sr.kurtosis_cell(runs(tmp, "short", 4.0, 2.0, last=150.0))
    check("no record of this scene reaches rotation 225" in cell, "claim 2, records ending at 150")

# claim 3: per run (q_1/3 - q_1/2) / q_1/2 on both plots, the rule's 25 %
def coll(pairs):
    return {"runs": [{"q_lin": [1.0, 1.0 + a], "q_log": [1.0, 1.0 + b]} for a, b in pairs],
            "groups": [{"pooled": {"t_a_rotations": {"mean": 100}, "t_b_rotations": {"mean": 225}}}]}


for what, pairs, want in [
        ("t^1/3 clearly worse on the semilog plot", [(0.1, 0.9), (0.12, 1.0), (0.11, 0.95)], "**agree**"),
        ("alike on both plots", [(0.05, 0.02), (0.07, 0.0), (0.06, 0.01)], "**disagree**"),
        ("an interval holding 25 %", [(0.05, 0.1), (0.07, 0.5), (0.06, 0.3)], "**not measurable yet**"),
        ("one run", [(0.1, 0.9)], "not measurable yet (one run")]:
    cell = sr.collapse_cell(coll(pairs))
    check(want in cell, f"claim 3, {what}: {want}")


# claim 7: 1 inside beta's 95 % interval
def msd(mean, lo, hi, n):
    return {"groups": [{"pooled": {"beta": {"mean": mean, "se": (hi - lo) / 5, "n": n,
                                            "dof": n - 1, "ci95": [lo, hi]},
                                   "t_a_rotations": {"mean": 10}, "t_b_rotations": {"mean": 225}}}]}


for what, args, want in [("1 inside", (1.05, 0.9, 1.2, 3), "**agree**: 1 inside"),
                         ("1 outside", (1.3, 1.2, 1.4, 3), "**disagree**: 1 outside"),
                         ("1 and 2/3 both inside", (1.1, 0.6, 1.6, 2), "**not measurable yet**: the interval holds both"),
                         ("one run", (1.16, 1.16, 1.16, 1), "not measurable yet (one run")]:
    cell = sr.msd_slope_cell(msd(*args))
    check(want in cell, f"claim 7, {what}: {want}")

done("report_rules.py", "every rule gives the verdict its input asks")
