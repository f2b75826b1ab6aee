#!/usr/bin/env bash
# Issue 29 (which scene reproduces the paper): every table and figure of docs/results.md's first
# section, regenerated from results/ alone (a minute or two):
#   results/scenes-L60/fill_check.md   the fill each scene compacts to (bench/fill_check.py)
#   results/scenes-L60/band.{md,json}  the band criterion, plates, fill, the profile at 150
#   results/scenes-L60/mixture.{md,json}  the mixed start at 50 rotations beside the pulse
#   results/analysis-scene-*.{json,txt}   tumble analyze of each scene (segregation time, D)
#   results/scenes-L60/claims.md       the paper's eight observations x the scenes
#   docs/results/scenes-map.png, scenes-fig6.png, scenes-mixture.png
# usage: scripts/scenes_report.sh [TUMBLE]   (default build/tumble)
set -euo pipefail
cd "$(dirname "$0")/.."
T=${1:-build/tumble}
PY=/usr/bin/python3
R=results/scenes-L60
shopt -s nullglob
join() { local IFS=,; echo "$*"; }
# the sets: NAME=records (the shipped scene and issue 18's sets beside the new scenes)
sets=(--set "shipped=$(join results/pulse-L60/s1.h5 results/pulse-L60/seed*.h5)"
      --set "fill32.6=$(join results/band-L60/fill0.105/s*.h5)"
      --set "plates-mu0.1=$(join results/band-L60/plates-mu0.1/s*.h5)"
      --set "plates-frictionless=$(join results/band-L60/plates-frictionless/s*.h5)")
fixed50=(results/band-L60/plates-fixed/s*.h5)
fixed150=("$R"/plates-fixed/s*.h5)
if [ ${#fixed150[@]} -gt 0 ]; then
  sets+=(--set "plates-fixed=$(join "${fixed150[@]}")")
else
  sets+=(--set "plates-fixed=$(join "${fixed50[@]}")")
fi
names=(shipped plates-fixed)
for s in fill37-l fill37-n; do
  f=("$R/$s"/s*.h5)
  [ ${#f[@]} -gt 0 ] || continue
  sets+=(--set "$s=$(join "${f[@]}")")
  names+=("$s")
done
# the fill each scene compacts to: rotations 1-10 of every record of the 37 % scenes
fills=("$R"/fill37-*/s*.h5 "$R"/self-*-fill37/s*.h5)
if [ ${#fills[@]} -gt 0 ]; then
  $PY bench/fill_check.py --window 1,10 "${fills[@]}" > "$R/fill_check.md" || true
fi
$PY scripts/band_report.py "${sets[@]}" --md "$R/band.md" --json "$R/band.json" \
  --map docs/results/scenes-map.png --profile-at 150 --profile-png docs/results/scenes-fig6.png
# the mixed start (the shipped scene's grains mixed at random): its profile at rotations 45-50
mix=("$R"/mixture/s*.h5)
if [ ${#mix[@]} -gt 0 ]; then
  $PY scripts/band_report.py --set "shipped=$(join results/pulse-L60/s1.h5 results/pulse-L60/seed*.h5)" \
    --set "mixed start=$(join "${mix[@]}")" --md "$R/mixture.md" --json "$R/mixture.json" \
    --profile-at 50 --profile-png docs/results/scenes-mixture.png
fi
# tumble analyze per scene (the shipped scene's is results/analysis-L60.json)
analyses=(--analysis shipped=results/analysis-L60.json)
for s in plates-fixed fill37-l fill37-n; do
  f=("$R/$s"/s*.h5)
  [ "$s" = plates-fixed ] && [ ${#f[@]} -eq 0 ] && f=("${fixed50[@]}")
  [ ${#f[@]} -gt 0 ] || continue
  "$T" analyze "${f[@]}" --window 2:50 --json "results/analysis-scene-$s.json" \
    > "results/analysis-scene-$s.txt"
  analyses+=(--analysis "$s=results/analysis-scene-$s.json")
done
# the shipped scene in L = 420 d_S: its four realisations to 225 rotations (claims 2 and 7)
L420=(results/pulse-L420/s1.h5 results/pulse-L420/seed*.h5)
"$T" analyze "${L420[@]}" --window 10:225 --json results/analysis-scene-L420-10-225.json \
  > results/analysis-scene-L420-10-225.txt
# the 37 % scene keeping N at L = 420 d_S (issue 29, results/pulse-L420-fill37-n/): claim 4 from
# every record past rotation 20 (a running record's first 20 rotations are final), claims 2, 3
# and 7 from the records that reached 225
reach() { $PY -c 'import h5py, sys; print(int(h5py.File(sys.argv[1], "r")["series/rotations"][-1] + 0.05))' "$1"; }
l420=(--l420 "shipped=$(join "${L420[@]}")" --msd shipped=results/analysis-scene-L420-10-225.json
      --collapse shipped=results/analysis-L420-100-225.json --lengths shipped=results/analysis-lengths.json)
P=results/pulse-L420-fill37-n
early=() done225=()
for f in "$P"/s*.h5 "$P"/running/s*.h5 "$P"/to21/s*.h5; do
  r=$(reach "$f")
  [ "$r" -ge 20 ] && early+=("$f")
  [ "$r" -ge 225 ] && done225+=("$f")
done
if [ ${#early[@]} -gt 0 ] && [ -d "$R/fill37-n" ]; then
  # the initial slope's window: rotations 3-20 as for the shipped scene, ending before the
  # earliest onset of confinement among the L = 60 d_S runs (at 37 % the pulse reaches the plates
  # sooner: the plates, not the spreading, would bend the slope)
  "$T" analyze "$R"/fill37-n/s*.h5 --window 3:20 --json results/analysis-lengths-fill37-n.json > /dev/null
  wb=$($PY -c 'import json, math, sys
r = [x["t_conf_rotations"] for x in json.load(open(sys.argv[1]))["runs"]]
r = [x for x in r if isinstance(x, (int, float)) and math.isfinite(x)]
print(min([20] + [int(math.floor(x)) for x in r]))' results/analysis-lengths-fill37-n.json)
  "$T" analyze "$R"/fill37-n/s*.h5 "${early[@]}" --window "3:$wb" --json results/analysis-lengths-fill37-n.json \
    > results/analysis-lengths-fill37-n.txt
  l420+=(--lengths fill37-n=results/analysis-lengths-fill37-n.json)
fi
if [ ${#done225[@]} -gt 0 ]; then
  "$T" analyze "${done225[@]}" --window 10:225 --json results/analysis-L420-fill37-n-10-225.json \
    > results/analysis-L420-fill37-n-10-225.txt
  "$T" analyze "${done225[@]}" --window 100:225 --json results/analysis-L420-fill37-n-100-225.json \
    > results/analysis-L420-fill37-n-100-225.txt
  l420+=(--l420 "fill37-n=$(join "${done225[@]}")" --msd fill37-n=results/analysis-L420-fill37-n-10-225.json
         --collapse fill37-n=results/analysis-L420-fill37-n-100-225.json)
fi
$PY scripts/scenes_report.py --band "$R/band.json" "${analyses[@]}" --fixed "$R/fixed.json" \
  "${l420[@]}" --scenes "$(join "${names[@]}")" --md "$R/claims.md"
# docs/results.md's first section: the claims table and the band table between their markers
$PY scripts/doc_block.py docs/results.md scenes-claims "$R/claims.md"
$PY scripts/doc_block.py docs/results.md scenes-band "$R/band.md"
echo "docs/results.md: the scenes' tables rewritten"
