/* Velocity Verlet for translation and rotation (spheres: no orientation is needed), with a velocity
 * predictor for the dissipative forces: the forces at t+dt need v(t+dt), which velocity Verlet only
 * knows after them; using the half-step velocity would make the damping first order in dt. The
 * prediction v(t) + dt a(t) is second order, so the scheme stays second order (tests/test_impact).
 *   v <- v + dt/2 a(t);  x <- x + dt v;  v_pred = v + dt/2 a(t);  a(t+dt) = F(x, v_pred)/m;
 *   v <- v + dt/2 a(t+dt)
 * Inside tb_sim_run the second kick of a step and the first kick and drift of the next are one
 * sweep (tb_integrate_range, TB_SWEEP_FUSED), with the same operations in the same order as the two
 * separate kicks, so the result is the same bit for bit; the same sweep zeroes the forces and adds
 * the wall forces (walls need only the grain's own new position and predicted velocities). The
 * pair pass (forces.c) calls it on each cell layer as soon as that layer's forces are final, so a
 * step reads and writes each layer's arrays while they are still in cache.
 * The sweep also checks every grain in release builds: a NaN or a centre outside the drum stops
 * the run with the grain, the step and what to change. */
#include <math.h>
#include <omp.h>
#include <stdint.h>

#include "tumble/engine/sim.h"

/* The sweep over grains [i0, i1). poly: each grain's own 1/m, 1/I and R (grains.polydispersity),
 * else its species' (a byte per grain instead of 24: the sweep is limited by memory traffic).
 * Always inlined with poly a constant, so the paper's scenes keep their loop. */
static inline __attribute__((always_inline)) void sweep(tb_sim *s, size_t i0, size_t i1, int mode,
                                                        tb_thread_diag *acc, const int poly) {
  tb_grains *g = &s->g;
  const double dt = s->dt, h = 0.5 * dt, gz = s->gz;
  double *restrict vx = g->vx, *restrict vy = g->vy, *restrict vz = g->vz;
  double *restrict wx = g->wx, *restrict wy = g->wy, *restrict wz = g->wz;
  double *restrict fx = g->fx, *restrict fy = g->fy, *restrict fz = g->fz;
  double *restrict tx = g->tx, *restrict ty = g->ty, *restrict tz = g->tz;
  /* 1/m, 1/I and R by species (the values tb_grains holds per grain: 1/mass, 1/inertia and
   * radius of the species, which tb_sim_start checks, so the bits are the same) */
  const uint8_t *restrict sp = g->species;
  const double *restrict gim = g->inv_mass, *restrict gii = g->inv_inertia, *restrict grad = g->rad;
  const double im0 = 1.0 / s->model.mass[0], im1 = 1.0 / s->model.mass[1];
  const double ii0 = 1.0 / s->model.inertia[0], ii1 = 1.0 / s->model.inertia[1];
  if (mode == TB_SWEEP_SECOND) { /* the second kick alone: the end of a run */
    for (size_t i = i0; i < i1; i++) {
      const double im = poly ? gim[i] : sp[i] ? im1 : im0, ii = poly ? gii[i] : sp[i] ? ii1 : ii0;
      vx[i] += h * fx[i] * im;
      vy[i] += h * fy[i] * im;
      vz[i] += h * (fz[i] * im + gz);
      wx[i] += h * tx[i] * ii;
      wy[i] += h * ty[i] * ii;
      wz[i] += h * tz[i] * ii;
    }
    return;
  }
  const int fused = mode == TB_SWEEP_FUSED;
  const double R = s->radius, R2 = R * R, hl = s->half_len;
  double md2 = acc->md2, md2b = acc->md2b, wall_worst = acc->wall_ratio;
  size_t bad = acc->bad, wall_i = acc->wall_i;
  double *restrict x = g->x, *restrict y = g->y, *restrict z = g->z;
  double *restrict px = g->px, *restrict py = g->py, *restrict pz = g->pz;
  double *restrict qx = g->qx, *restrict qy = g->qy, *restrict qz = g->qz;
  const double r0 = s->model.radius[0], r1 = s->model.radius[1];
  const double *restrict xb = g->xb, *restrict yb = g->yb, *restrict zb = g->zb;
  /* in chunks: a vector loop for the kinematics, then a short scalar pass for the displacement's
   * top two, the guard and the walls of the grains that need them */
  enum { CH = 256 };
  double d2c[CH];
  unsigned char flag[CH]; /* 1: outside or NaN, 2: near a wall */
  for (size_t c0 = i0; c0 < i1; c0 += CH) {
    const int n = i1 - c0 < CH ? (int)(i1 - c0) : CH;
    double *restrict d2o = d2c;
    unsigned char *restrict fo = flag;
#pragma omp simd
    for (int k = 0; k < n; k++) {
      const size_t i = c0 + (size_t)k;
      const double im = poly ? gim[i] : sp[i] ? im1 : im0, ii = poly ? gii[i] : sp[i] ? ii1 : ii0;
      double ux = vx[i], uy = vy[i], uz = vz[i], ox = wx[i], oy = wy[i], oz = wz[i];
      if (fused) { /* second kick of the step whose forces are now final */
        ux += h * fx[i] * im, uy += h * fy[i] * im, uz += h * (fz[i] * im + gz);
        ox += h * tx[i] * ii, oy += h * ty[i] * ii, oz += h * tz[i] * ii;
      }
      const double ax = fx[i] * im, ay = fy[i] * im, az = fz[i] * im + gz;
      const double ux1 = ux + h * ax, uy1 = uy + h * ay, uz1 = uz + h * az;
      vx[i] = ux1, vy[i] = uy1, vz[i] = uz1;
      px[i] = ux1 + h * ax, py[i] = uy1 + h * ay, pz[i] = uz1 + h * az;
      const double xi = x[i] + dt * ux1, yi = y[i] + dt * uy1, zi = z[i] + dt * uz1;
      x[i] = xi, y[i] = yi, z[i] = zi;
      const double bx = tx[i] * ii, by = ty[i] * ii, bz = tz[i] * ii;
      const double ox1 = ox + h * bx, oy1 = oy + h * by, oz1 = oz + h * bz;
      wx[i] = ox1, wy[i] = oy1, wz[i] = oz1;
      qx[i] = ox1 + h * bx, qy[i] = oy1 + h * by, qz[i] = oz1 + h * bz;
      fx[i] = fy[i] = fz[i] = 0.0;
      tx[i] = ty[i] = tz[i] = 0.0;
      const double dx = xi - xb[i], dy = yi - yb[i], dz = zi - zb[i];
      d2o[k] = dx * dx + dy * dy + dz * dz;
      /* NaN fails every comparison, so test for "inside" rather than "outside" */
      const double rho2 = yi * yi + zi * zi, ri = poly ? grad[i] : sp[i] ? r1 : r0;
      const int inside = rho2 <= R2 && xi <= hl && xi >= -hl && ox1 == ox1 && oy1 == oy1 &&
                         oz1 == oz1 && ux1 == ux1 && uy1 == uy1 && uz1 == uz1;
      const int wall = rho2 > (R - ri) * (R - ri) || xi + ri > hl || xi - ri < -hl;
      fo[k] = (unsigned char)((inside ? 0 : 1) | (wall ? 2 : 0));
    }
    for (int k = 0; k < n; k++) {
      tb_top2_add(d2c[k], &md2, &md2b);
      if (!flag[k]) continue;
      const size_t i = c0 + (size_t)k;
      if ((flag[k] & 1) && i < bad) bad = i;
      if (flag[k] & 2) {
        const double ratio = tb_walls_grain(s, i); /* ties: the smaller index, on any partition */
        if (ratio > wall_worst || (ratio == wall_worst && ratio > 0 && i < wall_i))
          wall_worst = ratio, wall_i = i;
      }
    }
  }
  acc->md2 = md2, acc->md2b = md2b, acc->bad = bad, acc->wall_ratio = wall_worst,
  acc->wall_i = wall_i;
}

void tb_integrate_range(tb_sim *s, size_t i0, size_t i1, int mode, tb_thread_diag *acc) {
  if (s->model.poly > 0)
    sweep(s, i0, i1, mode, acc, 1);
  else
    sweep(s, i0, i1, mode, acc, 0);
}

void tb_integrate_kick_drift(tb_sim *s, int fused, tb_thread_diag *slot) {
  int b0, b1; /* the grains of this thread's pair blocks (sim.h) */
  tb_sim_thread_blocks(s, omp_get_thread_num(), omp_get_num_threads(), &b0, &b1);
  const size_t i0 = tb_cells_layer_begin(&s->cells, b0), i1 = tb_cells_layer_begin(&s->cells, b1);
  *slot = tb_thread_diag_empty();
  tb_integrate_range(s, i0, i1, fused ? TB_SWEEP_FUSED : TB_SWEEP_FIRST, slot);
}

int tb_integrate_report(tb_sim *s, size_t i, tb_err *err) {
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
