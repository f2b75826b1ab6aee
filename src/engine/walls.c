/* Drum walls of SPEC §2: the cylinder (radius R about the x axis) and the two end plates at
 * x = +-L/2, each a particle of infinite mass and radius that turns with the drum, so the wall's
 * velocity at the contact point r_c is Omega x r_c = omega (0, -z_c, y_c). The plates have their
 * own law (the cylinder's with drum.plate_mu: 0 = frictionless) and their own rotation
 * (drum.plates = fixed: at rest), for issue 18's end-plate scenes. Each grain touches the walls
 * independently of all others, so the wall forces are added grain by grain inside the sweep of
 * the step (sweep.c), before the pair forces. One geometry for every law: the contact itself is
 * the paper's fast path (tb_contact_kernel) or the law's composition (contact/parts.h) with the
 * tangential spring's wall history per grain, and the rolling part when it is on (against the
 * wall's own rotation W: w_i - W, with R* = R_i). */
#include "tumble/engine/kernels.h"

/* One wall contact: normal n (from the wall into the grain), overlap delta, the wall's velocity
 * vw at the contact point and its rotation W about x; h: grain i's history slot with this wall
 * (x, y, z, step) or NULL. A slot last updated before the previous step's evaluation belongs to
 * a contact that has ended, so it starts from zero. Adds to f, t (the torque over R_i) and tr
 * (the rolling torque). */
static inline void wall_contact(const tb_walls *w, const tb_pair_law *law, double nx, double ny,
                                double nz, double delta, double vwx, double vwy, double vwz,
                                double W, const tb_grains *g, size_t i, double *hx, double *hy,
                                double *hz, double *hs, double f[3], double t[3], double tr[3]) {
  const double ri = g->rad[i];
  const tb_v3 vr = {g->px[i] - vwx, g->py[i] - vwy, g->pz[i] - vwz};
  const tb_v3 cw = {ri * g->qx[i], ri * g->qy[i], ri * g->qz[i]};
  tb_ft r;
  if (!w->general) {
    r = tb_contact_kernel(tb_paper_law_of(law), nx, ny, nz, delta, vr, cw);
  } else {
    const tb_v3 ur = {g->vx[i] - vwx, g->vy[i] - vwy, g->vz[i] - vwz};
    const tb_v3 uw = {ri * g->wx[i], ri * g->wy[i], ri * g->wz[i]};
    tb_v3 xi = {0, 0, 0};
    if (hx && hs[i] >= (double)w->step - 1.0) xi = (tb_v3){hx[i], hy[i], hz[i]};
    const tb_law_coef coef = tb_law_coef_of(law);
    r = tb_law_eval(w->law, coef, w->dt, nx, ny, nz, delta, vr, cw, ur, uw, xi);
    if (hx) hx[i] = r.xx, hy[i] = r.xy, hz[i] = r.xz, hs[i] = (double)w->step;
    if (w->rolling) {
      const tb_v3 dw = {g->qx[i] - W, g->qy[i], g->qz[i]};
      const tb_v3 rt = tb_rolling_viscous(&coef, r.fn, nx, ny, nz, dw, ri);
      tr[0] += rt.x, tr[1] += rt.y, tr[2] += rt.z;
    }
  }
  f[0] += r.fx, f[1] += r.fy, f[2] += r.fz, t[0] += r.tx, t[1] += r.ty, t[2] += r.tz;
}

double tb_walls_grain(const tb_walls *w, tb_grains *g, size_t i) {
  const double ri = g->rad[i], x = g->x[i], y = g->y[i], z = g->z[i];
  const int sp = g->species[i], h = w->history;
  double f[3] = {0, 0, 0}, t[3] = {0, 0, 0}, tr[3] = {0, 0, 0}, dmax = 0;
  tb_drum_contact c;
  if (tb_drum_cylinder(&w->drum, y, z, ri, &c)) { /* the cylinder */
    wall_contact(w, &w->wall[sp], c.nx, c.ny, c.nz, c.delta, c.vx, c.vy, c.vz, w->drum.omega, g,
                 i, h ? g->hcx : NULL, g->hcy, g->hcz, g->hcs, f, t, tr);
    dmax = c.delta;
  }
  /* the plates (a grain is shorter than the drum: it touches one at most) */
  for (int side = 1; side >= -1; side -= 2) {
    if (!tb_drum_plate(&w->drum, side, x, y, z, ri, &c)) continue;
    wall_contact(w, &w->plate[sp], c.nx, c.ny, c.nz, c.delta, c.vx, c.vy, c.vz,
                 w->drum.omega_plates, g, i, h ? g->hpx : NULL, g->hpy, g->hpz, g->hps, f, t, tr);
    dmax = c.delta > dmax ? c.delta : dmax;
  }
  double *F = tb_grains_force(g, i);
  F[TB_FX] += f[0], F[TB_FY] += f[1], F[TB_FZ] += f[2];
  F[TB_TX] += ri * t[0], F[TB_TY] += ri * t[1], F[TB_TZ] += ri * t[2];
  if (w->rolling) F[TB_TX] += tr[0], F[TB_TY] += tr[1], F[TB_TZ] += tr[2];
  return dmax / (2.0 * ri);
}

void tb_walls_zero_range(const tb_walls *w, tb_grains *g, size_t i0, size_t i1,
                         tb_thread_diag *slot) {
  double worst = 0.0;
  size_t worst_i = SIZE_MAX;
  for (size_t i = i0; i < i1; i++) {
    double *F = tb_grains_force(g, i);
    for (int a = 0; a < TB_FORCE_RECORD; a++)
      F[a] = 0.0;
    const double ratio = tb_walls_grain(w, g, i);
    if (ratio > worst) worst = ratio, worst_i = i;
  }
  *slot = tb_thread_diag_empty();
  slot->wall_ratio = worst, slot->wall_i = worst_i;
}
