#!/usr/bin/python3
"""scripts/spread_cause.py on grains whose answer is known: independent walkers (the steps carry
the whole growth, no slope, whatever the spread of D between grains), walkers moved by a field of
their place (x -> x (1 + a) each step plus noise: the slope compounds to (1 + a)^K - 1), and a
mixture of two spreads (the displacements' excess kurtosis 3 var(s2) / mean(s2)^2). Each written
as the compact .npz the script keeps and read back through its loader.

usage: spread_cause.py SOURCE_DIR"""
import os
import sys
import tempfile

try:
    import numpy as np
except ImportError as e:
    sys.exit(f"spread_cause.py (test): {e} (Debian: apt-get install python3-numpy)")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pychecks import check, done  # noqa: E402
import spread_cause as sc  # noqa: E402


def walkers(n, k, sd, a=0.0, x0=0.05, seed=1):
    """k + 1 snapshots of n grains, 1 s apart, from a slab of half-width x0; each step x (1 + a)
    plus a Gaussian step of spread sd (one per grain)."""
    rng = np.random.default_rng(seed)
    x = np.empty((k + 1, n))
    x[0] = rng.uniform(-x0, x0, n)
    for i in range(k):
        x[i + 1] = x[i] * (1 + a) + rng.standard_normal(n) * sd
    return x


def roundtrip(tmp, name, x, rho):
    p = os.path.join(tmp, name + ".npz")
    unit = 5e-5
    np.savez_compressed(p, x=np.round(x / unit).astype(np.int16), x_unit=unit,
                        rho=rho.astype(np.float32), time=np.arange(len(x), dtype=float),
                        rotations=np.arange(len(x), dtype=float) * 0.5)
    return sc.load(p, 0, (len(x) - 1) * 0.5)


n, k = 50000, 40
with tempfile.TemporaryDirectory() as tmp:
    # 1. independent walkers, D differing fourfold between two halves of rho
    rho = np.where(np.arange(n) % 2 == 0, 0.06, 0.07)
    sd = np.where(rho < 0.065, 0.004, 0.008)
    r = sc.analyse(*roundtrip(tmp, "free", walkers(n, k, sd), rho))
    total = r["share_steps"] + r["share_within"] + r["share_before"]
    check(abs(total - 1) < 1e-9, f"the three shares add to 1 ({total:.12f})")
    check(abs(r["share_steps"] - 1) < 0.05, f"independent walkers: the steps carry {100 * r['share_steps']:.1f} % (100 %)")
    check(abs(r["slope"]) < 2 * r["null95"], f"independent walkers: slope {r['slope']:+.4f} inside twice the "
          f"walkers' 95 % ({r['null95']:.4f})")
    want = (0.5 * 0.004 ** 2 + 0.5 * 0.008 ** 2) / 2  # sd^2 / (2 dt), dt 1 s, mean over grains
    check(abs(r["D_steps"] / want - 1) < 0.03, f"D from the steps {r['D_steps']:.4g} against {want:.4g}")
    # the displacements over 40 steps: a two-variance mixture, s2 in ratio 1 : 4
    s2 = np.array([1.0, 4.0])
    km = 3 * s2.var() / s2.mean() ** 2
    check(abs(r["kurt_mix"] - km) < 0.05 and abs(r["kurt_dx"] - km) < 0.15,
          f"a mixture of spreads 1 : 4: predicted {r['kurt_mix']:.3f}, measured {r['kurt_dx']:.3f}, exact {km:.3f}")
    check(r["kurt_shuffled95"] < 0.02, f"rho shuffled: no mixture ({r['kurt_shuffled95']:.4f})")
    # 2. a field of the place: x (1 + a) each step
    a = 0.01
    r = sc.analyse(*roundtrip(tmp, "field", walkers(n, k, np.full(n, 0.004), a=a), np.full(n, 0.06) + 1e-9 * np.arange(n)))
    want = (1 + a) ** k - 1
    check(abs(r["slope"] / want - 1) < 0.05, f"a field x (1 + {a}) per step: slope {r['slope']:.4f} against "
          f"(1 + a)^K - 1 = {want:.4f}")
    check(r["share_steps"] < 0.8 and r["share_before"] > 0.1,
          f"the field: the steps {100 * r['share_steps']:.0f} %, memory before {100 * r['share_before']:.0f} %")
    check(r["slope"] > 10 * r["null95"], f"the field's slope far outside the walkers' ({r['null95']:.4f})")
done("spread_cause.py (test)", "every case as its construction asks")
