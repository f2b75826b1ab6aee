#!/usr/bin/env bash
# tumble export and run --from: a profile's bed, a snapshot and a checkpoint exported to LAMMPS data
# files (the snapshot and the checkpoint of the same instant give the same atoms); a run from the
# exported file starts from exactly the exported grains (its first snapshot equals them) and says
# where it came from (initial_bed); a run --from a checkpoint continued with a second dt records a
# restart that reads its own checkpoint; bad --from input exits 2 and writes nothing.
# usage: cli_export.sh TUMBLE SOURCE_DIR
set -u
T=$1
SRC=$2
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
P="$SRC/profiles/demo.ini"
OPTS=(--threads 1 --set run.sample_interval=0.002 --set output.snapshot_interval=0.004)
"$T" export "$P" -o "$D/grid.data" 2>"$D/e0.log" || { cat "$D/e0.log"; fail "export of a profile"; }
grep -q '^2464 atoms$' "$D/grid.data" || fail "grid.data: not 2464 atoms"
grep -q '^variable k11 equal 125$' "$D/grid.data.vars" || fail "grid.data.vars: k11 is not 125"
"$T" run "$P" --steps 400 -o "$D/a.h5" "${OPTS[@]}" 2>"$D/a.log" || fail "run a"
"$T" export "$D/a.h5" -o "$D/snap.data" 2>/dev/null || fail "export of the last snapshot"
"$T" export "$D/a.ckpt" -o "$D/ckpt.data" 2>/dev/null || fail "export of the checkpoint"
cmp -s <(tail -n +2 "$D/snap.data") <(tail -n +2 "$D/ckpt.data") ||
  fail "the last snapshot and the checkpoint of the same step export differently"
"$T" export "$D/a.h5" --snapshot 0 -o "$D/snap0.data" 2>/dev/null || fail "export of snapshot 0"
cmp -s <(tail -n +8 "$D/snap0.data") <(tail -n +8 "$D/grid.data") ||
  fail "snapshot 0 is not the profile's bed"
"$T" run "$P" --from "$D/snap.data" --steps 100 -o "$D/b.h5" "${OPTS[@]}" 2>"$D/b.log" ||
  { cat "$D/b.log"; fail "run --from a LAMMPS file"; }
/usr/bin/python3 - "$D/snap.data" "$D/b.h5" <<'PYEOF' || fail "the run --from did not start from the file's grains"
import sys, h5py, numpy as np
rows, sec = [], None
for line in open(sys.argv[1]):
    w = line.split()
    if not w: continue
    if w[0] in ("Atoms", "Velocities"): sec = w[0]; continue
    if sec == "Atoms": rows.append([float(x) for x in w[:7]])
a = np.array(rows); a = a[np.argsort(a[:, 0])]
f = h5py.File(sys.argv[2], "r")
pos = f["snapshots/position"][0]
assert pos.shape == (len(a), 3), pos.shape
assert np.array_equal(pos, a[:, 4:7]), "positions differ by up to %g m" % np.abs(pos - a[:, 4:7]).max()
assert np.array_equal(f["snapshots/initial_position"][()], a[:, 4:7]), "x0 is not the bed"
assert f["series/time"][0] == 0.0
assert "snap.data" in f.attrs["initial_bed"], f.attrs["initial_bed"]
print("run --from: %d grains start exactly where the file puts them" % len(a))
PYEOF
# from a checkpoint at another dt, then continued from its own checkpoint
"$T" run "$P" --from "$D/a.ckpt" --set time.steps_per_contact=40 --steps 100 -o "$D/c.h5" \
  "${OPTS[@]}" 2>"$D/c.log" || { cat "$D/c.log"; fail "run --from a checkpoint at another dt"; }
"$T" run --restart "$D/c.ckpt" --steps 200 --threads 1 2>"$D/c2.log" ||
  { cat "$D/c2.log"; fail "restart of a run --from"; }
# bad input: exit 2, nothing written
"$T" run "$P" --from "$D/missing.data" -o "$D/x.h5" 2>"$D/x.log"; rc=$?
[ $rc -eq 2 ] && [ ! -e "$D/x.h5" ] && grep -q "missing.data" "$D/x.log" || fail "missing --from file: rc $rc"
printf 'title\n3 atoms\n\nAtoms # sphere\n\n1 1 0.005 600 0 0 0\n' > "$D/short.data"
"$T" run "$P" --from "$D/short.data" -o "$D/y.h5" 2>"$D/y.log"; rc=$?
[ $rc -eq 2 ] && [ ! -e "$D/y.h5" ] && grep -q "1 Atoms rows" "$D/y.log" || fail "short file: rc $rc"
# an infinite diameter (1e999 reads as inf; found by tests/fuzz/fuzz_bed) and a second header
printf 'title\n1 atoms\n\nAtoms # sphere\n\n1 1 1e999 600 0 0 0\n' > "$D/inf.data"
"$T" run "$P" --from "$D/inf.data" -o "$D/i.h5" 2>"$D/i.log"; rc=$?
[ $rc -eq 2 ] && [ ! -e "$D/i.h5" ] && grep -q "inf.data:6: cannot read this Atoms row" "$D/i.log" ||
  fail "infinite diameter: rc $rc: $(tail -1 "$D/i.log")"
printf 'title\n1 atoms\n2 atoms\n' > "$D/two.data"
"$T" run "$P" --from "$D/two.data" -o "$D/t.h5" 2>"$D/t.log"; rc=$?
[ $rc -eq 2 ] && grep -q "a second 'N atoms' header line" "$D/t.log" || fail "two headers: rc $rc"
"$T" run "$P" --from "$D/snap.data" --set drum.length=0.05 -o "$D/w.h5" 2>"$D/w.log"; rc=$?
[ $rc -eq 2 ] && [ ! -e "$D/w.h5" ] && grep -q "outside the profile's drum" "$D/w.log" ||
  fail "a bed longer than the drum: rc $rc"
"$T" run --restart "$D/a.ckpt" --from "$D/snap.data" 2>"$D/z.log"; rc=$?
[ $rc -eq 2 ] && grep -q "not both" "$D/z.log" || fail "--restart with --from: rc $rc"
"$T" export "$P" 2>/dev/null; [ $? -eq 2 ] || fail "export without -o"
echo "cli_export: 1 passed, 0 failed"
