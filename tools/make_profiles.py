#!/usr/bin/python3
"""Writes profiles/*.ini for the paper's scenes (Taberlet & Richard, PRE) from one template, so
that every profile explains every key it sets. Run from the repository root."""

TEMPLATE = """; {title}
; {why}
; Units are SI. Every key below can be overridden with --set section.key=value.

[drum]
radius = 0.1              ; m, 20 d_S (paper)
length = {length}{lpad}; m, {ld} d_S: distance between the flat end plates at x = +-L/2
rotation_rate = 0.5       ; rev/s about the x axis (the end plates turn with the drum)
gravity = 9.81            ; m/s^2 along -z

[grains]
d_small = 0.005           ; m, d_S
d_large = 0.010           ; m, d_L = 2 d_S
density = 600             ; kg/m^3 for both species (paper: 0.6 g/cm^3)

[scene]
kind = {kind}{kpad}; pulse: small grains in a central slab, large elsewhere; mono: one species
{scene_extra}fill_height = 0.08          ; m above the drum bottom: 16 rows of small grains (440 per layer),
                            ; 8 rows of large ones (102 per layer): 37 % of the drum's section as
                            ; a grid, which compacts to 27-30 % (pulse-L60 27.4 %, pulse-L420 28.4 %)
jitter = 0                  ; cubic grid exactly as in the paper (jitter > 0 widens it: another scene)
seed = 0                    ; realisation: 0 = the grid at rest (the paper's); k >= 1 = the same grid,
                            ; counts and pulse, each grain given a random velocity drawn from k
agitation = 0.01            ; m/s, rms of each velocity component of a realisation (seed >= 1)

[contact]
stiffness_law = corrected   ; k = k0 Reff/R0 keeps e constant (SPEC §2); "printed" = k0 R0/Reff
k0 = 400                    ; N/m (paper)
r0 = 0.004                  ; m, R_0 (paper)
restitution = 0.9           ; normal restitution; gamma_n per pair from it (paper varied 0.4-0.9)
mu = 0.3                    ; Coulomb friction (paper)
gamma_t = 6                 ; kg/s, tangential regularisation (paper); too stiff for an explicit step
tangential = explicit       ; the paper's law as printed: closest to the converged law at this dt
                            ; (docs/accuracy.md); chatters near sticking, bounded by mu F_n.
                            ; implicit | limited are stable but let sticking contacts creep
coordination = 6            ; Z of implicit | limited: stable for ~6 sticking contacts per grain
damping = linear            ; gamma_n by SPEC §2's formula (rebound 0.902 with the F_n >= 0 clamp)

[time]
steps_per_contact = 30      ; dt = shortest contact time of the pairs present / 30 (paper):
                            ; 4.15e-5 s with small grains, 8.3e-5 s with large ones only
rotations = {rotations}{rpad}; default run length ({rot_why})

[neighbor]
skin = 0.001                ; m, Verlet skin: the list is rebuilt when a grain moved skin/2
max_neighbors = 48          ; capacity guard per grain (half list); a dense small-grain bed needs ~7

[run]
sample_interval = 0.1       ; rotations between samples of the time series
progress_interval = 30      ; s of wall clock between progress lines when not on a terminal
max_overlap = 0.20          ; stop if an overlap exceeds 20 % of the pair's mean diameter. The
                            ; paper's soft springs (k0 = 400 N/m) let a large grain that lands on a
                            ; small one at the wall reach ~10 % (measured 9.7-10 % within 3
                            ; rotations), so the default 10 % would stop a long run on physics
"""

PULSE = """pulse_length = 0.125       ; m, l = 25 d_S: the pulse occupies |x| < l/2 (25 layers of small grains)
pulse_count = 10300         ; N small grains (paper), 412 per layer, rows filled from the bottom
"""


def pad(s, width):
    return " " * max(1, width - len(s))


def write(name, title, why, length, kind, rotations, rot_why, extra):
    ld = round(length / 0.005)
    text = TEMPLATE.format(title=title, why=why, length=length, lpad=pad(str(length), 18), ld=ld,
                           kind=kind, kpad=pad(kind, 20), scene_extra=extra,
                           rotations=rotations, rpad=pad(str(rotations), 18), rot_why=rot_why)
    open(f"profiles/{name}.ini", "w").write(text)


for L, fig, rot, rw, n in [
    (60, "Fig. 5-8: the short drum; the end plates confine the pulse after ~100 rotations", 300,
     "steady state by ~150 rotations (Fig. 7)", "11 932"),
    (120, "Fig. 1: the illustration (snapshots after 0, 30 and 100 rotations)", 100,
     "the last snapshot of Fig. 1", "14 992"),
    (150, "Fig. 6: the middle drum of the L-collapse", 300, "a few hundred rotations", "16 624"),
    (280, "Fig. 9: projection of the small grains after 75 rotations, before confinement", 75,
     "Fig. 9 is at 75 rotations", "23 152"),
    (420, "Fig. 3-6: the long drum, unconfined for 200 rotations", 300,
     "a few hundred rotations", "30 292"),
]:
    write(f"pulse-L{L}", f"Pulse of 10 300 small grains in a drum of length L = {L} d_S ({n} grains).",
          f"Taberlet & Richard, {fig}.", round(L * 0.005, 4), "pulse", rot, rw, PULSE)

for sp, n in (("small", "26 400"), ("large", "3 060")):
    write(f"self-{sp}-L60", f"Self-diffusion of {sp} grains: a monodisperse drum, L = 60 d_S ({n} grains).",
          "Taberlet & Richard, Fig. 8; the tracked set is the grains that start within 10 d_S of x = 0.",
          0.3, "mono", 300, "as the pulse run it is compared with",
          f"species = {sp}{pad(sp, 18)}; the one species of this mono scene\n"
          "track_halfwidth = 0.05      ; m, 10 d_S: grains with |x0| < this are tracked (paper)\n")

# A workstation user's big drum (issue 20): R = 60 d_S, L = 240 d_S, filled to the same fraction
# of its radius (0.24 m of grid), a pulse of 120 d_S filled to that height: 556 920 grains
# (496 080 small, 60 840 large). For benchmarks of beds larger than the cache, not the paper.
BIG = """pulse_length = 0.6         ; m, 120 d_S: the pulse occupies |x| < l/2
pulse_count = 0             ; 0: every site of the pulse's layers below fill_height (4 134 per layer)
"""
write("big-drum", "A big drum for benchmarks: R = 60 d_S, L = 240 d_S, 556 920 grains (issue 20).",
      "Beds larger than the cache against LAMMPS (bench/lammps_compare.sh); not one of the paper's scenes.",
      1.2, "pulse", 10, "a benchmark, not a study", BIG)
p = "profiles/big-drum.ini"
s = open(p).read()
s = s.replace("radius = 0.1              ; m, 20 d_S (paper)",
              "radius = 0.3              ; m, 60 d_S (3x the paper's)")
s = s.replace("fill_height = 0.08          ; m above the drum bottom: 16 rows of small grains (440 per layer),\n"
              "                            ; 8 rows of large ones (102 per layer); about 37 % filling once compacted",
              "fill_height = 0.24          ; m above the drum bottom: 48 rows of small grains, 24 of large\n"
              "                            ; ones (the paper's fill fraction of the radius)")
open(p, "w").write(s)
