#!/usr/bin/python3
"""A run's compact record for results/: the output file without its grain snapshots (attributes,
/drum, /series, /profiles: a few hundred kB), plus the command that made it and its wall time as
attributes. The record reads like the output it came from (bench/motion.py, h5py), minus /snapshots.
usage: tools/compact_record.py OUTPUT.h5 RECORD.h5 [--command CMD] [--wall-s S] [--note TEXT]"""
import argparse

import h5py


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("src")
    ap.add_argument("dst")
    ap.add_argument("--command", default="")
    ap.add_argument("--wall-s", type=float, default=None)
    ap.add_argument("--note", default="")
    a = ap.parse_args()
    with h5py.File(a.src, "r", swmr=True) as s, h5py.File(a.dst, "w") as d:
        for k, v in s.attrs.items():
            d.attrs[k] = v
        for g in ("drum", "series", "profiles"):
            if g in s:
                s.copy(g, d, name=g)
        d.attrs["record_of"] = a.src
        d.attrs["record_command"] = a.command
        if a.wall_s is not None:
            d.attrs["record_wall_s"] = a.wall_s
        if a.note:
            d.attrs["record_note"] = a.note
        n = len(d["series/time"])
        print(f"{a.dst}: {n} samples, t = {d['series/time'][-1]:.4g} s")


if __name__ == "__main__":
    main()
