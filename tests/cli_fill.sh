#!/usr/bin/env bash
# A mixture set by its fill and its species' volume fractions (scene.kind = mixture with
# scene.fill_fraction, issue 33): the counts are those the profile asks (the grain volume
# fill_fraction x packing x the drum's volume, small_volume_fraction of it small), the species'
# volume shares within 1 % of small_volume_fraction, and after one rotation (the grid collapsed
# and sheared) the bed's segment fills fill_fraction of the drum within 1 %, with scene.packing
# the value a first run's series/packing_fraction gave (0.58 for this 2:1 mixture; the default
# 0.6 fills 3 % more).
# The shipped banding example (profiles/banding-L120.ini) by the same rule: its counts those its
# fill and shares ask, its small grains' volume share within 1 % of 0.5.
# usage: cli_fill.sh TUMBLE [SOURCE_DIR]
set -u
T=$1
SRC=${2:-$(dirname "$0")/..}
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
# The same mixture poured (scene.bed = poured: random places without overlap, falling from rest)
# and settled 0.6 s with the drum at rest before t = 0 (scene.settle): a packed random bed. Its
# counts are the grid's; at t = 0 it fills fill_fraction within 1 % at the packing a poured bed
# settles to at rest (0.63: random close packing), and its MSD starts from there (0 at t = 0).
"$T" run "$D/mix.ini" --set scene.bed=poured --set scene.settle=0.6 --set scene.packing=0.63 \
  --rotations 0.3 --threads 1 -o "$D/p.h5" > "$D/prun.log" 2>&1 || fail "poured run: $(tail -3 "$D/prun.log")"
grep -q "^settle: " "$D/prun.log" || fail "the run does not say it settles: $(head -5 "$D/prun.log")"
$PY - "$D/m.h5" "$D/p.h5" <<'PYEOF' || fail "the poured bed"
import math
import sys
import h5py
g, f = (h5py.File(a, "r") for a in sys.argv[1:3])
cp = tuple(f["species/count"][()])
R, L = 0.1, 0.05
vg = 0.3 * 0.63 * math.pi * R * R * L
vs, vl = math.pi / 6 * 0.005 ** 3, math.pi / 6 * 0.01 ** 3
want = (round(0.5 * vg / vs), round(0.5 * vg / vl))
assert cp == want, f"poured counts {cp}, want {want}"
fill0, msd0 = f["series/fill_area"][0], f["series/msd"][0]
print(f"poured and settled at rest: counts {cp} (asked {want}); fill at t = 0 {fill0:.4f} (asked "
      f"0.3000), packing {f['series/packing_fraction'][0]:.4f}, MSD at t = 0 {max(msd0):.2g} m^2")
assert abs(fill0 / 0.3 - 1) < 0.01, f"fill {fill0}"
assert max(msd0) == 0, f"MSD at t = 0: {msd0}"
PYEOF
# check flags the start that the overlap guard will stop: the same pour under a guard of 10 %
# (its fall's overlaps reach about 14 %) is warned of, and the run does stop within its first
# 0.3 s (exit 3); under the profile's 20 % neither the warning nor the stop.
"$T" check "$D/mix.ini" --set scene.bed=poured > "$D/c20.txt" 2>&1 || fail "check: $(tail -2 "$D/c20.txt")"
grep -q "start falls" "$D/c20.txt" && fail "check warns of the fall under 20 %: $(grep 'start falls' "$D/c20.txt")"
"$T" check "$D/mix.ini" --set scene.bed=poured --set run.max_overlap=0.1 > "$D/c10.txt" 2>&1 || fail "check 10 %"
grep -q "start falls.*likely to stop the run" "$D/c10.txt" || fail "check does not warn of the fall under 10 %: $(cat "$D/c10.txt")"
"$T" run "$D/mix.ini" --set scene.bed=poured --set run.max_overlap=0.1 --steps 7000 --threads 1 \
  -o "$D/stop.h5" > "$D/stop.log" 2>&1
rc=$?
[ $rc -eq 3 ] && grep -q "above run.max_overlap = 10.0%" "$D/stop.log" || fail "the warned pour did not stop (exit $rc): $(tail -2 "$D/stop.log")"
echo "cli_fill: check warns of the fall under a 10 % guard and the run stops (exit 3); not under 20 %"
"$T" check "$SRC/profiles/banding-L120.ini" > "$D/band.txt" 2>&1 || fail "check banding-L120: $(tail -2 "$D/band.txt")"
$PY - "$D/band.txt" <<'PYEOF' || fail "banding-L120's counts"
import math, re, sys
t = open(sys.argv[1]).read()
m = re.search(r"grains: +(\d+) in all: (\d+) small .*?, (\d+) large", t)
ns, nl = int(m.group(2)), int(m.group(3))
R, L, fill, pack = 0.05, 0.6, 0.35, 0.58
vs, vl = math.pi / 6 * 0.005 ** 3, math.pi / 6 * 0.01 ** 3
vg = fill * pack * math.pi * R * R * L
want = (round(0.5 * vg / vs), round(0.5 * vg / vl))
share = ns * vs / (ns * vs + nl * vl)
print(f"banding-L120: {ns} small, {nl} large (asked {want}); small volume share {share:.4f}")
assert (ns, nl) == want, f"counts {(ns, nl)}, want {want}"
assert abs(share / 0.5 - 1) < 0.01, share
PYEOF
echo "cli_fill: counts, volume shares and the settled fill as asked (grid and poured)"
