#!/usr/bin/env bash
# tumble ensemble: bad input refused before any run (exit 2, nothing written); K realisations of
# the demo run two at a time, each its own output, checkpoint and log, with distinct seeds that
# analyze pools as realisations of one scene; SIGTERM stops every run at a checkpoint (exit 0) and
# the same command continues them to the end; a longer --rotations continues finished ones;
# --only I runs realisation I alone (a job array's task).
# usage: cli_ensemble.sh TUMBLE SOURCE_DIR
set -u
T=$1
SRC=$2
D=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export OMP_WAIT_POLICY=passive
P="$SRC/profiles/demo.ini"
"$T" ensemble --help | grep -q '^usage: tumble ensemble' || fail "--help"
"$T" ensemble "$P" --realisations 2 2>"$D/e"; [ $? -eq 2 ] && grep -q -- "-o DIR" "$D/e" || fail "no -o: $(cat "$D/e")"
"$T" ensemble "$P" -o "$D/x" 2>"$D/e"; [ $? -eq 2 ] && grep -q "realisations" "$D/e" || fail "no K: $(cat "$D/e")"
"$T" ensemble "$P" -o "$D/x" --realisations 2 --set scene.seed=4 2>"$D/e"; [ $? -eq 2 ] || fail "seed in --set"
"$T" ensemble "$P" -o "$D/x" --realisations 2 --set scene.sed=4 2>"$D/e"; [ $? -eq 2 ] && grep -q "scene.seed" "$D/e" || fail "misspelt key: $(cat "$D/e")"
"$T" ensemble "$P" -o "$D/x" --realisations 2 --threads 2 2>"$D/e"; [ $? -eq 2 ] || fail "--threads accepted"
[ -e "$D/x" ] && fail "bad input wrote $D/x"
# three realisations, two at a time
"$T" ensemble "$P" --set run.sample_interval=0.02 -o "$D/e3" --realisations 3 --rotations 0.2 --jobs 2 > "$D/log1" || fail "ensemble: $(cat "$D/log1")"
for s in 1 2 3; do
  [ -s "$D/e3/s$s.h5" ] && [ -s "$D/e3/s$s.ckpt" ] && [ -s "$D/e3/s$s.log" ] || fail "s$s files"
  grep -q "^realisation: seed $s:" "$D/e3/s$s.log" || fail "s$s: seed not $s"
done
out=$("$T" analyze "$D"/e3/s*.h5 --window 0:0.2) || fail "analyze"
grep -q "3 realisations" <<< "$out" || fail "not pooled as 3 realisations: $out"
# resumable: done ones skipped; stopped ones continue from their checkpoints
"$T" ensemble "$P" --set run.sample_interval=0.02 -o "$D/e3" --realisations 3 --rotations 0.2 > "$D/log2" || fail "rerun"
grep -q "3 already done, 0 to run" "$D/log2" || fail "not skipped: $(cat "$D/log2")"
"$T" ensemble "$P" --set run.sample_interval=0.02 -o "$D/e3" --realisations 3 --rotations 3 --jobs 2 > "$D/log3" 2>&1 &
pid=$!
sleep 4
kill -TERM $pid
wait $pid; rc=$?
[ $rc -eq 0 ] || fail "stopped ensemble exit $rc: $(cat "$D/log3")"
grep -q "stopped at a checkpoint" "$D/log3" || fail "no run stopped at a checkpoint: $(cat "$D/log3")"
[ -e "$D/e3/s1.done" ] && [ "$(cat "$D/e3/s1.done")" = "3" ] && fail "s1 marked done at 3 rotations after a stop"
"$T" ensemble "$P" --set run.sample_interval=0.02 -o "$D/e3" --realisations 3 --rotations 0.5 --jobs 2 > "$D/log4" || fail "continue: $(cat "$D/log4")"
[ "$(grep -c "continues from its checkpoint" "$D/log4")" = 3 ] || fail "not continued: $(cat "$D/log4")"
/usr/bin/python3 - "$D/e3" <<'PY' || fail "rotations reached"
import sys, h5py
for s in (1, 2, 3):
    with h5py.File(f"{sys.argv[1]}/s{s}.h5", "r", swmr=True) as f:
        r = f["series/rotations"][-1]
        assert r >= 0.499, (s, r)
PY
# --only: one realisation of a job array
"$T" ensemble "$P" -o "$D/arr" --realisations 4 --rotations 0.1 --only 3 > "$D/log5" || fail "--only"
[ -s "$D/arr/s3.h5" ] && [ ! -e "$D/arr/s1.h5" ] && [ ! -e "$D/arr/s4.h5" ] || fail "--only 3 ran others: $(ls "$D/arr")"
# the CPUs it was given, not the host's: one CPU in the affinity mask (taskset), or Slurm's share
if command -v taskset >/dev/null; then
  taskset -c 0 "$T" ensemble "$P" -o "$D/aff" --realisations 2 --rotations 0.02 > "$D/log6" || fail "taskset"
  grep -q "1 at a time on 1 thread each (1 cores" "$D/log6" || fail "taskset -c 0: $(head -1 "$D/log6")"
fi
SLURM_CPUS_PER_TASK=1 "$T" ensemble "$P" -o "$D/slurm" --realisations 1 --rotations 0.02 > "$D/log7" || fail "slurm"
grep -q "1 at a time on 1 thread each (1 cores given by SLURM_CPUS_PER_TASK)" "$D/log7" || fail "SLURM_CPUS_PER_TASK: $(head -1 "$D/log7")"
echo "cli_ensemble: all checks passed"
