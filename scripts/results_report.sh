#!/usr/bin/env bash
# Regenerates the reproduction report's numbers and figures from results/ alone (docs/results.md):
#   results/analysis-*.json   every number tumble analyze measured, per run and pooled
#   docs/results/SET/*.png     its figures
# usage: scripts/results_report.sh [TUMBLE]   (default build/tumble; about a minute)
set -euo pipefail
cd "$(dirname "$0")/.."
T=${1:-build/tumble}
sets=()
analyze() { # NAME FILES...
  local name=$1
  shift
  [ $# -gt 0 ] || return 0
  "$T" analyze "$@" --plots "docs/results/$name" --json "results/analysis-$name.json" \
    > "results/analysis-$name.txt"
  sets+=("$name")
}
shopt -s nullglob
analyze L60 results/pulse-L60/*.h5
analyze L150 results/pulse-L150/*.h5
analyze self results/pulse-L60/*.h5 results/self-small-L60/*.h5 results/self-large-L60/*.h5
analyze lengths results/pulse-L60/*.h5 results/pulse-L150/*.h5
analyze implicit results/diffusion-L60/explicit-s*.h5 results/diffusion-L60/implicit6-s*.h5
for s in "${sets[@]}"; do
  echo "== $s: results/analysis-$s.txt, docs/results/$s/"
  grep -E '^==|^  (D|beta|alpha|alpha_var|D_profile|Dc_m|end_drop) ' "results/analysis-$s.txt" || true
done
