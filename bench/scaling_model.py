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

The list build, a second way (JSON from tumble 15th sitting on: build_parts_s_per_step): each
part of the build partitioned as the code partitions it (engine/neighbor.c, cells.c, grains.c),
from its own 1-thread time: the sort serial below 4 threads (TB_CELLS_PARALLEL_SORT_MIN, cells.h)
and balanced by grains from 4 on, the carried state and the records balanced by grains
(t1/n), the permutation's 32 arrays dealt one at a time (t1 ceil(32/n)/32), the layers' scan
dealt one layer at a time in layer order (OpenMP dynamic,1, simulated on the bed's layers: their
pairs + grains), the row sums and the copy in contiguous ranges of layers cut by weight (grains;
grains + pairs: engine/neighbor.c layer_range, ported below), plus o log2 n per parallel region (10 per build) over the steps
between builds. Its 2-thread prediction is printed part by part beside the measurement; where
the measurement is slower the difference is what the structure does not explain (the memory's
bandwidth, the VM), and the two ways bracket the list's cost at n threads: the fit carries the
2-thread shortfall to every n as if it were serial, the structure drops it.

usage: scaling_model.py BENCH.json [MORE.json ...] [--threads 1,2,4,8,16,32,64] [--md OUT.md]
                        [--sync-from OTHER.json]
The tiled schedule (issue 34, engine/tiles.h), a third way: where the JSON has `schedule_model`
(tumble bench from the eighteenth sitting on), the pass on n threads is c times the tiled
schedule's own simulated makespan on this bed (the list scheduling the driver runs, with equal
thread speeds: its units' work and their order, so the heaviest block no longer bounds it) in
place of the range partition's heaviest thread; the sync and the list build as in the parts' way.
A run made with TUMBLE_SCHEDULE=tiles (its "schedule": "tiles") is predicted that way, so its
2-thread measurement checks this model too.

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


def dynamic_max(w, n):
    """OpenMP schedule(dynamic, 1) over iterations of cost w in order: the largest thread finish."""
    if n <= 1:
        return float(sum(w))
    free = [0.0] * n
    for x in w:
        k = min(range(n), key=lambda t: free[t])
        free[k] += x
    return max(free)


def contiguous_max(w, n):
    """engine/neighbor.c layer_range: n contiguous ranges cut where the weight before a layer
    reaches k/n of the total; the heaviest range."""
    total, cuts, cum, k = sum(w), [0], 0, 1
    for b, x in enumerate(w):
        while k < n and cum * n >= total * k:
            cuts.append(b)
            k += 1
        cum += x
    cuts += [len(w)] * (n + 1 - len(cuts))
    return max(sum(w[cuts[t]:cuts[t + 1]]) for t in range(n))


PERMUTED = 32  # 30 double arrays + id + species (40 with the walls' spring history)
SORT_PARALLEL_MIN = 4  # engine/cells.h TB_CELLS_PARALLEL_SORT_MIN: the counting sort's threads
REGIONS = 10   # parallel regions per build (sort 3, permute 1, scan 1, rows 2, copy 1, carry 1, records 1)


def build_structural(j, r1, n, o):
    """The list build's s per step on n threads, part by part (dict), from the 1-thread parts."""
    parts = r1.get("build_parts_s_per_step")
    if not parts:
        return None
    pairs, grains = j["blocks"]["pairs"], j["blocks"]["sweep_grains"]
    layer = [p + g for p, g in zip(pairs, grains)]
    lsum = float(sum(layer)) or 1.0
    out = {}
    for k, t1 in parts.items():
        if k == "scan":
            out[k] = t1 * dynamic_max(layer, n) / lsum
        elif k == "copy":
            out[k] = t1 * contiguous_max(layer, n) / lsum
        elif k == "rows":
            out[k] = t1 * contiguous_max(grains, n) / (float(sum(grains)) or 1.0)
        elif k == "permute":
            out[k] = t1 * math.ceil(PERMUTED / n) / PERMUTED
        elif k == "sort":
            out[k] = t1 if n < SORT_PARALLEL_MIN else t1 / n
        else:
            out[k] = t1 / n
    spb = r1.get("steps_per_build", -1)
    out["sync"] = REGIONS * o * math.log2(n) / spb if n > 1 and spb and spb > 0 else 0.0
    return out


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
    return dict(w=w, W=W, c=c, fit=fit, o=o, r1=r1, j=j)


def tiles_makespan(j, n):
    """The tiled schedule's simulated pass on n equal threads (work units), or None."""
    sm = j.get("schedule_model")
    if not sm or n not in sm["threads"]:
        return None
    x = sm["tiles_makespan"][sm["threads"].index(n)]
    return x if x > 0 else None


def predict_tiles(m, n):
    """predict()'s T(n) (the list build by its parts where the JSON has them, else the fit) with
    the tiled schedule's simulated pass in place of the range partition's."""
    ms = tiles_makespan(m["j"], n)
    if ms is None:
        return None
    p = predict(m, n)
    passt = ms * m["c"]
    T = (p["Ts"] if p["Ts"] is not None else p["T"]) - p["passt"] + passt
    return dict(T=T, passt=passt)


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
    bs = build_structural(m["j"], m["r1"], n, m["o"])
    Ts = passt + sync + sum(bs.values()) if bs else None
    return dict(T=T, Ts=Ts, bs=bs, passt=passt, sync=sync, nb=nb, so=so,
                imbalance=max(shares) / (sum(shares) / n), idle=idle, biggest=max(w) / sum(w))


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
        structural = predict(m, 1)["Ts"] is not None
        tiled = predict_tiles(m, 1) is not None
        out.append("| threads | predicted M particle-steps/s | per core | efficiency | pass | sync | list + sort "
                   "| load max/mean | idle threads | measured (same bench) |"
                   + (" list + sort, by parts | efficiency, by parts |" if structural else "")
                   + (" tiled: pass | tiled: efficiency (list by parts) |" if tiled else ""))
        out.append("|---|---|---|---|---|---|---|---|---|---|" + ("---|---|" if structural else "")
                   + ("---|---|" if tiled else ""))
        for n in ns:
            p = predict(m, n)
            meas = run_of(j, n)
            ms = ""
            if meas and meas.get("schedule") == "tiles" and tiled:
                pt = predict_tiles(m, n)  # equal speeds: the tiled schedule's simulation's
                ms = (f"{meas['pss_median'] / 1e6:.2f}, tiled (tiled model "
                      f"{grains / pt['T'] / 1e6:.2f}: {100 * (grains / pt['T'] / meas['pss_median'] - 1):+.0f} %)")
            elif meas:
                # the measured run's own thread speeds (a shared VM's cores differ)
                sp = [t["speed"] for t in meas["per_thread"]] if n > 1 else None
                pm = predict(m, n, sp)
                ms = (f"{meas['pss_median'] / 1e6:.2f} (model with its threads' speeds "
                      f"{grains / pm['T'] / 1e6:.2f}: {100 * (grains / pm['T'] / meas['pss_median'] - 1):+.0f} %)")
            pss = grains / p["T"]
            row = (f"| {n} | {pss / 1e6:.2f} | {pss / n / 1e6:.2f} | {100 * T1 / (n * p['T']):.0f} % | "
                   f"{1e6 * p['passt']:.0f} µs | {1e6 * p['sync']:.1f} µs | "
                   f"{1e6 * (p['nb'] + p['so']):.1f} µs | {p['imbalance']:.2f} | {p['idle']} | {ms} |")
            if structural:
                T1s = predict(m, 1)["Ts"]
                row += f" {1e6 * sum(p['bs'].values()):.1f} µs | {100 * T1s / (n * p['Ts']):.0f} % |"
            if tiled:
                pt, p1 = predict_tiles(m, n), predict_tiles(m, 1)
                row += (f" {1e6 * pt['passt']:.0f} µs | {100 * p1['T'] / (n * pt['T']):.0f} % |" if pt
                        else " - | - |")
            out.append(row)
        out.append("")
        r2 = run_of(j, 2)
        if structural and r2 and r2.get("build_parts_s_per_step"):
            pr = predict(m, 2)["bs"]
            meas = r2["build_parts_s_per_step"]
            one = m["r1"]["build_parts_s_per_step"]
            out.append("The list build part by part, µs per step (1 thread measured; 2 threads predicted "
                       "by the parts' partitions, and measured):")
            out.append("")
            out.append("| part | 1 thread | 2 threads predicted | 2 threads measured |")
            out.append("|---|---|---|---|")
            for k in one:
                out.append(f"| {k} | {1e6 * one[k]:.1f} | {1e6 * pr[k]:.1f} | {1e6 * meas.get(k, float('nan')):.1f} |")
            out.append(f"| all (+ sync {1e6 * pr['sync']:.1f}) | {1e6 * sum(one.values()):.1f} | "
                       f"{1e6 * sum(pr.values()):.1f} | {1e6 * sum(meas.values()):.1f} |")
            out.append("")
    text = "\n".join(out)
    print(text)
    if a.md:
        open(a.md, "w").write(text + "\n")


if __name__ == "__main__":
    main()
