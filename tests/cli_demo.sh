#!/bin/bash
# The demo scene end to end: `tumble run profiles/demo.ini --rotations 2` exits 0, no grain leaves the
# drum (summary, every sample of the series, and the final CSV), and the bed is carried up: the
# free-surface angle, printed and recomputed from the final CSV (atan2(y_com, -z_com)), is 15..45 deg.
# usage: cli_demo.sh TUMBLE SOURCE_DIR
tumble=$(realpath "$1")
src=$(realpath "$2")
pass=0
fail=0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# passive waiting: on a shared, loaded machine spinning OpenMP threads slow the run many times over
export OMP_WAIT_POLICY=passive
t0=$(date +%s)
log=$("$tumble" run "$src/profiles/demo.ini" --rotations 2 --threads 2 -o "$work/demo" 2>&1)
rc=$?
echo "demo: $(($(date +%s) - t0)) s"
grep '^summary' <<< "$log"
[ "$rc" -eq 0 ] && ok || bad "run exit $rc: $(tail -5 <<< "$log")"

n=$(sed -n 's/^summary: grains inside the drum: [0-9]* of \([0-9]*\).*/\1/p' <<< "$log")
[ "$n" = 2464 ] && ok || bad "summary reports '$n' grains, want 2464"
grep -q "grains inside the drum: $n of $n (none lost)" <<< "$log" && ok || bad "summary reports lost grains"
printed=$(sed -n 's/^summary: free-surface angle \([-0-9.]*\) degrees.*/\1/p' <<< "$log")
awk -v a="$printed" 'BEGIN { exit !(a != "" && a >= 15 && a <= 45) }' && ok ||
  bad "printed angle '$printed' deg not in [15, 45]"
# With CSV output (PREFIX.series.csv, PREFIX.final.csv) the same from the files.
if [ -f "$work/demo.final.csv" ]; then
  m=$(awk -F, 'NR > 1' "$work/demo.final.csv" | wc -l)
  [ "$m" -eq 2464 ] && ok || bad "final CSV has $m grains, want 2464"
  # every sample of the series: column 10 (inside) = n
  lost=$(awk -F, -v n="$m" 'NR > 1 && $10 != n' "$work/demo.series.csv" | wc -l)
  samples=$(awk 'NR > 1' "$work/demo.series.csv" | wc -l)
  [ "$lost" -eq 0 ] && [ "$samples" -ge 20 ] && ok || bad "$lost of $samples samples with lost grains"
  # final CSV: id,species,x,y,z,...,radius(12): centre inside the drum (R = 0.1 m, L = 0.1 m)
  out=$(awk -F, 'NR > 1 && ($4 * $4 + $5 * $5 > 0.01 || $3 > 0.05 || $3 < -0.05)' "$work/demo.final.csv" | wc -l)
  [ "$out" -eq 0 ] && ok || bad "$out grains outside the drum in the final CSV"
  # angle from the CSV (mass ~ radius^3, one density) against the printed one
  csv_angle=$(awk -F, 'NR > 1 { m = $12 * $12 * $12; my += m * $4; mz += m * $5; mt += m }
    END { printf "%.3f", atan2(my / mt, -mz / mt) * 45 / atan2(1, 1) }' "$work/demo.final.csv")
  echo "demo: free-surface angle from the final CSV $csv_angle deg"
  awk -v a="$csv_angle" -v b="$printed" 'BEGIN { d = a - b; exit !(b != "" && d < 0.06 && d > -0.06) }' &&
    ok || bad "printed angle '$printed' differs from the CSV's $csv_angle"
else
  echo "demo: no CSV output (HDF5 run): checked the summary only"
fi
echo "demo: free-surface angle $printed deg (printed)"

echo "cli_demo: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
