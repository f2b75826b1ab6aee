/* The rolling part (contact/parts.h, contact/rolling.inc; contact.rolling_friction = mu_r):
 *  1. a sphere launched rolling without slip along the bottom line of a still drum (a flat track
 *     along x) decelerates at 5/7 mu_r g: the torque mu_r r m g about its centre acts on the
 *     sphere's rolling inertia I + m r^2 = 7/5 m r^2, and the friction force keeps it rolling.
 *     Fitted over 10-80 % of the stopping time t_s = v0 / (5/7 mu_r g): within 1 %, for the
 *     paper's explicit dashpot, the implicit one, the tangential spring and Hertz + Mindlin; it
 *     falls below 1e-3 v0 within 2 % of t_s, is at rest at 1.2 t_s, and rolls on (v > 0.99 v0
 *     after the same time) with mu_r = 0 (the part off, the control). The paper's explicit
 *     dashpot (g_t dt / m_t = 22 at a wall, the hard case of SPEC §2) decelerates the same, but
 *     its tangential force flips between +mu m g and -mu m g at every step (a period-2 cycle of
 *     zero mean) and freezes the slip it had when the torque left its limit: the grain is left
 *     drifting at about 5e-3 v0 (asserted 0 < v < 1e-2 v0), the artefact of that treatment, not
 *     of the rolling part;
 *  2. two equal grains in contact at rest, the first spinning at +w about y, the second at -w:
 *     their contact points move together (no slip, no tangential force), the relative rotation
 *     2w rolls them on each other, and the torques are the model's at its limit, mu_r R* F_n
 *     (R* = r/2, F_n = k delta) against the rolling, -tau on the second grain: to rounding, on
 *     whichever vector path runs the pairs (TUMBLE_ISA chooses; sanitize.sh runs every one);
 *  3. with mu_r = 0 the same pair has no torque at all (the shipped laws' path). */
#include <math.h>
#include <stdio.h>

#include "beds.h"
#include "check.h"
#include "tumble/engine/sim.h"

static const char *mode_name[] = {"implicit", "explicit", "limited", "spring", "hertz+mindlin"};

typedef struct roll {
  double decel;   /* m/s^2, fitted -dv/dt over 0.1 ... 0.8 t_s */
  double v_late;  /* m/s, v at 1.2 t_s */
  double t_stop;  /* s, first time v < 1e-3 v0 */
  double g_r, m_r;
} roll;

static double fit_slope(const double *t, const double *y, int n) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (int i = 0; i < n; i++)
    st += t[i], sy += y[i], stt += t[i] * t[i], sty += t[i] * y[i];
  return (n * sty - st * sy) / (n * stt - st * st);
}

static int run_roll(int mode, double v0, double mu_r, double t_s, roll *out) {
  tb_profile prof;
  flat_track(&prof, mode);
  prof.p.rolling_friction = mu_r;
  const int present[TB_NSPECIES] = {1, 0};
  tb_sim s;
  tb_err err;
  tb_err_clear(&err);
  if (tb_sim_init_custom(&s, &prof.p, 1, present, &err))
    return fprintf(stderr, "init: %s\n", err.msg), -1;
  const tb_pair_law *law = &s.model.wall[TB_SMALL];
  const double r = s.model.radius[TB_SMALL], m = s.model.mass[TB_SMALL], g = prof.p.gravity;
  const double z0 =
      -s.drum.R + r - (law->kh > 0 ? pow(m * g / law->kh, 2.0 / 3.0) : m * g / law->k);
  tb_sim_set_grain(&s, 0, TB_SMALL, -0.12, 0, z0, v0, 0, 0);
  s.g.wy[0] = v0 / r; /* rolling: the contact point (0, 0, -r) at rest, v - r w_y = 0 */
  out->g_r = law->g_r, out->m_r = law->m_r;
  int rc = -1;
  if (tb_sim_start(&s, &err)) goto done;
  const long nsteps = (long)(1.2 * t_s / s.dt) + 1;
  static double ft[100000], fv[100000];
  int nfit = 0;
  out->t_stop = -1;
  for (long k = 0; k < nsteps; k++) {
    if (tb_sim_run(&s, 1, &err)) goto done;
    const double t = tb_sim_time(&s);
    if (out->t_stop < 0 && fabs(s.g.vx[0]) < 1e-3 * v0) out->t_stop = t;
    if (t > 0.1 * t_s && t < 0.8 * t_s && nfit < 100000) ft[nfit] = t, fv[nfit] = s.g.vx[0], nfit++;
  }
  out->decel = -fit_slope(ft, fv, nfit);
  out->v_late = s.g.vx[0];
  rc = 0;
done:
  if (rc) fprintf(stderr, "run: %s\n", err.msg);
  tb_sim_free(&s);
  return rc;
}

/* test 2 and 3: the pair's torques after one force evaluation; tau[2][3] by id */
static int pair_torques(double mu_r, double w, double tau[2][3], double f[2][3], double *fn,
                        double *rstar) {
  tb_profile prof;
  tb_params_defaults(&prof);
  prof.p.drum_radius = 0.05;
  prof.p.drum_length = 0.1;
  prof.p.rotation_rate = 0;
  prof.p.gravity = 0;
  prof.p.rolling_friction = mu_r;
  const int present[TB_NSPECIES] = {1, 0};
  tb_sim s;
  tb_err err;
  tb_err_clear(&err);
  if (tb_sim_init_custom(&s, &prof.p, 2, present, &err))
    return fprintf(stderr, "init: %s\n", err.msg), -1;
  const double r = s.model.radius[TB_SMALL], delta = 1e-5;
  tb_sim_set_grain(&s, 0, TB_SMALL, 0.5 * (2 * r - delta), 0, 0, 0, 0, 0);
  tb_sim_set_grain(&s, 1, TB_SMALL, -0.5 * (2 * r - delta), 0, 0, 0, 0, 0);
  s.g.wy[0] = w, s.g.wy[1] = -w;
  const int rc = tb_sim_start(&s, &err);
  if (rc) fprintf(stderr, "start: %s\n", err.msg);
  for (size_t i = 0; i < 2 && !rc; i++) {
    const unsigned id = s.g.id[i];
    tau[id][0] = tb_grains_force(&s.g, i)[TB_TX], tau[id][1] = tb_grains_force(&s.g, i)[TB_TY], tau[id][2] = tb_grains_force(&s.g, i)[TB_TZ];
    f[id][0] = tb_grains_force(&s.g, i)[TB_FX], f[id][1] = tb_grains_force(&s.g, i)[TB_FY], f[id][2] = tb_grains_force(&s.g, i)[TB_FZ];
  }
  *fn = s.model.pair[TB_SMALL][TB_SMALL].k * delta;
  *rstar = 0.5 * r;
  tb_sim_free(&s);
  return rc;
}

int main(void) {
  const double v0 = 0.1, mu_r = 0.05, g = 9.81;
  const double a = 5.0 / 7.0 * mu_r * g, t_s = v0 / a;
  printf("analytic: deceleration 5/7 mu_r g = %.5f m/s^2, stops at t_s = %.5f s\n", a, t_s);
  for (int mode = 0; mode < 5; mode++) {
    roll res;
    char what[128];
    if (run_roll(mode, v0, mu_r, t_s, &res)) {
      CHECK(0, "%s: the run failed", mode_name[mode]);
      continue;
    }
    printf("%-13s g_r %.4g kg/s (m_r %.3g kg): deceleration %.5f (%+.2e), v < 1e-3 v0 from "
           "%.5f s (%+.2e), v(1.2 t_s) %.2e m/s\n",
           mode_name[mode], res.g_r, res.m_r, res.decel, res.decel / a - 1, res.t_stop,
           res.t_stop / t_s - 1, res.v_late);
    snprintf(what, sizeof what, "%s: deceleration while rolling, 5/7 mu_r g", mode_name[mode]);
    CHECK_REL(res.decel, a, 0.01, what);
    if (mode == TB_TANG_EXPLICIT) { /* see the header: the dashpot's period-2 cycle */
      CHECK(res.v_late > 0 && res.v_late < 1e-2 * v0,
            "explicit: v = %.3e m/s at 1.2 t_s, want the frozen slip's drift, 0 < v < 1e-2 v0",
            res.v_late);
      continue;
    }
    snprintf(what, sizeof what, "%s: time v falls below 1e-3 v0, t_s", mode_name[mode]);
    CHECK_REL(res.t_stop, t_s, 0.02, what);
    CHECK(fabs(res.v_late) < 1e-3 * v0, "%s: v = %.3e m/s at 1.2 t_s, want at rest",
          mode_name[mode], res.v_late);
  }
  {
    roll off;
    if (run_roll(TB_TANG_EXPLICIT, v0, 0.0, t_s, &off) == 0) {
      printf("%-13s mu_r = 0: v(1.2 t_s) %.6f m/s\n", mode_name[1], off.v_late);
      CHECK(off.v_late > 0.99 * v0, "mu_r = 0: v %.4f m/s at 1.2 t_s, want it rolling on",
            off.v_late);
    }
  }
  /* the pair */
  const double w = 2.0;
  double tau[2][3], f[2][3], fn, rstar;
  if (pair_torques(mu_r, w, tau, f, &fn, &rstar) == 0) {
    const double want = mu_r * rstar * fn; /* at the limit: g_r v_r >> mu_r F_n here */
    printf("pair: tau_y %.10e, %.10e N m; mu_r R* F_n %.10e; tau_x, tau_z %.1e %.1e; F_t %.1e\n",
           tau[0][1], tau[1][1], want, tau[0][0], tau[0][2], f[0][2]);
    CHECK_REL(-tau[0][1], want, 1e-12, "pair: torque on the first grain against its spin");
    CHECK_REL(tau[1][1], want, 1e-12, "pair: torque on the second, opposite");
    CHECK(tau[0][0] == 0 && tau[0][2] == 0 && tau[1][0] == 0 && tau[1][2] == 0,
          "pair: torque off the y axis %g %g %g %g", tau[0][0], tau[0][2], tau[1][0], tau[1][2]);
    CHECK(fabs(f[0][2]) < 1e-12 * fn, "pair: a tangential force %g N without slip", f[0][2]);
  } else {
    CHECK(0, "the pair's run failed");
  }
  if (pair_torques(0.0, w, tau, f, &fn, &rstar) == 0)
    CHECK(tau[0][0] == 0 && tau[0][1] == 0 && tau[0][2] == 0 && tau[1][1] == 0,
          "mu_r = 0: torques %g %g", tau[0][1], tau[1][1]);
  TEST_DONE();
}
