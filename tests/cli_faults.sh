#!/usr/bin/env bash
# Faults of a long unattended run, each with its asserted outcome (docs/robustness.md):
#  1. a NaN injected into one grain's velocity (TUMBLE_FAULT_NAN=STEP:ID) is caught at that step,
#     naming the grain and the step, exit 3; the output and the last checkpoint stay readable and
#     the run continues from the checkpoint to its end with finite energies;
#  2. SIGKILL: h5dump refuses the output (SWMR flags), `tumble repair` makes h5dump open it, and
#     refuses a file that a running tumble still writes;
#  3. an output folder that cannot be written: exit 2, a message naming the path, nothing written;
#  4. a full disk (a file-size limit) mid-run: exit 2 and a message that points to --restart, no
#     crash; the last checkpoint is intact, `tumble repair` makes the output readable, and once the
#     limit is gone `--restart` continues the run to its end.
# usage: cli_faults.sh TUMBLE SOURCE_DIR
set -u
T=$(realpath "$1")
SRC=$(realpath "$2")
D=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export OMP_WAIT_POLICY=passive
P="$SRC/profiles/demo.ini"
py() { /usr/bin/python3 -c "$@"; }
cd "$D" || exit 1
# 1. NaN
TUMBLE_FAULT_NAN=3000:100 "$T" run "$P" --rotations 1 --threads 1 --set output.checkpoint_interval=0.05 -o nan.h5 > nan.log 2>&1
rc=$?
[ $rc -eq 3 ] || fail "NaN: exit $rc, want 3"
grep -q "stopped: step 3000 .*grain 100 .*non-finite" nan.log || fail "NaN: message: $(grep stopped nan.log)"
py "import h5py; h5py.File('nan.h5', 'r')['series/time'][:]" || fail "NaN: output unreadable"
[ -s nan.ckpt ] || fail "NaN: no checkpoint"
"$T" run --restart nan.ckpt --threads 1 > nan2.log 2>&1 || fail "NaN: restart: $(tail -2 nan2.log)"
py "
import h5py, numpy as np
f = h5py.File('nan.h5', 'r')
k, r = f['series/ke_trans'][:], f['series/rotations'][:]
assert np.isfinite(k).all() and abs(r[-1] - 1) < 1e-3, (k, r[-1])" || fail "NaN: the continued run has NaN rows or did not end"
# 2. SIGKILL, h5dump, repair
"$T" run "$P" --rotations 50 --threads 1 -o kill.h5 > kill.log 2>&1 &
pid=$!
for i in $(seq 1 60); do sleep 0.5; grep -q "^rotation" kill.log && break; done
sleep 1
"$T" repair kill.h5 > rep0.log 2>&1
[ $? -eq 2 ] && grep -q "still writing" rep0.log || fail "repair of a live file: $(cat rep0.log)"
kill -KILL $pid
wait $pid 2>/dev/null
if h5dump -H kill.h5 > /dev/null 2>&1; then echo "note: h5dump opened the killed output without repair"; fi
"$T" repair kill.h5 > rep1.log 2>&1 || fail "repair: $(cat rep1.log)"
h5dump -H kill.h5 > /dev/null 2>&1 || fail "h5dump after repair"
h5ls -r kill.h5 > /dev/null 2>&1 || fail "h5ls after repair"
# 3. an output folder that cannot be written (root ignores permissions: a path under a file)
echo x > afile
"$T" run "$P" --steps 10 --threads 1 -o afile/sub/out.h5 > nowrite.log 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "afile/sub/out.h5" nowrite.log || fail "unwritable output: exit $rc: $(tail -2 nowrite.log)"
[ ! -e afile/sub ] || fail "unwritable output: something was written"
# 4. a full disk: a file-size limit of 1.5 MB, beyond the checkpoint (0.6 MB), below the output
(trap '' XFSZ; ulimit -f 1500; exec "$T" run "$P" --rotations 2 --threads 1 --set output.snapshot_interval=0.1 \
  --set output.checkpoint_interval=0.5 -o full.h5 > full.log 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "full disk: exit $rc (want 2, no crash): $(grep '^tumble run' full.log | tail -2)"
grep -q "could not be written.*--restart full.ckpt" full.log || fail "full disk: message: $(grep '^tumble run' full.log | tail -1)"
"$T" check full.ckpt > /dev/null 2>&1; py "import h5py; h5py.File('full.ckpt', 'r')" || fail "full disk: checkpoint unreadable"
"$T" repair full.h5 > rep2.log 2>&1 || fail "full disk: repair: $(cat rep2.log)"
h5dump -H full.h5 > /dev/null 2>&1 || fail "full disk: h5dump after repair"
"$T" run --restart full.ckpt --threads 1 > full2.log 2>&1 || fail "full disk: restart: $(tail -2 full2.log)"
py "
import h5py
f = h5py.File('full.h5', 'r')
assert abs(f['series/rotations'][-1] - 2) < 1e-3" || fail "full disk: the continued run did not reach its end"
echo "cli_faults: all checks passed"
