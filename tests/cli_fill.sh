#!/usr/bin/env bash
# A mixture set by its fill and its species' volume fractions (scene.kind = mixture with
# scene.fill_fraction, issue 33): the counts are those the profile asks (the grain volume
# fill_fraction x packing x the drum's volume, small_volume_fraction of it small), the species'
# volume shares within 1 % of small_volume_fraction, and after one rotation (the grid collapsed
# and sheared) the bed's segment fills fill_fraction of the drum within 1 %, with scene.packing
# the value a first run's series/packing_fraction gave (0.58 for this 2:1 mixture; the default
# 0.6 fills 3 % more).
# usage: cli_fill.sh TUMBLE
set -u
T=$1
PY=/usr/bin/python3
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cat > "$D/mix.ini" <<'INI'
[drum]
length = 0.05
[scene]
kind = mixture
fill_fraction = 0.3
small_volume_fraction = 0.5
packing = 0.58
seed = 1
[run]
max_overlap = 0.2
INI
"$T" check "$D/mix.ini" > "$D/check.txt" 2>&1 || fail "check: $(cat "$D/check.txt")"
grep -q "fill 30 % of the drum's volume" "$D/check.txt" || fail "check does not say the fill: $(head -3 "$D/check.txt")"
"$T" run "$D/mix.ini" --rotations 1 --threads 1 -o "$D/m.h5" > "$D/run.log" 2>&1 || fail "run: $(tail -3 "$D/run.log")"
$PY - "$D/m.h5" <<'PYEOF' || fail "the fill"
import math, sys
import h5py
import numpy as np
f = h5py.File(sys.argv[1], "r")
R, L = 0.1, 0.05
vs, vl = math.pi / 6 * 0.005 ** 3, math.pi / 6 * 0.01 ** 3
vg = 0.3 * 0.58 * math.pi * R * R * L
ns, nl = (int(c) for c in f["species/count"][()])
want_s, want_l = round(0.5 * vg / vs), round(0.5 * vg / vl)
assert (ns, nl) == (want_s, want_l), f"counts {ns}, {nl}; want {want_s}, {want_l}"
share = ns * vs / (ns * vs + nl * vl)
assert abs(share - 0.5) < 0.01 * 0.5, f"small volume share {share}"
fill = f["series/fill_area"][()]
end = fill[len(fill) // 2:].mean()
print(f"counts {ns} small, {nl} large (asked {want_s}, {want_l}); small volume share {share:.4f}; "
      f"fill after the collapse {end:.4f} (asked 0.3000), at the start {fill[0]:.4f}")
assert abs(end / 0.3 - 1) < 0.01, f"fill {end}"
PYEOF
echo "cli_fill: counts, volume shares and the settled fill as asked"
