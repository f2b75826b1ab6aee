#!/usr/bin/env bash
# A run killed with SIGKILL leaves an output readable up to its last flush (SWMR), and continues
# from its last checkpoint; SIGTERM stops a run cleanly (checkpoint, closed output, exit 0). A run
# killed within its first second (the default checkpoint interval, 10 rotations) has its start's
# checkpoint: the hint to rerun names a file that exists, and the continued run equals a run that
# never stopped.
# usage: cli_kill.sh TUMBLE SOURCE_DIR
set -u
T=$1
SRC=$2
PY=/usr/bin/python3
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
OPTS=(--threads 2 --set run.sample_interval=0.002 --set output.snapshot_interval=0.01
      --set output.checkpoint_interval=0.005 --set run.progress_interval=1000)

# wait until FILE holds at least $2 samples, read live by a SWMR reader (the run goes on)
wait_samples() {
  for _ in $(seq 1 120); do
    n=$($PY - "$1" <<'PYEOF' 2>/dev/null
import h5py, sys
f = h5py.File(sys.argv[1], "r", libver="latest", swmr=True)
print(f["series/step"].shape[0])
PYEOF
)
    [ -n "$n" ] && [ "$n" -ge "$2" ] && return 0
    sleep 0.5
  done
  return 1
}

# 1. SIGKILL during the run
"$T" run "$SRC/profiles/demo.ini" --steps 100000 -o "$D/k.h5" "${OPTS[@]}" 2>"$D/k.log" &
pid=$!
wait_samples "$D/k.h5" 4 || { kill -9 $pid; cat "$D/k.log"; fail "no samples seen while running"; }
[ -f "$D/k.ckpt" ] || sleep 2
kill -9 $pid
wait $pid 2>/dev/null
[ -f "$D/k.ckpt" ] || fail "no checkpoint written before the kill"
$PY - "$D/k.h5" <<'PYEOF' || fail "killed output not readable"
import h5py, sys, numpy as np
f = h5py.File(sys.argv[1], "r", libver="latest", swmr=True)
# A SIGKILL may fall between the appends of two series: the rows every series holds are the
# readable record (tumble's readers take that shortest length; seen under AddressSanitizer, where
# the appends are slower: step had one row more than msd)
names = ("step", "time", "angle_deg", "ke_trans", "msd")
rows = min(f["series/" + k].shape[0] for k in names)
s = f["series/step"][:rows]
assert rows >= 4, rows
assert np.all(np.diff(s) > 0), s
for k in names[1:]:
    v = f["series/" + k][:rows]
    v = v[:, 0] if v.ndim == 2 else v  # small grains (a pulse tracks no large grain: NaN)
    assert np.all(np.isfinite(v)), k
assert f["profiles/small"].shape[0] >= rows - 1 and f["profiles/small"].shape[1] == f["profiles/centers"].shape[0]
assert f["profiles/small"][rows - 2].sum() == (f["snapshots/species"][()] == 0).sum()
p = f["snapshots/position"]
assert p.shape[0] >= 1 and np.all(np.isfinite(p[p.shape[0] - 1]))
print("killed file: %d samples, %d snapshots readable" % (rows, p.shape[0]))
PYEOF
cp "$D/k.h5" "$D/copy.h5"
h5clear -s "$D/copy.h5" && h5dump -H "$D/copy.h5" | grep -q 'DATASET "angle_deg"' ||
  fail "h5dump cannot read the killed output after h5clear -s"

# 2. continue the killed run from its checkpoint (the file's leftover SWMR flags are cleared)
ck=$($PY -c 'import h5py, sys; print(h5py.File(sys.argv[1], "r").attrs["step"])' "$D/k.ckpt")
end=$((ck + 250))
mkdir "$D/rebuilt" && cp "$D/k.h5" "$D/k.ckpt" "$D/rebuilt/"
# a killed SWMR writer can leave the superblock's end-of-allocation before chunks the kept rows
# need (HDF5: "addr overflow"; seen in CI): made on purpose in a copy, continued below
mkdir "$D/loweoa" && cp "$D/k.h5" "$D/k.ckpt" "$D/loweoa/"
$PY "$SRC/tests/h5_lower_eoa.py" "$D/loweoa/k.h5" || fail "could not lower the copy's end-of-file"
"$T" run --restart "$D/k.ckpt" --steps $end --threads 2 2>"$D/r.log" || { cat "$D/r.log"; fail "restart after kill"; }
# the same restart when cutting the datasets back must rebuild them from their kept rows (after a
# SIGKILL the chunks past the checkpoint can lie beyond the file's end: seen once on a fresh
# machine): the same output, values and attributes
(cd "$D/rebuilt" && TUMBLE_FAULT_CUT=1 "$T" run --restart k.ckpt -o "$D/rebuilt/k.h5" --steps $end --threads 2 2>r.log) ||
  { cat "$D/rebuilt/r.log"; fail "restart with rebuilt datasets"; }
(cd "$D/loweoa" && "$T" run --restart k.ckpt -o "$D/loweoa/k.h5" --steps $end --threads 2 2>r.log) ||
  { grep -v '^ ' "$D/loweoa/r.log" | tail -5; fail "restart of an output whose end-of-file lies before its chunks"; }
$PY - "$D/k.h5" "$D/rebuilt/k.h5" "$D/loweoa/k.h5" <<'PYEOF' || fail "rebuilt or low-EOF continued datasets differ"
import h5py, sys, numpy as np
a = h5py.File(sys.argv[1], "r")
for other in sys.argv[2:]:
    b = h5py.File(other, "r")
    bad = []
    def cmp(name, o):
        if isinstance(o, h5py.Dataset) and (name.startswith("series") or name.startswith("profiles")):
            p = b[name]
            if o.shape != p.shape or sorted(o.attrs) != sorted(p.attrs) or not np.array_equal(o[()], p[()], equal_nan=o.dtype.kind == "f"):
                bad.append(name)
    a.visititems(cmp)
    assert not bad, (other, bad)
print("rebuilt datasets and the low-EOF copy: the same series and profiles, values and attributes")
PYEOF
$PY - "$D/k.h5" $end <<'PYEOF' || fail "continued output inconsistent"
import h5py, sys, numpy as np
f = h5py.File(sys.argv[1], "r")
s = f["series/step"][()]
assert np.all(np.diff(s) > 0), "duplicate or unordered samples: %s" % s
end = int(sys.argv[2])
assert s[-1] == end, (s[-1], end)
assert np.all(s[:-1] % 96 == 0), s
assert f["profiles/large"].shape[0] == len(s)
assert f["snapshots/step"][-1] == end and np.all(np.diff(f["snapshots/step"][()]) > 0)
assert f.attrs["restarts"] == 1
print("continued: %d samples up to step %d" % (len(s), s[-1]))
PYEOF

# 3. SIGTERM: clean stop
"$T" run "$SRC/profiles/demo.ini" --steps 100000 -o "$D/t.h5" "${OPTS[@]}" --set output.checkpoint_interval=0 2>"$D/t.log" &
pid=$!
wait_samples "$D/t.h5" 3 || { kill -9 $pid; fail "no samples seen (SIGTERM run)"; }
kill -TERM $pid
wait $pid
rc=$?
[ $rc -eq 0 ] || { cat "$D/t.log"; fail "SIGTERM: exit status $rc, expected 0"; }
grep -q "stopped by signal 15" "$D/t.log" || fail "SIGTERM: no stop message"
[ -f "$D/t.ckpt" ] || fail "SIGTERM: no checkpoint"
h5dump -H "$D/t.h5" >/dev/null || fail "SIGTERM: output not closed cleanly (h5dump fails)"
# 5. a second writer is refused: the checkpoint of a running run continued again, or a --force
#    over its output (two writers interleave their rows and damage the file: 21 December 2026),
#    and nothing is written; once the run has stopped, its output continues as before
n0=$($PY -c 'import h5py, sys; print(h5py.File(sys.argv[1], "r")["series/step"].shape[0])' "$D/t.h5")
"$T" run --restart "$D/t.ckpt" --steps 100000 --threads 2 2>"$D/w.log" &
pid=$!
wait_samples "$D/t.h5" $((n0 + 3)) || { kill -9 $pid; cat "$D/w.log"; fail "no samples seen (live writer)"; }
ck_before=$(md5sum < "$D/t.ckpt")
"$T" run --restart "$D/t.ckpt" --steps 200000 --threads 1 2>"$D/w2.log"
rc=$?
"$T" run "$SRC/profiles/demo.ini" --steps 10 -o "$D/t.h5" --force --threads 1 2>"$D/w3.log"
rc3=$?
kill -TERM $pid
wait $pid || { cat "$D/w.log"; fail "the live writer did not stop cleanly"; }
[ $rc -eq 2 ] || { cat "$D/w2.log"; fail "a second restart of a live run: exit $rc, expected 2"; }
[ $rc3 -eq 2 ] || { cat "$D/w3.log"; fail "--force over a live run's output: exit $rc3, expected 2"; }
grep -q "is being written by a running tumble (pid $pid on this host)" "$D/w2.log" ||
  fail "the refusal does not name the writer: $(cat "$D/w2.log")"
grep -q "is being written by a running tumble (pid $pid" "$D/w3.log" || fail "--force refusal: $(cat "$D/w3.log")"
$PY - "$D/t.h5" <<'PYEOF' || fail "the live run's output is damaged"
import h5py, sys, numpy as np
f = h5py.File(sys.argv[1], "r")
s = f["series/step"][()]
assert np.all(np.diff(s) > 0), s
small = f["profiles/small"][()]
n = (f["snapshots/species"][()] == 0).sum()
assert small.shape[0] == len(s) and np.all(small.sum(axis=1) == n), small.sum(axis=1)
print("the live run's output intact: %d samples, every profile holds the %d small grains" % (len(s), n))
PYEOF
ck=$($PY -c 'import h5py, sys; print(h5py.File(sys.argv[1], "r").attrs["step"])' "$D/t.ckpt")
"$T" run --restart "$D/t.ckpt" --steps $((ck + 96)) --threads 2 2>"$D/w4.log" ||
  { cat "$D/w4.log"; fail "the stopped run's output does not continue (its writer attribute names an ended process)"; }

# 4. SIGKILL at about 1 s with the default checkpoint settings: the start's checkpoint exists
P4=(--threads 2 --set run.sample_interval=0.002 --set run.progress_interval=1000)
"$T" run "$SRC/profiles/demo.ini" --steps 1500 -o "$D/e.h5" "${P4[@]}" 2>/dev/null || fail "straight run"
"$T" run "$SRC/profiles/demo.ini" --steps 100000 -o "$D/k1.h5" "${P4[@]}" 2>"$D/k1.log" &
pid=$!
for _ in $(seq 1 40); do [ -f "$D/k1.h5" ] && break; sleep 0.05; done
sleep 1
kill -9 $pid
wait $pid 2>/dev/null
[ -f "$D/k1.ckpt" ] || fail "a run killed at 1 s has no checkpoint"
"$T" run "$SRC/profiles/demo.ini" --steps 10 -o "$D/k1.h5" --threads 2 2>"$D/k1b.log"
hint=$(grep -o -- "--restart [^ ]*" "$D/k1b.log" | head -1 | cut -d' ' -f2)
[ -n "$hint" ] && [ -f "$hint" ] || fail "the hint names no file that exists: $(cat "$D/k1b.log")"
"$T" run --restart "$hint" --steps 1500 --threads 2 2>"$D/k1r.log" || { cat "$D/k1r.log"; fail "restart of the 1 s run"; }
$PY - "$D/e.h5" "$D/k1.h5" <<'PYEOF' || fail "the run killed at 1 s and continued differs from the straight run"
import h5py, sys, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
bad = [f"{g}/{k}" for g in ("series", "profiles") for k in a[g] if k != "wait_s" and not
       (a[g][k].shape == b[g][k].shape and np.array_equal(a[g][k][()], b[g][k][()], equal_nan=True))]
assert not bad, "differ: %s" % bad
print("killed at 1 s, continued from the start's checkpoint: %d samples, the straight run's bits" % b["series/step"].shape[0])
PYEOF
echo "all checks passed"
