#!/usr/bin/env bash
# tumble bench: settles the bed once and caches it as a state file; a second call reads the cache
# and must measure the same bed (the neighbour and contact counts of deterministic runs are equal);
# a damaged cache is reported and replaced; the JSON has every field the docs name. Timings are
# not checked (benchmarks are not tests).
# usage: cli_bench.sh TUMBLE SOURCE_DIR
set -u
T=$1
SRC=$2
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export HOME=$D # the cache goes to $HOME/.cache/tumble
B=(bench "$SRC/profiles/demo.ini" --threads 1,2 --steps 200 --repeat 2 --settle 0.05)
"$T" "${B[@]}" --json "$D/a.json" >"$D/a.out" 2>"$D/a.log" || { cat "$D/a.log"; fail "first bench"; }
grep -q "cached as" "$D/a.log" || fail "no cache written: $(cat "$D/a.log")"
ls "$D"/.cache/tumble/bed-*.state.h5 >/dev/null 2>&1 || fail "no state file in the cache"
"$T" "${B[@]}" --json "$D/b.json" >"$D/b.out" 2>"$D/b.log" || { cat "$D/b.log"; fail "second bench"; }
grep -q "read from the cache" "$D/b.log" || fail "cache not read: $(cat "$D/b.log")"
/usr/bin/python3 - "$D/a.json" "$D/b.json" <<'PYEOF' || fail "bench JSON"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for j in (a, b):
    assert [r["threads"] for r in j["runs"]] == [1, 2], j["runs"]
    for r in j["runs"]:
        assert r["pss_median"] > 0 and r["pss_min"] <= r["pss_median"] <= r["pss_max"], r
        assert set(r["phase_s_per_step"]) == {"forces", "walls", "neighbours", "sort", "integration"}
        assert r["neighbours_per_grain"] > 1 and r["contacts_per_grain"] > 0.5, r
        # the list build's parts (engine/neighbor.c TB_NLIST_PART_*) cover the whole build: their
        # sum is the list's time and the sort's (the partition and the schedule, outside the
        # build, take the rest: under 10 %), the sort's parts are the sort phase
        bp, ph = r["build_parts_s_per_step"], r["phase_s_per_step"]
        assert list(bp) == ["sort", "permute", "scan", "rows", "copy", "carry", "mirror"], bp
        assert all(v >= 0 for v in bp.values()) and bp["scan"] > 0, bp
        whole = ph["neighbours"] + ph["sort"]
        assert 0.9 * whole <= sum(bp.values()) <= whole * 1.0001, (bp, ph)
        assert abs(bp["sort"] + bp["permute"] - ph["sort"]) <= 1e-3 * ph["sort"] + 1e-12, (bp, ph)
        pt = r["per_thread"]  # each thread's working time, range of x-blocks and speed
        assert len(pt) == r["threads"], pt
        if r["threads"] > 1:
            assert pt[0]["blocks"][0] == 0 and all(pt[t]["blocks"][1] == pt[t + 1]["blocks"][0]
                                                   for t in range(len(pt) - 1)), pt
            assert all(p["busy_s_per_step"] > 0 and 0.25 <= p["speed"] <= 4 for p in pt), pt
    # the memory budget: 400 bytes per grain until the pair pass's records (tb_grains xr, pq:
    # 96 bytes per grain for 6-9 % of a step, docs/performance.md) took it to 446-454, and the
    # force records (8 doubles where 6 arrays were: +16 bytes) to 462-481 on pulse-L60 (the
    # list's capacity and the threads' buffers vary with the bed and the team)
    assert 0 < j["bytes_per_grain"] <= 500, j["bytes_per_grain"]
for ra, rb in zip(a["runs"], b["runs"]):  # the same bed, the same deterministic runs
    assert ra["neighbours_per_grain"] == rb["neighbours_per_grain"], (ra, rb)
    assert ra["contacts_per_grain"] == rb["contacts_per_grain"], (ra, rb)
print("bench JSON ok; cached bed gives the same counts:", a["runs"][0]["contacts_per_grain"])
PYEOF
grep -q "per thread" "$D/a.out" || fail "no per-thread line for 2 threads"
# a damaged cache file: reported, the bed settled again and the cache rewritten
for f in "$D"/.cache/tumble/bed-*.state.h5; do head -c 1000 "$f" >"$f.cut" && mv "$f.cut" "$f"; done
"$T" "${B[@]}" >"$D/c.out" 2>"$D/c.log" || { cat "$D/c.log"; fail "bench with a damaged cache"; }
grep -q "not used" "$D/c.log" || fail "damaged cache not reported: $(cat "$D/c.log")"
grep -q "cached as" "$D/c.log" || fail "cache not rewritten"
echo "all checks passed"
