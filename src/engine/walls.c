/* Drum walls of SPEC §2: the cylinder (radius R about the x axis) and the two end plates at
 * x = +-L/2, each a particle of infinite mass and radius that turns with the drum, so the wall's
 * velocity at the contact point r_c is Omega x r_c = omega (0, -z_c, y_c). The plates have their
 * own law (the cylinder's with drum.plate_mu: 0 = frictionless) and their own rotation
 * (drum.plates = fixed: at rest), for issue 18's end-plate scenes. Each grain touches the
 * walls independently of all others, so the wall forces are added grain by grain inside the
 * integration sweep (integrate.c) of the step, before the pair forces. */
#include <omp.h>

#include "tumble/contact/laws.h"
#include "tumble/engine/sim.h"

static inline double wall_contact(const tb_pair_law *law, double nx, double ny, double nz,
                                  double delta, double vwx, double vwy, double vwz,
                                  const tb_grains *g, size_t i, double f[3], double t[3]) {
  const double ri = g->rad[i];
  return tb_contact_kernel(law, nx, ny, nz, delta, g->px[i] - vwx, g->py[i] - vwy, g->pz[i] - vwz,
                           ri * g->qx[i], ri * g->qy[i], ri * g->qz[i], f, t);
}

/* One wall contact of the general laws; h: the wall's history slot of grain i (x, y, z, step) or
 * NULL. A slot last updated before the previous step's evaluation belongs to a contact that has
 * ended, so it starts from zero. */
static void wall_general(const tb_sim *s, const tb_pair_law *law, double nx, double ny, double nz,
                         double delta, double vwx, double vwy, double vwz, const tb_grains *g,
                         size_t i, double *hx, double *hy, double *hz, double *hs, double f[3],
                         double t[3]) {
  const double ri = g->rad[i];
  const tb_v3 vr = {g->px[i] - vwx, g->py[i] - vwy, g->pz[i] - vwz};
  const tb_v3 cw = {ri * g->qx[i], ri * g->qy[i], ri * g->qz[i]};
  const tb_v3 ur = {g->vx[i] - vwx, g->vy[i] - vwy, g->vz[i] - vwz};
  const tb_v3 uw = {ri * g->wx[i], ri * g->wy[i], ri * g->wz[i]};
  tb_v3 xi = {0, 0, 0};
  if (hx && hs[i] >= (double)s->step - 1.0) xi = (tb_v3){hx[i], hy[i], hz[i]};
  const tb_ft r = tb_contact_general(tb_law_coef_of(law), hx != NULL, s->dt, nx, ny, nz, delta, vr,
                                     cw, ur, uw, xi);
  f[0] = r.fx, f[1] = r.fy, f[2] = r.fz, t[0] = r.tx, t[1] = r.ty, t[2] = r.tz;
  if (hx) hx[i] = r.xx, hy[i] = r.xy, hz[i] = r.xz, hs[i] = (double)s->step;
}

/* The walls of grain i under the general laws (tb_walls_grain's geometry). */
static double walls_grain_general(tb_sim *s, size_t i) {
  tb_grains *g = &s->g;
  const double R = s->radius, hl = s->half_len, om = s->omega;
  const double ri = g->rad[i], x = g->x[i], y = g->y[i], z = g->z[i];
  const tb_pair_law *law = &s->model.wall[g->species[i]];
  const tb_pair_law *plaw = &s->model.plate[g->species[i]];
  const double op = s->omega_plates;
  const int h = s->model.history;
  double f[3], t[3], fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0, dmax = 0;
  const double rho2 = y * y + z * z;
  if (rho2 > (R - ri) * (R - ri)) {
    const double rho = sqrt(rho2), delta = rho + ri - R;
    if (delta > 0 && rho > 0) {
      const double ny = -y / rho, nz = -z / rho, sc = R / rho;
      wall_general(s, law, 0, ny, nz, delta, 0, -om * z * sc, om * y * sc, g, i, h ? g->hcx : NULL,
                   g->hcy, g->hcz, g->hcs, f, t);
      fx += f[0], fy += f[1], fz += f[2], tx += t[0], ty += t[1], tz += t[2];
      dmax = delta;
    }
  }
  for (int side = -1; side <= 1; side += 2) { /* plate at side L/2, normal -side x */
    const double delta = side > 0 ? x + ri - hl : -hl - (x - ri);
    if (!(delta > 0)) continue;
    wall_general(s, plaw, -side, 0, 0, delta, 0, -op * z, op * y, g, i, h ? g->hpx : NULL, g->hpy,
                 g->hpz, g->hps, f, t);
    fx += f[0], fy += f[1], fz += f[2], tx += t[0], ty += t[1], tz += t[2];
    dmax = delta > dmax ? delta : dmax;
  }
  g->fx[i] += fx, g->fy[i] += fy, g->fz[i] += fz;
  g->tx[i] += ri * tx, g->ty[i] += ri * ty, g->tz[i] += ri * tz;
  return dmax / (2.0 * ri);
}

double tb_walls_grain(tb_sim *s, size_t i) {
  if (s->model.general) return walls_grain_general(s, i);
  tb_grains *g = &s->g;
  const double R = s->radius, hl = s->half_len, om = s->omega;
  const double ri = g->rad[i], x = g->x[i], y = g->y[i], z = g->z[i];
  const tb_pair_law *law = &s->model.wall[g->species[i]];
  const tb_pair_law *plaw = &s->model.plate[g->species[i]];
  const double op = s->omega_plates;
  double f[3], t[3], fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0, dmax = 0;
  const double rho2 = y * y + z * z;
  if (rho2 > (R - ri) * (R - ri)) { /* cylinder */
    const double rho = sqrt(rho2), delta = rho + ri - R;
    if (delta > 0 && rho > 0) {
      const double ny = -y / rho, nz = -z / rho, sc = R / rho;
      wall_contact(law, 0, ny, nz, delta, 0, -om * z * sc, om * y * sc, g, i, f, t);
      fx += f[0], fy += f[1], fz += f[2], tx += t[0], ty += t[1], tz += t[2];
      dmax = delta;
    }
  }
  if (x + ri > hl) { /* plate at +L/2, normal -x */
    const double delta = x + ri - hl;
    wall_contact(plaw, -1, 0, 0, delta, 0, -op * z, op * y, g, i, f, t);
    fx += f[0], fy += f[1], fz += f[2], tx += t[0], ty += t[1], tz += t[2];
    dmax = delta > dmax ? delta : dmax;
  }
  if (x - ri < -hl) { /* plate at -L/2, normal +x */
    const double delta = -hl - (x - ri);
    wall_contact(plaw, 1, 0, 0, delta, 0, -op * z, op * y, g, i, f, t);
    fx += f[0], fy += f[1], fz += f[2], tx += t[0], ty += t[1], tz += t[2];
    dmax = delta > dmax ? delta : dmax;
  }
  g->fx[i] += fx, g->fy[i] += fy, g->fz[i] += fz;
  g->tx[i] += ri * tx, g->ty[i] += ri * ty, g->tz[i] += ri * tz;
  return dmax / (2.0 * ri);
}

void tb_walls_zero_add(tb_sim *s, tb_thread_diag *slot) {
  tb_grains *g = &s->g;
  double worst = 0.0;
  size_t worst_i = SIZE_MAX;
  int b0, b1; /* the grains of this thread's pair blocks (sim.h) */
  tb_sim_thread_blocks(s, omp_get_thread_num(), omp_get_num_threads(), &b0, &b1);
  const size_t i0 = tb_cells_layer_begin(&s->cells, b0), i1 = tb_cells_layer_begin(&s->cells, b1);
  for (size_t i = i0; i < i1; i++) {
    g->fx[i] = g->fy[i] = g->fz[i] = 0.0;
    g->tx[i] = g->ty[i] = g->tz[i] = 0.0;
    const double ratio = tb_walls_grain(s, i);
    if (ratio > worst) worst = ratio, worst_i = i;
  }
  *slot = tb_thread_diag_empty();
  slot->wall_ratio = worst, slot->wall_i = worst_i;
}
