/* A sphere launched sliding without spin on a flat wall with Coulomb friction (SPEC §2): while it
 * slides dv/dt = -mu g and r dw/dt = 5/2 mu g, so the slip v - r w falls as v0 - 7/2 mu g t and it
 * rolls from t_r = 2 v0 / (7 mu g) on at v = 5/7 v0, w = v / r. Checked for all three treatments
 * of the stiff tangential dashpot (implicit, explicit, limited) and for the tangential spring with
 * the linear and the Hertz normal law. The spring stores mu m g / k_t when the sliding ends and
 * gives it back as a damped elastic oscillation of the contact point (amplitude about
 * 7/2 mu g / omega_t, decaying in ~10 ms): the slip after the transition is bounded by 1e-2 v0
 * there instead of 1e-3 v0, and the first instant of slip < 1e-3 v0 is not asserted. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "beds.h"
#include "check.h"
#include "tumble/engine/sim.h"

static const char *mode_name[] = {"implicit", "explicit", "limited", "spring", "hertz+spring"};

typedef struct slide {
  double t_thr;        /* s, first time the slip is below 1e-3 v0 */
  double t_fit;        /* s, zero of the straight line fitted to the slip at 0.1 ... 0.9 t_r */
  double decel;        /* m/s^2, fitted -dv/dt over the same window */
  double v_end, w_end; /* m/s, rad/s at 1.5 t_r */
  double slip_after;   /* m/s, largest slip over 1.1 ... 1.5 t_r */
  double z_drift;      /* m, largest |z - z0| */
  double stiff_ratio;
} slide;

static double fit_slope(const double *t, const double *y, int n, double *intercept) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (int i = 0; i < n; i++)
    st += t[i], sy += y[i], stt += t[i] * t[i], sty += t[i] * y[i];
  const double a = (n * sty - st * sy) / (n * stt - st * st);
  *intercept = (sy - a * st) / n;
  return a;
}

static int run_slide(int mode, double v0, double mu, slide *out) {
  tb_profile prof;
  flat_track(&prof, mode);
  prof.p.mu = mu;
  const int present[TB_NSPECIES] = {1, 0};
  tb_sim s;
  tb_err err;
  tb_err_clear(&err);
  if (tb_sim_init_custom(&s, &prof.p, 1, present, &err)) {
    fprintf(stderr, "init: %s\n", err.msg);
    return -1;
  }
  const tb_pair_law *law = &s.model.wall[TB_SMALL];
  const double r = s.model.radius[TB_SMALL], m = s.model.mass[TB_SMALL], g = prof.p.gravity;
  /* resting at the static overlap m g / k: no normal oscillation, N = m g from the start */
  const double z0 =
      -s.drum.R + r - (law->kh > 0 ? pow(m * g / law->kh, 2.0 / 3.0) : m * g / law->k);
  tb_sim_set_grain(&s, 0, TB_SMALL, -0.12, 0, z0, v0, 0, 0);
  int rc = -1;
  if (tb_sim_start(&s, &err)) goto done;
  const double t_r = 2 * v0 / (7 * mu * g);
  const long nsteps = (long)(1.5 * t_r / s.dt) + 1;
  static double ft[200000], fslip[200000], fv[200000];
  int nfit = 0;
  out->t_thr = -1;
  out->slip_after = 0;
  out->z_drift = 0;
  out->stiff_ratio = law->stiff_ratio;
  for (long k = 0; k < nsteps; k++) {
    if (tb_sim_run(&s, 1, &err)) goto done;
    const tb_grains *gr = &s.g;
    const double t = tb_sim_time(&s);
    /* contact point at (0, 0, -r) from the centre: its velocity is v + w x (0, 0, -r) */
    const double cx = gr->vx[0] - r * gr->wy[0], cy = gr->vy[0] + r * gr->wx[0];
    const double slip = sqrt(cx * cx + cy * cy);
    if (out->t_thr < 0 && slip < 1e-3 * v0) out->t_thr = t;
    if (t > 0.1 * t_r && t < 0.9 * t_r && nfit < 200000)
      ft[nfit] = t, fslip[nfit] = cx, fv[nfit] = gr->vx[0], nfit++;
    if (t > 1.1 * t_r && slip > out->slip_after) out->slip_after = slip;
    if (fabs(gr->z[0] - z0) > out->z_drift) out->z_drift = fabs(gr->z[0] - z0);
  }
  double b;
  const double a = fit_slope(ft, fslip, nfit, &b);
  out->t_fit = -b / a;
  out->decel = -fit_slope(ft, fv, nfit, &b);
  out->v_end = s.g.vx[0];
  out->w_end = s.g.wy[0];
  rc = 0;
done:
  if (rc) fprintf(stderr, "run: %s\n", err.msg);
  tb_sim_free(&s);
  return rc;
}

int main(void) {
  const double v0 = 1.0, mu = 0.3, g = 9.81, r = 0.0025;
  const double t_r = 2 * v0 / (7 * mu * g);
  printf("analytic: t_r = %.6f s, v = %.6f m/s, w = %.3f rad/s, deceleration %.4f m/s^2\n", t_r,
         5.0 / 7.0 * v0, 5.0 / 7.0 * v0 / r, mu * g);
  for (int mode = 0; mode < 5; mode++) {
    const int spring = mode >= TB_TANG_SPRING;
    slide res;
    char what[128];
    if (run_slide(mode, v0, mu, &res)) {
      CHECK(0, "%s: the run failed", mode_name[mode]);
      continue;
    }
    printf("%-8s (gamma_t dt / m_t = %.1f): t(slip < 1e-3 v0) = %.6f s (%+.3e), fitted kink %.6f "
           "s (%+.3e), v_end %.6f (%+.3e), w_end r / v_end - 1 = %+.2e, deceleration %.5f "
           "(%+.2e), slip after %.2e m/s, |z - z0| <= %.2e m\n",
           mode_name[mode], res.stiff_ratio, res.t_thr, res.t_thr / t_r - 1, res.t_fit,
           res.t_fit / t_r - 1, res.v_end, res.v_end / (5.0 / 7.0 * v0) - 1,
           res.w_end * r / res.v_end - 1, res.decel, res.decel / (mu * g) - 1, res.slip_after,
           res.z_drift);
    /* the threshold is crossed 1e-3 / (7/2 mu g) = 1e-4 s (0.1 %) before t_r in the exact solution
     */
    snprintf(what, sizeof what, "%s: time the slip falls below 1e-3 v0 (s)", mode_name[mode]);
    if (!spring) CHECK_REL(res.t_thr, t_r, 0.01, what);
    snprintf(what, sizeof what, "%s: zero of the fitted slip line (s)", mode_name[mode]);
    CHECK_REL(res.t_fit, t_r, 0.01, what);
    snprintf(what, sizeof what, "%s: deceleration while sliding, mu g (m/s^2)", mode_name[mode]);
    CHECK_REL(res.decel, mu * g, 0.01, what);
    snprintf(what, sizeof what, "%s: rolling speed 5/7 v0 (m/s)", mode_name[mode]);
    CHECK_REL(res.v_end, 5.0 / 7.0 * v0, 0.01, what);
    snprintf(what, sizeof what, "%s: spin w = v / r (rad/s)", mode_name[mode]);
    CHECK_REL(res.w_end, 5.0 / 7.0 * v0 / r, 0.01, what);
    CHECK(res.slip_after < (spring ? 1e-2 : 1e-3) * v0,
          "%s: slip %.3e m/s after the transition, want < %g v0", mode_name[mode], res.slip_after,
          spring ? 1e-2 : 1e-3);
    CHECK(res.z_drift < 1e-6, "%s: the grain moved %.3e m off its resting height, want < 1 um",
          mode_name[mode], res.z_drift);
  }
  TEST_DONE();
}
