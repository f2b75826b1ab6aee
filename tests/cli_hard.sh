#!/usr/bin/env bash
# Hard scenes through the whole program (run, output, analyze), each with its asserted outcome
# (docs/robustness.md):
#  1. one grain (a LAMMPS data file with one atom): the run, its output and `tumble analyze` work,
#     the grain stays inside and rolls at the bottom, and analyze cautions that one grain is no
#     statistics (this case overflowed a buffer of the output writer before: AddressSanitizer);
#  2. no small grains (an empty pulse cannot be asked for: scene.pulse_length is at least one
#     diameter and pulse_count = 0 means "as many as fit"; a bed without small grains is a mono
#     scene of large ones): the run works and analyze measures the large grains;
#  3. a drum filled to 95 % (fill height 0.19 m of 0.2 m): 3 856 grains, none lost, finite energy.
# usage: cli_hard.sh TUMBLE SOURCE_DIR
set -u
T=$(realpath "$1")
SRC=$(realpath "$2")
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export OMP_WAIT_POLICY=passive
P="$SRC/profiles/demo.ini"
py() { /usr/bin/python3 -c "$@"; }
cd "$D" || exit 1
# 1. one grain, at the bottom of the turning drum, at rest
cat > one.data <<'DATA'
tumble hard case: one small grain at the bottom of the drum

1 atoms
2 atom types

-0.05 0.05 xlo xhi
-0.1 0.1 ylo yhi
-0.1 0.1 zlo zhi

Atoms # sphere

1 1 0.005 600 0 0 -0.0975
DATA
"$T" run "$P" --from one.data --rotations 2 --threads 1 -o one.h5 > one.log 2>&1 ||
  { tail -5 one.log; fail "one grain: run exit $?"; }
grep -q "grains inside the drum: 1 of 1" one.log || fail "one grain: $(grep 'inside' one.log)"
# it rolls at the bottom: the centre stays within a few degrees of it, the energy is finite
py "
import h5py, numpy as np
f = h5py.File('one.h5', 'r')
x = f['snapshots/position'][-1][0]
ang = np.degrees(np.arctan2(abs(x[1]), -x[2]))
ke = f['series/ke_trans'][:]
assert np.all(np.isfinite(ke)), 'non-finite energy'
assert ang < 10 and abs(x[0]) < 1e-9, 'the grain at %s, %.1f degrees from the bottom' % (x, ang)
print('one grain: %.2f degrees from the bottom after 2 rotations' % ang)
" || fail "one grain: output"
"$T" analyze one.h5 > one.txt 2>&1 || { cat one.txt; fail "one grain: analyze exit $?"; }
grep -q "tracks only 1 grain" one.txt || fail "one grain: no caution: $(cat one.txt)"
# 2. no small grains
"$T" run "$P" --set scene.kind=mono --set scene.species=large --rotations 1.5 --threads 2 \
  -o large.h5 > large.log 2>&1 || { tail -5 large.log; fail "mono large: run exit $?"; }
grep -q "0 small" large.log || fail "mono large: $(grep grains: large.log)"
"$T" analyze large.h5 > large.txt 2>&1 || { cat large.txt; fail "mono large: analyze exit $?"; }
grep -q "large grains tracked" large.txt || fail "mono large: analyze: $(head -3 large.txt)"
# 3. 95 % fill
"$T" run "$P" --set scene.fill_height=0.19 --rotations 0.3 --threads 2 -o full.h5 > full.log 2>&1 ||
  { tail -5 full.log; fail "95 % fill: run exit $?"; }
grep -q "grains inside the drum: 3856 of 3856" full.log || fail "95 % fill: $(grep inside full.log)"
py "
import h5py, numpy as np
f = h5py.File('full.h5', 'r')
assert np.all(np.isfinite(f['series/ke_trans'][:])), 'non-finite energy'
" || fail "95 % fill: output"
echo "cli_hard: one grain, no small grains and a 95 % fill run, write and analyse"
