#!/usr/bin/env bash
# The rolling part against LAMMPS (issue 32): one small grain launched rolling without slip at
# v0 along the bottom line of a still drum (contact.rolling_friction = mu_r), the same LAMMPS data
# file read by both (tumble run --from), the coefficients from tumble export (FILE.data.vars).
# Prints each code's deceleration (fitted over 10-80 % of the analytic stopping time
# t_s = v0 / (5/7 mu_r g)) against its model's 5/7 mu_r g R*/r, and their largest difference in v
# over that span. R* differs: tumble takes a wall's R* = r (the wall flat, as its Hertz wall law
# does); LAMMPS's region wall gives a concave cylinder the contact radius -2R and so
# R* = r (-2R) / (r - 2R) = r / (1 - r / 2R): 6.7 % more torque in a 2 cm drum, 0.6 % in 20 cm.
# Exit 1 if either is more than 0.2 % off its model; 77 without lmp (ctest lammps_rolling skips).
# usage: bench/lammps_rolling.sh TUMBLE [MU_R] [V0] [R]   (needs lmp: apt-get install lammps)
set -eu
T=$1
MUR=${2:-0.05}
V0=${3:-0.1}
R=${4:-0.02}
HERE=$(cd "$(dirname "$0")" && pwd)
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
command -v lmp >/dev/null || { echo "lammps_rolling: no lmp (apt-get install lammps)"; exit 77; }
cat > "$D/roll.ini" <<INI
[drum]
radius = $R
length = 0.3
rotation_rate = 0
[scene]
fill_height = 0.02
pulse_count = 0
[contact]
rolling_friction = $MUR
tangential = explicit
[run]
sample_interval = 0.002
INI
# the grain: d = 5 mm, 600 kg/m^3, resting at its static overlap m g / k on the cylinder's bottom
read -r Z W < <(/usr/bin/python3 - "$V0" "$R" <<'PY'
import math, sys
v0, R = float(sys.argv[1]), float(sys.argv[2]); r = 0.0025; m = 600 * math.pi / 6 * 0.005 ** 3
k = 400 * r / 0.004  # the corrected law's wall stiffness, k0 Reff / R0
print(-R + r - m * 9.81 / k, v0 / r)
PY
)
cat > "$D/grain.data" <<DATA
one grain rolling (bench/lammps_rolling.sh)

1 atoms
2 atom types

-0.16 0.16 xlo xhi
-$R $R ylo yhi
-$R $R zlo zhi

Atoms # sphere

1 1 0.005 600 -0.12 0 $Z

Velocities

1 $V0 0 0 0 $W 0
DATA
"$T" export "$D/grain.data" -o "$D/bed.data" --set drum.radius="$R" --set drum.length=0.3 \
  --set drum.rotation_rate=0 --set scene.fill_height=0.02 --set scene.pulse_count=0 \
  --set contact.rolling_friction="$MUR" \
  >/dev/null
DT=$(awk '$2 == "dt" {print $4}' "$D/bed.data.vars")
TS=$(/usr/bin/python3 -c "print($V0 / (5 / 7 * $MUR * 9.81))")
STEPS=$(/usr/bin/python3 -c "print(int(0.9 * $TS / $DT))")
"$T" run "$D/roll.ini" --from "$D/bed.data" --steps "$STEPS" --threads 1 -o "$D/t.h5" >/dev/null 2>&1
(cd "$D" && lmp -in "$HERE/in.roll.lmp" -var data bed.data -var series l.txt -var every 50 \
  -var steps "$STEPS" -log none -screen none)
/usr/bin/python3 - "$D/t.h5" "$D/l.txt" "$MUR" "$V0" "$TS" "$R" <<'PY'
import sys
import h5py
import numpy as np
mur, v0, ts, R = (float(a) for a in sys.argv[3:7])
r = 0.0025
f = h5py.File(sys.argv[1], "r")
m = 600 * np.pi / 6 * 0.005 ** 3
tt = f["series/time"][()]
vt = np.sqrt(2 * f["series/ke_trans"][()] / m)
l = np.loadtxt(sys.argv[2])
a = 5 / 7 * mur * 9.81
out, bad = [], 0
for name, t, v, rs in (("tumble", tt, vt, r), ("LAMMPS", l[:, 0], l[:, 1], r / (1 - r / (2 * R)))):
    w = (t > 0.1 * ts) & (t < 0.8 * ts)
    dec = -np.polyfit(t[w], v[w], 1)[0]
    out.append((t, v))
    want = a * rs / r
    print(f"{name:7s} deceleration {dec:.6f} m/s^2: {dec / want - 1:+.2e} against 5/7 mu_r g R*/r = "
          f"{want:.6f} (R*/r = {rs / r:.5f}); {dec / a - 1:+.2e} against 5/7 mu_r g")
    bad |= abs(dec / want - 1) > 2e-3
(t1, v1), (t2, v2) = out
w = (t2 > 0.1 * ts) & (t2 < 0.8 * ts)
diff = np.abs(np.interp(t2[w], t1, v1) - v2[w]).max()
print(f"largest |v_tumble - v_LAMMPS| over 10-80 % of t_s: {diff:.2e} m/s ({diff / v0:.1e} v0; "
      "the two R* conventions)")
sys.exit(1 if bad else 0)
PY
