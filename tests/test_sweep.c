/* The sweep (engine/sweep.c, the integration kernel) on its own, without tb_sim:
 *  1. constant acceleration (a force held fixed plus gravity) and a constant torque: velocity
 *     Verlet is exact there, so after a FIRST sweep, K FUSED sweeps and a SECOND one the grain is
 *     at x0 + v0 t + a t^2 / 2 with velocity v0 + a t and angular velocity w0 + (tau / I) t, to
 *     rounding; the predicted velocities (px, qx) are the full-step ones at the force evaluation;
 *  2. the guard: the first grain whose centre left the drum (or whose velocity is NaN) is reported,
 *     not a later one; a grain overlapping the cylinder gets its wall force (pointing inwards)
 *     and its overlap ratio reported; grains away from the walls get none (forces zeroed);
 *  3. the same bits and results when the grains are swept in two ranges instead of one (what the
 *     thread partition does), and the displacement's top two since the last build. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "tumble/contact/laws.h"
#include "tumble/engine/drum.h"
#include "tumble/engine/kernels.h"
#include "tumble/model/params.h"

enum { N = 7, K = 40 };

typedef struct world {
  tb_grains g;
  tb_walls w;
  tb_sweep k;
  double a[N][3], tau[N][3]; /* the held force / m and torque */
} world;

static void set_forces(world *W) {
  for (int i = 0; i < N; i++) {
    const double m = 1 / W->g.inv_mass[i];
    double *f = tb_grains_force(&W->g, i);
    f[TB_FX] = m * W->a[i][0], f[TB_FY] = m * W->a[i][1], f[TB_FZ] = m * W->a[i][2];
    f[TB_TX] = W->tau[i][0], f[TB_TY] = W->tau[i][1], f[TB_TZ] = W->tau[i][2];
  }
}

static void sweep(world *W, int mode, int split, tb_thread_diag *acc) {
  *acc = tb_thread_diag_empty();
  if (!split) {
    tb_sweep_range(&W->k, &W->g, 0, N, mode, acc);
  } else { /* two ranges into one accumulator, as the threads' ranges are merged */
    tb_sweep_range(&W->k, &W->g, 0, 3, mode, acc);
    tb_sweep_range(&W->k, &W->g, 3, N, mode, acc);
  }
}

static int init(world *W, const tb_params *p, const tb_contact_model *m) {
  tb_err err;
  tb_err_clear(&err);
  memset(W, 0, sizeof *W);
  if (tb_grains_alloc(&W->g, N, &err)) return fprintf(stderr, "%s\n", err.msg), -1;
  tb_grains *g = &W->g;
  g->n = N;
  const tb_drum d = tb_drum_of(p);
  for (int i = 0; i < N; i++) {
    const int sp = i % 2;
    g->species[i] = (uint8_t)sp, g->id[i] = (uint32_t)i;
    g->rad[i] = m->radius[sp], g->inv_mass[i] = 1 / m->mass[sp];
    g->inv_inertia[i] = 1 / m->inertia[sp];
    /* free grains spread along the axis, well inside */
    g->x[i] = (-0.6 + 0.2 * i) * d.hl, g->y[i] = 0.1 * d.R * (i - 3), g->z[i] = -0.2 * d.R;
    g->vx[i] = 0.01 * (i + 1), g->vy[i] = -0.02 * i, g->vz[i] = 0.03;
    g->wx[i] = 1.0 * i, g->wy[i] = -2.0, g->wz[i] = 0.5 * i;
    W->a[i][0] = 0.5 * i, W->a[i][1] = -0.3, W->a[i][2] = 0.1 * i;
    W->tau[i][0] = 1e-9 * (i + 1), W->tau[i][1] = -2e-9, W->tau[i][2] = 3e-10 * i;
    g->xb[i] = g->x[i], g->yb[i] = g->y[i], g->zb[i] = g->z[i];
  }
  /* grain 4 at rest on the cylinder at -y, overlapping by a tenth of its radius, its gravity held
   * by the force; grain 6 outside the drum (past the cylinder) */
  const double r4 = g->rad[4];
  g->x[4] = 0, g->y[4] = -(d.R - 0.9 * r4), g->z[4] = 0;
  g->vx[4] = g->vy[4] = g->vz[4] = 0, g->wx[4] = g->wy[4] = g->wz[4] = 0;
  W->a[4][0] = W->a[4][1] = 0, W->a[4][2] = p->gravity; /* cancels g_z = -gravity */
  W->tau[4][0] = W->tau[4][1] = W->tau[4][2] = 0;
  g->xb[4] = g->x[4], g->yb[4] = g->y[4], g->zb[4] = g->z[4];
  g->y[6] = 1.2 * d.R, g->z[6] = 0, g->yb[6] = g->y[6], g->zb[6] = 0;
  W->w = (tb_walls){.drum = d, .dt = m->dt, .step = 1, .wall = m->wall, .plate = m->plate,
                    .law = m->law, .general = m->general, .history = m->history};
  W->k = (tb_sweep){.dt = m->dt, .gz = -p->gravity, .drum = d, .poly = 0, .walls = &W->w};
  for (int sp = 0; sp < TB_NSPECIES; sp++)
    W->k.inv_mass[sp] = 1 / m->mass[sp], W->k.inv_inertia[sp] = 1 / m->inertia[sp],
    W->k.radius[sp] = m->radius[sp];
  tb_grains_mirror(g, 0, N);
  return 0;
}

int main(void) {
  tb_profile prof;
  tb_params_defaults(&prof);
  const tb_params *p = &prof.p;
  const int present[TB_NSPECIES] = {1, 1};
  tb_contact_model m;
  tb_contact_model_init(&m, p, present);
  static world A, B;
  if (init(&A, p, &m) || init(&B, p, &m)) return 1;
  double x0[N][3], v0[N][3], w0[N][3];
  for (int i = 0; i < N; i++) {
    x0[i][0] = A.g.x[i], x0[i][1] = A.g.y[i], x0[i][2] = A.g.z[i];
    v0[i][0] = A.g.vx[i], v0[i][1] = A.g.vy[i], v0[i][2] = A.g.vz[i];
    w0[i][0] = A.g.wx[i], w0[i][1] = A.g.wy[i], w0[i][2] = A.g.wz[i];
  }
  const double dt = m.dt, gz = -p->gravity;
  tb_thread_diag da, db;
  for (int s = 0; s <= K + 1; s++) {
    const int mode = s == 0 ? TB_SWEEP_FIRST : s <= K ? TB_SWEEP_FUSED : TB_SWEEP_SECOND;
    set_forces(&A), set_forces(&B);
    sweep(&A, mode, 0, &da);
    sweep(&B, mode, 1, &db);
    if (s == 0) { /* the guard and the walls, after the first drift */
      CHECK(da.bad == 6, "first grain outside: %zu, want 6", da.bad);
      /* the worst wall overlap: grain 6, past the cylinder by 0.2 R (its centre after the drift) */
      const double rho6 = hypot(A.g.y[6], A.g.z[6]), r6 = A.g.rad[6];
      const double want6 = (rho6 + r6 - A.k.drum.R) / (2 * r6);
      CHECK(da.wall_i == 6, "the worst wall overlap: grain %zu, want 6", da.wall_i);
      CHECK(fabs(da.wall_ratio - want6) < 1e-12 * want6, "its ratio %.12g, want %.12g",
            da.wall_ratio, want6);
      double *f4 = tb_grains_force(&A.g, 4);
      CHECK(f4[TB_FY] > 0, "the cylinder pushes grain 4 inwards (+y): fy %g", f4[TB_FY]);
      const double fy4 = f4[TB_FY];
      f4[TB_FY] = 0;
      const double ratio4 = tb_walls_grain(&A.w, &A.g, 4);
      CHECK(fabs(ratio4 - 0.05) < 1e-9, "grain 4's wall overlap ratio %.12g, want 0.05 (0.1 r / 2 r)",
            ratio4);
      CHECK(f4[TB_FY] == fy4, "the wall force of grain 4: %g in the sweep, %g alone", fy4,
            f4[TB_FY]);
      for (int i = 0; i < N; i++)
        if (i != 4 && i != 6)
          CHECK(tb_grains_force(&A.g, i)[TB_FX] == 0 && tb_grains_force(&A.g, i)[TB_FY] == 0 &&
                    tb_grains_force(&A.g, i)[TB_FZ] == 0 && tb_grains_force(&A.g, i)[TB_TX] == 0,
                "grain %d away from the walls keeps no force after the sweep", i);
    }
    CHECK(da.bad == db.bad && da.wall_i == db.wall_i && da.wall_ratio == db.wall_ratio &&
              da.md2 == db.md2 && da.md2b == db.md2b,
          "step %d: one range and two ranges report differently", s);
  }
  /* the free grains against the exact constant-acceleration motion */
  const double t = (K + 1) * dt;
  double worst_x = 0, worst_v = 0, worst_w = 0;
  for (int i = 0; i < N; i++) {
    if (i == 4 || i == 6) continue;
    const double a[3] = {A.a[i][0], A.a[i][1], A.a[i][2] + gz};
    const double *xs[3] = {A.g.x, A.g.y, A.g.z}, *vs[3] = {A.g.vx, A.g.vy, A.g.vz},
                 *ws[3] = {A.g.wx, A.g.wy, A.g.wz};
    const double ii = A.g.inv_inertia[i];
    for (int c = 0; c < 3; c++) {
      const double xe = x0[i][c] + v0[i][c] * t + 0.5 * a[c] * t * t;
      const double ve = v0[i][c] + a[c] * t, we = w0[i][c] + A.tau[i][c] * ii * t;
      worst_x = fmax(worst_x, fabs(xs[c][i] - xe));
      worst_v = fmax(worst_v, fabs(vs[c][i] - ve));
      worst_w = fmax(worst_w, fabs(ws[c][i] - we) / fmax(1, fabs(we)));
      CHECK(fabs(xs[c][i] - xe) < 1e-14, "grain %d axis %d: x %.17g, exact %.17g", i, c, xs[c][i],
            xe);
      CHECK(fabs(vs[c][i] - ve) < 1e-13, "grain %d axis %d: v %.17g, exact %.17g", i, c, vs[c][i],
            ve);
      CHECK(fabs(ws[c][i] - we) < 1e-12 * fmax(1, fabs(we)), "grain %d axis %d: w %.17g, exact %.17g",
            i, c, ws[c][i], we);
    }
  }
  printf("%d steps of %.3g s: free grains within %.2g m, %.2g m/s, %.2g (relative) rad/s of the "
         "exact motion\n", K + 1, dt, worst_x, worst_v, worst_w);
  /* the predicted velocities of the last FUSED sweep are the full-step velocities at the force
   * evaluation that the SECOND sweep then used: after SECOND, v = p (same forces held) */
  for (int i = 0; i < N; i++)
    if (i != 4 && i != 6)
      CHECK(fabs(A.g.px[i] - A.g.vx[i]) < 1e-15 && fabs(A.g.qz[i] - A.g.wz[i]) < 1e-12,
            "grain %d: predicted velocity %.17g, full-step %.17g", i, A.g.px[i], A.g.vx[i]);
  /* the two runs bit for bit */
  int same = 1;
#define SAME(f) same &= memcmp(A.g.f, B.g.f, N * sizeof(double)) == 0;
  TB_GRAINS_DOUBLE_FIELDS(SAME)
#undef SAME
  same &= memcmp(A.g.f, B.g.f, N * TB_FORCE_RECORD * sizeof(double)) == 0;
  CHECK(same, "one range and two ranges give different bits");
  /* the displacement's top two since the build (grain 6 outside moved freely too) */
  double m1 = 0, m2 = 0;
  for (int i = 0; i < N; i++) {
    const double dx = A.g.x[i] - A.g.xb[i], dy = A.g.y[i] - A.g.yb[i], dz = A.g.z[i] - A.g.zb[i];
    tb_top2_add(dx * dx + dy * dy + dz * dz, &m1, &m2);
  }
  double t1, t2;
  tb_nlist_top2_disp2(&A.g, &t1, &t2);
  CHECK(t1 == m1 && t2 == m2, "top two displacements %g, %g; by hand %g, %g", t1, t2, m1, m2);
  tb_grains_free(&A.g), tb_grains_free(&B.g);
  TEST_DONE();
}
