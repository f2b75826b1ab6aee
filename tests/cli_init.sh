#!/usr/bin/env bash
# tumble init (a commented profile for a new study): the written file passes check, holds every
# key of the table, is never written over without --force, takes --set and --from (the same scene
# as its source), refuses a bad --set with nothing written; and a profile with lines longer than
# libinih's 199 characters in its comments (the resolved profile a run stores) reads right, while
# such a line before any comment is refused.
# usage: cli_init.sh TUMBLE SOURCE_DIR
set -u
T=$1
SRC=$2
PY=/usr/bin/python3
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$T" init "$D/new.ini" > "$D/init.log" 2>&1 || fail "init exited $?: $(cat "$D/init.log")"
"$T" check "$D/new.ini" > "$D/check.log" 2>&1 || fail "check of the new profile exited $?: $(tail -3 "$D/check.log")"
for k in $("$T" check --keys --tsv | tail -n +2 | cut -f1); do
  sect=${k%%.*} key=${k#*.}
  awk -v s="[$sect]" -v k="$key" '$0 == s {in_s = 1; next} /^\[/ {in_s = 0} in_s && $1 == k && $2 == "=" {found = 1} END {exit !found}' "$D/new.ini" ||
    fail "key $k is not in the new profile's [$sect]"
done
echo "init: the new profile passes check and holds every key of the table"
cp "$D/new.ini" "$D/keep.ini"
"$T" init "$D/new.ini" > "$D/again.log" 2>&1
rc=$?
[ $rc -eq 2 ] || fail "init over an existing file exited $rc, expected 2"
grep -q "exists" "$D/again.log" || fail "the refusal does not say the file exists: $(cat "$D/again.log")"
cmp -s "$D/new.ini" "$D/keep.ini" || fail "the existing file was changed"
"$T" init "$D/new.ini" --force --set drum.radius=0.15 --set scene.kind=mixture > /dev/null 2>&1 ||
  fail "init --force --set exited $?"
"$T" check "$D/new.ini" > "$D/check2.log" 2>&1 || fail "check after --set exited $?"
grep -q "mixture, drum radius 0.15 m" "$D/check2.log" || fail "the --set values are not in the profile: $(head -3 "$D/check2.log")"
echo "init: refuses an existing file (exit 2, unchanged), --force and --set work"
"$T" init "$D/bad.ini" --set drum.radiuss=0.15 > "$D/bad.log" 2>&1
rc=$?
[ $rc -eq 2 ] && [ ! -e "$D/bad.ini" ] || fail "a bad --set: exit $rc, file written: $(ls "$D")"
"$T" init "$D/l420.ini" --from "$SRC/profiles/pulse-L420.ini" > /dev/null 2>&1 || fail "init --from exited $?"
a=$("$T" check "$SRC/profiles/pulse-L420.ini" | grep '^grains:')
b=$("$T" check "$D/l420.ini" | grep '^grains:')
[ "$a" = "$b" ] || fail "--from gives another scene: '$b', its source '$a'"
echo "init: a bad --set writes nothing; --from keeps the source's scene ($a)"
# the resolved profile a run stores: help texts past 199 characters in comments
"$T" run "$SRC/profiles/demo.ini" --steps 1 -o "$D/one.h5" > /dev/null 2>&1 || fail "the demo's one step failed"
$PY -c 'import h5py,sys; t=h5py.File(sys.argv[1],"r").attrs["profile"]; open(sys.argv[2],"w").write(t.decode() if isinstance(t,bytes) else t)' "$D/one.h5" "$D/stored.ini"
long=$(awk 'length($0) > 199' "$D/stored.ini" | wc -l)
[ "$long" -gt 0 ] || fail "the stored profile has no line past 199 characters: this check tests nothing"
"$T" check "$D/stored.ini" > "$D/stored.log" 2>&1 || fail "the stored profile ($long long lines) does not read: $(head -3 "$D/stored.log")"
printf '[drum]\nradius = 0.1%0250d\n' 0 > "$D/long.ini"
"$T" check "$D/long.ini" > "$D/long.log" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "longer than 199" "$D/long.log" || fail "a long line before any comment: exit $rc: $(cat "$D/long.log")"
echo "profiles with $long lines longer than 199 characters in comments read right; a long value is refused"
echo "cli_init: ok"
