/* A bed: the grains of one instant (species, diameter, position, velocity, angular velocity) in id
 * order, independent of any simulation. It is how a run starts from a state other than the
 * profile's grid (`tumble run PROFILE --from BED`) and how any snapshot leaves tumble for a peer
 * code (`tumble export`, a LAMMPS data file of atom_style sphere). Read from:
 *   - a tumble state or checkpoint (HDF5, format "tumble-state"),
 *   - a tumble output file (HDF5, /snapshots: snapshot K, default the last),
 *   - a LAMMPS data file (atom_style sphere: "Atoms # sphere" and "Velocities"; type 1 = small,
 *     type 2 = large, as tumble writes it). */
#ifndef TUMBLE_BED_H
#define TUMBLE_BED_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "tumble/sys/error.h"
#include "tumble/model/params.h"
#include "tumble/engine/sim.h"
#include "tumble/io/checkpoint.h"

typedef struct tb_bed {
  size_t n;
  uint8_t *species;          /* TB_SMALL or TB_LARGE */
  double *diam;              /* m */
  double *density;           /* kg/m^3 (from the file, or the profile's) */
  double *pos, *vel, *omega; /* n x 3 each: m, m/s, rad/s */
  double time;               /* s, the instant of the bed (0 if the file has none) */
  char kind[32];             /* "state", "output", "lammps" or "simulation" */
} tb_bed;

int tb_bed_alloc(tb_bed *b, size_t n, tb_err *err);
void tb_bed_free(tb_bed *b);
/* The grains of a simulation, in id order. */
int tb_bed_from_sim(tb_bed *b, const tb_sim *s, tb_err *err);
/* The grains of a state file read by tb_checkpoint_load, in id order (kind "state", its t = step dt). */
int tb_bed_from_state(tb_bed *b, const tb_checkpoint *st, tb_err *err);
/* Read a bed from path (kind detected from the file: HDF5 state, HDF5 output, or LAMMPS text).
 * snapshot: row of /snapshots of an output file, -1 for the last; ignored for other kinds. A state
 * is read once, by tb_checkpoint_load, with all its checks. */
int tb_bed_read(tb_bed *b, const char *path, long snapshot, tb_err *err);
/* The profile a tumble HDF5 file (state or output) was made with (-1 if it holds none). */
int tb_bed_read_profile(const char *path, tb_profile *prof, tb_err *err);
/* LAMMPS data file of the bed (atom_style sphere; ids from 1 in bed order) and, in path.vars, the
 * contact model of s as LAMMPS variables (bench/in.drum.lmp reads them). */
int tb_bed_write_lammps(const tb_bed *b, const tb_sim *s, const char *path, tb_err *err);
/* Set up s for profile p with the grains of b (time 0, x0 = the bed's positions): every grain's
 * diameter and density must be its species' in p (grains of one species are identical in this
 * version). Then tb_sim_start. */
int tb_sim_init_bed(tb_sim *s, const tb_params *p, const tb_bed *b, tb_err *err);

#endif
