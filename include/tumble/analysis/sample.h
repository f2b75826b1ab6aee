/* In-situ measurements of SPEC §3 from one snapshot: concentration profiles of each species in
 * slices of width d_small along x, <x> and <x^2> = (1/N) sum (x_i - x_i0)^2 of the tracked grains
 * per species, the free surface (from the bed's centre of mass, see sample.c), the small grains'
 * depth below it (radial segregation), the filling and packing fractions, the dynamic angle
 * (tb_bedstate_measure) and the kinetic energy. Everything per grain is kept by permanent id, since the
 * integrator re-sorts the grains. */
#ifndef TUMBLE_ANALYSIS_SAMPLE_H
#define TUMBLE_ANALYSIS_SAMPLE_H

#include <stddef.h>
#include <stdint.h>

#include "tumble/sys/error.h"
#include "tumble/engine/grains.h"
#include "tumble/io/output.h"
#include "tumble/io/schema.h"
#include "tumble/engine/sim.h"
#include "tumble/analysis/flow.h"
#include "tumble/analysis/snapring.h"

typedef struct tb_sampler {
  size_t n;
  tb_drum drum;  /* the walls (engine/drum.h) */
  double period; /* s per rotation */
  int nslices;
  double *edges; /* nslices + 1, m: slice k is [edges[k], edges[k+1]) */
  /* constant per id */
  uint8_t *species;
  double *rad, *inv_mass, *inv_inertia, *x0, *y0, *z0;
  uint8_t *tracked; /* counted in <x>, <x^2> */
  size_t ntracked[TB_NSPECIES];
  double grain_volume; /* m^3, all grains */
  double d_small;      /* m, slice width and the camera layers' unit */
  int shadow_nx, shadow_nt; /* cells of the shadow grid along x and across the chord */
  int band_bin;             /* slices per axial bin of the mixing index and the bands */
  /* the last snapshot in id order */
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
  tb_grains view; /* points into the arrays above, for tb_bedstate_measure */
} tb_sampler;

typedef struct tb_sample {
  long step;
  double time, rotations;      /* s, drum rotations */
  double ke_trans, ke_rot;     /* J */
  double angle_deg;            /* free-surface angle (bedstate.c) */
  double omega_orbit;          /* rad/s, grains' mean orbital angular velocity about the axis */
  double com[3];               /* m, bed centre of mass */
  double surface_dist;         /* m, distance from the axis to the free surface line */
  double fill_area;            /* bed segment area / drum cross-section */
  double volume_fraction;      /* grain volume / drum volume */
  double packing_fraction;     /* grain volume / bed segment volume */
  double depth[TB_NSPECIES];   /* m, mean depth below the free surface per species */
  double segregation;          /* depth of small grains / depth of all grains (1 = mixed) */
  double segregation_core;     /* mean distance of small grains from the bed's centre of mass in
                                * (y, z) / that of large grains: 1 mixed, below 1 a core of small
                                * grains (which the depth index misses when large grains lie both
                                * on the surface and at the wall) */
  double segregation_mixed;    /* the same over the slices that hold both species (each at least
                                * 10 % of the slice's grains): the radial segregation where small
                                * and large grains meet, not diluted by a pure slab */
  double mixing_axial;         /* Lacey's index along the axis (analysis/mixing.h) */
  double bands;                /* small-rich axial bands (a count; NaN: one species) */
  double band_wavelength;      /* m, drum length / bands */
  double flow_thickness;       /* m, the flowing layer's thickness (analysis/flow.h) */
  double surface_velocity;     /* m/s, the top layer's mean streamwise velocity (< 0: flowing) */
  double flow_profile[TB_FLOW_PROFILE_BINS]; /* m/s, mean streamwise velocity in depth bins of
                                              * d_S / 2 from the surface chord (NaN: empty) */
  double mean_dx[TB_NSPECIES]; /* m, <x - x0> over the tracked grains */
  double msd[TB_NSPECIES];     /* m^2, <(x - x0)^2> over the tracked grains */
  long inside;                 /* grains whose centre is inside the drum */
  double max_overlap;          /* overlap / mean pair diameter */
  long contacts, builds;
  double wait_s;               /* s, integrator waits for a free buffer so far */
  long tracked[TB_NSPECIES];   /* tracked grains per species */
  int32_t *count[TB_NSPECIES]; /* nslices each, grains per slice */
  /* what a camera outside the drum sees, per slice (tb_sample_alloc owns these):
   *   surface: grains in the free surface's top layer, centre less than r_i + d_S/2 below the
   *            surface chord (the chord of sample.c);
   *   wall:    grains of the bed (centre below the chord) whose surface is within d_S/2 of the
   *            cylinder, seen through a transparent wall;
   *   shadow:  the fraction of the bed's projection perpendicular to the free surface (x along the
   *            axis, the chord's direction across) that small grains cover: Khan et al.'s
   *            back-lit projection of opaque small grains; cells of d_S/4 */
  int32_t *surface[TB_NSPECIES], *wall[TB_NSPECIES];
  double *shadow;
  uint8_t *grid; /* scratch for the shadow: 2 bits per cell */
  double *dsum[TB_NSPECIES]; /* scratch: depth sums per slice */
  double *fdep, *fvt, *fbins; /* scratch: each grain's depth and streamwise velocity, the bins */
  int nflow;                  /* depth bins of d_S / 2 across the drum */
} tb_sample;

/* The sample's fields as the output writes them and analyze reads them (io/schema.h): the one
 * declaration of /series/NAME and /profiles/NAME (docs/output.md lists them). A new measurement
 * is a member of tb_sample above, a row of this table (sample.c) and its computation in
 * tb_sampler_measure. */
extern const tb_schema tb_sample_schema;
/* What the output writer needs of a: the schema, the slices and the constant arrays by id. */
void tb_sampler_layout(const tb_sampler *a, tb_output_layout *lay);
/* The loaded snapshot's nine arrays (x, y, z, vx, ..., wz by id) for tb_output_append_snapshot. */
void tb_sampler_snapshot_view(const tb_sampler *a, const double *v[9]);

/* Keep x0, species, radius, mass by id from the simulation's current state (x0 is part of the
 * state, so this is the same after a restart). Tracked grains: every small grain of a pulse
 * scene; grains with |x0| < scene.track_halfwidth otherwise. */
int tb_sampler_init(tb_sampler *a, const tb_sim *s, tb_err *err);
void tb_sampler_free(tb_sampler *a);
/* The per-slice arrays of a sample (count, surface, wall, shadow, the shadow's scratch). */
int tb_sample_alloc(const tb_sampler *a, tb_sample *q, tb_err *err);
void tb_sample_free(tb_sample *q);
/* Put the snapshot into id order (a->x ... a->wz). */
void tb_sampler_load(tb_sampler *a, const tb_snapshot *q);
/* Measure the loaded snapshot into a sample from tb_sample_alloc. */
void tb_sampler_measure(const tb_sampler *a, const tb_snapshot *q, tb_sample *out);

#endif
