/* The simulation object and its step loop (see sim.h for the data flow of one step). */
#define _POSIX_C_SOURCE 200809L
#include "tumble/sim.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "tumble/scene.h"

#define TB_PI 3.14159265358979323846

double tb_sim_time(const tb_sim *s) { return (double)s->step * s->dt; }

/* Everything but the grains: contact table, dt, drum, storage for n grains, cells, list. */
int tb_sim_init_custom(tb_sim *s, const tb_params *p, size_t n, const int present[TB_NSPECIES],
                       tb_err *err) {
  memset(s, 0, sizeof *s);
  s->p = *p;
  tb_contact_model_init(&s->model, p, present);
  s->dt = s->model.dt;
  s->omega = 2.0 * TB_PI * p->rotation_rate;
  s->half_len = 0.5 * p->drum_length;
  s->radius = p->drum_radius;
  s->gz = -p->gravity;
  if (n == 0) {
    tb_err_add(err, TB_EXIT_INPUT, "the scene holds no grain (check scene.fill_height)");
    return -1;
  }
  if (n >= UINT32_MAX / 2) {
    tb_err_add(err, TB_EXIT_INPUT, "%zu grains: more than this build supports (2^31)", n);
    return -1;
  }
  if (tb_grains_alloc(&s->g, n, err)) return -1;
  double rmax = 0;
  for (int sp = 0; sp < TB_NSPECIES; sp++)
    if (present[sp] && s->model.radius[sp] > rmax) rmax = s->model.radius[sp];
  if (tb_cells_init(&s->cells, s->half_len, s->radius, 2 * rmax + p->skin, n, err)) return -1;
  if (tb_nlist_init(&s->nl, n, p->skin, p->max_neighbors, 0, err)) return -1;
  s->block_width = 1; /* one cell layer per block: the half list only reaches forward (forces.c) */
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

int tb_sim_start(tb_sim *s, tb_err *err) {
  if (tb_nlist_build(&s->nl, &s->cells, &s->g, s->step, err)) return -1;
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
  if (tb_scene_build(p, &s->model, &s->g, err)) return -1;
  return tb_sim_start(s, err);
}

void tb_sim_free(tb_sim *s) {
  tb_grains_free(&s->g);
  tb_cells_free(&s->cells);
  tb_nlist_free(&s->nl);
  free(s->blocks);
  memset(s, 0, sizeof *s);
}

int tb_sim_forces(tb_sim *s, tb_err *err) {
  tb_grains *g = &s->g;
  double t0 = omp_get_wtime();
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < g->n; i++) {
    g->fx[i] = g->fy[i] = g->fz[i] = 0.0;
    g->tx[i] = g->ty[i] = g->tz[i] = 0.0;
  }
  tb_forces_pairs(s);
  /* reduce the per-block diagnostics in block order (deterministic) */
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
  double t1 = omp_get_wtime();
  tb_forces_walls(s);
  double t2 = omp_get_wtime();
  if (s->max_overlap_ratio > s->run_max_overlap) s->run_max_overlap = s->max_overlap_ratio;
  s->timer[TB_TIMER_PAIRS] += t1 - t0;
  s->timer[TB_TIMER_WALLS] += t2 - t1;
  if (s->max_overlap_ratio > s->p.max_overlap) {
    char with[64];
    if (s->max_overlap_id[1] == UINT32_MAX) snprintf(with, sizeof with, "the drum wall");
    else snprintf(with, sizeof with, "grain %u", s->max_overlap_id[1]);
    tb_err_add(err, TB_EXIT_GUARD,
               "step %ld (t = %.6g s): grain %u overlaps %s by %.1f%% of their mean diameter, above "
               "run.max_overlap = %.1f%%: the contacts are too soft for the impact speeds or dt is "
               "too large; raise contact.k0 or time.steps_per_contact",
               s->step, tb_sim_time(s), s->max_overlap_id[0], with, 100 * s->max_overlap_ratio,
               100 * s->p.max_overlap);
    return -1;
  }
  return 0;
}

int tb_sim_run(tb_sim *s, long nsteps, tb_err *err) {
  const double half_skin2 = 0.25 * s->p.skin * s->p.skin;
  for (long k = 0; k < nsteps; k++) {
    double t0 = omp_get_wtime(), md2;
    int rc = tb_integrate_first_half(s, &md2, err);
    double t1 = omp_get_wtime();
    s->timer[TB_TIMER_INTEGRATE] += t1 - t0;
    s->step++;
    if (rc) return -1;
    if (md2 > half_skin2) {
      if (tb_nlist_build(&s->nl, &s->cells, &s->g, s->step, err)) return -1;
      s->timer[TB_TIMER_NEIGHBOR] += omp_get_wtime() - t1;
    }
    if (tb_sim_forces(s, err)) return -1;
    double t2 = omp_get_wtime();
    tb_integrate_second_half(s);
    s->timer[TB_TIMER_INTEGRATE] += omp_get_wtime() - t2;
  }
  return 0;
}
