#!/bin/bash
# The demo scene end to end: `tumble run profiles/demo.ini --rotations 2` exits 0, no grain leaves the
# drum (summary, every sample of /series, and the last snapshot in the HDF5 output), and the bed is
# carried up: the free-surface angle, printed and recomputed from the last snapshot
# (atan2(y_com, -z_com)), is 15..45 deg.
# usage: cli_demo.sh TUMBLE SOURCE_DIR
tumble=$(realpath "$1")
src=$(realpath "$2")
pass=0
fail=0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# passive waiting: on a shared, loaded machine spinning OpenMP threads slow the run many times over
export OMP_WAIT_POLICY=passive
t0=$(date +%s)
log=$("$tumble" run "$src/profiles/demo.ini" --rotations 2 --threads 2 -o "$work/demo" 2>&1)
rc=$?
echo "demo: $(($(date +%s) - t0)) s"
grep '^summary' <<< "$log"
[ "$rc" -eq 0 ] && ok || bad "run exit $rc: $(tail -5 <<< "$log")"

n=$(sed -n 's/^summary: grains inside the drum: [0-9]* of \([0-9]*\).*/\1/p' <<< "$log")
[ "$n" = 2464 ] && ok || bad "summary reports '$n' grains, want 2464"
grep -q "grains inside the drum: $n of $n (none lost)" <<< "$log" && ok || bad "summary reports lost grains"
printed=$(sed -n 's/^summary: free-surface angle \([-0-9.]*\) degrees.*/\1/p' <<< "$log")
awk -v a="$printed" 'BEGIN { exit !(a != "" && a >= 15 && a <= 45) }' && ok ||
  bad "printed angle '$printed' deg not in [15, 45]"
# The same from the HDF5 output: every sample of /series, and the last snapshot of all grains.
check=$(/usr/bin/python3 - "$work/demo" "$printed" <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
inside, n = f["series/inside"][:], f["snapshots/radius"].shape[0]
pos, r = f["snapshots/position"][-1], f["snapshots/radius"][:]
print("grains", n)
print("samples", len(inside), "lost", int(np.sum(inside != n)))
print("outside", int(np.sum((pos[:, 1]**2 + pos[:, 2]**2 > 0.01) | (np.abs(pos[:, 0]) > 0.05))))
m = r**3  # one density: mass ~ r^3
ang = np.degrees(np.arctan2(np.sum(m * pos[:, 1]), -np.sum(m * pos[:, 2])))
print("angle %.3f" % ang)
PY
)
echo "$check" | sed 's/^/demo: output: /'
[ "$(awk '$1 == "grains" {print $2}' <<< "$check")" = 2464 ] && ok || bad "snapshot grain count: $check"
awk '$1 == "samples" { exit !($2 >= 20 && $4 == 0) }' <<< "$check" && ok ||
  bad "samples with lost grains, or too few samples: $check"
[ "$(awk '$1 == "outside" {print $2}' <<< "$check")" = 0 ] && ok || bad "grains outside the drum in the last snapshot"
h5_angle=$(awk '$1 == "angle" {print $2}' <<< "$check")
awk -v a="$h5_angle" -v b="$printed" 'BEGIN { d = a - b; exit !(a != "" && b != "" && d < 0.06 && d > -0.06) }' &&
  ok || bad "printed angle '$printed' differs from the last snapshot's '$h5_angle'"
echo "demo: free-surface angle $printed deg (printed)"

echo "cli_demo: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
