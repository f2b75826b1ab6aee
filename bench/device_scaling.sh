#!/usr/bin/env bash
# The 2-to-N-core scaling bench for a lent machine with more cores (issue 20), in two halves:
#
#   bench/device_scaling.sh pack [BUNDLE]     here: a self-contained bundle (default build-device/):
#                                             tumble built for x86-64-v4 (AVX-512) and x86-64-v3
#                                             (AVX2), every shared library each needs with the
#                                             loader itself (so the other machine's own glibc,
#                                             HDF5 or hwloc do not matter), the settled beds of
#                                             this machine's bench cache, the profiles and the model
#   bench/device_scaling.sh run [BUNDLE] [OUTDIR] [THREADS]
#                                             there: `tumble info`, then `tumble bench` on pulse-L60
#                                             and pulse-L420 for THREADS (default 1,2,4,8,16 up to
#                                             the cores it has; 3 repeats of 1000 steps, pinned;
#                                             pulse-L60 also with each schedule forced),
#                                             each scene's JSON, and bench/scaling_model.py's
#                                             prediction beside the measurement (scaling-*.md)
#
# With the device tool (docs/performance.md, "Scaling beyond 2 cores"): pack here, then
#   run(command="bash bench/device_scaling.sh run build-device $OUT", carry=["build-device"])
# The bundle stays under the 64 MiB a call may carry (about 25 MiB: two binaries, ~20 libraries,
# two settled beds). The same run on this machine is the check that the bundle works
# (`bench/device_scaling.sh run build-device /tmp/out 1,2`).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cmd=${1:-}
B=${2:-build-device}
case "$cmd" in
pack)
  rm -rf "$B" && mkdir -p "$B/lib" "$B/home/.cache/tumble" "$B/profiles" "$B/bench"
  for level in x86-64-v4 x86-64-v3; do
    d="$B/build-$level"
    cmake -S "$here" -B "$d" -DCMAKE_BUILD_TYPE=Release "-DTUMBLE_ARCH=$level" > "$d.cmake.log"
    cmake --build "$d" -j"$(nproc)" --target tumble > "$d.build.log"
    cp "$d/tumble" "$B/tumble-$level"
    rm -rf "$d"
    # every library the binary loads, the loader and libc too (absolute paths from ldd)
    ldd "$B/tumble-$level" | awk '/=>/ {print $3} /^\t\/lib/ {print $1}' | while read -r so; do
      [ -f "$so" ] && cp -L "$so" "$B/lib/"
    done
  done
  # the beds this machine's bench settled for the two scenes (the same bed there: a cache key is
  # the resolved profile; a bed not cached here is settled now, deterministically)
  for scene in pulse-L60 pulse-L420; do
    "$B/tumble-x86-64-v3" bench "$here/profiles/$scene.ini" --threads 1 --steps 1 --repeat 1 \
      2>&1 >/dev/null | sed -n 's/.*\(bed-[0-9a-f]*\.state\.h5\).*/\1/p' | head -1 |
      while read -r f; do cp "$HOME/.cache/tumble/$f" "$B/home/.cache/tumble/"; done
  done
  cp "$here"/profiles/pulse-L60.ini "$here"/profiles/pulse-L420.ini "$B/profiles/"
  cp "$here/bench/scaling_model.py" "$B/bench/"
  du -sh "$B"
  ;;
run)
  OUT=${3:-${OUT:-/tmp/tumble-device}}
  mkdir -p "$OUT"
  B=$(cd "$B" && pwd)
  level=x86-64-v3
  grep -q ' avx512f ' /proc/cpuinfo && grep -q ' avx512bw ' /proc/cpuinfo &&
    grep -q ' avx512dq ' /proc/cpuinfo && grep -q ' avx512vl ' /proc/cpuinfo && level=x86-64-v4
  ncpu=$(nproc)
  THREADS=${4:-}
  if [ -z "$THREADS" ]; then
    THREADS=1
    for t in 2 4 8 16 32 64; do [ "$t" -le "$ncpu" ] && THREADS="$THREADS,$t"; done
  fi
  # through the bundle's loader; GOMP_SPINCOUNT set here as tumble sets it (src/cli/main.c), since
  # its re-execution of /proc/self/exe would start the loader, not tumble
  T() {
    HOME="$B/home" GOMP_SPINCOUNT=${GOMP_SPINCOUNT:-1000} \
      "$B/lib/ld-linux-x86-64.so.2" --library-path "$B/lib" "$B/tumble-$level" "$@"
  }
  {
    echo "# device_scaling: $(date -u '+%Y-%m-%d %H:%M UTC'), $(uname -srm), $ncpu CPUs, binary $level"
    grep -m1 'model name' /proc/cpuinfo || true
    echo "# load: $(cat /proc/loadavg)"
    T info || echo "tumble info failed"
  } > "$OUT/info.txt" 2>&1
  cat "$OUT/info.txt"
  for scene in pulse-L60 pulse-L420; do
    T bench "$B/profiles/$scene.ini" --threads "$THREADS" --repeat 3 --steps 1000 --bind cores \
      --json "$OUT/$scene.json" > "$OUT/$scene.txt" 2> "$OUT/$scene.err" || {
      echo "bench $scene failed:"; tail -5 "$OUT/$scene.err"; continue; }
    grep -v '^# Mps' "$OUT/$scene.txt"
  done
  # pulse-L60 with each schedule forced (issue 34: auto runs the tiled one from 4 threads where
  # its simulated pass is 10 % shorter; the same bits either way): the measurement of the cut
  for kind in ranges tiles; do
    TUMBLE_SCHEDULE=$kind T bench "$B/profiles/pulse-L60.ini" --threads "$THREADS" --repeat 3 \
      --steps 1000 --bind cores --json "$OUT/pulse-L60-$kind.json" > "$OUT/pulse-L60-$kind.txt" \
      2> "$OUT/pulse-L60-$kind.err" || { echo "bench pulse-L60 ($kind) failed"; continue; }
    grep -v '^# Mps' "$OUT/pulse-L60-$kind.txt"
  done
  PY=$(command -v python3 || true)
  if [ -n "$PY" ] && [ -f "$OUT/pulse-L60.json" ] && [ -f "$OUT/pulse-L420.json" ]; then
    "$PY" "$B/bench/scaling_model.py" "$OUT/pulse-L60.json" --sync-from "$OUT/pulse-L420.json" \
      --md "$OUT/scaling-L60.md" > "$OUT/model-L60.txt" 2>&1 || true
    "$PY" "$B/bench/scaling_model.py" "$OUT/pulse-L420.json" --sync-from "$OUT/pulse-L60.json" \
      --md "$OUT/scaling-L420.md" > "$OUT/model-L420.txt" 2>&1 || true
    cat "$OUT/model-L60.txt" "$OUT/model-L420.txt"
    [ -f "$OUT/pulse-L60-tiles.json" ] && "$PY" "$B/bench/scaling_model.py" \
      "$OUT/pulse-L60-tiles.json" --sync-from "$OUT/pulse-L420.json" --md "$OUT/scaling-L60-tiles.md" \
      > "$OUT/model-L60-tiles.txt" 2>&1 && cat "$OUT/model-L60-tiles.txt"
  fi
  ;;
*)
  sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
  ;;
esac
