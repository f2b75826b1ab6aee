#!/usr/bin/env bash
# The checks of .ci/run beyond the test suite (issue 10; docs/robustness.md says what each covers):
#  1. the ctest suite (but cli_bad_table, see below) built with AddressSanitizer + UndefinedBehaviorSanitizer (gcc; leaks
#     on, tests/lsan.supp suppresses only libhdf5's own allocations);
#  2. data races: ThreadSanitizer with LLVM's OpenMP and its Archer tool (clang), on the threaded
#     tests and on tumble run (OpenMP team + analysis thread + checkpoints + SIGTERM);
#  3. cppcheck on src/ and tests/ (warning, performance, portability), no finding allowed;
#  4. the libFuzzer targets, FUZZ_S seconds each (scripts/fuzz.sh);
#  5. the other vector paths the host can run (baseline x86-64: omp simd and scalar; x86-64-v3:
#     the AVX2 intrinsics, on an AVX-512 host; chosen by TUMBLE_ISA in the one build) through the
#     engine's tests, test_golden among them: the same stored checksums as the best path's, so a
#     run continues bit for bit on another host; and a -DTUMBLE_ARCH=native build's golden sums.
# usage: scripts/sanitize.sh [FUZZ_S]   (0: no fuzzing; needs scripts/install-deps.sh --dev)
set -euo pipefail
cd "$(dirname "$0")/.."
FUZZ_S=${1:-20}
J=$(nproc)
t0=$(date +%s)
STEPS=${SANITIZE_STEPS:-1 2 3 4 5} # by hand: SANITIZE_STEPS="2 3" scripts/sanitize.sh
has() { case " $STEPS " in *" $1 "*) return 0 ;; *) return 1 ;; esac; }
if has 1; then
echo "== 1. AddressSanitizer + UndefinedBehaviorSanitizer: the whole suite"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTUMBLE_SANITIZE=address,undefined >/dev/null
cmake --build build-asan -j"$J" >/dev/null
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp \
  ctest --test-dir build-asan --output-on-failure --timeout 900 -E '^cli_bad_table$' -j"$J"
# (cli_bad_table's ~360 processes go through the profile parser only, which fuzz_profile and
# fuzz_set run under ASan + UBSan in step 4; the plain suite runs it)
fi
if has 2; then
echo "== 2. ThreadSanitizer (clang, libomp, Archer)"
CC=clang cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTUMBLE_SANITIZE=thread \
  -DOpenMP_C_FLAGS=-fopenmp=libomp -DOpenMP_C_LIB_NAMES=omp \
  -DOpenMP_omp_LIBRARY=/usr/lib/llvm-14/lib/libomp.so >/dev/null
cmake --build build-tsan -j"$J" --target tumble test_determinism test_neighbor test_sort test_restart test_snapring >/dev/null
export TSAN_OPTIONS="ignore_noninstrumented_modules=1 halt_on_error=0 exitcode=66"
export OMP_TOOL_LIBRARIES=/usr/lib/llvm-14/lib/libarcher.so
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
tsan_ok=1
# (test_determinism_history: the same with Hertz and the tangential spring, whose per-contact state
#  every thread updates in its own blocks)
for t in test_determinism test_determinism_history test_neighbor test_sort test_restart test_snapring; do
  args=""; exe=$t
  [ $t = test_determinism_history ] && exe=test_determinism && args="contact.normal=hertz contact.tangential=spring"
  # shellcheck disable=SC2086
  OMP_NUM_THREADS=2 build-tsan/tests/$exe $args > "$D/$t.log" 2>&1 || tsan_ok=0
  n=$(grep -c "WARNING: ThreadSanitizer" "$D/$t.log" || true)
  echo "$t: $n race reports$(grep -q 'all checks passed' "$D/$t.log" && echo ', all checks passed')"
  [ "$n" -eq 0 ] || { grep -A12 "WARNING: ThreadSanitizer" "$D/$t.log" | head -40; tsan_ok=0; }
done
# tumble run: 2 OpenMP threads, the analysis thread writing HDF5, checkpoints, then SIGTERM
(cd "$D" && build_t=$OLDPWD/build-tsan/tumble &&
  "$build_t" run "$OLDPWD/profiles/demo.ini" --rotations 0.4 --threads 2 \
    --set output.checkpoint_interval=0.1 --set output.snapshot_interval=0.1 -o run.h5 > run.log 2>&1 &&
  { "$build_t" run "$OLDPWD/profiles/demo.ini" --rotations 5 --threads 2 -o term.h5 > term.log 2>&1 &
    sleep 8; kill -TERM $!; wait $! || true; }) || tsan_ok=0
for l in run term; do
  n=$(grep -c "WARNING: ThreadSanitizer" "$D/$l.log" || true)
  echo "tumble run ($l): $n race reports"
  [ "$n" -eq 0 ] || { grep -A12 "WARNING: ThreadSanitizer" "$D/$l.log" | head -40; tsan_ok=0; }
done
unset OMP_TOOL_LIBRARIES TSAN_OPTIONS
[ $tsan_ok -eq 1 ] || { echo "ThreadSanitizer: races or failures (above)"; exit 1; }
fi
if has 3; then
echo "== 3. cppcheck"
cppcheck --enable=warning,performance,portability --std=c11 -I include -I tests --quiet \
  --inline-suppr --error-exitcode=1 src/ tests/
echo "cppcheck: no findings (checks: warning, performance, portability; src/ and tests/)"
fi
if has 4 && [ "$FUZZ_S" -gt 0 ]; then
  echo "== 4. fuzzing, ${FUZZ_S} s per target"
  bash scripts/fuzz.sh "$FUZZ_S"
fi
if has 5; then
# every vector path this host can run beside the best (every law's determinism tests too: each
# path has its own kernels for the general laws), chosen at run time in the one default build
# (engine/isa.h; test_golden itself runs every path once), and the one-path build of the
# TUMBLE_ARCH option (-march=native) through the golden checksums
[ -x build/tumble ] || { cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null; cmake --build build -j"$J" >/dev/null; }
build/tumble info | grep "^vector paths"
best=$(build/tumble info | sed -n 's/^vector path: \([^,]*\),.*/\1/p')
for p in x86-64 x86-64-v3 x86-64-v4; do
  [ "$p" = "$best" ] && continue
  TUMBLE_ISA=$p build/tumble info >/dev/null 2>&1 || { echo "== 5. $p: not on this CPU"; continue; }
  echo "== 5. vector path $p (TUMBLE_ISA) through the engine's tests (the same stored checksums)"
  TUMBLE_ISA=$p ctest --test-dir build --output-on-failure --timeout 900 -j"$J" -R \
    'test_(golden|contact_parts|determinism|laws|impact|sliding|mirror$|schedule|scene|restart$|neighbor|sort|plates|drive)'
done
echo "== 5. the one-path build (-DTUMBLE_ARCH=native) through the golden checksums"
cmake -S . -B build-native -DCMAKE_BUILD_TYPE=Release -DTUMBLE_ARCH=native >/dev/null
cmake --build build-native -j"$J" --target test_golden tumble >/dev/null
build-native/tumble info | grep "^vector path:"
OMP_NUM_THREADS=2 GOMP_SPINCOUNT=1000 build-native/tests/test_golden | tail -1
fi
echo "sanitize.sh: all green in $(( $(date +%s) - t0 )) s"
