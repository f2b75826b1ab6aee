#!/usr/bin/env bash
# Regenerate the tables and figures of docs/accuracy.md from the records in results/ alone (no
# simulation is run): the sweep's table and speed-against-error figure, the collective motion of
# the main settings against the reference, the pulse's spreading over 30 rotations and D per
# setting, and the LAMMPS comparison.
# usage: bash scripts/accuracy_report.sh [RESULTS_DIR] [DOCS_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
R=${1:-results}
O=${2:-docs}
PY=/usr/bin/python3
S=$R/accuracy/series
$PY bench/accuracy_sweep.py --records --out "$R/accuracy" > "$R/accuracy/report.txt"
cp "$R/accuracy/speed_vs_error.png" "$O/accuracy-speed-error.png"
echo "== collective motion against the reference (t_c/1800), from the bed at rest"
$PY bench/motion_compare.py --plot "$O/accuracy-motion.png" \
  "$S/ref-explicit-tc1800.csv" "$S/ref-explicit-tc900.csv" "$S/explicit-tc30.csv" \
  "$S/explicit-tc10.csv" "$S/implicit-Z1-tc30.csv" "$S/implicit-Z6-tc30.csv" \
  "$S/limited-Z6-tc30.csv" "$S/implicit-Z6-tc100.csv" "$S/floor-explicit-tc30-seed1.csv"
echo "== D over 30 rotations"
$PY bench/diffusion_compare.py --plot "$O/accuracy-msd.png" --json "$R/diffusion-L60/D.json" \
  "$R"/diffusion-L60/*.h5
if [ -f "$R/lammps-L60/lammps.txt" ]; then
  echo "== LAMMPS from the same bed (first row), 2 s"
  $PY bench/motion_compare.py --plot "$O/accuracy-lammps.png" "$R/lammps-L60/lammps.txt" \
    "$R"/lammps-L60/tumble-*.h5
fi
echo "figures: $O/accuracy-speed-error.png $O/accuracy-motion.png $O/accuracy-msd.png $O/accuracy-lammps.png"
