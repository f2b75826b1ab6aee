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
#include "tumble/engine/drum.h"
#include "tumble/engine/kernels.h"
#include "tumble/engine/schedule.h"
#include "tumble/engine/tiles.h"
#include "tumble/contact/laws.h"
#include "tumble/sys/error.h"
#include "tumble/engine/grains.h"
#include "tumble/engine/neighbor.h"
#include "tumble/model/params.h"

enum { TB_TIMER_PAIRS, TB_TIMER_WALLS, TB_TIMER_NEIGHBOR, TB_TIMER_INTEGRATE, TB_NTIMERS };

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

typedef struct tb_sim {
  tb_params p;
  tb_contact_model model;
  tb_grains g;
  tb_cells cells;
  tb_nlist nl;
  double dt;           /* s */
  tb_drum drum;        /* the walls: radius, plates at +-hl, the cylinder's and the plates'
                          rotation (omega_plates 0 with drum.plates = fixed): engine/drum.h */
  double gz;           /* m/s^2, gravity along z (negative) */
  long step;           /* steps done; time = step * dt */
  int block_width;     /* cell layers along x per color block */
  int nblocks;
  tb_block_diag *blocks;
  int nthread_diag;
  tb_thread_diag *thread_diag; /* one per thread of the team */
  /* thread partition (tb_sim_thread_blocks) for part_nt threads, recomputed after every list
   * build from the work of the blocks and the speed each thread showed since the last one */
  int part_nt;
  int *part;               /* part_nt + 1 block boundaries */
  tb_thread_stat *tstat;   /* one per thread */
  tb_pass_flag *pass_flag; /* one per thread: the SIGNAL of the schedule */
  tb_schedule sched;       /* the step's operations per thread for part_nt threads (schedule.h) */
  tb_schedule sched1;      /* the same for one thread (a team of another size) */
  long pass;               /* passes so far: the value a thread's flag takes in this one */
  /* diagnostics of the last force evaluation */
  double max_overlap_ratio;   /* largest overlap / mean diameter of the pair (R_i + R_j; a grain's
                                 diameter against a wall), last force evaluation */
  double run_max_overlap;     /* the same, largest over every step so far */
  uint32_t max_overlap_id[2]; /* permanent ids of that pair; UINT32_MAX for a wall */
  size_t contacts;            /* grain-grain contacts */
  double timer[TB_NTIMERS];   /* s, accumulated wall time per phase */
  /* 1: the pair blocks prefetch their layers' force lines whatever the bed's size (tests set it
   * on a small bed to check that it changes no bit); 0: only in a bed of at least
   * TB_PREFETCH_LAYERS_MIN grains (tb_pairs.prefetch_layers) */
  int force_prefetch_layers;
  /* The schedule's kind (issue 34): TB_SCHED_AUTO (the tiled schedule from TB_TILES_MIN_THREADS
   * threads when its simulated pass is at least 10 % shorter than the ranges'), TB_SCHED_RANGES
   * or TB_SCHED_TILES (tests, benchmarks; TUMBLE_SCHEDULE=auto|ranges|tiles at tb_sim_init). The
   * bits are the same with either. */
  int schedule_kind;
  int use_tiles;           /* the partition for part_nt threads runs the tiled schedule */
  tb_tiles tiles;          /* its units and operations (tiles.h) */
  long tiles_list;         /* the list build (nl.builds) they were made for */
  tb_pass_flag *unit_flag; /* one per unit: the pass in which it was signalled */
  int unit_flag_cap;
  tb_block_diag *unit_diag; /* per unit of the tiled schedule, folded into blocks in unit order */
  int unit_diag_cap;
} tb_sim;
enum { TB_SCHED_AUTO = 0, TB_SCHED_RANGES = 1, TB_SCHED_TILES = 2 };
/* The threads from which TB_SCHED_AUTO considers the tiled schedule: at 1 to 3 the ranges keep
 * each thread's layers in its cache, and the ranges' cut is fine enough. */
#define TB_TILES_MIN_THREADS 4
/* The bed size from which the pair blocks prefetch their force lines: measured +6 % on 556 920
 * grains and 0 to -3 % on 11 932 and 30 292 (docs/performance.md); no bed between was measured. */
#define TB_PREFETCH_LAYERS_MIN 100000
/* Whether the pair blocks of s prefetch their layers' force lines (tb_pairs.prefetch_layers). */
static inline int tb_sim_prefetch_layers(const tb_sim *s) {
  return s->force_prefetch_layers || s->g.n >= TB_PREFETCH_LAYERS_MIN;
}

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

/* ---- what a benchmark reads of a run (cli/bench.c), through functions, not tb_sim's fields ---- */
enum { TB_SIM_MAX_COUNTED_THREADS = 64 };
typedef struct tb_sim_counters {
  double pairs_s, walls_s, neighbor_s, sort_s, integrate_s; /* s per phase since the reset; the
                                                             * list's build without its sort */
  double build_part_s[TB_NLIST_PARTS]; /* s per part of the list's build (TB_NLIST_PART_*, neighbor.h) */
  long builds;      /* neighbour-list builds so far (not reset) */
  size_t npairs;    /* pairs in the list now */
  size_t contacts;  /* grain-grain contacts at the last force evaluation */
  int threads;      /* the partition's thread count (0: none yet) */
  double busy_s[TB_SIM_MAX_COUNTED_THREADS], wait_s[TB_SIM_MAX_COUNTED_THREADS];
  double speed[TB_SIM_MAX_COUNTED_THREADS]; /* each thread's relative speed (mean 1) */
  int part[TB_SIM_MAX_COUNTED_THREADS + 1];  /* the partition's block boundaries */
  int tiled;        /* 1: the partition runs the tiled schedule (tiles.h) */
  int tiled_units;  /* its units */
} tb_sim_counters;
/* Zero the phase timers and the threads' busy and wait times. */
void tb_sim_counters_reset(tb_sim *s);
void tb_sim_counters_get(const tb_sim *s, tb_sim_counters *c);
/* The scaling model's pass on nt threads of equal speed, in work units (3 per listed pair, 4 per
 * swept grain): the range partition's heaviest thread, and the tiled schedule's simulated
 * makespan with its unit count. 0, or -1 out of memory. */
int tb_sim_schedule_model(const tb_sim *s, int nt, double *ranges, double *tiles, int *units);
/* Bytes of memory per grain: the grains, the list, the cells and the blocks' diagnostics. */
double tb_sim_bytes_per_grain(const tb_sim *s);
/* The x-blocks (the partition's units) and the listed pairs of block b. */
int tb_sim_nblocks(const tb_sim *s);
uint64_t tb_sim_block_pairs(const tb_sim *s, int b);
/* The grains and the step, read (a copy into bed, allocated for tb_sim_grain_count) and set back
 * (the bed and its step, e.g. to time several runs from one settled bed). */
size_t tb_sim_grain_count(const tb_sim *s);
long tb_sim_step(const tb_sim *s);
double tb_sim_dt(const tb_sim *s);
void tb_sim_copy_grains(const tb_sim *s, tb_grains *bed);
void tb_sim_set_bed(tb_sim *s, const tb_grains *bed, long step);
/* The bed settled with the drum and its plates at rest for `seconds` (scene.settle: a poured bed
 * so settled is a packed random one), then the clock set back to step 0 and every grain's
 * reference position (x0: the MSD's, the tracked set's) to where it came to rest. The contacts'
 * history and the velocities are kept. 0, or -1 with err set (the overlap guard, a bad grain). */
int tb_sim_settle(tb_sim *s, double seconds, tb_err *err);

/* Thread t of nt owns the contiguous x-blocks [*b0, *b1), cut so that each thread needs about the
 * same time: the work of a block (listed pairs + the grains it integrates, weighted by their
 * costs) over the thread's measured speed (a shared machine gives threads unequal speeds: a
 * core busy with someone else's job). Fixed between list builds, so each thread works on the
 * same part of the drum in every step and its grains stay in its cache. Any partition gives the
 * same result: a block is done by one thread, in a fixed order. */
void tb_sim_thread_blocks(const tb_sim *s, int t, int nt, int *b0, int *b1);
/* The work of block b that the partition balances: 3 per listed pair + 4 per grain it sweeps
 * (odd block o sweeps layers o and o + 1, block 0 layer 0), from their measured costs. */
uint64_t tb_sim_block_work(const tb_sim *s, int b);

#endif
