#!/usr/bin/env bash
# The engine's vector path chosen at run time (engine/isa.h): tumble info names the best path this
# CPU runs (judged here from /proc/cpuinfo's flags, independently of the binary's own test),
# TUMBLE_ISA picks each path the CPU runs (info, a run's output and bench say which), and a path
# the CPU lacks or an unknown name is refused (exit 2, nothing written). The same bits on every
# path: test_golden. A one-path build (TUMBLE_NATIVE=ON) says "native".
# usage: cli_isa.sh TUMBLE SOURCE_DIR
set -u
T=$1
SRC=$2
PY=/usr/bin/python3
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
info=$(env -u TUMBLE_ISA "$T" info) || fail "tumble info exited $?"
line=$(grep "^vector path:" <<<"$info") || fail "info has no 'vector path:' line"
paths=$(grep "^vector paths:" <<<"$info") || fail "info has no 'vector paths:' line"
echo "$line"
echo "$paths"
if grep -q "one path" <<<"$paths"; then
  echo "a one-path build: nothing to choose"
  out=$(TUMBLE_ISA=x86-64 "$T" info 2>&1)
  [ $? -eq 2 ] && grep -q "one path" <<<"$out" || fail "a one-path build took TUMBLE_ISA=x86-64: $out"
  exit 0
fi
# the best path by the CPU's flags (the x86-64 levels' vector and bit-manipulation flags; the
# kernel lists a flag only where the OS saves its registers; LZCNT's "abm" left out: some VMs do
# not list it, and cpuid, which the binary asks, still has it)
flags=" $(grep -m1 '^flags' /proc/cpuinfo | cut -d: -f2) "
has() { for f in "$@"; do [[ "$flags" == *" $f "* ]] || return 1; done; }
want=x86-64
has avx avx2 bmi1 bmi2 f16c fma movbe xsave && want=x86-64-v3
[ $want = x86-64-v3 ] && has avx512f avx512bw avx512cd avx512dq avx512vl && want=x86-64-v4
[[ "$line" == "vector path: $want,"* ]] || fail "info chose '$line'; the CPU's flags say $want"
echo "the CPU's flags say $want: info agrees"
runnable="x86-64"
case $want in x86-64-v3) runnable="x86-64 x86-64-v3" ;; x86-64-v4) runnable="x86-64 x86-64-v3 x86-64-v4" ;; esac
for p in $runnable; do
  TUMBLE_ISA=$p "$T" info | grep -q "^vector path: $p," || fail "TUMBLE_ISA=$p: info says otherwise"
  TUMBLE_ISA=$p "$T" run "$SRC/profiles/demo.ini" --steps 40 --threads 1 -o "$D/$p.h5" \
    > "$D/$p.log" 2>&1 || { cat "$D/$p.log"; fail "TUMBLE_ISA=$p: the run failed"; }
  got=$($PY -c 'import h5py,sys; v=h5py.File(sys.argv[1],"r").attrs["vector_path"]; print(v.decode() if isinstance(v,bytes) else v)' "$D/$p.h5")
  [ "$got" = "$p" ] || fail "TUMBLE_ISA=$p: the output's vector_path is '$got'"
  echo "TUMBLE_ISA=$p: info and the output's vector_path say $p"
done
# refusals: an unknown name, and (where there is one) a level above the CPU's
for bad in avx512 x86-64-v9; do
  out=$(TUMBLE_ISA=$bad "$T" run "$SRC/profiles/demo.ini" --steps 10 -o "$D/bad.h5" 2>&1)
  rc=$?
  [ $rc -eq 2 ] || fail "TUMBLE_ISA=$bad: exit $rc, expected 2 ($out)"
  grep -q "unknown" <<<"$out" || fail "TUMBLE_ISA=$bad: the message does not say unknown: $out"
  [ ! -e "$D/bad.h5" ] || fail "TUMBLE_ISA=$bad: an output was written"
done
echo "unknown paths refused (exit 2, nothing written)"
above=""
case $want in x86-64) above=x86-64-v3 ;; x86-64-v3) above=x86-64-v4 ;; esac
if [ -n "$above" ]; then
  out=$(TUMBLE_ISA=$above "$T" info 2>&1)
  rc=$?
  [ $rc -eq 2 ] && grep -q "cannot run" <<<"$out" || fail "TUMBLE_ISA=$above on a $want CPU: exit $rc: $out"
  echo "TUMBLE_ISA=$above refused on this $want CPU"
else
  echo "no level above $want to refuse on this CPU"
fi
# TUMBLE_SCHEDULE (the step's schedule, engine/tiles.h): the same bits either way is test_golden's;
# here an unknown value is refused before anything runs
out=$(TUMBLE_SCHEDULE=bogus "$T" run "$SRC/profiles/demo.ini" --steps 10 -o "$D/sched.h5" 2>&1)
rc=$?
[ $rc -eq 2 ] && grep -q "want auto, ranges or tiles" <<<"$out" || fail "TUMBLE_SCHEDULE=bogus: exit $rc: $out"
[ ! -e "$D/sched.h5" ] || fail "TUMBLE_SCHEDULE=bogus: an output was written"
echo "TUMBLE_SCHEDULE=bogus refused (exit 2, nothing written)"
echo "cli_isa: ok"
