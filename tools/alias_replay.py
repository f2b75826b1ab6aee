#!/usr/bin/python3
"""Replays the addresses of the pair pass's law loop (engine/pairs.c, chunk_run) modulo 4 KiB and
counts the loads that match a store still likely pending: every result store of a vector against
the input loads of the next W vectors. A load whose low 12 address bits match an older pending
store waits for it (4 KiB aliasing). Prints the count for the chunk's layout before b329763 and
for today's (the offsets pairs.c asserts), with 8 lanes (AVX-512) and 4 (AVX2).
Usage: tools/alias_replay.py [W]  (default 6 vectors)"""
import sys

N = 512  # TB_CHUNK
W = int(sys.argv[1]) if len(sys.argv) > 1 else 6
INPUTS = "kdx kdy kdz kr2 kri krj".split()
WORDS = "ki kj kt".split()  # 4-byte columns the paper's law loads
RESULTS = "fx fy fz tix tiy tiz tjx tjy tjz ratio".split()


def place(columns):
    """columns: (name, bytes) in struct order, a name None for padding: offsets modulo 4096"""
    off, pos = {}, 0
    for name, size in columns:
        if name: off[name] = pos % 4096
        pos += size
    return off


def matches(off, lanes):
    count = 0
    for s in RESULTS:
        for l in INPUTS + WORDS:
            width = 4 if l in WORDS else 8
            for t in range(N // lanes):
                sa = (off[s] + 8 * lanes * t) % 4096
                for dt in range(1, W + 1):
                    if t + dt >= N // lanes: break
                    la = (off[l] + width * lanes * (t + dt)) % 4096
                    d = (la - sa) % 4096
                    if d < 8 * lanes or d > 4096 - width * lanes:
                        count += 1
                        break
    return count


d, w = 8 * (N + 8), 4 * (N + 8)
before = place([("ov", 8 * N)] + [(n, w) for n in WORDS + ["kk"]] + [(n, d) for n in INPUTS] +
               [(n, 8 * N) for n in RESULTS])
today = place([(n, d) for n in INPUTS] + [(None, 256)] + [(n, 4096) for n in WORDS + ["kk"]] +
              [(None, 384)] + [(n, d) for n in RESULTS])
assert today["krj"] == 320 and today["ki"] == 640 and today["fx"] == 1024 and today["ratio"] == 1600
for name, off in (("before b329763", before), ("today", today)):
    print(f"{name}: {matches(off, 8)} matches with 8 lanes, {matches(off, 4)} with 4 (W = {W})")
