#!/usr/bin/python3
"""Walk a tumble output (or compact record) and fail on any dataset without a "unit" and a
"description" attribute (non-empty; "1" is the unit of a pure number), and on a group of
attributes (/drum) without "units" and "description"; lists every such place.
usage: tools/check_output.py FILE.h5 [FILE.h5 ...]"""
import sys

import h5py


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def check(path):
    bad = []
    with h5py.File(path, "r", swmr=True) as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                for a in ("unit", "description"):
                    if a not in obj.attrs or not text(obj.attrs[a]).strip():
                        bad.append(f"/{name}: no {a}")
            elif isinstance(obj, h5py.Group) and len(obj.attrs):
                for a in ("units", "description"):
                    if a not in obj.attrs:
                        bad.append(f"/{name} (a group with attributes): no {a}")
        f.visititems(visit)
        if "species" in f:
            names = text(f["species/code"].attrs.get("names", ""))
            if [s.strip() for s in names.split(",")] != ["small", "large"]:
                bad.append(f"/species/code: names {names!r}, want 'small, large'")
        else:
            bad.append("/species: missing (the species table)")
    return bad


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    rc = 0
    for path in sys.argv[1:]:
        bad = check(path)
        for b in bad:
            print(f"{path}: {b}")
        print(f"{path}: {'every dataset has its unit and description' if not bad else f'{len(bad)} missing'}")
        rc |= bool(bad)
    return rc


if __name__ == "__main__":
    sys.exit(main())
