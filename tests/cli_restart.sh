#!/usr/bin/env bash
# tumble run --restart: a run of 2N steps against N steps + restart + N steps, compared dataset by
# dataset in the output (every time series, profile and snapshot bit for bit; wait_s is a timing).
# Also: a run continued from its compact record (--record) after its output is gone equals it too;
# an existing output is not overwritten without --force; a restart into another run's output, or
# from another run's record, is refused with exit 2, the setting that differs named, and every file
# byte-identical after (issue 31: it used to cut the other output and mix the runs' rows).
# usage: cli_restart.sh TUMBLE SOURCE_DIR
set -u
T=$1
SRC=$2
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
OPTS=(--threads 2 --set run.sample_interval=0.002 --set output.snapshot_interval=0.005)
"$T" run "$SRC/profiles/demo.ini" --steps 700 -o "$D/full.h5" "${OPTS[@]}" 2>"$D/a.log" || fail "straight run"
"$T" run "$SRC/profiles/demo.ini" --steps 350 -o "$D/part.h5" "${OPTS[@]}" 2>"$D/b.log" || fail "first half"
"$T" run --restart "$D/part.ckpt" --steps 700 --threads 2 2>"$D/c.log" || { cat "$D/c.log"; fail "restart"; }
/usr/bin/python3 - "$D/full.h5" "$D/part.h5" <<'PYEOF' || fail "restarted output differs"
import h5py, sys, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
def datasets(f):
    out = {}
    f.visititems(lambda n, o: out.__setitem__(n, o) if isinstance(o, h5py.Dataset) else None)
    return out
da, db = datasets(a), datasets(b)
assert sorted(da) == sorted(db)
bad = [k for k in da if k != "series/wait_s" and not (da[k].shape == db[k].shape and
       np.array_equal(da[k][()], db[k][()], equal_nan=da[k].dtype.kind == "f"))]
assert not bad, "differ: %s" % bad
assert da["snapshots/position"].shape[0] >= 3
print("restarted output identical: %d datasets, %d samples" % (len(da), da["series/step"].shape[0]))
PYEOF
# the engine's bits: recorded, and a continued output begun by other bits says from which sample
"$T" run "$SRC/profiles/demo.ini" --steps 350 -o "$D/q.h5" "${OPTS[@]}" 2>/dev/null || fail "q run"
/usr/bin/python3 - "$D/part.h5" "$D/q.h5" <<'PYEOF' || fail "engine_bits"
import h5py, sys
a = h5py.File(sys.argv[1], "r").attrs
assert a["engine_bits"] and "bits_changed" not in a, dict(a)
with h5py.File(sys.argv[2], "r+") as f:  # as if an older binary had begun it
    f.attrs["engine_bits"] = "older bits"
PYEOF
"$T" run --restart "$D/q.ckpt" --steps 700 --threads 2 2>"$D/q.log" || fail "q restart"
grep -q "begun by other engine bits (older bits)" "$D/q.log" || fail "no note of the bits: $(cat "$D/q.log")"
/usr/bin/python3 - "$D/q.h5" "$D/part.h5" <<'PYEOF' || fail "bits_changed"
import h5py, sys
q, p = h5py.File(sys.argv[1], "r").attrs, h5py.File(sys.argv[2], "r").attrs
assert q["bits_changed"].startswith("from sample ") and "older bits -> " in q["bits_changed"], q["bits_changed"]
assert q["engine_bits"] == p["engine_bits"]
print("engine bits recorded; a continuation across them says so: %s" % q["bits_changed"])
PYEOF
# continued from its compact record after the full output is gone (another machine): the series and
# profiles equal the straight run's bit for bit
"$T" run "$SRC/profiles/demo.ini" --steps 350 -o "$D/p2.h5" "${OPTS[@]}" 2>/dev/null || fail "p2"
/usr/bin/python3 "$SRC/tools/compact_record.py" "$D/p2.h5" "$D/p2-record.h5" --command "p2 by cli_restart" \
  --note "the first 350 steps" >/dev/null || fail "record"
/usr/bin/python3 - "$D/p2-record.h5" <<'PYEOF' || fail "could not mark the record"
import h5py, sys
with h5py.File(sys.argv[1], "r+") as f:  # as a record continued once before, with its core-seconds
    f.attrs["restarts"] = 2
    f.attrs["record_core_s"] = 12.5
    f.attrs["history_record_command"] = "an earlier seeding's command"
    f.attrs["record_counts"] = [1, 2, 3]  # an array: not carried
PYEOF
rm "$D/p2.h5"
"$T" run --restart "$D/p2.ckpt" --steps 700 --threads 2 2>"$D/r0.log"
[ $? -eq 2 ] && grep -q -- "--record" "$D/r0.log" || fail "a missing output does not point to --record: $(cat "$D/r0.log")"
"$T" run --restart "$D/p2.ckpt" --record "$D/p2-record.h5" -o "$D/p3.h5" --steps 700 --threads 2 \
  2>"$D/r1.log" || { cat "$D/r1.log"; fail "restart --record"; }
/usr/bin/python3 - "$D/full.h5" "$D/p3.h5" <<'PYEOF' || fail "the run continued from its record differs"
import h5py, sys, numpy as np
a, b = h5py.File(sys.argv[1], "r"), h5py.File(sys.argv[2], "r")
bad = [f"{g}/{k}" for g in ("series", "profiles") for k in a[g] if k != "wait_s" and not
       (a[g][k].shape == b[g][k].shape and np.array_equal(a[g][k][()], b[g][k][()], equal_nan=True))]
assert not bad, "differ: %s" % bad
print("continued from the record: identical series and profiles, %d samples" % b["series/step"].shape[0])
PYEOF
# the continued output says where its first rows came from: the record's restarts + 1, its record_*
# as history_record_* (the record's own before an earlier seeding's), its creation time and path
/usr/bin/python3 - "$D/p2-record.h5" "$D/p3.h5" <<'PYEOF' || fail "the record's history is not carried"
import h5py, sys
r, b = h5py.File(sys.argv[1], "r").attrs, h5py.File(sys.argv[2], "r").attrs
assert b["restarts"] == 3, b["restarts"]
assert b["history_record_command"] == "p2 by cli_restart", b["history_record_command"]
assert b["history_record_note"] == "the first 350 steps"
assert b["history_record_core_s"] == 12.5
assert b["history_created"] == r["created"] and b["created"] != "" and b["history_of"].endswith("p2-record.h5")
assert "history_record_counts" not in b
print("the record's history carried: restarts %d, %s" % (b["restarts"], b["history_record_command"]))
PYEOF
"$T" run --restart "$D/p2.ckpt" --record "$D/none.h5" -o "$D/p4.h5" 2>/dev/null
[ $? -eq 2 ] || fail "a missing record is not refused"
# another run (another realisation: scene.seed = 3) into full.h5, or seeded from part.h5's record
"$T" run "$SRC/profiles/demo.ini" --steps 350 -o "$D/other.h5" "${OPTS[@]}" --set scene.seed=3 \
  2>/dev/null || fail "the other run"
sum_before=$(cd "$D" && md5sum full.h5 full.ckpt other.h5 other.ckpt part.h5)
"$T" run --restart "$D/other.ckpt" -o "$D/full.h5" --steps 700 --threads 2 2>"$D/o1.log"
rc=$?
[ $rc -eq 2 ] || fail "a restart into another run's output: exit $rc, expected 2"
grep -q "another run's.*seed = 0.*seed = 3" "$D/o1.log" || fail "no named difference: $(cat "$D/o1.log")"
"$T" run --restart "$D/other.ckpt" --record "$D/part.h5" -o "$D/o2.h5" --steps 700 --threads 2 \
  2>"$D/o2.log"
rc=$?
[ $rc -eq 2 ] && [ ! -e "$D/o2.h5" ] || fail "a restart from another run's record: exit $rc, $(ls "$D")"
[ "$(cd "$D" && md5sum full.h5 full.ckpt other.h5 other.ckpt part.h5)" = "$sum_before" ] ||
  fail "a refused restart changed a file"
echo "another run's output and record refused, files unchanged"
# refuse to overwrite
"$T" run "$SRC/profiles/demo.ini" --steps 10 -o "$D/full.h5" --threads 2 2>"$D/d.log"
rc=$?
[ $rc -eq 2 ] || fail "overwrite without --force: exit $rc, expected 2"
grep -q "refusing to overwrite" "$D/d.log" || fail "no clear message: $(cat "$D/d.log")"
"$T" run "$SRC/profiles/demo.ini" --steps 10 -o "$D/full.h5" --threads 2 --force 2>/dev/null || fail "--force"
echo "all checks passed"
