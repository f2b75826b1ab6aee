#!/usr/bin/env bash
# The shipped Slurm job script (scripts/slurm-array.sh), run as Slurm would run an array task:
# SIGTERM sent to the batch shell (what --signal=B:TERM does) must reach the run, which stops at a
# checkpoint past its start and exits 0; the resubmitted script continues from that checkpoint.
# usage: cli_slurm.sh TUMBLE SOURCE_DIR
set -u
T=$1
SRC=$2
PY=/usr/bin/python3
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export TUMBLE="$T" SLURM_ARRAY_TASK_ID=2 SLURM_CPUS_PER_TASK=1
bash "$SRC/scripts/slurm-array.sh" "$SRC/profiles/demo.ini" "$D/arr" 3 50 > "$D/job.log" 2>&1 &
shell=$!
# wait for samples past the start (the run is going), then signal the batch shell only
for _ in $(seq 1 100); do
  n=$($PY -c 'import h5py,sys; print(h5py.File(sys.argv[1],"r",swmr=True)["series/step"].shape[0])' "$D/arr/s2.h5" 2>/dev/null)
  [ -n "$n" ] && [ "$n" -ge 3 ] && break
  sleep 0.2
done
[ -n "$n" ] && [ "$n" -ge 3 ] || { kill -9 $shell; cat "$D/job.log"; fail "the array task's run did not start"; }
kill -TERM $shell
wait $shell
rc=$?
[ $rc -eq 0 ] || { cat "$D/job.log" "$D/arr/s2.log"; fail "the job's shell exited $rc after SIGTERM, expected 0"; }
grep -q "stopped by signal 15" "$D/arr/s2.log" || fail "the run did not see the signal: $(tail -3 "$D/arr/s2.log")"
step=$($PY -c 'import h5py,sys; print(h5py.File(sys.argv[1],"r").attrs["step"])' "$D/arr/s2.ckpt")
[ "$step" -gt 0 ] || fail "the checkpoint is the start's (step $step), not the stop's"
[ ! -e "$D/arr/s1.h5" ] && [ ! -e "$D/arr/s3.h5" ] || fail "the task ran other realisations: $(ls "$D/arr")"
# resubmitted (a shorter target, so that it ends): continues from the checkpoint
bash "$SRC/scripts/slurm-array.sh" "$SRC/profiles/demo.ini" "$D/arr" 3 0.3 > "$D/job2.log" 2>&1 ||
  { cat "$D/job2.log"; fail "the resubmitted task"; }
grep -q "continues from its checkpoint" "$D/job2.log" || fail "not continued: $(cat "$D/job2.log")"
echo "slurm-array.sh: SIGTERM to the batch shell stopped the run at step $step with a checkpoint; resubmitted, it continued"
echo "all checks passed"
