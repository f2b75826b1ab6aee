#!/usr/bin/env bash
# Regenerates the reproduction report's numbers and figures from results/ alone (docs/results.md):
#   results/analysis-*.json   every number tumble analyze measured, per run and pooled
#   docs/results/SET/*.png     its figures
# usage: scripts/results_report.sh [TUMBLE]   (default build/tumble; about a minute)
set -euo pipefail
cd "$(dirname "$0")/.."
T=${1:-build/tumble}
sets=()
analyze() { # NAME "OPTIONS" FILES...
  local name=$1 opts=$2
  shift 2
  [ $# -gt 0 ] || return 0
  # shellcheck disable=SC2086
  "$T" analyze "$@" $opts --plots "docs/results/$name" --json "results/analysis-$name.json" \
    > "results/analysis-$name.txt"
  sets+=("$name")
}
shopt -s nullglob
analyze L60 "" results/pulse-L60/*.h5
# the two regimes of L = 60 d_S: the grains' normal diffusion, then the band
analyze L60-early "--window 2:20" results/pulse-L60/*.h5
analyze L60-late "--window 25:150" results/pulse-L60/*.h5
analyze L150 "" results/pulse-L150/*.h5
analyze L420 "" results/pulse-L420/*.h5
# the same fixed window for every scene, so that D compares like with like
analyze self "--window 2:20" results/pulse-L60/*.h5 results/self-small-L60/*.h5 results/self-large-L60/*.h5
analyze lengths "--window 2:20" results/pulse-L60/*.h5 results/pulse-L150/*.h5 results/pulse-L420/*.h5
# issue 8's window (rotations 10-30): the explicit and implicit tangential treatments
analyze treatments "--window 10:30" results/diffusion-L60/*.h5
for s in "${sets[@]}"; do
  echo "== $s: results/analysis-$s.txt, docs/results/$s/"
  grep -E '^==|^  (D|beta|alpha|alpha_var|D_profile|Dc_m|end_drop) ' "results/analysis-$s.txt" || true
done
