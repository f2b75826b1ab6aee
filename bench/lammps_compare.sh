#!/bin/sh
# Peer comparison in one run: the same settled drum in LAMMPS (Debian package lammps, GRANULAR:
# pair_style granular hooke + damping velocity + tangential linear_nohistory, fix wall/gran/region
# on a rotating region cylinder; same grains, dt and skin) on 1 and 2 MPI ranks, and tumble on 1 and
# 2 threads; prints both throughputs (particle-steps/s, medians of REPEAT runs) and the ratio.
# Where the models differ is written in bench/in.drum-model.lmp (one wall fix per species group;
# the tangential dashpot is explicit in both, tumble's default).
# With HM=1 both run Hertz-Mindlin instead (tumble: --set contact.normal=hertz
# --set contact.tangential=spring; LAMMPS: bench/in.drum-hm.lmp, hertz/material + mindlin).
# SETTLE=R settles the bed R rotations instead of tumble bench's 1 (a big drum: R = 0.05 is a
# dense bed still collapsing from the grid, the same for both codes; say so beside its numbers).
# usage: [HM=1] [SETTLE=R] bench/lammps_compare.sh [TUMBLE] [PROFILE] [STEPS] [REPEAT]
#   e.g. bench/lammps_compare.sh build-perf/tumble profiles/pulse-L60.ini 2000 5
set -eu
here=$(cd "$(dirname "$0")" && pwd)
TUMBLE=${1:-build-perf/tumble}
PROFILE=${2:-profiles/pulse-L60.ini}
STEPS=${3:-2000}
REPEAT=${4:-5}
HM=${HM:-0}
SETTLE_OPT=""; [ -n "${SETTLE:-}" ] && SETTLE_OPT="--settle $SETTLE"
LAW=""; LMPIN="$here/in.drum.lmp"
if [ "$HM" = 1 ]; then
  LAW="--set contact.normal=hertz --set contact.tangential=spring"; LMPIN="$here/in.drum-hm.lmp"
fi
LMP=$(command -v lmp || command -v lmp_mpi || command -v lmp_serial)
work=${TMPDIR:-/tmp}/tumble-lammps.$$
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT
echo "# machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) CPUs; $(uptime | sed 's/.*load/load/')"
echo "# LAMMPS: $("$LMP" -h | grep -m1 'Large-scale' | sed 's/.*Simulator - //'), $LMP; tumble: $TUMBLE"
# 1. the settled bed (tumble settles it, or reads its cache) written for LAMMPS
echo "# law: $([ "$HM" = 1 ] && echo "Hertz-Mindlin ($LAW; LAMMPS $LMPIN)" || echo "the paper's (LAMMPS $LMPIN)")"
# shellcheck disable=SC2086
"$TUMBLE" bench "$PROFILE" $LAW $SETTLE_OPT --threads 1 --steps 10 --repeat 1 --write-lammps "$work/bed.data" \
  > /dev/null 2> "$work/tumble.err"
# 2. interleaved, so that both codes see the same load on a shared machine: per repeat, tumble on
#    np threads then LAMMPS on np ranks (processor grid cut along the drum axis: 2x1x1 is the fast one)
ROOT=""; [ "$(id -u)" = 0 ] && ROOT="--allow-run-as-root"
for r in $(seq "$REPEAT"); do
  for np in 1 2; do
    # shellcheck disable=SC2086
    "$TUMBLE" bench "$PROFILE" $LAW $SETTLE_OPT --threads "$np" --steps "$STEPS" --repeat 1 --bind cores \
      --json "$work/tumble.$np.$r.json" > "$work/tumble.$np.$r.txt" 2>> "$work/tumble.err"
    mpirun $ROOT --oversubscribe -np "$np" --bind-to core "$LMP" -in "$LMPIN" -var here "$here" \
      -var data "$work/bed.data" -var px "$np" -var warm 100 -var steps "$STEPS" \
      -log "$work/lmp.$np.$r.log" -screen none > /dev/null
    grep 'Loop time' "$work/lmp.$np.$r.log" | tail -1 >> "$work/lmp.$np.txt"
  done
done
cat "$work/tumble.1.1.txt" "$work/tumble.2.1.txt" | grep -v '^# Mps'
# 3. table: medians, ratio per core (1 thread vs 1 rank, 2 threads vs 2 ranks)
python3 - "$work" "$REPEAT" <<'PY'
import json, re, statistics, sys
work, rep = sys.argv[1], int(sys.argv[2])
tum = {}
for np in (1, 2):
    runs = [json.load(open(f"{work}/tumble.{np}.{r}.json")) for r in range(1, rep + 1)]
    v = sorted(x["runs"][0]["pss_median"] for x in runs)
    tum[np] = {"pss_median": statistics.median(v), "pss_min": v[0], "pss_max": v[-1],
               "pinning": runs[0]["runs"][0]["pinning"]}
    t = runs[0]
tum[2]["efficiency"] = tum[2]["pss_median"] / (2 * tum[1]["pss_median"])
print(f"# scene: {t['profile']}, {t['grains']} grains, {t['steps']} steps, dt {t['dt']:.4g} s, "
      f"skin {t['skin']} m; medians of {rep} runs (min-max in brackets)")
print(f"{'cores':>5} {'LAMMPS Mps/s':>22} {'tumble Mps/s':>22} {'ratio':>6} {'LAMMPS/core':>11} "
      f"{'tumble/core':>11}")
for np in (1, 2):
    v = []
    for line in open(f"{work}/lmp.{np}.txt"):
        m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", line)
        v.append(int(m.group(3)) * int(m.group(4)) / float(m.group(1)))
    lm, tu = statistics.median(v), tum[np]["pss_median"]
    print(f"{np:>5} {lm/1e6:8.3f} [{min(v)/1e6:.2f}-{max(v)/1e6:.2f}] "
          f"{tu/1e6:8.3f} [{tum[np]['pss_min']/1e6:.2f}-{tum[np]['pss_max']/1e6:.2f}] "
          f"{tu/lm:6.2f} {lm/np/1e6:11.3f} {tu/np/1e6:11.3f}")
print(f"# tumble 2-thread efficiency {100*tum[2]['efficiency']:.1f} %, {t['bytes_per_grain']:.0f} bytes/grain; "
      f"pinning: {tum[2]['pinning']}")
PY
