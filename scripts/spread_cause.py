#!/usr/bin/python3
"""Where a pulse's spreading comes from, grain by grain: the grains' own steps, their memory, or both.

From a full output's snapshots (positions in id order) over rotations TA-TB, the small grains of a
pulse (in a one-species scene the tracked grains: a pulse of labels in a bed with no gradient of
composition, the control). With X_k each grain's axial place at snapshot k less the grains' mean
then (the pulse's common shift taken out) and d_k = X_{k+1} - X_k its step, the profile's variance
grows over the window by exactly

    var X_B - var X_A = sum_k var d_k                 (the steps: what independent walkers give)
                      + 2 sum_{j<k} cov(d_j, d_k)     (memory inside the window)
                      + 2 cov(X_A, X_B - X_A)         (memory of the history before TA)

Independent walkers (Brownian, with any spread of D between grains) give the first term alone.
The script prints the three shares; the last as the slope of the displacement X_B - X_A on X_A (an
outward drift of grains in proportion to their distance from the pulse's middle where > 0, the
plates pushing back where < 0) beside the same slope for independent walkers from the same places
with each grain's spread kept (200 draws); D from the steps against D from the profile; and the
steps' autocorrelation at lags of 1 to 40 steps. Second, the heavy tails: the displacements' excess
kurtosis beside what a mixture of Gaussians with the spread of each band of distance from the
drum's axis (rho) predicts, 3 var(s2) / mean(s2)^2, against rho shuffled among the grains.

usage: spread_cause.py FULL.h5|GRAINS.npz --window TA:TB [--bands 8] [--out TEXT] [--save GRAINS.npz]
       spread_cause.py --window TA:TB --group NAME[@TA:TB]=SRC[,SRC...] ... [--out TABLE.md] [--png FIG]
  --save keeps the window's axial places (int16, 0.05 mm) and the grains' mean rho: the compact record the
  numbers rest on (full outputs are not kept in results/); an .npz is read back like a full output"""
import argparse
import os
import sys

try:
    import h5py
    import numpy as np
except ImportError as e:
    sys.exit(f"spread_cause.py: {e} (Debian: apt-get install python3-numpy python3-h5py)")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # band_report's pool (--group)


def load(path, ta, tb):
    """(x[k, grain] over the window's snapshots, the grains' mean rho, times s, rotations)"""
    if path.endswith(".npz"):
        z = np.load(path)
        rot, ts = z["rotations"], z["time"]
        k = (rot >= ta - 0.6) & (rot <= tb + 0.6)
        return z["x"][k] * float(z["x_unit"]), z["rho"].astype(float), ts[k], rot[k]
    with h5py.File(path, "r", swmr=True) as f:
        st, sr = f["series/time"][:], f["series/rotations"][:]
        rot = f["snapshots/time"][:] * (sr[-1] / st[-1])  # the drum turns at a constant rate
        rad = f["snapshots/radius"][:]
        if rad.max() > rad.min():  # a pulse: the small grains, the smaller species
            sel = np.flatnonzero(rad < 0.5 * (rad.min() + rad.max()))
        else:  # one species: the tracked grains, those nearest x0 = 0
            ntr = int(f["series/tracked_count"][-1].sum())
            sel = np.sort(np.argsort(np.abs(f["snapshots/initial_position"][:, 0]))[:ntr])
        ia, ib = int(np.argmin(abs(rot - ta))), int(np.argmin(abs(rot - tb)))
        if abs(rot[ia] - ta) > 0.6 or abs(rot[ib] - tb) > 0.6:
            sys.exit(f"spread_cause.py: no snapshot within 0.6 rotations of {ta:g} and {tb:g} "
                     f"(snapshots at {rot[0]:.1f}..{rot[-1]:.1f})")
        pos = f["snapshots/position"]
        xs = np.empty((ib - ia + 1, len(sel)))
        rho = np.zeros(len(sel))
        for k in range(ia, ib + 1):
            p = pos[k][sel]
            xs[k - ia] = p[:, 0]
            rho += np.hypot(p[:, 1], p[:, 2])
        return xs, rho / (ib - ia + 1), f["snapshots/time"][ia:ib + 1], rot[ia:ib + 1]


def kurt(v):
    v = v - v.mean()
    m2 = (v * v).mean()
    return (v ** 4).mean() / (m2 * m2) - 3.0


def bands_of(v, n):
    e = np.quantile(v, np.linspace(0, 1, n + 1))
    return np.clip(np.searchsorted(e, v, side="right") - 1, 0, n - 1), e


def mixture_kurtosis(dx, rho, n):
    """3 var(s2) / mean(s2)^2 over the grains, s2 the variance of dx in each grain's rho band."""
    bi, e = bands_of(rho, n)
    cnt = np.bincount(bi, minlength=n)
    s2 = np.array([dx[bi == b].var() if cnt[b] > 1 else 0.0 for b in range(n)])
    w = np.where(cnt > 1, cnt, 0) / max(1, cnt[cnt > 1].sum())  # tied rho: empty bands weigh 0
    m = (w * s2).sum()
    return 3.0 * (w * (s2 - m) ** 2).sum() / (m * m), s2, e, bi


def analyse(xs, rho, ts, rot, bands=8, draws=200):
    X = xs - xs.mean(axis=1, keepdims=True)
    d = np.diff(X, axis=0)
    xa, xb, dx = X[0], X[-1], X[-1] - X[0]
    va, vb = (xa * xa).mean(), (xb * xb).mean()
    steps = (d * d).mean(axis=1).sum()
    within = (dx * dx).mean() - steps
    before = 2 * (xa * dx).mean()
    slope = (xa * dx).mean() / va
    km, s2, e, bi = mixture_kurtosis(dx, rho, bands)
    rng = np.random.default_rng(2)
    sd = np.sqrt(s2[bi])
    null = np.array([((rng.standard_normal(len(xa)) * sd) * xa).mean() / va for _ in range(draws)])
    shuf = np.array([mixture_kurtosis(dx, rng.permutation(rho), bands)[0] for _ in range(draws)])

    def acf(lag):
        a, b = d[:-lag], d[lag:]
        return float((a * b).sum() / np.sqrt((a * a).sum() * (b * b).sum()))
    dt = np.diff(ts)
    return dict(
        n=xs.shape[1], ra=float(rot[0]), rb=float(rot[-1]), steps=len(d),
        sig_a=float(np.sqrt(va)), sig_b=float(np.sqrt(vb)), kurt_a=float(kurt(xa)), kurt_b=float(kurt(xb)),
        growth=float(vb - va), share_steps=float(steps / (vb - va)), share_within=float(within / (vb - va)),
        share_before=float(before / (vb - va)), slope=float(slope), null95=float(np.quantile(abs(null), 0.95)),
        D_profile=float((vb - va) / (2 * (ts[-1] - ts[0]))), D_steps=float(((d * d).mean(axis=1) / (2 * dt)).mean()),
        acf={g: acf(g) for g in (1, 2, 3, 5, 10, 20, 40) if g < len(d) - 2},
        kurt_dx=float(kurt(dx)), kurt_mix=float(km), kurt_shuffled95=float(np.quantile(shuf, 0.95)),
        rho_edges=e, rho_s2=s2 / (dx * dx).mean())


def report(r, name):
    a = [f"# spread_cause.py {name}: {r['n']} grains, rotations {r['ra']:.2f}-{r['rb']:.2f}, "
         f"{r['steps']} steps between snapshots",
         f"the profile: sigma {1e3 * r['sig_a']:.1f} -> {1e3 * r['sig_b']:.1f} mm (x {r['sig_b'] / r['sig_a']:.3f}; "
         f"t^1/2 from the start gives x {np.sqrt(r['rb'] / r['ra']):.3f}), excess kurtosis {r['kurt_a']:+.3f} -> "
         f"{r['kurt_b']:+.3f}",
         f"its variance's growth {1e6 * r['growth']:.0f} mm^2: the steps {100 * r['share_steps']:.0f} %, memory "
         f"inside the window {100 * r['share_within']:+.0f} %, memory of the history before "
         f"{100 * r['share_before']:+.0f} %",
         f"  (the displacement on the place at TA: slope {r['slope']:+.4f}; independent walkers from the same "
         f"places: 95 % of |slope| below {r['null95']:.4f})",
         f"D (m^2/s): from the profile {r['D_profile']:.3g}, from the steps {r['D_steps']:.3g} "
         f"({100 * r['D_steps'] / r['D_profile']:.0f} %)",
         "the steps' autocorrelation by lag (steps): " + ", ".join(f"{g} {v:+.3f}" for g, v in r["acf"].items()),
         f"heavy tails: the displacements' excess kurtosis {r['kurt_dx']:+.3f}; a mixture of the rho bands' "
         f"spreads predicts {r['kurt_mix']:+.3f} (rho shuffled: 95 % below {r['kurt_shuffled95']:+.4f})",
         "  rho band (mm) and its spread / the mean: " + ", ".join(
             f"{1e3 * r['rho_edges'][b]:.0f}-{1e3 * r['rho_edges'][b + 1]:.0f} {r['rho_s2'][b]:.2f}"
             for b in range(len(r["rho_s2"])))]
    return "\n".join(a)


def plot(rows, png, pick=None):
    """(a) each group's first run: the mean displacement over the window against the place at its
    start, both over the profile's width at the start (independent walkers: 0 everywhere);
    (b) the three shares of the variance's growth, the realisations' means."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(13, max(4.8, 0.9 + 0.42 * len(rows))),
                               gridspec_kw=dict(width_ratios=[1.1, 1]))
    for j, (label, rs, xs) in enumerate(rows):
        if pick and j + 1 not in pick:
            continue
        X = xs - xs.mean(axis=1, keepdims=True)
        sg = X[0].std()
        u, dx = X[0] / sg, (X[-1] - X[0]) / sg
        e = np.linspace(-2.5, 2.5, 21)
        c = 0.5 * (e[1:] + e[:-1])
        i = np.digitize(u, e) - 1
        m = np.array([dx[i == k].mean() if (i == k).sum() > 30 else np.nan for k in range(len(c))])
        a.plot(c, m, marker=".", label=label, color=f"C{j % 10}", ls="-" if j < 10 else "--")
    a.axhline(0, color="k", lw=0.8)
    a.set_xlabel("place at the window's start / the profile's width sigma")
    a.set_ylabel("mean displacement over the window / sigma")
    a.set_title("(a) independent walkers: 0 at every place", fontsize=10)
    a.legend(fontsize=7)
    names = [r[0] for r in rows]
    parts = [("share_steps", "the steps", "tab:blue"), ("share_within", "memory inside the window", "tab:orange"),
             ("share_before", "memory of the history before", "tab:green")]
    y = np.arange(len(rows))[::-1]
    pos = np.zeros(len(rows))
    neg = np.zeros(len(rows))
    for key, lab, col in parts:
        v = np.array([100 * np.mean([r[key] for r in rs]) for _, rs, _ in rows])
        left = np.where(v >= 0, pos, neg + v)
        b.barh(y, np.abs(v), left=left, color=col, label=lab)
        pos += np.where(v >= 0, v, 0)
        neg += np.where(v < 0, v, 0)
    b.axvline(100, color="k", lw=0.8, ls="--")
    b.axvline(0, color="k", lw=0.8)
    b.set_yticks(y)
    b.set_yticklabels(names, fontsize=7)
    b.set_xlabel("share of the profile variance's growth over the window (%)")
    b.set_title("(b) independent walkers: the steps 100 %", fontsize=10)
    b.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def table(groups, window, bands, png=None, pick=None):
    """One row per group of realisations: each share's mean ± SE between runs, [95 % t interval]."""
    from band_report import pool  # mean, SE, n, dof, Student's t interval
    keys = [("share_steps", "the steps", 100, "%"), ("share_within", "memory inside", 100, "%"),
            ("share_before", "memory before", 100, "%"), ("slope", "slope", 1, ""),
            ("null95", "walkers' 95 %", 1, ""), ("D_steps", "D steps (1e-5 m^2/s)", 1e5, ""),
            ("D_profile", "D profile (1e-5 m^2/s)", 1e5, ""), ("kurt_b", "kurtosis at TB", 1, "")]
    out = ["| scene, rotations | n | " + " | ".join(k[1] for k in keys) + " |",
           "|---|---|" + "---|" * len(keys)]
    rows = []
    for item in groups:
        name, srcs = item.split("=", 1)
        name, _, win = name.partition("@")
        ta, tb = (float(x) for x in (win or window).split(":"))
        loaded = [load(src, ta, tb) for src in srcs.split(",") if src]
        rs = [analyse(*z, bands) for z in loaded]
        rows.append((f"{name}, {ta:g}-{tb:g}", rs, loaded[0][0]))
        cells = []
        for key, _, scale, unit in keys:
            p = pool([r[key] * scale for r in rs])
            if p["n"] >= 2:
                cells.append(f"{p['mean']:.3g} ± {p['se']:.2g} [{p['lo']:.3g}, {p['hi']:.3g}]{unit}")
            else:
                cells.append(f"{p['mean']:.3g}{unit}")
        out.append(f"| {name}, {ta:g}-{tb:g} | {len(rs)} | " + " | ".join(cells) + " |")
    if png:
        plot(rows, png, pick)
    out.append("")
    out.append("± : the SE between realisations, n − 1 dof; [ ]: the 95 % Student-t interval; one run: no "
               "interval. The shares add to 100 % (the variance's growth over the window, exactly); "
               "independent walkers give the steps 100 % and a slope inside ± the walkers' 95 %.")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("source", nargs="?")
    ap.add_argument("--group", action="append", default=[],
                    help="NAME[@TA:TB]=SRC[,SRC...]: a table row pooled over realisations")
    ap.add_argument("--window", required=True, help="TA:TB in rotations")
    ap.add_argument("--bands", type=int, default=8)
    ap.add_argument("--out")
    ap.add_argument("--save")
    ap.add_argument("--png", help="with --group: the figure (the drift by place; the shares)")
    ap.add_argument("--png-groups", help="the groups (1-based, comma-separated) drawn in panel (a)")
    o = ap.parse_args()
    if o.group:
        pick = [int(x) for x in o.png_groups.split(",")] if o.png_groups else None
        text = table(o.group, o.window, o.bands, o.png, pick)
        print(text)
        if o.out:
            with open(o.out, "w") as f:
                f.write(text + "\n")
        return
    ta, tb = (float(x) for x in o.window.split(":"))
    xs, rho, ts, rot = load(o.source, ta, tb)
    if len(ts) < 4:
        sys.exit(f"spread_cause.py: {len(ts)} snapshots in rotations {ta:g}-{tb:g}: too few")
    text = report(analyse(xs, rho, ts, rot, o.bands), f"{o.source} --window {o.window}")
    print(text)
    if o.out:
        with open(o.out, "w") as f:
            f.write(text + "\n")
    if o.save:  # the places in units of 0.05 mm (int16: +-1.6 m; the steps are ~10 mm)
        unit = 5e-5
        np.savez_compressed(o.save, x=np.round(xs / unit).astype(np.int16), x_unit=unit,
                            rho=rho.astype(np.float32), time=np.asarray(ts), rotations=np.asarray(rot))


if __name__ == "__main__":
    main()
