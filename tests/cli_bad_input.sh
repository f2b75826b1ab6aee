#!/bin/bash
# Bad input to the command line: every case exits 2 with a message that names the file and line (for
# a profile), the key, the value given and what is allowed, and writes nothing; an existing output is
# not overwritten without --force. A good profile passes `tumble check` (11 932 grains for L = 60 d_S).
# usage: cli_bad_input.sh TUMBLE SOURCE_DIR
tumble=$(realpath "$1")
src=$(realpath "$2")
pass=0
fail=0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prof="$work/profiles"   # bad profiles are written here
out="$work/out"         # commands run here: it must stay empty
mkdir -p "$prof" "$out"

ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# expect_bad NAME FILE_OR_EMPTY 'PATTERN...' -- ARGS: run check and run with ARGS; each must exit 2,
# write nothing, and print every fixed-string PATTERN (separated by '|').
expect_bad() {
  local name=$1 patterns=$2
  shift 2
  local cmd
  for cmd in check run; do
    local msg rc
    msg=$(cd "$out" && "$tumble" "$cmd" "$@" 2>&1 >/dev/null)
    rc=$?
    [ "$rc" -eq 2 ] && ok || bad "$name ($cmd): exit $rc, want 2: $msg"
    [ -z "$(ls -A "$out")" ] && ok || { bad "$name ($cmd): wrote $(ls -A "$out")"; rm -rf "$out"/*; }
    local p
    IFS='|' read -ra pats <<< "$patterns"
    for p in "${pats[@]}"; do
      grep -qF -- "$p" <<< "$msg" && ok || bad "$name ($cmd): message lacks '$p': $msg"
    done
  done
}

# A profile whose line 4 holds the bad entry (lines 1-3: comment, blank, section).
mkprof() { # NAME SECTION LINE
  printf '; bad profile for cli_bad_input.sh\n\n[%s]\n%s\n' "$2" "$3" > "$prof/$1.ini"
  echo "$prof/$1.ini"
}

f=$(mkprof unknown_section colour 'hue = 3')
expect_bad "unknown section" "$f:4|colour|hue|drum" "$f"

f=$(mkprof unknown_key drum 'colour = red')
expect_bad "unknown key" "$f:4|colour|red|radius" "$f"

f=$(mkprof wrong_type drum 'length = abc')
expect_bad "wrong type" "$f:4|drum.length|abc|[0.001, 100]" "$f"

f=$(mkprof negative grains 'd_small = -0.005')
expect_bad "out of range" "$f:4|grains.d_small|-0.005|[1e-05, 1]" "$f"

f=$(mkprof overfill scene 'fill_height = 0.3')
expect_bad "fill beyond the drum" "$f:4|scene.fill_height|0.3|0.2" "$f"

f=$(mkprof overcount scene 'pulse_count = 10000000')
expect_bad "more grains than fit" "$f:4|scene.pulse_count|10000000|at most" "$f"

f=$(mkprof overlayer scene 'large_per_layer = 500')
expect_bad "a large layer overfull" "$f:4|scene.large_per_layer|500|holds 102" "$f"

expect_bad "missing profile" "$prof/nonexistent.ini|No such file" "$prof/nonexistent.ini"

good="$src/profiles/pulse-L60.ini"
expect_bad "--set unknown key" "--set|drum.colour=1|colour|radius" "$good" --set drum.colour=1
expect_bad "--set without '='" "--set|drum.length|section.key=value" "$good" --set drum.length
expect_bad "--set wrong type" "--set|drum.length|abc|[0.001, 100]" "$good" --set drum.length=abc
expect_bad "unknown option" "--bogus" "$good" --bogus

# Two problems in one profile: both reported, with their lines.
printf '[drum]\nlength = abc\n[grains]\nd_small = -1\n' > "$prof/two.ini"
expect_bad "two problems" "$prof/two.ini:2|$prof/two.ini:4|2 problems" "$prof/two.ini"

# A good profile passes check and prints its grain count.
msg=$("$tumble" check "$good" 2>&1)
rc=$?
[ "$rc" -eq 0 ] && ok || bad "check $good: exit $rc: $msg"
grep -q '11932' <<< "$msg" && ok || bad "check $good does not print 11932"
# The general laws: check prints the Hertz damping, the contact time at the impact speed, k_t and
# steps per contact; a tangential spring too stiff for dt is warned about; a bad law name refused.
msg=$("$tumble" check "$good" --set contact.normal=hertz --set contact.tangential=spring 2>&1)
grep -q 'Hertz: E = 440000 Pa, nu = 0.25, damping c = 0.0766' <<< "$msg" &&
  grep -qE '^  small-small +0.001244 +30.0 ' <<< "$msg" && grep -q 'k_t(N/m)' <<< "$msg" && ok ||
  bad "check with Hertz-Mindlin: $msg"
msg=$("$tumble" check "$good" --set contact.tangential=spring --set contact.kt_ratio=10 --set time.steps_per_contact=12 2>&1)
grep -q 'WARNING: the tangential spring of small-small contacts oscillates in' <<< "$msg" && ok ||
  bad "no warning for a stiff tangential spring: $msg"
msg=$("$tumble" check "$good" --set contact.normal=mindlin 2>&1)
[ $? -eq 2 ] && grep -q 'linear | hertz' <<< "$msg" && ok || bad "unknown normal law: $msg"

# An existing output is kept without --force (exit 2, the message names it and --force), replaced
# with --force. -o o writes o.series.csv + o.final.csv (CSV output) or o (HDF5 output): all exist.
names="o o.h5 o.series.csv o.final.csv"
for f in $names; do echo keep > "$out/$f"; done
msg=$(cd "$out" && "$tumble" run "$src/profiles/demo.ini" --steps 5 -o o 2>&1)
rc=$?
[ "$rc" -eq 2 ] && ok || bad "existing output: exit $rc, want 2: $msg"
grep -qE "(^|[ /])o(\.series\.csv|\.final\.csv|\.h5)? exists" <<< "$msg" && grep -qF -- '--force' <<< "$msg" &&
  ok || bad "existing output: message does not name the file and --force: $msg"
kept=0
for f in $names; do cmp -s "$out/$f" <(echo keep) && kept=$((kept + 1)); done
[ "$kept" -eq 4 ] && [ "$(ls -A "$out" | wc -l)" -eq 4 ] && ok ||
  bad "existing output touched without --force: $(ls -A "$out")"
msg=$(cd "$out" && "$tumble" run "$src/profiles/demo.ini" --steps 5 -o o --force 2>&1)
rc=$?
[ "$rc" -eq 0 ] && ok || bad "run --force: exit $rc: $msg"
replaced=0
for f in $names; do ! cmp -s "$out/$f" <(echo keep) && replaced=$((replaced + 1)); done
[ "$replaced" -ge 1 ] && ok || bad "run --force replaced no output"

# dt too large for the stiffest pair (contact time / 3): check and run refuse, naming the factor and
# the largest safe dt; overridden (time.min_steps_per_contact = 0) at contact time / 1.2, the
# overlap guard stops the run (exit 3) and the output stays readable
rm -rf "${out:?}"/* # the --force checks above leave their outputs
expect_bad "dt = contact time / 3" "contact time / 3.00|largest safe dt is|time.min_steps_per_contact = 0" \
  "$src/profiles/demo.ini" --set time.steps_per_contact=3
hdir2="$work/coarse"
mkdir -p "$hdir2"
(cd "$hdir2" && "$tumble" run "$src/profiles/demo.ini" --set time.steps_per_contact=1.2 \
  --set time.min_steps_per_contact=0 --rotations 1 --threads 1 -o coarse.h5 > log 2>&1)
rc=$?
[ "$rc" -eq 3 ] && grep -q "above run.max_overlap" "$hdir2/log" && ok || bad "overridden coarse dt: exit $rc, $(tail -3 "$hdir2/log")"
h5dump -H "$hdir2/coarse.h5" > /dev/null 2>&1 || /usr/bin/python3 -c "import h5py,sys; h5py.File(sys.argv[1])['series/time'][:]" "$hdir2/coarse.h5" && ok || bad "the stopped run's output is not readable"

# tumble CMD --help: that command's usage on stdout, exit 0, nothing written
hdir="$work/help"
mkdir -p "$hdir"
for c in check run bench info export analyze; do
  msg=$(cd "$hdir" && "$tumble" $c --help 2>/dev/null)
  rc=$?
  [ "$rc" -eq 0 ] && grep -q "^usage: tumble $c" <<< "$msg" && ok || bad "$c --help: exit $rc, '$msg'"
done
[ -z "$(ls -A "$hdir")" ] && ok || bad "--help wrote $(ls -A "$hdir")"

echo "cli_bad_input: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
