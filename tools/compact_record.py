#!/usr/bin/python3
"""A run's compact record for results/: the output file without its grain snapshots (attributes,
/drum, /series, /profiles, gzip-compressed: a few hundred kB to a few MB), plus the command that
made it and its wall time as attributes, and the last snapshot's positions, the initial positions and the species only (float32,
for the projection of the small grains, Fig. 9, and the drift of each grain from where it began). The record reads like the output it came from
(tumble analyze, bench/motion.py, h5py).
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
        def copy(name, obj):
            if isinstance(obj, h5py.Group):
                d.require_group(name)
            else:
                data = obj[()]
                big = data.ndim > 0 and data.size > 64
                ds = d.create_dataset(name, data=data, compression="gzip" if big else None,
                                      compression_opts=6 if big else None)
                for k, v in obj.attrs.items():
                    ds.attrs[k] = v
            for k, v in obj.attrs.items():
                d[name].attrs[k] = v
        for g in ("drum", "series", "profiles", "species"):
            if g in s:
                d.require_group(g)
                for k, v in s[g].attrs.items():
                    d[g].attrs[k] = v
                s[g].visititems(lambda n, o, g=g: copy(f"{g}/{n}", o))
        if "snapshots/position" in s and s["snapshots/position"].shape[0] > 0:
            g = d.create_group("snapshots")
            g.attrs["units"] = "see each dataset"
            g.attrs["description"] = ("the last snapshot's positions only (float32), the initial "
                                      "positions, the species and radii, for Fig. 9, the drift and "
                                      "the views")
            g.attrs["note"] = "the last snapshot's positions only (float32), for Fig. 9"
            kept = (("species", s["snapshots/species"][()]),
                    ("radius", s["snapshots/radius"][()].astype("f4")),
                    ("position", s["snapshots/position"][-1:].astype("f4")),
                    ("time", s["snapshots/time"][-1:]),
                    ("initial_position", s["snapshots/initial_position"][()].astype("f4")))
            for name, data in kept:
                ds = g.create_dataset(name, data=data, compression="gzip" if data.size > 64 else None)
                for k, v in s["snapshots/" + name].attrs.items():
                    ds.attrs[k] = v
                if name == "position":
                    ds.attrs["description"] = "grain positions of the last snapshot only (float32)"
                elif name == "radius":
                    ds.attrs["description"] = "each grain's radius (float32)"
                elif name == "initial_position":
                    ds.attrs["description"] = "each grain's position at the run's start (float32)"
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
