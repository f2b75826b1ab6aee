#!/usr/bin/env bash
# Damaged, foreign and other-version checkpoints are refused with a message (exit 2), never read
# as garbage (docs/robustness.md):
#  1. truncated; not HDF5; a foreign HDF5 file; a tumble output given as a checkpoint;
#  2. another format version (99): the message names it and the versions this tumble reads;
#  3. a stored profile that no longer validates (a value out of range; a key this tumble does not
#     know; keys that conflict): the message names the key and says the profile does not validate;
#  4. one value changed in a grain array: the checksum (format 2) refuses it;
#  5. format 1 files (no checksum, as in results/) with impossible values: a duplicated id, an
#     unknown species, a NaN position, a centre outside the drum: each named;
#  6. 24 single-byte flips at spread offsets: each restart either refuses (exit 2) or, when the
#     byte did not matter (padding, free space), continues to exactly the state of the undamaged
#     restart; never a crash, never a different state;
#  7. a read that never returns (injected) is stopped by the read watchdog, and so is the file on
#     which libhdf5 1.10 loops forever (found by fuzz_bed);
#  8. a checkpoint of the tangential spring (format 3, group history): it continues; a changed
#     spring displacement is refused by the history's checksum, a missing history group by name.
# usage: cli_checkpoint.sh TUMBLE SOURCE_DIR
set -u
T=$(realpath "$1")
SRC=$(realpath "$2")
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export OMP_WAIT_POLICY=passive
P="$SRC/profiles/demo.ini"
py() { /usr/bin/python3 -c "$@"; }
cd "$D" || exit 1
"$T" run "$P" --steps 200 --threads 1 -o a.h5 > base.log 2>&1 || { tail -3 base.log; fail "base run"; }
# the undamaged restart, the reference of case 6
mkdir ref && cp a.h5 a.ckpt ref/ && (cd ref && "$T" run --restart a.ckpt --steps 300 --threads 1 > log 2>&1) ||
  fail "undamaged restart: $(tail -2 ref/log)"
# refused: run a restart of case directory $1 and want exit 2 and the pattern $2 in the message
refused() {
  (cd "$1" && "$T" run --restart a.ckpt --steps 300 --threads 1 > log 2>&1)
  local rc=$?
  [ $rc -eq 2 ] || fail "$1: exit $rc, want 2: $(grep -v '^WARN' "$1/log" | tail -2)"
  grep -q -- "$2" "$1/log" || fail "$1: message lacks '$2': $(grep 'tumble run' "$1/log" | tail -3)"
  echo "$1: refused: $(grep -v '^WARN' "$1/log" | tail -3 | cut -c1-220 | tr '\n' ' ')"
}
case_dir() { mkdir "$1" && cp a.h5 a.ckpt "$1/"; }
# 1.
case_dir trunc && head -c $(( $(stat -c %s a.ckpt) / 2 )) a.ckpt > trunc/a.ckpt && refused trunc "a.ckpt"
case_dir text && echo "not a checkpoint" > text/a.ckpt && refused text "cannot open"
case_dir foreign && py "import h5py; h5py.File('foreign/a.ckpt', 'w')['x'] = [1, 2]" && refused foreign "not a tumble state"
case_dir output && cp a.h5 output/a.ckpt && refused output "not a tumble state"
# 2.
case_dir version && py "
import h5py; f = h5py.File('version/a.ckpt', 'r+'); f.attrs['format_version'] = 99" &&
  refused version "format version 99 .*reads versions 1 to 3"
# 3.
edit_profile() { # dir, python expression on the profile text p
  py "
import h5py, numpy as np, re
f = h5py.File('$1/a.ckpt', 'r+')
p = f.attrs['profile']; p = p.decode() if isinstance(p, bytes) else p
p = $2
f.attrs['profile'] = p
"
}
case_dir range && edit_profile range "re.sub(r'\nmu = \S+', '\nmu = -1', p)" &&
  refused range "contact.mu.*does not validate\|mu.*out of range"
grep -q "does not validate" range/log || fail "range: no 'does not validate' line"
case_dir newkey && edit_profile newkey "p.replace('[contact]', '[contact]\nnormal_law = hertz', 1)" &&
  refused newkey "normal_law"
grep -q "does not validate" newkey/log || fail "newkey: no 'does not validate' line"
case_dir cross && edit_profile cross "re.sub(r'\nd_large = \S+', '\nd_large = 0.004', p)" &&
  refused cross "d_large"
# 4.
case_dir value && py "
import h5py; f = h5py.File('value/a.ckpt', 'r+'); v = f['grains/vx']; a = v[:]; a[7] += 1e-3; v[...] = a" &&
  refused value "checksum does not match"
# 5. format 1: no checksum
v1() { # dir, python statements on the grains group g
  case_dir "$1" && py "
import h5py, numpy as np, re
f = h5py.File('$1/a.ckpt', 'r+')
f.attrs['format_version'] = np.int32(1); del f.attrs['checksum']
g = f['grains']
$2
"
}
v1 v1ok "pass" && (cd v1ok && "$T" run --restart a.ckpt --steps 300 --threads 1 > log 2>&1) ||
  fail "a format 1 checkpoint is no longer read: $(tail -2 v1ok/log)"
v1 dupid "a = g['id'][:]; a[5] = a[6]; g['id'][...] = a" && refused dupid "an id that another grain has too"
v1 species "a = g['species'][:]; a[3] = 7; g['species'][...] = a" && refused species "unknown species"
v1 nan "a = g['x'][:]; a[9] = np.nan; g['x'][...] = a" && refused nan "non-finite x"
v1 outside "a = g['z'][:]; a[11] = -0.5; g['z'][...] = a" && refused outside "outside"
# 6. byte flips
n=$(stat -c %s a.ckpt)
ok=0; ref=0
for k in $(seq 1 24); do
  off=$(( (k * 7919 * 131 + k * k * 104729) % n ))
  d=flip$k; case_dir $d
  py "
f = open('$d/a.ckpt', 'r+b'); f.seek($off); b = f.read(1); f.seek($off); f.write(bytes([b[0] ^ 0x5a]))"
  (cd $d && "$T" run --restart a.ckpt --steps 300 --threads 1 > log 2>&1)
  rc=$?
  if [ $rc -eq 2 ]; then ref=$((ref + 1)); continue; fi
  [ $rc -eq 0 ] || fail "flip at byte $off: exit $rc: $(tail -3 $d/log)"
  py "
import h5py, numpy as np, sys
a = h5py.File('ref/a.ckpt', 'r')['grains']; b = h5py.File('$d/a.ckpt', 'r')['grains']
bad = [k for k in a if not np.array_equal(a[k][:], b[k][:], equal_nan=True)]
sys.exit('differs in ' + ', '.join(bad) if bad else 0)
" || fail "flip at byte $off was read and gave another state"
  ok=$((ok + 1))
done
echo "byte flips: $ref refused, $ok harmless (continued to the undamaged restart's state exactly)"
[ $ref -gt 0 ] || fail "no byte flip was refused"
# 7. a read that never returns (injected: TUMBLE_FAULT_READ_HANG) is stopped by the watchdog, and so
#    is the damaged file on which libhdf5 1.10.8 loops forever (tests/fuzz/known)
case_dir hang && start=$(date +%s)
(cd hang && TUMBLE_FAULT_READ_HANG=1 TUMBLE_READ_LIMIT_S=2 timeout 60 "$T" run --restart a.ckpt --threads 1 > log 2>&1)
rc=$?; took=$(( $(date +%s) - start ))
[ $rc -eq 2 ] && grep -q "took more than 2 s" hang/log || fail "hang: exit $rc after $took s: $(tail -2 hang/log)"
echo "hang: stopped by the watchdog after $took s"
case_dir known && cp "$SRC/tests/fuzz/known/hdf5-vlen-hang.h5" known/a.ckpt || fail "known: the file is missing"
start=$(date +%s)
(cd known && TUMBLE_READ_LIMIT_S=3 timeout 60 "$T" run --restart a.ckpt --steps 300 --threads 1 > log 2>&1)
rc=$?; took=$(( $(date +%s) - start ))
[ $rc -eq 2 ] && [ $took -lt 30 ] || fail "known: exit $rc after $took s: $(tail -2 known/log)"
echo "known libhdf5 hang file: exit $rc after $took s ($(grep -v '^WARN' known/log | tail -1 | cut -c1-100))"
# 8. contact history
mkdir hist && (cd hist && "$T" run "$P" --steps 200 --threads 1 -o a.h5 --set contact.normal=hertz \
  --set contact.tangential=spring > log 2>&1) || fail "history base run: $(tail -2 hist/log)"
py "
import h5py; h = h5py.File('hist/a.ckpt', 'r')['history']
assert h.attrs['pairs'] > 100 and h['pair_xi'].shape[0] == 3 * h.attrs['pairs'], 'history group'
print('history group:', h.attrs['pairs'], 'contacts with a spring')" || fail "no history group"
hist_case() { mkdir "$1" && cp hist/a.h5 hist/a.ckpt "$1/"; }
hist_case histok && (cd histok && "$T" run --restart a.ckpt --steps 300 --threads 1 > log 2>&1) ||
  fail "history checkpoint does not continue: $(tail -2 histok/log)"
hist_case histval && py "
import h5py; import numpy as np; d = h5py.File('histval/a.ckpt', 'r+')['history/pair_xi']; a = d[:]; a[np.argmax(abs(a))] *= 1.5; d[...] = a" &&
  refused histval "contact history has its checksum does not match"
hist_case histgone && py "
import h5py; f = h5py.File('histgone/a.ckpt', 'r+'); del f['history']" &&
  refused histgone "holds no contact history"
echo "cli_checkpoint: damaged, foreign and other-version checkpoints refused"
