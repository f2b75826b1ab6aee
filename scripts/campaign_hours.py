#!/usr/bin/python3
"""The runs behind results/: every compact record's rotations, wall time, threads and core-hours
(wall x threads, from the record's record_wall_s and threads attributes; record_core_s where a
run went on over segments with pauses or other thread counts), per folder and in all.
A record whose wall time was lost (a host restart) counts as unknown and is named, so the total
is a lower bound by exactly those runs. Prints a markdown table (results/README.md).

usage: campaign_hours.py [RESULTS_DIR]"""
import glob
import os
import sys

try:
    import h5py
except ImportError as e:  # pragma: no cover
    sys.exit(f"campaign_hours.py: {e} (Debian: apt-get install python3-h5py)")


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "results")
    rows, total, unknown = [], 0.0, []
    for path in sorted(glob.glob(os.path.join(root, "**", "*.h5"), recursive=True)):
        with h5py.File(path, "r") as h:
            a = h.attrs
            wall = float(a["record_wall_s"]) if "record_wall_s" in a else float("nan")
            threads = int(a["threads"]) if "threads" in a else 1
            rot = float(h["series/rotations"][-1]) if "series/rotations" in h else float("nan")
            # a run continued over segments (other thread counts, pauses) states its core-seconds
            core_s = float(a["record_core_s"]) if "record_core_s" in a else None
            # a run whose first segment's wall time was lost: the segments that are known
            known_s = float(a["record_core_known_s"]) if "record_core_known_s" in a else None
        rel = os.path.relpath(path, root)
        if core_s:
            ch = core_s / 3600
            total += ch
            rows.append((rel, rot, "in segments (COMMANDS)", "-", f"{ch:.2f}"))
        elif wall == wall and wall > 0:
            ch = wall * threads / 3600
            total += ch
            rows.append((rel, rot, f"{wall:.0f}", threads, f"{ch:.2f}"))
        elif known_s:
            unknown.append(rel)
            total += known_s / 3600
            rows.append((rel, rot, "partly lost", threads, f">= {known_s / 3600:.2f}"))
        else:
            unknown.append(rel)
            rows.append((rel, rot, "lost", threads, "unknown"))
    print("| record | rotations | wall (s) | threads | core-hours |")
    print("|---|---|---|---|---|")
    for r in rows:
        print(f"| `{r[0]}` | {r[1]:.1f} | {r[2]} | {r[3]} | {r[4]} |")
    print(f"\nIn all: {total:.1f} core-hours over {len(rows) - len(unknown)} records with a wall "
          f"time" + (f", and {len(unknown)} whose wall time was lost in whole or in part ({', '.join(unknown)}; "
                     f"the known segments are counted)"
                     if unknown else "") + ".")


if __name__ == "__main__":
    main()
