#!/bin/sh
# Speed of each contact law on the settled pulse-L60 bed, and the paper's law before and after a
# change, in one sitting, interleaved (a shared machine's load then falls on both alike):
#  1. the paper's law: BEFORE's and AFTER's tumble bench, alternating, REPEAT rounds;
#  2. AFTER with each law (paper, spring, hertz, hertz+spring) on 1 and 2 threads.
# Prints medians (particle-steps/s) and writes JSON (laws: {"LAW": {"1": pss, "2": pss}}, for
# scripts/laws_report.py --speed). Each law settles its own bed once (cached in ~/.cache/tumble).
# usage: bench/laws_bench.sh BEFORE_TUMBLE AFTER_TUMBLE [PROFILE] [STEPS] [REPEAT] [JSON]
set -eu
BEFORE=$1
AFTER=$2
PROFILE=${3:-profiles/pulse-L60.ini}
STEPS=${4:-2000}
REPEAT=${5:-3}
JSON=${6:-laws-bench.json}
work=${TMPDIR:-/tmp}/tumble-laws.$$
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT
echo "# machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) CPUs; $(uptime | sed 's/.*load/load/')"
echo "# before: $BEFORE; after: $AFTER; $PROFILE, $STEPS steps, $REPEAT rounds, pinned (--bind cores)"
for r in $(seq "$REPEAT"); do
  for who in before after; do
    bin=$BEFORE; [ $who = after ] && bin=$AFTER
    "$bin" bench "$PROFILE" --threads 1,2 --steps "$STEPS" --repeat 1 --bind cores \
      --json "$work/paper-$who-$r.json" > "$work/paper-$who-$r.txt" 2>&1
  done
  for law in spring hertz hertzspring; do
    case $law in
      spring) sets="--set contact.tangential=spring" ;;
      hertz) sets="--set contact.normal=hertz" ;;
      hertzspring) sets="--set contact.normal=hertz --set contact.tangential=spring" ;;
    esac
    # shellcheck disable=SC2086
    "$AFTER" bench "$PROFILE" $sets --threads 1,2 --steps "$STEPS" --repeat 1 --bind cores \
      --json "$work/$law-after-$r.json" > "$work/$law-after-$r.txt" 2>&1
  done
done
grep -E '^(machine|topology|pinning|waiting)' "$work/paper-after-1.txt" | head -4 || true
/usr/bin/python3 - "$work" "$REPEAT" "$JSON" <<'PY'
import json, statistics, sys
work, rep, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def med(tag):
    v = {1: [], 2: []}
    for r in range(1, rep + 1):
        for run in json.load(open(f"{work}/{tag}-{r}.json"))["runs"]:
            v[run["threads"]].append(run["pss_median"])
    return {t: (statistics.median(x), min(x), max(x)) for t, x in v.items()}
rows = {"paper (before)": med("paper-before"), "paper": med("paper-after"),
        "spring": med("spring-after"), "hertz": med("hertz-after"),
        "hertz+spring": med("hertzspring-after")}
print(f"| law | 1 thread, M particle-steps/s | 2 threads | 2-thread efficiency |")
print("|---|---|---|---|")
for k, v in rows.items():
    print(f"| {k} | {v[1][0]/1e6:.2f} [{v[1][1]/1e6:.2f}-{v[1][2]/1e6:.2f}] | "
          f"{v[2][0]/1e6:.2f} [{v[2][1]/1e6:.2f}-{v[2][2]/1e6:.2f}] | {100*v[2][0]/(2*v[1][0]):.0f} % |")
b, a = rows["paper (before)"], rows["paper"]
print(f"# paper's law after / before: 1 thread {a[1][0]/b[1][0]:.3f}, 2 threads {a[2][0]/b[2][0]:.3f} "
      f"(medians of {rep} interleaved rounds)")
names = {"paper": "paper", "spring": "spring", "hertz": "hertz", "hertz+spring": "hertz+spring"}
json.dump({names[k]: {"1": v[1][0], "2": v[2][0]} for k, v in rows.items() if k in names},
          open(out, "w"), indent=1)
PY
