#!/usr/bin/env bash
# Build the libFuzzer targets (tests/fuzz, Debian's clang 14, with AddressSanitizer and
# UndefinedBehaviorSanitizer) and run each for SECONDS (default 30) from seeds made here: the
# shipped profiles, every key at its default (--set), a small checkpoint and its LAMMPS export.
# A crash, leak, undefined behaviour or timeout fails the script and leaves the input in
# WORK/NAME/ (crash-*, leak-*, timeout-*). CI runs it short (.ci/run); by hand:
#   bash scripts/fuzz.sh 900        # 15 min per target, an hour in all
# usage: scripts/fuzz.sh [SECONDS] [WORK]
set -euo pipefail
cd "$(dirname "$0")/.."
T=${1:-30}
W=$(realpath -m "${2:-build-fuzz/work}")
B=$PWD/build-fuzz
command -v clang > /dev/null || { echo "fuzz.sh: needs clang (apt-get install clang libomp-dev)"; exit 2; }
CC=clang cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTUMBLE_FUZZ=ON \
  -DOpenMP_C_FLAGS=-fopenmp=libomp -DOpenMP_C_LIB_NAMES=omp \
  -DOpenMP_omp_LIBRARY=/usr/lib/llvm-14/lib/libomp.so > /dev/null
cmake --build build-fuzz -j2 --target tumble fuzz_profile fuzz_set fuzz_bed fuzz_state > /dev/null
mkdir -p "$W"/profile "$W"/set "$W"/bed "$W"/state "$W"/seed
cp profiles/*.ini "$W/profile/"
build-fuzz/tumble check --keys --tsv | awk -F'\t' '{print $1 "=" $5}' > "$W/set/defaults"
printf 'contact.mu=0.3\ndrum.length=0.2\nscene.kind=mono\ncontact.restitution=0.05\n' > "$W/set/some"
if [ ! -s "$W/seed/small.ckpt" ]; then
  (cd "$W/seed" && OMP_NUM_THREADS=1 "$B/tumble" run "$OLDPWD/profiles/demo.ini" \
     --set drum.length=0.02 --set scene.pulse_length=0.005 --set scene.pulse_count=100 \
     --steps 50 --threads 1 -o small.h5 --force > /dev/null 2>&1)
  build-fuzz/tumble export "$W/seed/small.ckpt" -o "$W/bed/small.data" > /dev/null 2>&1
  rm -f "$W/bed/small.data.vars"
fi
[ -s "$W/state/edits" ] || printf '\x01' > "$W/state/edits"
export TUMBLE_FUZZ_SEED=$W/seed/small.ckpt OMP_NUM_THREADS=1
export LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp
status=0
for t in profile set bed state; do
  start=$(date +%s)
  (cd "$W/$t" && "$B/tests/fuzz/fuzz_$t" -max_total_time="$T" -timeout=30 -rss_limit_mb=2048 \
     -print_final_stats=1 . > ../fuzz_$t.log 2>&1) || status=1
  runs=$(grep -o 'number_of_executed_units: [0-9]*' "$W/fuzz_$t.log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  cov=$(grep -o 'cov: [0-9]*' "$W/fuzz_$t.log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  found=$(ls "$W/$t" | grep -cE '^(crash|leak|timeout|oom)-' || true)
  echo "fuzz_$t: $(( $(date +%s) - start )) s, $runs inputs, coverage $cov edges, corpus $(ls "$W/$t" | wc -l) files, $found failing inputs"
  [ "$found" -eq 0 ] || { grep -E "ERROR|SUMMARY" "$W/fuzz_$t.log" | head -3; status=1; }
done
exit $status
