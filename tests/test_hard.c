/* Numerically hard cases (issue 10), each against an analytic outcome or a stated bound:
 *  1. the stiff tangential dashpot of SPEC §2 over a long sticking contact: a small grain rolling
 *     without slip on the inclined wall of the turning drum (a rolling pendulum, the contact
 *     sticks throughout, friction 2/7 m g sin(phi)). Every treatment stays bounded; the explicit
 *     law's friction force flips sign from step to step, the stable ones' does not;
 *  2. a fast impact (10 m/s) of a small grain on the wall and on a large grain: the overlap guard
 *     stops the run before any grain passes through (the default, run.max_overlap = 10 %); with the
 *     guard opened (100 %) the grain rebounds from the large grain with the law's restitution, and
 *     the wall's impact, which would need an overlap beyond the grain's radius, is stopped by the
 *     escape guard (5 m/s rebounds);
 *  3. mu = 0: no grain ever spins and the turning drum cannot lift the bed;
 *  4. a bed at rest for 1e5 steps does not creep: the largest displacement of any grain stays below
 *     the stated bound for every treatment. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "tumble/analysis/bedstate.h"
#include "tumble/engine/sim.h"

#define PI 3.14159265358979323846

static const char *tang_name[] = {"implicit", "explicit", "limited"};

/* ---- 1. rolling pendulum on the drum wall ---------------------------------------------------- */

/* A small grain at angle phi0 from the bottom of the drum (R = 0.1 m, 0.5 rev/s), its centre at
 * rest, spinning at w_x = Omega R / r so that its contact point moves with the wall: it rolls
 * without slip, (R-r) phi'' = -5/7 g sin(phi), and the wall's friction on it is 2/7 m g sin(phi)
 * up the slope, below mu m g cos(phi) for tan(phi) < 7/2 mu. phi0 = 0.25 rad is also below the
 * friction angle atan(0.3) = 0.29 rad. */
static void check_incline(int mode) {
  tb_profile prof;
  tb_params_defaults(&prof);
  prof.p.drum_length = 0.05;
  prof.p.tangential = mode;
  const int present[TB_NSPECIES] = {1, 0};
  tb_err err;
  tb_err_clear(&err);
  tb_sim s;
  if (tb_sim_init_custom(&s, &prof.p, 1, present, &err)) {
    CHECK(0, "incline %s: init: %s", tang_name[mode], err.msg);
    return;
  }
  const double r = s.model.radius[TB_SMALL], m = s.model.mass[TB_SMALL], g = prof.p.gravity;
  const double R = s.drum.R, Rc = R - r, mu = prof.p.mu, phi0 = 0.25;
  const tb_pair_law *wl = &s.model.wall[TB_SMALL];
  const double rho = Rc + m * g * cos(phi0) / wl->k; /* static overlap */
  tb_sim_set_grain(&s, 0, TB_SMALL, 0, rho * sin(phi0), -rho * cos(phi0), 0, 0, 0);
  s.g.wx[0] = s.drum.omega * R / r;
  if (tb_sim_start(&s, &err)) {
    CHECK(0, "incline %s: start: %s", tang_name[mode], err.msg);
    tb_sim_free(&s);
    return;
  }
  const double period = 2 * PI * sqrt(7 * Rc / (5 * g));
  const long nsteps = (long)(2 * period / s.dt);
  long flips = 0, counted = 0, over_cap = 0;
  double prev_ft = 0, phi_max = 0, dev_max = 0, ft_max = 0, sum_fa = 0, sum_aa = 0;
  double t_down = -1, phi_prev = phi0;
  for (long k = 0; k < nsteps; k++) {
    if (tb_sim_run(&s, 1, &err)) {
      CHECK(0, "incline %s: run stopped at step %ld: %s", tang_name[mode], k, err.msg);
      break;
    }
    const double y = s.g.y[0], z = s.g.z[0], rr = hypot(y, z), phi = atan2(y, -z);
    /* e_phi = (0, cos phi, sin phi): up the slope for phi > 0; outward u = (0, sin, -cos) */
    const double ft = tb_grains_force(&s.g, 0)[TB_FY] * (-z / rr) + tb_grains_force(&s.g, 0)[TB_FZ] * (y / rr);
    const double fn = -(tb_grains_force(&s.g, 0)[TB_FY] * (y / rr) + tb_grains_force(&s.g, 0)[TB_FZ] * (z / rr));
    const double an = 2.0 / 7.0 * m * g * sin(phi);
    if (fabs(ft) > mu * fn * (1 + 1e-9) + 1e-15) over_cap++;
    if (fabs(phi) > phi_max) phi_max = fabs(phi);
    if (fabs(ft) > ft_max) ft_max = fabs(ft);
    /* away from the turning points, where the analytic force keeps its sign, and after the first
     * 0.1 s, in which the slip of the stable treatments settles to its creep speed F_t / g_t */
    if (fabs(phi) > 0.2 * phi0 && tb_sim_time(&s) > 0.1) {
      counted++;
      if (k > 0 && ft * prev_ft < 0) flips++;
      if (fabs(ft - an) > dev_max) dev_max = fabs(ft - an);
    }
    sum_fa += ft * an, sum_aa += an * an;
    if (t_down < 0 && phi_prev > 0 && phi <= 0)
      t_down = tb_sim_time(&s) - s.dt * phi / (phi - phi_prev);
    phi_prev = phi;
    prev_ft = ft;
  }
  const double f_scale = 2.0 / 7.0 * m * g * sin(phi0), frac = counted ? (double)flips / counted : 0;
  printf("incline %-8s: gamma_t dt/m_t = %.1f; amplitude %.5f rad after 2 periods (phi0 %.5f, "
         "%+.2e); first zero crossing %.5f s (T/4 = %.5f, %+.2e); friction sign flips in %.1f%% of "
         "steps; largest |F_t| %.3g mu m g, largest |F_t - 2/7 m g sin phi| %.3g of 2/7 m g sin "
         "phi0; F_t projected on 2/7 m g sin phi %.4f; %ld steps above mu F_n\n",
         tang_name[mode], wl->stiff_ratio, phi_max, phi0, phi_max / phi0 - 1, t_down, period / 4,
         t_down / (period / 4) - 1, 100 * frac, ft_max / (mu * m * g), dev_max / f_scale,
         sum_fa / sum_aa, over_cap);
  /* bounded, every treatment: Coulomb's cap holds, the swing neither grows nor dies */
  CHECK(over_cap == 0, "incline %s: |F_t| > mu F_n in %ld steps", tang_name[mode], over_cap);
  CHECK(phi_max < 1.02 * phi0 && phi_max > 0.97 * phi0,
        "incline %s: amplitude %.5f rad, started at %.5f (want within -3 %% .. +2 %%)",
        tang_name[mode], phi_max, phi0);
  CHECK_REL(t_down, period / 4, 0.01, "incline: first zero crossing at T/4 of the rolling pendulum");
  /* on average the friction is the rolling law's in every treatment: its least-squares projection
   * on 2/7 m g sin(phi) over the two periods (the stable treatments' creep at F_t/g_t: measured
   * 1.04, explicit 1.004) */
  CHECK_REL(sum_fa / sum_aa, 1.0, 0.06, "incline: F_t projected on 2/7 m g sin phi");
  if (mode == TB_TANG_EXPLICIT) {
    /* gamma_t dt/m_t = 22 > 2: the slip overshoots every step until Coulomb's cap holds it, so
     * the force alternates between about +-mu F_n */
    CHECK(frac > 0.5, "incline explicit: friction flips sign in %.1f%% of steps, expected the "
          "step-to-step chatter (> 50 %%)", 100 * frac);
    CHECK(ft_max > 0.5 * mu * m * g, "incline explicit: largest |F_t| %.3g mu m g, expected the "
          "chatter to reach the cap", ft_max / (mu * m * g));
  } else {
    CHECK(flips == 0, "incline %s: friction flips sign in %ld steps, want none", tang_name[mode],
          flips);
    CHECK(dev_max < 0.05 * f_scale, "incline %s: F_t departs from 2/7 m g sin phi by %.3g of its "
          "largest value, want < 5 %%", tang_name[mode], dev_max / f_scale);
  }
  tb_sim_free(&s);
}

/* ---- 2. fast impacts ------------------------------------------------------------------------- */

/* A small grain at v toward the cylinder wall (onto_large = 0) or toward a large grain at rest
 * (onto_large = 1), no gravity, drum at rest. guard: run.max_overlap. Returns the run's result and
 * fills the peak overlap ratio, the rebound ratio, and whether a grain passed through. */
typedef struct impact_out {
  int stopped;       /* the guard stopped the run */
  char msg[4200];    /* its message */
  double peak;       /* largest overlap / mean diameter seen */
  double rebound;    /* outgoing / incoming normal speed (relative, for a pair) */
  double e_law;      /* the law's restitution */
  int through;       /* the centre crossed the wall or the other grain's centre plane */
  int separated;
} impact_out;

static void fast_impact(int onto_large, double v, double guard, impact_out *o) {
  memset(o, 0, sizeof *o);
  tb_profile prof;
  tb_params_defaults(&prof);
  prof.p.gravity = 0;
  prof.p.rotation_rate = 0;
  prof.p.drum_radius = 0.02;
  prof.p.drum_length = 0.06;
  prof.p.max_overlap = guard;
  const int present[TB_NSPECIES] = {1, onto_large};
  tb_err err;
  tb_err_clear(&err);
  tb_sim s;
  if (tb_sim_init_custom(&s, &prof.p, onto_large ? 2 : 1, present, &err)) {
    snprintf(o->msg, sizeof o->msg, "init: %.4000s", err.msg);
    o->stopped = -1;
    return;
  }
  const double rs = s.model.radius[TB_SMALL], rl = s.model.radius[TB_LARGE];
  const double gap0 = 3 * v * s.dt; /* touches in the fourth step */
  if (onto_large) {
    tb_sim_set_grain(&s, 0, TB_SMALL, -rs - gap0, 0, 0, v, 0, 0);
    tb_sim_set_grain(&s, 1, TB_LARGE, rl, 0, 0, 0, 0, 0);
    o->e_law = s.model.pair[TB_SMALL][TB_LARGE].restitution;
  } else {
    tb_sim_set_grain(&s, 0, TB_SMALL, 0, s.drum.R - rs - gap0, 0, 0, v, 0);
    o->e_law = s.model.wall[TB_SMALL].restitution;
  }
  if (tb_sim_start(&s, &err)) {
    snprintf(o->msg, sizeof o->msg, "start: %.4000s", err.msg);
    o->stopped = -1;
    tb_sim_free(&s);
    return;
  }
  const double tc = onto_large ? s.model.pair[TB_SMALL][TB_LARGE].contact_time
                               : s.model.wall[TB_SMALL].contact_time;
  const long max_steps = 10 + (long)(3 * tc / s.dt);
  double vrel_out = 0;
  for (long k = 0; k < max_steps; k++) {
    if (tb_sim_run(&s, 1, &err)) {
      o->stopped = 1;
      snprintf(o->msg, sizeof o->msg, "%.4000s", err.msg);
      break;
    }
    if (s.max_overlap_ratio > o->peak) o->peak = s.max_overlap_ratio;
    /* grains are sorted by the list builds: find them by id */
    size_t is = s.g.id[0] == 0 ? 0 : 1, il = 1 - is;
    if (onto_large) {
      const double dx = s.g.x[il] - s.g.x[is];
      if (dx <= 0) o->through = 1;
      if (o->peak > 0 && dx > rs + rl) o->separated = 1;
      vrel_out = s.g.vx[is] - s.g.vx[il];
    } else {
      const double rho = hypot(s.g.y[0], s.g.z[0]);
      if (rho >= s.drum.R) o->through = 1;
      if (o->peak > 0 && rho < s.drum.R - rs) o->separated = 1;
      vrel_out = s.g.vy[0];
    }
    if (o->separated) break;
  }
  o->rebound = -vrel_out / v;
  tb_sim_free(&s);
}

static void check_fast_impacts(void) {
  const char *target[] = {"wall", "large grain"};
  for (int t = 0; t < 2; t++) {
    impact_out o;
    /* the default guard: a 10 m/s impact on these soft contacts (contact time 1.2-1.4 ms) would
     * overlap by ~60-80 % of a diameter; the guard stops the run at 10 % */
    fast_impact(t, 10.0, 0.1, &o);
    printf("10 m/s on the %s, run.max_overlap = 10 %%: %s; largest overlap %.1f %%; %s\n",
           target[t], o.stopped == 1 ? "stopped" : "not stopped", 100 * o.peak, o.msg);
    CHECK(o.stopped == 1, "10 m/s on the %s: the overlap guard did not stop the run", target[t]);
    CHECK(strstr(o.msg, "overlaps") && strstr(o.msg, "grain 0") &&
              strstr(o.msg, "run.max_overlap"),
          "10 m/s on the %s: the guard's message does not name the grain and the limit: %s",
          target[t], o.msg);
    CHECK(!o.through, "10 m/s on the %s: a grain passed through before the guard", target[t]);
    /* opened to 100 %: on the large grain (peak overlap v / omega_0 = 4.6 mm, 61 % of the mean
     * diameter) it bounces with the restitution of the linear law, which does not depend on the
     * speed. On the wall the linear spring would need 4.0 mm, more than the grain's radius: its
     * centre crosses the wall and the escape guard stops the run (never a grain carried on outside
     * the drum). At 5 m/s (2.0 mm) it bounces. */
    fast_impact(t, 10.0, 1.0, &o);
    printf("10 m/s on the %s, run.max_overlap = 100 %%: %s; peak overlap %.1f %% of the mean "
           "diameter; rebound %.4f (law %.4f); %s%s\n",
           target[t], o.stopped ? "stopped" : "rebounded", 100 * o.peak, o.rebound, o.e_law,
           o.through ? "the centre reached the wall" : "no tunnelling", o.stopped ? o.msg : "");
    if (t == 1) {
      CHECK(o.stopped == 0 && o.separated && !o.through,
            "10 m/s on the large grain, guard 100 %%: %s", o.stopped ? o.msg : "no separation");
      CHECK_REL(o.rebound, o.e_law, 0.03, "10 m/s on a large grain: rebound / the law's e");
      CHECK(o.peak > 0.5 && o.peak < 0.7, "10 m/s on the large grain: peak overlap %.3f of the "
            "mean diameter, want 0.5 .. 0.7 (v / omega_0 = 0.61)", o.peak);
    } else {
      CHECK(o.stopped == 1 && strstr(o.msg, "has left the drum") && strstr(o.msg, "too soft"),
            "10 m/s on the wall, guard 100 %%: want the escape guard to stop it, got: %s",
            o.stopped ? o.msg : "no stop");
      fast_impact(t, 5.0, 1.0, &o);
      printf("5 m/s on the wall, run.max_overlap = 100 %%: %s; peak overlap %.1f %%; rebound "
             "%.4f (law %.4f)\n", o.stopped ? o.msg : "rebounded", 100 * o.peak, o.rebound,
             o.e_law);
      CHECK(o.stopped == 0 && o.separated && !o.through, "5 m/s on the wall, guard 100 %%: %s",
            o.stopped ? o.msg : "no separation");
      CHECK_REL(o.rebound, o.e_law, 0.03, "5 m/s on the wall: rebound / the law's e");
    }
  }
}

/* ---- 3. mu = 0 ------------------------------------------------------------------------------- */

static void check_frictionless(void) {
  tb_profile prof;
  tb_params_defaults(&prof);
  prof.p.drum_length = 0.02;
  prof.p.scene_kind = TB_SCENE_MONO;
  prof.p.mono_species = TB_SMALL;
  prof.p.fill_height = 0.04;
  prof.p.mu = 0;
  tb_err err;
  tb_err_clear(&err);
  tb_sim *s = malloc(sizeof *s);
  if (!s || tb_sim_init(s, &prof.p, &err)) {
    CHECK(0, "mu = 0: init: %s", err.msg);
    free(s);
    return;
  }
  const double d = 2 * s->model.radius[TB_SMALL];
  if (tb_sim_run(s, (long)(1.0 / s->dt), &err)) CHECK(0, "mu = 0: run stopped: %s", err.msg);
  double wmax = 0;
  for (size_t i = 0; i < s->g.n; i++)
    wmax = fmax(wmax, fabs(s->g.wx[i]) + fabs(s->g.wy[i]) + fabs(s->g.wz[i]));
  tb_bed_state b;
  tb_bedstate_measure(&s->g, &s->drum, &b);
  printf("mu = 0: %zu grains after 1 s (half a rotation): largest spin %g rad/s; centre of mass "
         "y = %.3g d; surface angle %.2f deg; %zu inside\n",
         s->g.n, wmax, b.com[1] / d, b.angle_deg, b.inside);
  CHECK(wmax == 0.0, "mu = 0: a grain spins (%g rad/s): no torque acts without friction", wmax);
  CHECK(fabs(b.com[1]) < 0.05 * d, "mu = 0: the bed was lifted sideways by %.3g d", b.com[1] / d);
  CHECK(b.inside == s->g.n, "mu = 0: %zu of %zu inside", b.inside, s->g.n);
  tb_sim_free(s);
  free(s);
}

/* ---- 4. a bed at rest does not creep --------------------------------------------------------- */

/* test_rest's bed (306 large grains in a 3 cm drum at rest), settled for 1 s, then 1e5 steps
 * (8.3 s): the largest displacement of any grain, and the centre of mass's. */
static void check_no_creep(int mode, double spc, double lo_d, double bound_d) {
  tb_profile prof;
  tb_params_defaults(&prof);
  prof.p.drum_length = 0.03;
  prof.p.scene_kind = TB_SCENE_MONO;
  prof.p.mono_species = TB_LARGE;
  prof.p.rotation_rate = 0;
  prof.p.tangential = mode;
  prof.p.steps_per_contact = spc;
  tb_err err;
  tb_err_clear(&err);
  tb_sim *s = malloc(sizeof *s);
  if (!s || tb_sim_init(s, &prof.p, &err)) {
    CHECK(0, "rest %s: init: %s", tang_name[mode], err.msg);
    free(s);
    return;
  }
  const size_t n = s->g.n;
  const double d = 2 * s->model.radius[TB_LARGE];
  if (tb_sim_run(s, (long)ceil(1.0 / s->dt), &err))
    CHECK(0, "rest %s: settling stopped: %s", tang_name[mode], err.msg);
  double *x0 = malloc(3 * n * sizeof *x0);
  for (size_t i = 0; i < n; i++) { /* by permanent id: the list builds reorder the grains */
    const uint32_t id = s->g.id[i];
    x0[3 * id] = s->g.x[i], x0[3 * id + 1] = s->g.y[i], x0[3 * id + 2] = s->g.z[i];
  }
  tb_bed_state b0, b1;
  tb_bedstate_measure(&s->g, &s->drum, &b0);
  const long nrest = (long)ceil(100000 * spc / 30.0); /* 8.3 s: 1e5 steps at the default dt */
  if (tb_sim_run(s, nrest, &err)) CHECK(0, "rest %s: run stopped: %s", tang_name[mode], err.msg);
  tb_bedstate_measure(&s->g, &s->drum, &b1);
  double dmax = 0, d2 = 0;
  for (size_t i = 0; i < n; i++) {
    const uint32_t id = s->g.id[i];
    const double dx = s->g.x[i] - x0[3 * id], dy = s->g.y[i] - x0[3 * id + 1],
                 dz = s->g.z[i] - x0[3 * id + 2];
    const double dd = dx * dx + dy * dy + dz * dz;
    d2 += dd;
    if (dd > dmax) dmax = dd;
  }
  dmax = sqrt(dmax) / d;
  const double rms = sqrt(d2 / n) / d;
  const double dcom = sqrt(pow(b1.com[0] - b0.com[0], 2) + pow(b1.com[1] - b0.com[1], 2) +
                           pow(b1.com[2] - b0.com[2], 2)) / d;
  printf("rest %-8s dt = t_c/%g: %zu grains, %ld steps (%.2f s) after 1 s of settling: largest "
         "displacement %.3g d, rms %.3g d, centre of mass %.3g d (want %.3g .. %.3g d)\n",
         tang_name[mode], spc, n, nrest, nrest * s->dt, dmax, rms, dcom, lo_d, bound_d);
  CHECK(dmax < bound_d && dmax >= lo_d, "rest %s, dt = t_c/%g: largest displacement %.3g d in "
        "8.3 s, want %.3g .. %.3g d", tang_name[mode], spc, dmax, lo_d, bound_d);
  CHECK(b1.inside == n, "rest %s: %zu of %zu inside", tang_name[mode], b1.inside, n);
  free(x0);
  tb_sim_free(s);
  free(s);
}

int main(int argc, char **argv) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  const char *only = argc > 1 ? argv[1] : "";
  if (!*only || !strcmp(only, "incline"))
    for (int mode = 0; mode < 3; mode++) check_incline(mode);
  if (!*only || !strcmp(only, "impact")) check_fast_impacts();
  if (!*only || !strcmp(only, "mu0")) check_frictionless();
  if (!*only || !strcmp(only, "rest")) {
    /* The bound: 0.05 d in 8.3 s (1e5 steps of the default dt). The stable treatments find a
     * static state: measured 1e-10 and 2e-9 d, the same to two digits under four summation
     * orders of the forces (the cells' order of issue 34 and three others: rounding only).
     * The paper's law (explicit) does not, at any dt: its chatter may or may not trip a
     * rearrangement of the bed within 8.3 s, and which one happens is the rounding's. The
     * same bed under those four orders: largest displacement 0.0037, 0.020, 0.43, 0.50 d at
     * t_c/120 and 0.024, 0.85, 0.92, 1.06 d at t_c/30. (Until issue 34 this test asserted
     * < 0.05 d at t_c/120 and > 0.1 d at t_c/30 from one order's values: one trajectory each,
     * not a property of the law.) What is asserted of it is that it stays bounded: no runaway,
     * every grain inside. A scene at rest should use contact.tangential = implicit
     * (docs/robustness.md). */
    check_no_creep(TB_TANG_IMPLICIT, 30, 0, 1e-6);
    check_no_creep(TB_TANG_LIMITED, 30, 0, 1e-6);
    check_no_creep(TB_TANG_EXPLICIT, 120, 0, 3.0);
    check_no_creep(TB_TANG_EXPLICIT, 30, 0, 3.0);
  }
  TEST_DONE();
}
