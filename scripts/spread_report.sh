#!/usr/bin/env bash
# Where the pulse's spreading comes from, grain by grain (scripts/spread_cause.py), from the compact
# per-grain records in results/spread/ (each the window's axial places of the tracked grains, cut
# from a full output by `spread_cause.py FULL.h5 --window A:B --save NPZ`: results/spread/COMMANDS):
#   results/spread/table.md   the variance's growth split into the steps and the memory, the
#                             slope on the place, D from the steps and from the profile, per scene
# usage: scripts/spread_report.sh   (seconds)
set -euo pipefail
cd "$(dirname "$0")/.."
R=results/spread
shopt -s nullglob
join() { local IFS=,; echo "$*"; }
g=()
add() { local name=$1; shift; [ $# -gt 0 ] && g+=(--group "$name=$(join "$@")"); return 0; }
add "pulse-L420 (shipped)@103:148" $R/pulse-L420-seed5-103-148.npz
add "pulse-L420 (shipped)@150:225" $R/pulse-L420-seed5-150-225.npz
add "pulse-L420-fill37-n@3:13" $R/pulse-L420-fill37-n-s*-1-21.npz
add "pulse-L420-fill37-n@13:21" $R/pulse-L420-fill37-n-s*-1-21.npz
add "pulse-L420-fill37-n@114:225" $R/pulse-L420-fill37-n-s*-114-225.npz
add "pulse-L60-fill37-n@3:13" $R/pulse-L60-fill37-n-s*-2-43.npz
add "pulse-L60-fill37-n@13:43" $R/pulse-L60-fill37-n-s*-2-43.npz
add "pulse-L60-fill37-l@3:13" $R/pulse-L60-fill37-l-s*-2-43.npz
add "pulse-L60-fill37-l@13:43" $R/pulse-L60-fill37-l-s*-2-43.npz
add "pulse-L60-plates-fixed@3:13" $R/pulse-L60-plates-fixed-s*-2-43.npz
add "pulse-L60-plates-fixed@13:43" $R/pulse-L60-plates-fixed-s*-2-43.npz
add "self-small-L60-fill37 (labels)@3:13" $R/self-small-L60-fill37-s*-2-43.npz
add "self-small-L60-fill37 (labels)@13:43" $R/self-small-L60-fill37-s*-2-43.npz
add "self-large-L60-fill37 (labels)@3:13" $R/self-large-L60-fill37-s*-2-43.npz
add "self-large-L60-fill37 (labels)@13:43" $R/self-large-L60-fill37-s*-2-43.npz
/usr/bin/python3 scripts/spread_cause.py --window 3:13 "${g[@]}" --out $R/table.md --png docs/results/spread.png --png-groups 2,5,6,7,13,15
# docs/results.md's table between its markers
/usr/bin/python3 scripts/doc_block.py docs/results.md spread "$R/table.md"
echo "docs/results.md: the spread table rewritten"
