/* The kernels of one step, each knowing nothing of the others nor of tb_sim: the pairs of one
 * x-block (pairs.c), the integration of a range of grains (sweep.c) and one grain's wall contacts
 * (walls.c, called by the sweep for the grains near a wall). Each takes the data it needs in a
 * small context struct that the step driver (sim.c) fills once per parallel region; the driver
 * alone decides what runs where and in which order (schedule.h). */
#ifndef TUMBLE_ENGINE_KERNELS_H
#define TUMBLE_ENGINE_KERNELS_H

#include <stddef.h>
#include <stdint.h>

#include "tumble/contact/laws.h"
#include "tumble/engine/cells.h"
#include "tumble/engine/drum.h"
#include "tumble/engine/grains.h"
#include "tumble/engine/neighbor.h"

typedef struct tb_block_diag { /* per x-block results of the pair loop, reduced in block order */
  double max_ratio;            /* largest overlap / smaller diameter */
  uint32_t i, j;               /* grain indices of that pair */
  uint32_t contacts;           /* pairs with overlap > 0 */
  char pad[44];                /* keep blocks on separate cache lines */
} tb_block_diag;

typedef struct tb_thread_diag { /* per thread results of the grain sweep, reduced after it */
  double md2;                   /* m^2, largest squared displacement since the last list build */
  double md2b;                  /* m^2, second largest (of another grain; 0 if none) */
  size_t bad;                   /* first grain failing the NaN/escape guard, SIZE_MAX if none */
  double wall_ratio;            /* largest wall overlap / grain diameter */
  size_t wall_i;                /* its grain, SIZE_MAX if none */
  double busy, integ, wait;     /* s, this thread's time in the last pass, in its integration and
                                   waiting for a neighbour's flag (64 bytes: one cache line) */
} tb_thread_diag;

static inline tb_thread_diag tb_thread_diag_empty(void) {
  return (tb_thread_diag){.bad = SIZE_MAX, .wall_i = SIZE_MAX};
}

/* What a sweep integrates once a layer's forces are final (tb_sweep_range). */
enum {
  TB_SWEEP_NONE,  /* forces only */
  TB_SWEEP_FIRST, /* first kick and drift from full-step velocities (the start of a run) */
  TB_SWEEP_FUSED, /* second kick of this step, then first kick and drift of the next */
  TB_SWEEP_SECOND /* second kick only (the end of a run) */
};

/* ---- walls (walls.c) ---- */
typedef struct tb_walls {
  tb_drum drum;                    /* the walls' geometry and rotation (drum.h) */
  double dt;                       /* s (the spring's increment) */
  long step;                       /* the step being evaluated (history stamps) */
  const tb_pair_law *wall, *plate; /* per species: the cylinder's law, the plates' */
  tb_law_id law;                   /* the composition; the paper's law runs its fast path */
  int general, history;
  int rolling; /* 1: the rolling part (contact/parts.h) adds its torque */
} tb_walls;
/* Grain i's wall forces added to its force and torque; returns its largest wall overlap over its
 * diameter (0 when it touches no wall). */
double tb_walls_grain(const tb_walls *w, tb_grains *g, size_t i);
/* tb_walls_grain for grains idx[0..n), their ratios into ratio[0..n): the same values bit for bit
 * (tests/test_walls_batch.c), every law without the rolling part in vector loops (a batch of up to
 * TB_WALLS_BATCH grains; more, or the rolling part, grain by grain). */
#define TB_WALLS_BATCH 256
void tb_walls_grains(const tb_walls *w, tb_grains *g, const uint32_t *idx, int n, double *ratio);
/* Zero the forces and torques of grains [i0, i1) and add their wall forces; the worst wall
 * overlap (ratio, grain) into slot. */
void tb_walls_zero_range(const tb_walls *w, tb_grains *g, size_t i0, size_t i1,
                         tb_thread_diag *slot);

/* ---- the sweep (sweep.c) ---- */
typedef struct tb_sweep {
  double dt, gz; /* s, m/s^2 (gravity along z, negative) */
  tb_drum drum;  /* guards (inside) and which grains may touch a wall (near) */
  double inv_mass[TB_NSPECIES], inv_inertia[TB_NSPECIES], radius[TB_NSPECIES]; /* by species */
  int poly; /* 1: each grain's own 1/m, 1/I, R (polydisperse scenes) */
  const tb_walls *walls;
} tb_sweep;
/* Kick (two half kicks when fused), drift, predicted velocities, guards, zeroed forces and wall
 * forces of grains [i0, i1) for mode TB_SWEEP_FIRST, _FUSED or _SECOND (kick only); the
 * displacement, guard and wall results merged into acc (independent of how grains are split). */
void tb_sweep_range(const tb_sweep *k, tb_grains *g, size_t i0, size_t i1, int mode,
                    tb_thread_diag *acc);

/* ---- pair blocks (pairs.c) ---- */
typedef struct tb_pairs {
  const tb_cells *cells; /* the layer slices of the sorted grains */
  const tb_nlist *nl;    /* the half list (pairs of the block's grains) */
  double *state;         /* per listed pair: the spring's displacement, or NULL */
  double dt;             /* s */
  tb_law_id law;
  int general; /* 0: the paper's fast path */
  int rolling; /* 1: the rolling part adds its torques (general only) */
  /* 1: each block first prefetches the force lines of the two layers it writes (a bed larger
   * than the cache: tb_pairs_block) */
  int prefetch_layers;
  /* per species pair, index TB_NSPECIES s_i + s_j */
  double k[4], gn[4], mu[4], gt[4]; /* the paper's law (its vector tables) */
  tb_law_coef coef[4];              /* every other law's coefficients */
} tb_pairs;
/* The pair forces of the pairs whose first grain is one of [i0, i1) of x-block b's layer (the
 * whole block: the layer's slice; the tiled schedule: a chunk of one colour class), added to both
 * grains in list order; its diagnostics into d. */
void tb_pairs_block(const tb_pairs *k, tb_grains *g, int b, uint32_t i0, uint32_t i1,
                    tb_block_diag *d);
/* The tables of a tb_pairs from a contact model. */
void tb_pairs_tables(tb_pairs *k, const tb_contact_model *m);

#endif
