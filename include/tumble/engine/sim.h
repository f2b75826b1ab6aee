/* The simulation object: everything one drum needs, passed explicitly (no global state), so that a
 * test, a second drum or a later distributed mode can hold several. A run starts with one sweep
 * (first kick and drift, predicted velocities, guards, zeroed forces, wall forces); then each step
 * is one parallel region, one pass over the cell layers along the drum:
 *   pair forces (colored x-blocks, no atomics: even blocks before odd ones, ordered across a
 *   thread boundary by a flag per thread instead of a barrier between the colors), and as soon
 *   as the last block that reads or writes a layer is done, that layer's grains are integrated
 *   while their data are still in cache (second kick of this step, first kick and drift of the
 *   next, guards, zeroed forces and the next step's wall forces)
 *   -> [neighbour rebuild + Morton sort when the two largest displacements since the last build
 *      sum to more than the skin (tb_nlist_needs_rebuild), between the regions].
 * The last pass of tb_sim_run does the second kick alone, so callers always see full-step
 * velocities, and the forces of the last state. */
#ifndef TUMBLE_SIM_H
#define TUMBLE_SIM_H

#include <omp.h>
#include <stdatomic.h>
#include <stdint.h>

#include "tumble/engine/cells.h"
#include "tumble/contact/laws.h"
#include "tumble/sys/error.h"
#include "tumble/engine/grains.h"
#include "tumble/engine/neighbor.h"
#include "tumble/model/params.h"

enum { TB_TIMER_PAIRS, TB_TIMER_WALLS, TB_TIMER_NEIGHBOR, TB_TIMER_INTEGRATE, TB_NTIMERS };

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

typedef struct tb_thread_stat { /* per thread, for the partition and the bench report */
  double speed;                 /* relative speed (mean 1), smoothed over list builds */
  double acc_busy;              /* s of work (busy, not waiting) since the last partition */
  double acc_work;              /* work done in that time (block_work units, sim.c) */
  double work;                  /* work of its range in one pass */
  double busy;                  /* s in passes, working (callers may reset busy and wait) */
  double wait;                  /* s in passes, waiting for a neighbour's flag */
} tb_thread_stat;

typedef struct tb_pass_flag { /* per thread: the pass whose even range-end blocks are done */
  _Atomic long even_done;
  char pad[56];
} tb_pass_flag;

/* What a pass integrates once a layer's forces are final (tb_integrate_range). */
enum {
  TB_SWEEP_NONE,  /* forces only */
  TB_SWEEP_FIRST, /* first kick and drift from full-step velocities (the start of a run) */
  TB_SWEEP_FUSED, /* second kick of this step, then first kick and drift of the next */
  TB_SWEEP_SECOND /* second kick only (the end of a run) */
};

typedef struct tb_sim {
  tb_params p;
  tb_contact_model model;
  tb_grains g;
  tb_cells cells;
  tb_nlist nl;
  double dt;       /* s */
  double omega;    /* rad/s, drum rotation about +x */
  double omega_plates; /* rad/s, the end plates' rotation (omega, or 0 with drum.plates = fixed) */
  double half_len; /* m, end plates at x = +-half_len */
  double radius;   /* m, drum radius */
  double gz;       /* m/s^2, gravity along z (negative) */
  long step;       /* steps done; time = step * dt */
  int block_width; /* cell layers along x per color block */
  int nblocks;
  tb_block_diag *blocks;
  int nthread_diag;
  tb_thread_diag *thread_diag; /* one per thread of the team */
  /* thread partition (tb_sim_thread_blocks) for part_nt threads, recomputed after every list
   * build from the work of the blocks and the speed each thread showed since the last one */
  int part_nt;
  int *part;               /* part_nt + 1 block boundaries */
  tb_thread_stat *tstat;   /* one per thread */
  tb_pass_flag *pass_flag; /* one per thread (tb_forces_pairs_team) */
  long pass;               /* passes so far: the value a thread's flag takes in this one */
  /* diagnostics of the last force evaluation */
  double max_overlap_ratio;   /* largest overlap / mean diameter of the pair (R_i + R_j; a grain's
                                 diameter against a wall), last force evaluation */
  double run_max_overlap;     /* the same, largest over every step so far */
  uint32_t max_overlap_id[2]; /* permanent ids of that pair; UINT32_MAX for a wall */
  size_t contacts;            /* grain-grain contacts */
  double timer[TB_NTIMERS];   /* s, accumulated wall time per phase */
} tb_sim;

/* Build the scene of the profile, the contact table, the cells and the first neighbour list, and
 * evaluate the forces at t = 0. On failure nothing is left to free (also tb_sim_init_bed). */
int tb_sim_init(tb_sim *s, const tb_params *p, tb_err *err);
void tb_sim_free(tb_sim *s);
/* For tests and custom scenes: set up everything but the grains (storage for n of them), place
 * each with tb_sim_set_grain (species sets radius, mass, inertia; id = i), then tb_sim_start. */
int tb_sim_init_custom(tb_sim *s, const tb_params *p, size_t n, const int present[TB_NSPECIES],
                       tb_err *err);
void tb_sim_set_grain(tb_sim *s, size_t i, int species, double x, double y, double z, double vx,
                      double vy, double vz);
/* A polydisperse scene's grain i: its own diameter, and the mass and inertia of it. */
void tb_sim_set_grain_size(tb_sim *s, size_t i, double diameter);
/* Build the neighbour list (sorting the grains) and evaluate the forces at the current state. */
int tb_sim_start(tb_sim *s, tb_err *err);
/* Advance nsteps steps; stops at the first guard (NaN, escape, overlap, capacity). */
int tb_sim_run(tb_sim *s, long nsteps, tb_err *err);
/* Pair and wall forces at the current positions and predicted velocities (zeroes f and t first). */
int tb_sim_forces(tb_sim *s, tb_err *err);
double tb_sim_time(const tb_sim *s);

/* Phases (forces.c, walls.c, integrate.c). The _team and sweep functions are called by every
 * thread of a parallel region (work-shared loops inside); each writes its thread's slot.
 * tb_forces_pairs_team: the pair forces of pass s->pass (set by the caller before the region),
 * and the integration of mode (TB_SWEEP_*) of each layer once its forces are final, accumulated
 * into slot. */
void tb_forces_pairs_team(tb_sim *s, int mode, tb_thread_diag *slot);
/* Thread t of nt owns the contiguous x-blocks [*b0, *b1), cut so that each thread needs about the
 * same time: the work of a block (listed pairs + the grains it integrates, weighted by their
 * costs) over the thread's measured speed (a shared machine gives threads unequal speeds: a
 * core busy with someone else's job). Fixed between list builds, so each thread works on the
 * same part of the drum in every step and its grains stay in its cache. Any partition gives the
 * same result: a block is done by one thread, in a fixed order. */
void tb_sim_thread_blocks(const tb_sim *s, int t, int nt, int *b0, int *b1);
/* Wall forces on grain i, added to its force and torque; returns its largest wall overlap over
 * its diameter (0 when it touches no wall). */
double tb_walls_grain(tb_sim *s, size_t i);
/* Zero every force and torque and add the wall forces (no barrier at the end). */
void tb_walls_zero_add(tb_sim *s, tb_thread_diag *slot);
/* Kick (two half kicks when fused), drift, predicted velocities, guards, zeroed forces and wall
 * forces, in one sweep over this thread's range (no barrier at the end); resets slot. */
void tb_integrate_kick_drift(tb_sim *s, int fused, tb_thread_diag *slot);
/* The same on grains [i0, i1) for mode TB_SWEEP_FIRST, _FUSED or _SECOND (kick only), the
 * displacement, guard and wall results merged into acc (independent of how grains are split). */
void tb_integrate_range(tb_sim *s, size_t i0, size_t i1, int mode, tb_thread_diag *acc);
/* The error for grain i failing the guard; returns -1. */
int tb_integrate_report(tb_sim *s, size_t i, tb_err *err);

#endif
