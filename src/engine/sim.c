/* The simulation object and the step driver (see sim.h for the data flow of one step): it owns
 * the schedule (schedule.h), made at every list build from the thread partition, and executes
 * it; the kernels (kernels.h: pair blocks, sweeps, walls) only compute. */
#define _POSIX_C_SOURCE 200809L
#include "tumble/engine/sim.h"

#include <math.h>
#include <omp.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tumble/engine/scene.h"

#include "tumble/sys/consts.h"

static int ensure_thread_diag(tb_sim *s, tb_err *err);
static void partition(tb_sim *s, int nt);

double tb_sim_time(const tb_sim *s) {
  return (double)s->step * s->dt;
}

/* Everything but the grains: contact table, dt, drum, storage for n grains, cells, list. */
int tb_sim_init_custom(tb_sim *s, const tb_params *p, size_t n, const int present[TB_NSPECIES],
                       tb_err *err) {
  memset(s, 0, sizeof *s);
  s->p = *p;
  tb_contact_model_init(&s->model, p, present);
  s->dt = s->model.dt;
  s->drum = tb_drum_of(p);
  s->gz = -p->gravity;
  const char *kind = getenv("TUMBLE_SCHEDULE"); /* tests and benchmarks: the bits are the same */
  if (kind && *kind) {
    if (!strcmp(kind, "auto"))
      s->schedule_kind = TB_SCHED_AUTO;
    else if (!strcmp(kind, "ranges"))
      s->schedule_kind = TB_SCHED_RANGES;
    else if (!strcmp(kind, "tiles"))
      s->schedule_kind = TB_SCHED_TILES;
    else
      return tb_err_add(err, TB_EXIT_INPUT,
                        "TUMBLE_SCHEDULE=%s: want auto, ranges or tiles (the step's schedule; "
                        "the bits are the same with each)", kind),
             -1;
  }
  if (n == 0) {
    tb_err_add(err, TB_EXIT_INPUT, "the scene holds no grain (check scene.fill_height)");
    return -1;
  }
  if (n >= UINT32_MAX / 2) {
    tb_err_add(err, TB_EXIT_INPUT, "%zu grains: more than this build supports (2^31)", n);
    return -1;
  }
  if (tb_grains_alloc(&s->g, n, err)) return -1;
  if (s->model.history && tb_grains_alloc_history(&s->g, err)) return -1;
  double rmax = 0;
  for (int sp = 0; sp < TB_NSPECIES; sp++)
    if (present[sp] && s->model.radius[sp] > rmax) rmax = s->model.radius[sp];
  rmax *= 1.0 + s->model.poly; /* the largest grain of a polydisperse scene */
  if (tb_cells_init(&s->cells, s->drum.hl, s->drum.R, 2 * rmax + p->skin, n, err)) return -1;
  /* the law's history per listed pair: the registry's width (parts.h; the spring: 3 doubles) */
  if (tb_nlist_init(&s->nl, n, p->skin, p->max_neighbors, s->model.history_width, err))
    return -1;
  s->block_width = 1; /* one cell layer per block: the half list only reaches forward (pairs.c) */
  s->nblocks = (s->cells.n[0] + s->block_width - 1) / s->block_width;
  s->blocks = calloc((size_t)s->nblocks, sizeof *s->blocks);
  if (!s->blocks) return tb_err_add(err, TB_EXIT_INPUT, "out of memory"), -1;
  return 0;
}

void tb_sim_set_grain(tb_sim *s, size_t i, int species, double x, double y, double z, double vx,
                      double vy, double vz) {
  tb_grains *g = &s->g;
  g->x[i] = g->x0[i] = g->xb[i] = x;
  g->y[i] = g->y0[i] = g->yb[i] = y;
  g->z[i] = g->z0[i] = g->zb[i] = z;
  g->vx[i] = vx, g->vy[i] = vy, g->vz[i] = vz;
  g->wx[i] = g->wy[i] = g->wz[i] = 0.0;
  g->rad[i] = s->model.radius[species];
  g->inv_mass[i] = 1.0 / s->model.mass[species];
  g->inv_inertia[i] = 1.0 / s->model.inertia[species];
  g->species[i] = (uint8_t)species;
  g->id[i] = (uint32_t)i;
  if (i + 1 > g->n) g->n = i + 1;
}

void tb_sim_set_grain_size(tb_sim *s, size_t i, double diameter) {
  tb_grains *g = &s->g;
  const double m = s->p.density * 0.5235987755982988 * diameter * diameter * diameter; /* pi/6 */
  g->rad[i] = 0.5 * diameter;
  g->inv_mass[i] = 1.0 / m;
  g->inv_inertia[i] = 1.0 / (0.1 * m * diameter * diameter);
}

/* A polydisperse scene's grains: each radius within its species' bounds, its mass and inertia
 * those of its own diameter (to rounding). */
static int check_poly(const tb_sim *s, tb_err *err) {
  const tb_grains *g = &s->g;
  const double pd = s->model.poly;
  for (size_t i = 0; i < g->n; i++) {
    const int sp = g->species[i];
    const double R = sp < TB_NSPECIES ? s->model.radius[sp] : 0, r = g->rad[i], d = 2 * r;
    const double m = s->p.density * 0.5235987755982988 * d * d * d;
    if (sp >= TB_NSPECIES ||
        !(r >= R * (1 - pd) * (1 - 1e-12) && r <= R * (1 + pd) * (1 + 1e-12)) ||
        fabs(g->inv_mass[i] * m - 1) > 1e-12 ||
        fabs(g->inv_inertia[i] * 0.1 * m * d * d - 1) > 1e-12)
      return tb_err_add(err, TB_EXIT_INPUT,
                        "grain %u: species %d, radius %g m (allowed %g to %g m by "
                        "grains.polydispersity = %g), 1/m %g 1/kg (its own diameter's: %g)",
                        g->id[i], sp, r, R * (1 - pd), R * (1 + pd), pd, g->inv_mass[i], 1 / m),
             -1;
  }
  return 0;
}

int tb_sim_start(tb_sim *s, tb_err *err) {
  /* the integrator takes 1/m, 1/I and R from the species (sweep.c): every grain must agree */
  if (s->model.poly > 0 && check_poly(s, err)) return -1;
  for (size_t i = 0; i < s->g.n && !(s->model.poly > 0); i++) {
    const int sp = s->g.species[i];
    if (sp >= TB_NSPECIES || s->g.rad[i] != s->model.radius[sp] ||
        s->g.inv_mass[i] != 1.0 / s->model.mass[sp] ||
        s->g.inv_inertia[i] != 1.0 / s->model.inertia[sp]) {
      tb_err_add(err, TB_EXIT_INPUT,
                 "grain %u: species %d with radius %g m and 1/m %g 1/kg, not the species' %g m "
                 "and %g 1/kg (grains of one species must be identical in this version)",
                 s->g.id[i], sp, s->g.rad[i], s->g.inv_mass[i],
                 sp < TB_NSPECIES ? s->model.radius[sp] : 0.0,
                 sp < TB_NSPECIES ? 1.0 / s->model.mass[sp] : 0.0);
      return -1;
    }
  }
  if (tb_nlist_build(&s->nl, &s->cells, &s->g, s->step, err)) return -1;
  if (ensure_thread_diag(s, err)) return -1;
  const int one[2] = {0, s->nblocks}; /* for a team of another size (execute) */
  if (tb_schedule_build(&s->sched1, s->nblocks, 1, one, err)) return -1;
  partition(s, omp_get_max_threads());
  tb_grains *g = &s->g; /* predicted velocities at the start are the velocities */
  for (size_t i = 0; i < g->n; i++) {
    g->px[i] = g->vx[i], g->py[i] = g->vy[i], g->pz[i] = g->vz[i];
    g->qx[i] = g->wx[i], g->qy[i] = g->wy[i], g->qz[i] = g->wz[i];
  }
  return tb_sim_forces(s, err);
}

int tb_sim_init(tb_sim *s, const tb_params *p, tb_err *err) {
  size_t count[TB_NSPECIES];
  if (tb_scene_count(p, count, err)) return -1;
  const int present[TB_NSPECIES] = {count[0] > 0, count[1] > 0};
  if (tb_sim_init_custom(s, p, count[0] + count[1], present, err)) return -1;
  if (tb_scene_build(p, &s->model, &s->g, err) || tb_sim_start(s, err)) {
    tb_sim_free(s); /* nothing left for the caller to free */
    return -1;
  }
  return 0;
}

void tb_sim_free(tb_sim *s) {
  tb_grains_free(&s->g);
  tb_cells_free(&s->cells);
  tb_nlist_free(&s->nl);
  tb_schedule_free(&s->sched);
  tb_schedule_free(&s->sched1);
  tb_tiles_free(&s->tiles);
  free(s->unit_flag);
  free(s->unit_diag);
  free(s->blocks);
  free(s->thread_diag);
  free(s->pass_flag);
  free(s->part);
  free(s->tstat);
  memset(s, 0, sizeof *s);
}

/* Work of block b for the thread partition: its listed pairs, plus the grains it integrates in
 * a pass (pairs.c: odd block o integrates layers o and o + 1, block 0 layer 0, other even blocks
 * none), weighted by their measured costs (1 thread, pulse-L60: 7.2 ns per listed pair, 9.7 ns
 * per integrated grain, so 3 : 4). Fixed between list builds, so each thread keeps its part of
 * the drum from step to step. */
uint64_t tb_sim_block_work(const tb_sim *s, int b) {
  const tb_cells *c = &s->cells;
  const uint64_t pairs =
      s->nl.start[tb_cells_layer_begin(c, b + 1)] - s->nl.start[tb_cells_layer_begin(c, b)];
  const int l0 = b & 1 ? b : (b == 0 ? 0 : -1), l1 = b & 1 ? b + 2 : (b == 0 ? 1 : -1);
  uint64_t grains = 0;
  if (l0 >= 0) {
    const int end = l1 < s->nblocks ? l1 : s->nblocks;
    grains = tb_cells_layer_begin(c, end) - tb_cells_layer_begin(c, l0);
  }
  return 3 * pairs + 4 * grains;
}

void tb_sim_thread_blocks(const tb_sim *s, int t, int nt, int *b0, int *b1) {
  if (nt == s->part_nt) {
    *b0 = s->part[t], *b1 = s->part[t + 1];
    return;
  }
  /* a team of another size than the partition's (tb_sim's own regions never are: they call
   * ensure_partition first): thread 0 does everything, which is correct on any team */
  *b0 = 0, *b1 = t == 0 ? s->nblocks : 0;
}

/* Build the tiled schedule for nt threads and decide whether to run it: always for
 * TB_SCHED_TILES, for TB_SCHED_AUTO when its simulated pass is at least 10 % shorter than the
 * range partition's (the simulation counts no cache: the ranges' locality is worth the margin).
 * Sets each thread's work for the speeds' measurement. Out of memory: the ranges. */
static int use_tiles(tb_sim *s, int nt, const uint64_t *w, const double *speed) {
  tb_err err;
  tb_err_clear(&err);
  if (tb_tiles_build(&s->tiles, &s->cells, s->nl.start, nt, speed, s->part, &err)) return 0;
  if (s->schedule_kind != TB_SCHED_TILES &&
      s->tiles.makespan > 0.9 * tb_tiles_range_makespan(w, s->part, nt, speed))
    return 0;
  const int U = s->tiles.nunits;
  if (U > s->unit_flag_cap) {
    tb_pass_flag *f = aligned_alloc(64, (size_t)U * sizeof *f);
    tb_block_diag *d = aligned_alloc(64, (size_t)U * sizeof *d);
    if (!f || !d) {
      free(f), free(d);
      return 0;
    }
    free(s->unit_flag), free(s->unit_diag);
    s->unit_flag = f, s->unit_diag = d, s->unit_flag_cap = s->unit_diag_cap = U;
  }
  for (int u = 0; u < U; u++)
    atomic_init(&s->unit_flag[u].even_done, s->pass);
  for (int t = 0; t < nt; t++)
    s->tstat[t].work = s->tiles.thread_work[t];
  s->tiles_list = s->nl.builds;
  return 1;
}

/* The partition for nt threads after a list build: the speeds measured since the last one
 * (work over busy time, relative, smoothed: half old, half new, within 1/4..4) set each
 * thread's share of the total work; boundaries at the block start nearest to each cumulative
 * share. */
static void partition(tb_sim *s, int nt) {
  if (nt > s->nthread_diag || nt < 1) return;
  int measured = s->part_nt == nt && nt > 1;
  for (int t = 0; t < nt && measured; t++)
    measured = s->tstat[t].acc_busy > 0 && s->tstat[t].acc_work > 0;
  if (measured) {
    double mean = 0;
    for (int t = 0; t < nt; t++)
      mean += s->tstat[t].acc_work / s->tstat[t].acc_busy / nt;
    for (int t = 0; t < nt; t++) {
      double v =
          0.5 * s->tstat[t].speed + 0.5 * (s->tstat[t].acc_work / s->tstat[t].acc_busy) / mean;
      s->tstat[t].speed = v < 0.25 ? 0.25 : (v > 4.0 ? 4.0 : v);
    }
  } else if (s->part_nt != nt) {
    for (int t = 0; t < nt; t++)
      s->tstat[t].speed = 1.0;
  }
  for (int t = 0; t < nt; t++)
    s->tstat[t].acc_busy = s->tstat[t].acc_work = 0;
  const int nb = s->nblocks;
  uint64_t *w = malloc((size_t)(nb ? nb : 1) * sizeof *w);
  double *speed = malloc((size_t)nt * sizeof *speed);
  if (!w || !speed) { /* keep the last partition; nothing is computed wrongly with it */
    free(w), free(speed);
    return;
  }
  for (int b = 0; b < nb; b++)
    w[b] = tb_sim_block_work(s, b);
  for (int t = 0; t < nt; t++)
    speed[t] = s->tstat[t].speed;
  tb_partition_cut(w, nb, speed, nt, s->part);
  for (int t = 0; t < nt; t++) {
    s->tstat[t].work = 0;
    for (int q = s->part[t]; q < s->part[t + 1]; q++)
      s->tstat[t].work += w[q];
  }
  tb_err err;
  tb_err_clear(&err);
  if (tb_schedule_build(&s->sched, nb, nt, s->part, &err)) {
    free(w), free(speed);
    return; /* out of memory: part_nt stays, the next call retries */
  }
  s->use_tiles = 0;
  if (s->schedule_kind == TB_SCHED_TILES ||
      (s->schedule_kind == TB_SCHED_AUTO && nt >= TB_TILES_MIN_THREADS))
    s->use_tiles = use_tiles(s, nt, w, speed);
  free(w), free(speed);
  s->part_nt = nt;
}

/* Per-thread slots and a partition for the team size of the next parallel region. */
static int ensure_partition(tb_sim *s, tb_err *err) {
  if (ensure_thread_diag(s, err)) return -1;
  /* the tiled schedule's units are rows of the list it was built on: a list built outside a
   * step (a checkpoint's restore, a new bed) needs a new one */
  if (s->part_nt != omp_get_max_threads() || (s->use_tiles && s->tiles_list != s->nl.builds))
    partition(s, omp_get_max_threads());
  return 0;
}

static int ensure_thread_diag(tb_sim *s, tb_err *err) {
  const int nt = omp_get_max_threads();
  if (nt <= s->nthread_diag) return 0;
  /* one cache line per slot (64-byte aligned): threads write their slots during the pass */
  tb_thread_diag *d = aligned_alloc(64, (size_t)nt * sizeof *d);
  if (!d) return tb_err_add(err, TB_EXIT_GUARD, "out of memory"), -1;
  if (s->thread_diag) memcpy(d, s->thread_diag, (size_t)s->nthread_diag * sizeof *d);
  free(s->thread_diag);
  s->thread_diag = d;
  tb_pass_flag *f = aligned_alloc(64, (size_t)nt * sizeof *f); /* one cache line each */
  int *part = realloc(s->part, (size_t)(nt + 1) * sizeof *part);
  if (part) s->part = part;
  tb_thread_stat *ts = realloc(s->tstat, (size_t)nt * sizeof *ts);
  if (ts) s->tstat = ts;
  if (!f || !part || !ts) {
    free(f);
    return tb_err_add(err, TB_EXIT_GUARD, "out of memory"), -1;
  }
  for (int t = 0; t < nt; t++)
    atomic_init(&f[t].even_done, s->pass);
  memset(ts + s->nthread_diag, 0, (size_t)(nt - s->nthread_diag) * sizeof *ts);
  free(s->pass_flag);
  s->pass_flag = f;
  s->part_nt = 0; /* recomputed for the new size */
  memset(d + s->nthread_diag, 0, (size_t)(nt - s->nthread_diag) * sizeof *d);
  s->thread_diag = d, s->nthread_diag = nt;
  return 0;
}

/* The per-thread results of a sweep combined in a way that does not depend on the thread count:
 * max, min index, and for the wall the largest ratio with the smallest grain index on a tie. */
static tb_thread_diag reduce_threads(const tb_thread_diag *d, int nt) {
  tb_thread_diag r = d[0];
  for (int t = 1; t < nt; t++) {
    /* the two largest of the union of both pairs (the same on any partition) */
    tb_top2_add(d[t].md2, &r.md2, &r.md2b);
    tb_top2_add(d[t].md2b, &r.md2, &r.md2b);
    if (d[t].bad < r.bad) r.bad = d[t].bad;
    if (d[t].wall_ratio > r.wall_ratio ||
        (d[t].wall_ratio == r.wall_ratio && d[t].wall_i < r.wall_i))
      r.wall_ratio = d[t].wall_ratio, r.wall_i = d[t].wall_i;
  }
  return r;
}

/* Reduce the per-block diagnostics in block order (deterministic), take the wall's worst (grain
 * with permanent id wall_id), and apply the overlap guard. */
static int overlap_guard(tb_sim *s, double wall_ratio, uint32_t wall_id, tb_err *err) {
  const tb_grains *g = &s->g;
  s->max_overlap_ratio = 0.0;
  s->max_overlap_id[0] = s->max_overlap_id[1] = UINT32_MAX;
  s->contacts = 0;
  for (int b = 0; b < s->nblocks; b++) {
    s->contacts += s->blocks[b].contacts;
    if (s->blocks[b].max_ratio > s->max_overlap_ratio) {
      s->max_overlap_ratio = s->blocks[b].max_ratio;
      s->max_overlap_id[0] = g->id[s->blocks[b].i];
      s->max_overlap_id[1] = g->id[s->blocks[b].j];
    }
  }
  if (wall_ratio > s->max_overlap_ratio) {
    s->max_overlap_ratio = wall_ratio;
    s->max_overlap_id[0] = wall_id;
    s->max_overlap_id[1] = UINT32_MAX;
  }
  if (s->max_overlap_ratio > s->run_max_overlap) s->run_max_overlap = s->max_overlap_ratio;
  if (s->max_overlap_ratio > s->p.max_overlap) {
    char with[64];
    if (s->max_overlap_id[1] == UINT32_MAX)
      snprintf(with, sizeof with, "the drum wall");
    else
      snprintf(with, sizeof with, "grain %u", s->max_overlap_id[1]);
    tb_err_add(
        err, TB_EXIT_GUARD,
        "step %ld (t = %.6g s): grain %u overlaps %s by %.1f%% of their mean diameter, above "
        "run.max_overlap = %.1f%% (the guard's setting): the contacts are too soft for the "
        "impact speeds (contact.k0, which changes the physics) or dt is too large "
        "(time.steps_per_contact); where such overlaps are the model's own (soft springs: "
        "the paper's profiles set run.max_overlap = 0.2), raise run.max_overlap",
        s->step, tb_sim_time(s), s->max_overlap_id[0], with, 100 * s->max_overlap_ratio,
        100 * s->p.max_overlap);
    return -1;
  }
  return 0;
}

/* The kernels' data for a region (the step being evaluated is s->step). */
static void kernels_of(const tb_sim *s, tb_walls *w, tb_sweep *k, tb_pairs *pk) {
  *w = (tb_walls){.drum = s->drum,
                  .dt = s->dt,
                  .step = s->step,
                  .wall = s->model.wall,
                  .plate = s->model.plate,
                  .law = s->model.law,
                  .general = s->model.general,
                  .history = s->model.history,
                  .rolling = s->model.rolling};
  *k = (tb_sweep){.dt = s->dt,
                  .gz = s->gz,
                  .drum = s->drum,
                  .poly = s->model.poly > 0,
                  .walls = w};
  for (int sp = 0; sp < TB_NSPECIES; sp++) {
    k->inv_mass[sp] = 1.0 / s->model.mass[sp];
    k->inv_inertia[sp] = 1.0 / s->model.inertia[sp];
    k->radius[sp] = s->model.radius[sp];
  }
  if (pk) {
    *pk = (tb_pairs){.cells = &s->cells,
                     .nl = &s->nl,
                     .state = s->model.history ? s->nl.state : NULL,
                     .dt = s->dt,
                     .prefetch_layers = tb_sim_prefetch_layers(s)};
    tb_pairs_tables(pk, &s->model);
  }
}

/* Wait until flag f holds this pass (thread u's even range-end blocks, or a tiled unit, done). */
static void wait_flag(const tb_sim *s, const tb_pass_flag *f, tb_thread_diag *slot) {
  if (atomic_load_explicit(&f->even_done, memory_order_acquire) >= s->pass) return;
  const double t0 = omp_get_wtime();
  for (long spin = 0; atomic_load_explicit(&f->even_done, memory_order_acquire) < s->pass; spin++)
    if (spin > 4096) sched_yield(); /* more threads than free cores: let the owner run */
  slot->wait += omp_get_wtime() - t0;
}

/* Whether the tiled schedule runs: chosen for the partition, and made on the current list (its
 * units are rows of it; ensure_partition remakes it after a list built outside a step, and the
 * ranges, valid on any list, run should anything else build one). */
static int tiles_current(const tb_sim *s) { return s->use_tiles && s->tiles_list == s->nl.builds; }

/* Thread t's operations of the tiled schedule (tiles.h): the units' diagnostics into
 * s->unit_diag, folded into the blocks after the region (fold_units). */
static void execute_tiles(tb_sim *s, int mode, const tb_pairs *pk, const tb_sweep *sk, int t,
                          tb_thread_diag *slot) {
  const tb_tiles *ts = &s->tiles;
  tb_grains *g = &s->g;
  for (int x = ts->start[t]; x < ts->start[t + 1]; x++) {
    const tb_op o = ts->ops[x];
    const tb_unit *u = &ts->unit[o.arg];
    switch (o.kind) {
    case TB_OP_PAIRS:
      tb_pairs_block(pk, g, u->layer, u->i0, u->i1, &s->unit_diag[o.arg]);
      break;
    case TB_OP_SIGNAL:
      atomic_store_explicit(&s->unit_flag[o.arg].even_done, s->pass, memory_order_release);
      break;
    case TB_OP_WAIT:
      wait_flag(s, &s->unit_flag[o.arg], slot);
      break;
    case TB_OP_SWEEP:
      if (mode != TB_SWEEP_NONE) {
        const double t0 = omp_get_wtime();
        tb_sweep_range(sk, g, u->i0, u->i1, mode, slot);
        slot->integ += omp_get_wtime() - t0;
      }
      break;
    }
  }
}

/* The tiled schedule's per-unit diagnostics into the blocks', in unit order: a block's units are
 * its pairs in list order, so the first largest overlap is the range schedule's. */
static void fold_units(tb_sim *s) {
  memset(s->blocks, 0, (size_t)s->nblocks * sizeof *s->blocks);
  for (int u = 0; u < s->tiles.nunits; u++) {
    const tb_unit *x = &s->tiles.unit[u];
    if (x->kind != TB_OP_PAIRS) continue;
    tb_block_diag *b = &s->blocks[x->layer];
    const tb_block_diag *d = &s->unit_diag[u];
    b->contacts += d->contacts;
    if (d->max_ratio > b->max_ratio) b->max_ratio = d->max_ratio, b->i = d->i, b->j = d->j;
  }
}

/* This thread's operations of the schedule, for a pass of mode TB_SWEEP_* (sweeps skipped for
 * TB_SWEEP_NONE); the sweeps' results accumulate into out, with the thread's busy, integration
 * and waiting times. A team of another size than the schedule's (never one of tb_sim's own
 * regions, which make the partition first) runs the one-thread schedule on thread 0. */
static void execute(tb_sim *s, int mode, const tb_pairs *pk, const tb_sweep *sk,
                    tb_thread_diag *out) {
  const double t_start = omp_get_wtime();
  tb_thread_diag mine = *out, *slot = &mine; /* kept local, written back once */
  int t = omp_get_thread_num();
  const tb_schedule *sc = &s->sched;
  if (omp_get_num_threads() != sc->nthreads) {
    if (t != 0) return;
    sc = &s->sched1, t = 0;
  }
  tb_grains *g = &s->g;
  if (tiles_current(s) && sc == &s->sched) {
    execute_tiles(s, mode, pk, sk, t, slot);
    slot->busy = omp_get_wtime() - t_start;
    *out = mine;
    return;
  }
  for (int x = sc->start[t]; x < sc->start[t + 1]; x++) {
    const tb_op o = sc->ops[x];
    switch (o.kind) {
    case TB_OP_PAIRS:
      tb_pairs_block(pk, g, o.arg, tb_cells_layer_begin(&s->cells, o.arg),
                     tb_cells_layer_begin(&s->cells, o.arg + 1), &s->blocks[o.arg]);
      break;
    case TB_OP_SIGNAL:
      atomic_store_explicit(&s->pass_flag[t].even_done, s->pass, memory_order_release);
      break;
    case TB_OP_WAIT:
      wait_flag(s, &s->pass_flag[o.arg], slot);
      break;
    case TB_OP_SWEEP:
      if (mode != TB_SWEEP_NONE) {
        const double t0 = omp_get_wtime();
        tb_sweep_range(sk, g, tb_cells_layer_begin(&s->cells, o.arg),
                       tb_cells_layer_begin(&s->cells, o.arg + 1), mode, slot);
        slot->integ += omp_get_wtime() - t0;
      }
      break;
    }
  }
  slot->busy = omp_get_wtime() - t_start;
  *out = mine;
}

/* The grains of thread t's blocks in the current partition */
static void thread_grains(const tb_sim *s, size_t *i0, size_t *i1) {
  int b0, b1;
  tb_sim_thread_blocks(s, omp_get_thread_num(), omp_get_num_threads(), &b0, &b1);
  *i0 = tb_cells_layer_begin(&s->cells, b0), *i1 = tb_cells_layer_begin(&s->cells, b1);
}

/* One parallel region of the schedule for mode (kernels.h); with walls_first, each thread first
 * zeroes its grains' forces and adds their wall forces (the forces at the current state, as a
 * step orders them: zero, walls, pairs). Returns the team's size; the threads' results are in
 * s->thread_diag. */
static int pass_region(tb_sim *s, int mode, int walls_first) {
  int nt = 1;
  s->pass++;
  tb_walls w;
  tb_sweep k;
  tb_pairs pk;
  kernels_of(s, &w, &k, &pk);
#pragma omp parallel
  {
    tb_thread_diag *slot = &s->thread_diag[omp_get_thread_num()];
    if (walls_first) {
      size_t i0, i1;
      thread_grains(s, &i0, &i1);
      tb_walls_zero_range(&w, &s->g, i0, i1, slot);
      tb_grains_mirror(&s->g, i0, i1); /* the state as the caller left it */
#pragma omp barrier
    } else {
      *slot = tb_thread_diag_empty();
    }
    execute(s, mode, &pk, &k, slot);
#pragma omp master
    nt = omp_get_num_threads();
  }
  if (tiles_current(s) && nt == s->sched.nthreads) fold_units(s);
  return nt;
}

/* Forces at the current state in the order of a step: zero, walls, then pairs. */
int tb_sim_forces(tb_sim *s, tb_err *err) {
  if (ensure_partition(s, err)) return -1;
  const double t0 = omp_get_wtime();
  const int nt = pass_region(s, TB_SWEEP_NONE, 1);
  const tb_thread_diag r = reduce_threads(s->thread_diag, nt);
  s->timer[TB_TIMER_PAIRS] += omp_get_wtime() - t0;
  return overlap_guard(s, r.wall_ratio, r.wall_i == SIZE_MAX ? 0 : s->g.id[r.wall_i], err);
}

/* One pass of pair forces with the integration of mode (kernels.h); returns the reduced results
 * of the integration and splits the pass's wall time into pairs and integration (by thread 0's
 * share of its own busy time). */
static tb_thread_diag pass_run(tb_sim *s, int mode) {
  const double t0 = omp_get_wtime();
  const int nt = pass_region(s, mode, 0);
  const double el = omp_get_wtime() - t0;
  for (int t = 0; t < nt; t++)
    s->tstat[t].busy += s->thread_diag[t].busy - s->thread_diag[t].wait,
        s->tstat[t].wait += s->thread_diag[t].wait;
  if (nt == s->part_nt)
    for (int t = 0; t < nt; t++) {
      s->tstat[t].acc_busy += s->thread_diag[t].busy - s->thread_diag[t].wait;
      s->tstat[t].acc_work += (double)s->tstat[t].work;
    }
  const tb_thread_diag *d0 = &s->thread_diag[0];
  const double share = d0->busy > 0 ? d0->integ / d0->busy : 0.0;
  s->timer[TB_TIMER_INTEGRATE] += el * share;
  s->timer[TB_TIMER_PAIRS] += el * (1.0 - share);
  return reduce_threads(s->thread_diag, nt);
}

/* The error for grain i failing the sweep's guard (NaN, or its centre outside the drum). */
static int report_bad(tb_sim *s, size_t i, tb_err *err) {
  const tb_grains *g = &s->g;
  const int nan = !(isfinite(g->x[i]) && isfinite(g->y[i]) && isfinite(g->z[i]) &&
                    isfinite(g->vx[i]) && isfinite(g->wx[i]));
  char cause[512];
  if (!nan && s->run_max_overlap > 0.3)
    /* an impact too fast for the contacts, let through by an opened overlap guard */
    snprintf(cause, sizeof cause,
             "The largest overlap in this run was %.0f%% of a mean diameter (run.max_overlap = "
             "%.0f%%): the contacts are too soft for the impact speeds, and an overlap beyond a "
             "grain's radius carries its centre through the wall; raise contact.k0, or keep "
             "run.max_overlap at its default (10%%) so that the run stops before",
             100 * s->run_max_overlap, 100 * s->p.max_overlap);
  else
    snprintf(cause, sizeof cause,
             "The explicit step is unstable here: raise time.steps_per_contact (dt = %.4g s "
             "now)%s",
             s->dt,
             s->p.tangential == TB_TANG_EXPLICIT
                 ? " (the explicit tangential dashpot chatters at this dt; contact.tangential = "
                   "implicit is stable but changes the bed's motion, docs/accuracy.md)"
                 : "");
  tb_err_add(err, TB_EXIT_GUARD,
             "step %ld (t = %.6g s): grain %u (species %s) %s at (%.6g, %.6g, %.6g) m, velocity "
             "(%.4g, %.4g, %.4g) m/s. %s",
             s->step, s->step * s->dt, g->id[i], g->species[i] ? "large" : "small",
             nan ? "has a non-finite position or velocity" : "has left the drum", g->x[i], g->y[i],
             g->z[i], g->vx[i], g->vy[i], g->vz[i], cause);
  return -1;
}

int tb_sim_run(tb_sim *s, long nsteps, tb_err *err) {
  if (nsteps <= 0) return 0;
  if (ensure_partition(s, err)) return -1;
  const double skin = s->p.skin;
  /* the first kick and drift from the full-step state the caller holds */
  const double t0 = omp_get_wtime();
  int nt = 1;
  tb_walls w;
  tb_sweep kk;
  kernels_of(s, &w, &kk, NULL);
#pragma omp parallel
  {
    tb_thread_diag *slot = &s->thread_diag[omp_get_thread_num()];
    size_t i0, i1;
    thread_grains(s, &i0, &i1);
    *slot = tb_thread_diag_empty();
    tb_sweep_range(&kk, &s->g, i0, i1, TB_SWEEP_FIRST, slot);
#pragma omp master
    nt = omp_get_num_threads();
  }
  tb_thread_diag r = reduce_threads(s->thread_diag, nt);
  s->timer[TB_TIMER_INTEGRATE] += omp_get_wtime() - t0;
  for (long k = 0; k < nsteps; k++) {
    /* r: the sweep that moved the grains to this step's positions (guards, walls, displacement) */
    if (r.bad != SIZE_MAX) {
      report_bad(s, r.bad, err);
      s->step++;
      return -1;
    }
    s->step++;
    const double wall_ratio = r.wall_ratio;
    const uint32_t wall_id = r.wall_i == SIZE_MAX ? 0 : s->g.id[r.wall_i];
    if (tb_nlist_needs_rebuild(r.md2, r.md2b, skin)) {
      const double t1 = omp_get_wtime();
      if (tb_nlist_build(&s->nl, &s->cells, &s->g, s->step, err)) return -1;
      partition(s, omp_get_max_threads());
      s->timer[TB_TIMER_NEIGHBOR] += omp_get_wtime() - t1;
    }
    /* the pairs of this step; each layer then gets this step's second kick and, but on the last
     * step, the next step's first kick and drift */
    r = pass_run(s, k + 1 < nsteps ? TB_SWEEP_FUSED : TB_SWEEP_SECOND);
    if (overlap_guard(s, wall_ratio, wall_id, err)) {
      if (k + 1 < nsteps) s->step++; /* the grains have moved on: keep step and positions paired */
      return -1;
    }
  }
  return 0;
}

int tb_sim_settle(tb_sim *s, double seconds, tb_err *err) {
  const long n = (long)llround(seconds / s->dt);
  const double om = s->drum.omega, op = s->drum.omega_plates;
  s->drum.omega = s->drum.omega_plates = 0;
  const int rc = n > 0 ? tb_sim_run(s, n, err) : 0;
  s->drum.omega = om, s->drum.omega_plates = op;
  if (rc) return -1;
  tb_grains *g = &s->g;
  for (size_t i = 0; i < g->n; i++)
    g->x0[i] = g->x[i], g->y0[i] = g->y[i], g->z0[i] = g->z[i];
  s->step = 0;
  return 0;
}

/* ---- the benchmark's view (sim.h) ---- */
void tb_sim_counters_reset(tb_sim *s) {
  memset(s->timer, 0, sizeof s->timer);
  for (int t = 0; t < s->nthread_diag; t++)
    s->tstat[t].busy = s->tstat[t].wait = 0;
  s->nl.time_sort = 0;
  memset(s->nl.time_part, 0, sizeof s->nl.time_part);
}

void tb_sim_counters_get(const tb_sim *s, tb_sim_counters *c) {
  memset(c, 0, sizeof *c);
  c->pairs_s = s->timer[TB_TIMER_PAIRS];
  c->walls_s = s->timer[TB_TIMER_WALLS];
  c->neighbor_s = s->timer[TB_TIMER_NEIGHBOR] - s->nl.time_sort;
  c->sort_s = s->nl.time_sort;
  for (int k = 0; k < TB_NLIST_PARTS; k++)
    c->build_part_s[k] = s->nl.time_part[k];
  c->integrate_s = s->timer[TB_TIMER_INTEGRATE];
  c->builds = s->nl.builds;
  c->npairs = s->nl.npairs;
  c->contacts = s->contacts;
  c->threads = s->part_nt;
  c->tiled = s->use_tiles;
  c->tiled_units = s->use_tiles ? s->tiles.nunits : 0;
  for (int t = 0; t < s->nthread_diag && t < TB_SIM_MAX_COUNTED_THREADS; t++)
    c->busy_s[t] = s->tstat[t].busy, c->wait_s[t] = s->tstat[t].wait, c->speed[t] = s->tstat[t].speed;
  for (int t = 0; t <= s->part_nt && t <= TB_SIM_MAX_COUNTED_THREADS; t++)
    c->part[t] = s->part[t];
}

int tb_sim_schedule_model(const tb_sim *s, int nt, double *ranges, double *tiles, int *units) {
  const int nb = s->nblocks;
  uint64_t *w = malloc((size_t)(nb ? nb : 1) * sizeof *w);
  double *speed = malloc((size_t)nt * sizeof *speed);
  int *part = malloc((size_t)(nt + 1) * sizeof *part);
  tb_tiles ts = {0};
  tb_err err;
  tb_err_clear(&err);
  int rc = -1;
  if (w && speed && part) {
    for (int b = 0; b < nb; b++)
      w[b] = tb_sim_block_work(s, b);
    for (int t = 0; t < nt; t++)
      speed[t] = 1.0;
    tb_partition_cut(w, nb, speed, nt, part);
    *ranges = tb_tiles_range_makespan(w, part, nt, speed);
    if (tb_tiles_build(&ts, &s->cells, s->nl.start, nt, speed, part, &err) == 0)
      *tiles = ts.makespan, *units = ts.nunits, rc = 0;
  }
  tb_tiles_free(&ts);
  free(w), free(speed), free(part);
  return rc;
}

double tb_sim_bytes_per_grain(const tb_sim *s) {
  const double n = (double)s->g.n;
  const double grains = (double)tb_grains_bytes_per_grain() + sizeof(double) + sizeof(uint32_t) + 1;
  return grains + (double)tb_nlist_bytes_per_grain(&s->nl) + (double)tb_cells_bytes(&s->cells) / n +
         (double)s->nblocks * sizeof(tb_block_diag) / n;
}

int tb_sim_nblocks(const tb_sim *s) { return s->nblocks; }

uint64_t tb_sim_block_pairs(const tb_sim *s, int b) {
  return s->nl.start[tb_cells_layer_begin(&s->cells, b + 1)] -
         s->nl.start[tb_cells_layer_begin(&s->cells, b)];
}

size_t tb_sim_grain_count(const tb_sim *s) { return s->g.n; }
long tb_sim_step(const tb_sim *s) { return s->step; }
double tb_sim_dt(const tb_sim *s) { return s->dt; }
void tb_sim_copy_grains(const tb_sim *s, tb_grains *bed) { tb_grains_copy(bed, &s->g); }
void tb_sim_set_bed(tb_sim *s, const tb_grains *bed, long step) {
  tb_grains_copy(&s->g, bed);
  s->step = step;
}
