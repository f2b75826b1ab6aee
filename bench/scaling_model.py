#!/usr/bin/python3
"""A scaling model of tumble's step from measured parts (issue 20), and its check.

Inputs: `tumble bench PROFILE --threads 1,2[,...] --json FILE` on the machine to model (the JSON
holds each phase's time per step, each thread's busy and waiting time, and the settled bed's
x-blocks: their listed pairs, the grains each sweeps, and the work the partition balances).

The model of one step on n threads:
  T(n) = max_t W_t c / s_t          the pass: thread t's share of the block work W (3 per listed
                                    pair + 4 per swept grain, engine/sim.c), c = the 1-thread
                                    pass time per work unit, s_t its speed (1: equal cores)
       + o log2(n)                  the pass's synchronisation: fork/join of the region and the
                                    one SIGNAL/WAIT per range boundary (o from the 2-thread run)
       + a_nb + b_nb / n            the list build (neighbours), part serial (its copy into one
       + a_so + b_so / n            list) and the Morton sort, part serial: a + b/n fitted to the
                                    1- and 2-thread runs (Amdahl), per step (amortised over the
                                    steps between builds)
The partition for n threads is the driver's own (tb_partition_cut, ported below) on the real
bed's blocks, so the load imbalance and the granularity (a block is never split) are the bed's.
Not modelled: memory bandwidth and cache effects (each thread's working set is assumed to stay
cache-resident, as the wavefront keeps it: three layers), hyper-threads, NUMA.

usage: scaling_model.py BENCH.json [MORE.json ...] [--threads 1,2,4,8,16,32,64] [--md OUT.md]
                        [--sync-from OTHER.json]
Each JSON gives one scene; its 2-thread run (and any other) is predicted from its 1-thread run
and printed beside the measurement. With --sync-from the synchronisation cost o comes from
another scene's 2-thread run, so that the 2-thread prediction is a real check (with o from the
same run it fits that run by construction).
"""
import argparse
import json
import math
import sys


def partition_cut(w, speed):
    """engine/schedule.c tb_partition_cut: boundaries of len(speed) ranges over the blocks w."""
    nb, nt = len(w), len(speed)
    vsum, total = sum(speed), float(sum(w))
    part = [0] * (nt + 1)
    share = cum = 0.0
    b = 0
    for k in range(1, nt):
        share += speed[k - 1] / vsum
        target = share * total
        while b < nb and cum + w[b] <= target:
            cum += w[b]
            b += 1
        cut = b
        if b < nb and target - cum > cum + w[b] - target:
            cut = b + 1
            cum += w[b]
            b += 1
        part[k] = max(cut, part[k - 1])
    part[nt] = nb
    return part


def run_of(j, n):
    for r in j["runs"]:
        if r["threads"] == n:
            return r
    return None


def pass_time(r):
    ph = r["phase_s_per_step"]
    return ph["forces"] + ph["integration"]


def model(j, o_from=None):
    w = j["blocks"]["work"]
    r1, r2 = run_of(j, 1), run_of(j, 2)
    if r1 is None:
        sys.exit(f"{j['profile']}: the model needs a 1-thread run")
    W = float(sum(w))
    c = pass_time(r1) / W
    fit = {}
    # (the bench reports the list build without the sort, and the sort apart)
    def phase(r, ph):
        return r["phase_s_per_step"][ph]
    for ph in ("neighbours", "sort"):
        t1 = phase(r1, ph)
        if r2:
            t2 = phase(r2, ph)
            # t(n) = a + b / n through both points, 0 <= b <= t1 (a 2-thread time below half
            # the 1-thread one, which a shared VM's noise can give, counts as fully parallel)
            b = min(max(2 * (t1 - t2), 0.0), t1)
            a = t1 - b
        else:
            a, b = t1, 0.0
        fit[ph] = (a, b)
    o = 0.0
    if r2:  # the synchronisation cost: what the 2-thread pass took beyond its slower share
        speeds = [t["speed"] for t in r2["per_thread"]]
        part = partition_cut(w, speeds)
        share = max(sum(w[part[t]:part[t + 1]]) / speeds[t] for t in range(2))
        o = max(pass_time(r2) - share * c, 0.0)
    if o_from is not None:
        o = o_from
    return dict(w=w, W=W, c=c, fit=fit, o=o, r1=r1)


def predict(m, n, speeds=None):
    w = m["w"]
    speeds = speeds or [1.0] * n
    part = partition_cut(w, speeds)
    shares = [sum(w[part[t]:part[t + 1]]) for t in range(n)]
    passt = max(shares[t] / speeds[t] for t in range(n)) * m["c"]
    sync = m["o"] * math.log2(n) if n > 1 else 0.0
    nb = m["fit"]["neighbours"][0] + m["fit"]["neighbours"][1] / n
    so = m["fit"]["sort"][0] + m["fit"]["sort"][1] / n
    T = passt + sync + nb + so
    idle = sum(1 for s in shares if s == 0)
    return dict(T=T, passt=passt, sync=sync, nb=nb, so=so, imbalance=max(shares) / (sum(shares) / n),
                idle=idle, biggest=max(w) / sum(w))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("json", nargs="+")
    ap.add_argument("--threads", default="1,2,4,8,16,32,64")
    ap.add_argument("--md")
    ap.add_argument("--sync-from")
    a = ap.parse_args()
    o_from = None
    if a.sync_from:
        o_from = model(json.load(open(a.sync_from)))["o"]
    ns = [int(x) for x in a.threads.split(",")]
    out = []
    for path in a.json:
        j = json.load(open(path))
        m = model(j, o_from)
        grains = j["grains"]
        T1 = predict(m, 1)["T"]
        out.append(f"### {j['profile']}: {grains} grains, {len(m['w'])} x-blocks "
                   f"({j['machine']['cpu']}, {j['date']})")
        out.append("")
        out.append(f"Inputs (measured, 1 thread): the pass {1e6 * pass_time(m['r1']):.0f} µs/step = "
                   f"{1e9 * m['c']:.3f} ns per work unit x {m['W']:.0f} units; list build "
                   f"{1e6 * m['fit']['neighbours'][0]:.1f} + {1e6 * m['fit']['neighbours'][1]:.1f}/n µs, "
                   f"sort {1e6 * m['fit']['sort'][0]:.1f} + {1e6 * m['fit']['sort'][1]:.1f}/n µs per step "
                   f"(serial + parallel, from 1 and 2 threads); synchronisation o = "
                   f"{1e6 * m['o']:.1f} µs x log2 n ({'from ' + a.sync_from if a.sync_from else 'from this'} "
                   f"2-thread run's pass beyond its slower thread's share). The largest block is {100 * max(m['w']) / m['W']:.1f} % of the "
                   f"work, so no partition beats {m['W'] / max(m['w']):.1f} threads' worth.")
        out.append("")
        out.append("| threads | predicted M particle-steps/s | per core | efficiency | pass | sync | list + sort "
                   "| load max/mean | idle threads | measured (same bench) |")
        out.append("|---|---|---|---|---|---|---|---|---|---|")
        for n in ns:
            p = predict(m, n)
            meas = run_of(j, n)
            ms = ""
            if meas:
                # the measured run's own thread speeds (a shared VM's cores differ)
                sp = [t["speed"] for t in meas["per_thread"]] if n > 1 else None
                pm = predict(m, n, sp)
                ms = (f"{meas['pss_median'] / 1e6:.2f} (model with its threads' speeds "
                      f"{grains / pm['T'] / 1e6:.2f}: {100 * (grains / pm['T'] / meas['pss_median'] - 1):+.0f} %)")
            pss = grains / p["T"]
            out.append(f"| {n} | {pss / 1e6:.2f} | {pss / n / 1e6:.2f} | {100 * T1 / (n * p['T']):.0f} % | "
                       f"{1e6 * p['passt']:.0f} µs | {1e6 * p['sync']:.1f} µs | "
                       f"{1e6 * (p['nb'] + p['so']):.1f} µs | {p['imbalance']:.2f} | {p['idle']} | {ms} |")
        out.append("")
    text = "\n".join(out)
    print(text)
    if a.md:
        open(a.md, "w").write(text + "\n")


if __name__ == "__main__":
    main()
