/* Drum walls of SPEC §2: the cylinder (radius R about the x axis) and the two end plates at
 * x = +-L/2, each a particle of infinite mass and radius that turns with the drum, so the wall's
 * velocity at the contact point r_c is Omega x r_c = omega (0, -z_c, y_c). The plates have their
 * own law (the cylinder's with drum.plate_mu: 0 = frictionless) and their own rotation
 * (drum.plates = fixed: at rest), for issue 18's end-plate scenes. Each grain touches the walls
 * independently of all others, so the wall forces are added inside the sweep of the step
 * (sweep.c), before the pair forces: grain by grain (tb_walls_grain), or a sweep chunk's grains
 * in one batch (tb_walls_grains, the same operations: for the paper's law one vector loop over
 * the grains, for the other laws one over their listed wall contacts; with the rolling part grain
 * by grain). One geometry for every law: the contact itself is the paper's fast path
 * (tb_contact_kernel) or the law's composition (contact/parts.h) with the tangential spring's
 * wall history per grain, and the rolling part when it is on (against the wall's own rotation W:
 * w_i - W, with R* = R_i). */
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

/* The paper's law at a wall, per lane of a vector loop: tb_contact_kernel with the species' law
 * picked without a branch (sp: 0 or 1) from the two laws' coefficients. */
typedef struct paper_pair {
  double k[2], gn[2], mu[2], gt[2];
} paper_pair;
static inline paper_pair paper_pair_of(const tb_pair_law *law) {
  return (paper_pair){{law[0].k, law[1].k},
                      {law[0].gamma_n, law[1].gamma_n},
                      {law[0].mu, law[1].mu},
                      {law[0].g_t, law[1].g_t}};
}
static inline tb_ft paper_wall(const paper_pair *l, int sp, double nx, double ny, double nz,
                               double delta, tb_v3 vr, tb_v3 cw) {
  const tb_paper_law law = {sp ? l->k[1] : l->k[0], sp ? l->gn[1] : l->gn[0],
                            sp ? l->mu[1] : l->mu[0], sp ? l->gt[1] : l->gt[0]};
  return tb_contact_kernel(law, nx, ny, nz, delta, vr, cw);
}

/* tb_walls_grains for the general laws (Hertz, the tangential springs) without the rolling part,
 * in three passes: the grains' wall contacts found and listed as tb_walls_grain finds them
 * (tb_drum_cylinder, then the plates; their data and the wall histories' displacements, read as
 * wall_contact reads them, in columns); the law on the listed contacts in one vector loop per
 * composition (only real contacts: a grain near a wall mostly touches none, and the plates are
 * rare); and each grain's contacts summed in tb_walls_grain's order into its record, the
 * histories written back and stamped. The same operations, so the same bits. (One difference is
 * left: a grain touching both plates, which a grain shorter than the drum cannot, would read the
 * plates' history as it was, where tb_walls_grain's second plate reads the first one's.) */
static void walls_general(const tb_walls *w, tb_grains *g, const uint32_t *idx, int n,
                          double *ratio) {
  enum { B = TB_WALLS_BATCH, C = 3 * TB_WALLS_BATCH }; /* a grain: the cylinder, two plates */
  /* the contacts' columns, C + 8 doubles each: 6 208 bytes, so that the columns start 128 bytes
   * apart modulo 4 KiB (at C, 6 KiB, they sit two by two on the L1's same sets and alias in its
   * 4 KiB store checks: the batch took 1.6 times as long; columns cut from one buffer through
   * pointers cost gcc's run-time alias checks, 3.5 times) */
  enum { S = C + 8 };
  double nx[S], ny[S], nz[S], dl[S], vwy[S], vwz[S], ri[S];
  double px[S], py[S], pz[S], qx[S], qy[S], qz[S], vx[S], vy[S], vz[S], wx[S], wy[S], wz[S];
  double hx[S], hy[S], hz[S], fx[S], fy[S], fz[S], tx[S], ty[S], tz[S];
  int kind[C];      /* 2 (a plate) + the species */
  int first[B + 1]; /* grain e's contacts: first[e] .. first[e + 1] - 1 */
  const int h = w->history;
  const double live = (double)w->step - 1.0; /* a stamp older than this: the contact ended */
  int m = 0;
  if (h) /* the cylinder's histories (4 arrays read grain by grain, mostly from memory: their
          * misses were 40 % of this function) requested for all the batch at once */
    for (int e = 0; e < n; e++) {
      const uint32_t i = idx[e];
      __builtin_prefetch(g->hcs + i), __builtin_prefetch(g->hcx + i);
      __builtin_prefetch(g->hcy + i), __builtin_prefetch(g->hcz + i);
    }
  for (int e = 0; e < n; e++) {
    const uint32_t i = idx[e];
    const double r = g->rad[i], x = g->x[i], y = g->y[i], z = g->z[i];
    const int sp = g->species[i];
    first[e] = m;
    tb_drum_contact c[3];
    int wall[3], k = 0;
    if (tb_drum_cylinder(&w->drum, y, z, r, &c[k])) wall[k++] = 0;
    for (int side = 1; side >= -1; side -= 2)
      if (tb_drum_plate(&w->drum, side, x, y, z, r, &c[k])) wall[k++] = 1;
    for (int j = 0; j < k; j++, m++) {
      nx[m] = c[j].nx, ny[m] = c[j].ny, nz[m] = c[j].nz, dl[m] = c[j].delta;
      vwy[m] = c[j].vy, vwz[m] = c[j].vz, ri[m] = r, kind[m] = 2 * wall[j] + sp;
      px[m] = g->px[i] - c[j].vx, py[m] = g->py[i], pz[m] = g->pz[i];
      qx[m] = g->qx[i], qy[m] = g->qy[i], qz[m] = g->qz[i];
      vx[m] = g->vx[i] - c[j].vx, vy[m] = g->vy[i], vz[m] = g->vz[i];
      wx[m] = g->wx[i], wy[m] = g->wy[i], wz[m] = g->wz[i];
      const double *hs = wall[j] ? g->hps : g->hcs;
      const int on = h && hs[i] >= live;
      hx[m] = on ? (wall[j] ? g->hpx : g->hcx)[i] : 0.0;
      hy[m] = on ? (wall[j] ? g->hpy : g->hcy)[i] : 0.0;
      hz[m] = on ? (wall[j] ? g->hpz : g->hcz)[i] : 0.0;
    }
  }
  first[n] = m;
  /* the law of each contact: wall_contact's inputs (vr = p - v_wall, cw = R q, ur = v - v_wall,
   * uw = R w; the wall's x velocity is 0, subtracted above as wall_contact does) */
  const tb_law_coef L[4] = {tb_law_coef_of(&w->wall[0]), tb_law_coef_of(&w->wall[1]),
                            tb_law_coef_of(&w->plate[0]), tb_law_coef_of(&w->plate[1])};
  const double dt = w->dt;
#define WALLS_LAW(LAWFN, HERTZ, SPRING)                                                            \
  _Pragma("omp simd") for (int k = 0; k < m; k++) {                                                \
    tb_law_coef cf;                                                                                \
    const int s = kind[k];                                                                         \
    TB_LAW_COEF_FIELDS(PICK)                                                                       \
    const double r = ri[k];                                                                        \
    const tb_v3 vr = {px[k], py[k] - vwy[k], pz[k] - vwz[k]};                                      \
    const tb_v3 cw = {r * qx[k], r * qy[k], r * qz[k]};                                            \
    const tb_v3 ur = {vx[k], vy[k] - vwy[k], vz[k] - vwz[k]};                                      \
    const tb_v3 uw = {r * wx[k], r * wy[k], r * wz[k]};                                            \
    const tb_ft f =                                                                                \
        LAWFN(cf, dt, nx[k], ny[k], nz[k], dl[k], vr, cw, ur, uw, (tb_v3){hx[k], hy[k], hz[k]});   \
    fx[k] = f.fx, fy[k] = f.fy, fz[k] = f.fz, tx[k] = f.tx, ty[k] = f.ty, tz[k] = f.tz;            \
    hx[k] = f.xx, hy[k] = f.xy, hz[k] = f.xz;                                                      \
  }
#define PICK(f) cf.f = s & 2 ? (s & 1 ? L[3].f : L[2].f) : (s & 1 ? L[1].f : L[0].f);
  TB_LAW_SWITCH(w->law, WALLS_LAW)
#undef PICK
#undef WALLS_LAW
  const double stamp = (double)w->step;
  for (int e = 0; e < n; e++) { /* each grain's contacts in order, as tb_walls_grain */
    const uint32_t i = idx[e];
    double f[3] = {0, 0, 0}, t[3] = {0, 0, 0}, dmax = 0;
    for (int k = first[e]; k < first[e + 1]; k++) {
      f[0] += fx[k], f[1] += fy[k], f[2] += fz[k], t[0] += tx[k], t[1] += ty[k], t[2] += tz[k];
      const int plate = kind[k] >= 2;
      dmax = !plate ? dl[k] : dl[k] > dmax ? dl[k] : dmax;
      if (!h) continue;
      if (plate)
        g->hpx[i] = hx[k], g->hpy[i] = hy[k], g->hpz[i] = hz[k], g->hps[i] = stamp;
      else
        g->hcx[i] = hx[k], g->hcy[i] = hy[k], g->hcz[i] = hz[k], g->hcs[i] = stamp;
    }
    const double r = g->rad[i];
    double *F = tb_grains_force(g, i);
    F[TB_FX] += f[0], F[TB_FY] += f[1], F[TB_FZ] += f[2];
    F[TB_TX] += r * t[0], F[TB_TY] += r * t[1], F[TB_TZ] += r * t[2];
    ratio[e] = dmax / (2.0 * r);
  }
}

void tb_walls_grains(const tb_walls *w, tb_grains *g, const uint32_t *idx, int n, double *ratio) {
  _Static_assert(TB_NSPECIES == 2, "paper_wall picks the law of 2 species");
  if (w->rolling || n > TB_WALLS_BATCH) {
    for (int e = 0; e < n; e++)
      ratio[e] = tb_walls_grain(w, g, idx[e]);
    return;
  }
  if (w->general) {
    walls_general(w, g, idx, n, ratio);
    return;
  }
  enum { B = TB_WALLS_BATCH };
  /* the grains' data in columns first (gcc 12 does not vectorise the gathers here), then one
   * vector loop over them */
  double r[B], x[B], y[B], z[B], px[B], py[B], pz[B], qx[B], qy[B], qz[B];
  int sp[B];
  for (int e = 0; e < n; e++) {
    const uint32_t i = idx[e];
    r[e] = g->rad[i], x[e] = g->x[i], y[e] = g->y[i], z[e] = g->z[i];
    px[e] = g->px[i], py[e] = g->py[i], pz[e] = g->pz[i];
    qx[e] = g->qx[i], qy[e] = g->qy[i], qz[e] = g->qz[i];
    sp[e] = g->species[i];
  }
  /* each grain's wall force f, torque t (over R_i) and largest overlap */
  double fx[B], fy[B], fz[B], tx[B], ty[B], tz[B], dm[B];
  const tb_drum d = w->drum;
  const paper_pair lw = paper_pair_of(w->wall), lp = paper_pair_of(w->plate);
  /* the cylinder (tb_drum_cylinder, then wall_contact), then the plate it touches, if any
   * (tb_drum_plate: a grain shorter than the drum, which the profile's check ensures, touches one
   * at most, and the side +1 is tested first as in tb_walls_grain): the same operations, each
   * lane's law computed for both and kept where it touches (a lane that touches nothing keeps 0,
   * where tb_walls_grain adds nothing to 0) */
#pragma omp simd
  for (int e = 0; e < n; e++) {
    const double ri = r[e], R = d.R, rho2 = y[e] * y[e] + z[e] * z[e];
    const double rho = sqrt(rho2), delta = rho + ri - R;
    const int cyl = (rho2 > (R - ri) * (R - ri)) & (delta > 0) & (rho > 0);
    const double sc = R / rho;
    const tb_v3 cw = {ri * qx[e], ri * qy[e], ri * qz[e]};
    const tb_v3 vr = {px[e] - 0.0, py[e] - -d.omega * z[e] * sc, pz[e] - d.omega * y[e] * sc};
    const tb_ft c = paper_wall(&lw, sp[e], 0.0, -y[e] / rho, -z[e] / rho, delta, vr, cw);
    double ax = cyl ? 0.0 + c.fx : 0.0, ay = cyl ? 0.0 + c.fy : 0.0, az = cyl ? 0.0 + c.fz : 0.0;
    double bx = cyl ? 0.0 + c.tx : 0.0, by = cyl ? 0.0 + c.ty : 0.0, bz = cyl ? 0.0 + c.tz : 0.0;
    double top = cyl ? delta : 0.0;
    const double dp = x[e] + ri - d.hl, dn = -d.hl - (x[e] - ri);
    const int pos = dp > 0, plate = pos | (dn > 0);
    const double dl = pos ? dp : dn;
    const tb_v3 ur = {px[e] - 0.0, py[e] - -d.omega_plates * z[e], pz[e] - d.omega_plates * y[e]};
    const tb_ft p = paper_wall(&lp, sp[e], pos ? -1.0 : 1.0, 0.0, 0.0, dl, ur, cw);
    ax = plate ? ax + p.fx : ax, ay = plate ? ay + p.fy : ay, az = plate ? az + p.fz : az;
    bx = plate ? bx + p.tx : bx, by = plate ? by + p.ty : by, bz = plate ? bz + p.tz : bz;
    top = plate & (dl > top) ? dl : top;
    fx[e] = ax, fy[e] = ay, fz[e] = az, tx[e] = bx, ty[e] = by, tz[e] = bz, dm[e] = top;
  }
  /* into the grains' force records (as tb_walls_grain) */
  for (int e = 0; e < n; e++) {
    const double ri = r[e];
    double *F = tb_grains_force(g, idx[e]);
    F[TB_FX] += fx[e], F[TB_FY] += fy[e], F[TB_FZ] += fz[e];
    F[TB_TX] += ri * tx[e], F[TB_TY] += ri * ty[e], F[TB_TZ] += ri * tz[e];
    ratio[e] = dm[e] / (2.0 * ri);
  }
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
