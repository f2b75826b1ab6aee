#!/usr/bin/env bash
# tumble analyze from the command line: --help exits 0; a missing file, a file that is not HDF5 and
# an HDF5 file that is not a tumble output are refused with exit 2 and a message naming the file;
# on a short demo run it prints alpha with its uncertainty and D, writes the JSON (valid, with the
# pooled numbers) and the figures (when python3 has matplotlib and h5py); and it reads a file that
# a running tumble is still writing.
# usage: cli_analyze.sh TUMBLE SOURCE_DIR
set -u
T=$1
SRC=$2
D=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export OMP_WAIT_POLICY=passive
P="$SRC/profiles/demo.ini"
"$T" analyze --help | grep -q '^usage: tumble analyze' || fail "--help"
"$T" analyze "$D/none.h5" 2>"$D/e1"; [ $? -eq 2 ] && grep -q none.h5 "$D/e1" || fail "missing file: $(cat "$D/e1")"
echo junk > "$D/junk.h5"
"$T" analyze "$D/junk.h5" 2>"$D/e2"; [ $? -eq 2 ] && grep -q junk.h5 "$D/e2" || fail "not HDF5: $(cat "$D/e2")"
"$T" run "$P" --steps 50 -o "$D/tiny.h5" --threads 1 >/dev/null 2>&1 || fail "tiny run"
"$T" analyze "$D/tiny.ckpt" 2>"$D/e3"; [ $? -eq 2 ] && grep -q "tiny.ckpt" "$D/e3" || fail "a checkpoint is not an output: $(cat "$D/e3")"
"$T" analyze "$D/tiny.h5" 2>"$D/e4"; [ $? -eq 2 ] && grep -Eq "too few|nothing to analyse" "$D/e4" || fail "too short: $(cat "$D/e4")"
# the 2-rotation run of the --window checks below, continued to 3 rotations in a copy (a restart
# is bit-identical to the run straight through: cli_restart), saves the suite 2 rotations
"$T" run "$P" --rotations 2 -o "$D/short.h5" --threads 1 --set output.snapshot_interval=1 >/dev/null 2>&1 || fail "short run"
cp "$D/short.h5" "$D/demo.h5"
"$T" run --restart "$D/short.ckpt" -o "$D/demo.h5" --rotations 3 --threads 1 >/dev/null 2>&1 || fail "demo run (short.h5 continued)"
out=$("$T" analyze "$D/demo.h5" --json "$D/a.json") || fail "analyze the demo"
# 3 rotations: D with its block error (said to be one run's), the collapse not measurable (the
# pulse barely widens) and said why, the verdict refused, the drift reported
grep -Eq '^  D +[0-9.e-]+ \+- [0-9.e-]+ +\(blocks of one run' <<< "$out" || fail "no D +- SE: $out"
grep -Eq '^  alpha_v +not measurable yet: the profile.s variance grows only' <<< "$out" || fail "alpha_v: $out"
grep -Eq '^  verdict: not measurable yet' <<< "$out" || fail "verdict: $out"
grep -Eq '^  drift: <x - x0> at the window.s end' <<< "$out" || fail "drift: $out"
out2=$("$T" analyze "$D/demo.h5" --window 1:2.5) || fail "--window 1:2.5"
grep -q "window 1.0-2.5 rotations" <<< "$out2" || fail "--window not applied: $out2"
"$T" analyze "$D/demo.h5" --window 2:1 2>/dev/null; [ $? -eq 2 ] || fail "--window 2:1 not refused"
# a run that ends before --window's end is left out of the pool, by name; if all do, exit 2
out3=$("$T" analyze "$D/demo.h5" "$D/short.h5" --window 1:2.5 2>"$D/e5") || fail "--window with a short run: $(cat "$D/e5")"
grep -q "short.h5 ends at 2.0 rotations, before --window's end (2.5): left out" "$D/e5" || fail "short run not named: $(cat "$D/e5")"
grep -q "1 realisation ==" <<< "$out3" && ! grep -q "short.h5:" <<< "$out3" || fail "short run pooled: $out3"
grep -q "^left out: .*short.h5 ends at 2.0 rotations" <<< "$out3" || fail "the report does not name the short run: $out3"
# ... also where the window starts after the short run's end (it was refused as an error before)
out4=$("$T" analyze "$D/demo.h5" "$D/short.h5" --window 2.2:2.5 2>/dev/null) || fail "--window 2.2:2.5 with a short run refused"
grep -q "^left out: .*short.h5" <<< "$out4" && grep -q "1 realisation ==" <<< "$out4" || fail "window after the short run: $out4"
"$T" analyze "$D/short.h5" --window 1:2.5 >/dev/null 2>"$D/e6"; [ $? -eq 2 ] && grep -q "every file ends before" "$D/e6" || fail "all short: $(cat "$D/e6")"
if /usr/bin/python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); g = j["groups"][0]; assert g["pooled"]["D"]["mean"] > 0 and g["pooled"]["alpha_v"]["measurable"] is False and g["verdict"]["kind"] == "not measurable"' "$D/a.json"; then :; else fail "JSON"; fi
if /usr/bin/python3 -c 'import matplotlib, h5py' 2>/dev/null; then
  "$T" analyze "$D/demo.h5" --plots "$D/fig" > "$D/p.log" || fail "plots: $(tail -3 "$D/p.log")"
  n=$(grep -c '^figure: ' "$D/p.log")
  [ "$n" -ge 8 ] || fail "only $n figures"
  for f in $(sed -n 's/^figure: //p' "$D/p.log"); do [ -s "$f" ] || fail "figure $f missing"; done
fi
# a one-rotation run analyses without --window: exit 0, its measurable numbers, and "not
# measurable yet" (why) for what one rotation cannot give
"$T" run "$SRC/profiles/demo.ini" --rotations 1 -o "$D/one.h5" --threads 1 2>/dev/null || fail "one-rotation run"
"$T" analyze "$D/one.h5" > "$D/one.txt" 2>&1 || fail "a one-rotation run: $(tail -2 "$D/one.txt")"
grep -q "^  D  " "$D/one.txt" && grep -q "kurtosis_a             not measurable yet: the window is" "$D/one.txt" ||
  fail "a one-rotation run's analysis: $(head -12 "$D/one.txt")"
# a mixture (the demo's grains mixed, one rotation): its segregation and banding numbers, and with
# --plots the axial image, the segregation series and the species' views
"$T" run "$P" --set scene.kind=mixture --rotations 1 -o "$D/mix.h5" --threads 1 >/dev/null 2>&1 || fail "mixture run"
"$T" analyze "$D/mix.h5" > "$D/mix.txt" 2>&1 || fail "a mixture's analysis: $(tail -2 "$D/mix.txt")"
for q in segregation_core_end mixing_end bands_end; do
  grep -Eq "^  $q +[0-9.e+-]+" "$D/mix.txt" || fail "a mixture's $q: $(grep "$q" "$D/mix.txt")"
done
if /usr/bin/python3 -c 'import matplotlib, h5py' 2>/dev/null; then
  "$T" analyze "$D/mix.h5" --plots "$D/mfig" > "$D/mp.log" || fail "mixture plots: $(tail -3 "$D/mp.log")"
  for f in axial_image segregation mixture_view flow_profile; do
    [ -s "$D/mfig/$f.png" ] || fail "a mixture's $f.png missing: $(cat "$D/mp.log")"
  done
fi
# a live file: analyse while the run writes it
"$T" run "$P" --rotations 40 -o "$D/live.h5" --threads 1 --set output.snapshot_interval=0 >/dev/null 2>&1 &
pid=$!
ok=0
for i in $(seq 1 120); do
  sleep 1
  if "$T" analyze "$D/live.h5" --quiet --json "$D/live.json" 2>/dev/null; then ok=1; break; fi
done
kill -0 $pid 2>/dev/null || fail "the run ended before the live analysis (ok=$ok)"
[ $ok = 1 ] || fail "a live file was never analysed"
kill -TERM $pid; wait $pid
echo "cli_analyze: all checks passed"
