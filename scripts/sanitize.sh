#!/usr/bin/env bash
# The checks of .ci/run beyond the test suite (issue 10; docs/robustness.md says what each covers):
#  1. the ctest suite (but cli_bad_table, see below) built with AddressSanitizer + UndefinedBehaviorSanitizer (gcc; leaks
#     on, tests/lsan.supp suppresses only libhdf5's own allocations);
#  2. data races: ThreadSanitizer with LLVM's OpenMP and its Archer tool (clang), on the threaded
#     tests and on tumble run (OpenMP team + analysis thread + checkpoints + SIGTERM);
#  3. cppcheck on src/ and tests/ (warning, performance, portability), no finding allowed;
#  4. the libFuzzer targets, FUZZ_S seconds each (scripts/fuzz.sh);
#  5. the other vector paths the host can run (baseline x86-64: omp simd and scalar; x86-64-v3:
#     the AVX2 intrinsics, on an AVX-512 host) through the engine's tests, test_golden among
#     them: the same stored checksums as the native build's, so a run continues bit for bit on
#     another host.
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
cmake --build build-tsan -j"$J" --target tumble test_determinism test_neighbor test_sort test_restart >/dev/null
export TSAN_OPTIONS="ignore_noninstrumented_modules=1 halt_on_error=0 exitcode=66"
export OMP_TOOL_LIBRARIES=/usr/lib/llvm-14/lib/libarcher.so
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
tsan_ok=1
# (test_determinism_history: the same with Hertz and the tangential spring, whose per-contact state
#  every thread updates in its own blocks)
for t in test_determinism test_determinism_history test_neighbor test_sort test_restart; do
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
# every vector path this host can run beside the native one (every law's determinism tests too:
# each path has its own kernels for the general laws): baseline x86-64 always, AVX2
# (x86-64-v3) where the host has it and the native build is AVX-512
paths="x86-64"
grep -q avx512f /proc/cpuinfo && grep -q avx2 /proc/cpuinfo && paths="x86-64 x86-64-v3"
for arch in $paths; do
  echo "== 5. the $arch build through the engine's tests (the same stored checksums)"
  cmake -S . -B "build-$arch" -DCMAKE_BUILD_TYPE=Release -DTUMBLE_NATIVE=OFF \
    "-DCMAKE_C_FLAGS=-march=$arch" >/dev/null
  cmake --build "build-$arch" -j"$J" >/dev/null
  "build-$arch/tumble" info | grep "pair kernel"
  ctest --test-dir "build-$arch" --output-on-failure --timeout 900 -j"$J" -R \
    'test_(golden|contact_parts|determinism|laws|impact|sliding|mirror$|schedule|scene|restart$|neighbor|sort|plates|drive)'
done
fi
echo "sanitize.sh: all green in $(( $(date +%s) - t0 )) s"
