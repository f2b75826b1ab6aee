#!/usr/bin/env bash
# Every dataset of a run's output, and of its compact record, carries a unit and a description,
# and the file holds the species table (issue 31 item 6): tools/check_output.py on both; the
# checker itself fails on a copy with one description removed.
# usage: cli_output_schema.sh TUMBLE SOURCE_DIR
set -u
T=$1
SRC=$2
PY=/usr/bin/python3
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$T" run "$SRC/profiles/demo.ini" --steps 600 --threads 1 -o "$D/o.h5" \
  --set run.sample_interval=0.002 --set output.snapshot_interval=0.005 2>/dev/null || fail "run"
$PY "$SRC/tools/check_output.py" "$D/o.h5" || fail "the output misses units or descriptions"
$PY "$SRC/tools/compact_record.py" "$D/o.h5" "$D/r.h5" >/dev/null || fail "compact record"
$PY "$SRC/tools/check_output.py" "$D/r.h5" || fail "the compact record misses units or descriptions"
$PY - "$D/o.h5" <<'PYEOF' || fail "the species table"
import h5py, sys, numpy as np
f = h5py.File(sys.argv[1], "r")
sp = f["species"]
assert list(sp["code"][()]) == [0, 1]
assert np.allclose(sp["diameter"][()], [0.005, 0.01]) and np.allclose(sp["density"][()], [600, 600])
assert list(sp["count"][()]) == [int((f["snapshots/species"][()] == k).sum()) for k in (0, 1)]
print("species table: codes, diameters, densities and counts match the snapshots")
PYEOF
cp "$D/o.h5" "$D/bad.h5"
$PY -c 'import h5py,sys; f=h5py.File(sys.argv[1],"r+"); del f["series/msd"].attrs["description"]' "$D/bad.h5"
$PY "$SRC/tools/check_output.py" "$D/bad.h5" > "$D/bad.log" && fail "the checker passed a dataset without a description"
grep -q "/series/msd: no description" "$D/bad.log" || fail "the checker did not name it: $(cat "$D/bad.log")"
echo "all checks passed"
