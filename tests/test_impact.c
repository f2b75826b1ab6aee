/* Binary normal impact (SPEC §2) for every pair type and, per species, for the cylinder and both
 * end plates. Linear spring-dashpot: e = exp(-pi zeta / sqrt(1 - zeta^2)), t_c = pi / omega, omega
 * = omega0 sqrt(1 - zeta^2), omega0 = sqrt(k / m_eff); with the F_n >= 0 clamp exactly (Schwager &
 * Poschel, PRE 2008): e* = exp(-beta t*), t* = (pi - a) / omega, a = 2 atan(beta / omega), overlap
 * time (pi - a + sin a) / omega, beta = zeta omega0; the error against these must fall as dt^2. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "check.h"
#include "tumble/engine/sim.h"

#define PI 3.14159265358979323846

enum { PAIR, CYLINDER, PLATE_PLUS, PLATE_MINUS };
static const char *kind_name[] = {"pair", "cylinder", "plate +L/2", "plate -L/2"};
static const char *sp_name[] = {"small", "large"};

typedef struct impact {
  double e, tc; /* measured: -v_out / v_in and the time with geometric overlap > 0 */
  double e_exact,
      tc_exact; /* exact values of the clamped linear law with this pair's k, gamma, m */
  double e_linear, tc_linear; /* the classical values without the clamp (what the table reports) */
  double dt;
} impact;

static size_t find_id(const tb_sim *s, uint32_t id) {
  for (size_t i = 0; i < s->g.n; i++)
    if (s->g.id[i] == id) return i;
  return SIZE_MAX;
}

/* Gap (m) between the surfaces and approach speed (m/s) along the line of impact. */
static void measure(const tb_sim *s, int kind, double *gap, double *approach) {
  const tb_grains *g = &s->g;
  const size_t a = find_id(s, 0);
  if (kind == PAIR) {
    const size_t b = find_id(s, 1);
    *gap = (g->x[b] - g->x[a]) - g->rad[a] - g->rad[b];
    *approach = g->vx[a] - g->vx[b];
  } else if (kind == CYLINDER) { /* moving radially outward along +y */
    *gap = s->drum.R - g->rad[a] - g->y[a];
    *approach = g->vy[a];
  } else if (kind == PLATE_PLUS) {
    *gap = s->drum.hl - g->rad[a] - g->x[a];
    *approach = g->vx[a];
  } else {
    *gap = g->x[a] - g->rad[a] + s->drum.hl;
    *approach = -g->vx[a];
  }
}

/* Exact restitution and overlap time of F = k delta + gamma ddelta/dt clamped at F >= 0: the force
 * reaches zero at omega t* = pi - 2 atan(beta/omega) (where ddelta/dt = -v e^{-beta t*}); the
 * grains then fly apart freely while still overlapping for sin(a)/omega more. */
static void exact_clamped(const tb_pair_law *l, double *e, double *tc) {
  const double beta = l->gamma_n / (2 * l->m_eff), w0 = sqrt(l->k / l->m_eff);
  const double w = sqrt(w0 * w0 - beta * beta), a = 2 * atan(beta / w);
  *e = exp(-beta * (PI - a) / w);
  *tc = (PI - a + sin(a)) / w;
}

/* Profile for a head-on impact: no gravity, drum at rest (the walls stand still), restitution e. */
static void impact_profile(tb_profile *prof, double e) {
  tb_params_defaults(prof);
  prof->p.gravity = 0;
  prof->p.rotation_rate = 0;
  prof->p.restitution = e;
  /* a small drum (radius 2 cm, length 6 cm) keeps the cell grid, which every step visits, small */
  prof->p.drum_radius = 0.02;
  prof->p.drum_length = 0.06;
}

static const tb_pair_law *law_of(const tb_contact_model *m, int kind, int a, int b) {
  return kind == PAIR ? &m->pair[a][b] : &m->wall[a];
}

/* One impact at approach speed 0.2 m/s (peak overlap < 2 % of a diameter) with time step dt. The
 * grains start so that the surfaces touch at t = (10 + phase) dt: phase is where the onset falls
 * between two steps. Returns 0 on success. */
static int run_impact(int kind, int a, int b, double e, double dt, double phase, impact *out) {
  tb_profile prof;
  impact_profile(&prof, e);
  prof.p.dt = dt;
  int present[TB_NSPECIES] = {0, 0};
  present[a] = 1;
  if (kind == PAIR) present[b] = 1;
  tb_sim s;
  tb_err err;
  tb_err_clear(&err);
  if (tb_sim_init_custom(&s, &prof.p, kind == PAIR ? 2 : 1, present, &err)) {
    fprintf(stderr, "init: %s\n", err.msg);
    return -1;
  }
  const double v = 0.2, gap0 = v * (10 + phase) * dt;
  const double ra = s.model.radius[a], rb = s.model.radius[b];
  if (kind == PAIR) {
    tb_sim_set_grain(&s, 0, a, -ra - 0.5 * gap0, 0, 0, 0.5 * v, 0, 0);
    tb_sim_set_grain(&s, 1, b, rb + 0.5 * gap0, 0, 0, -0.5 * v, 0, 0);
  } else if (kind == CYLINDER) {
    tb_sim_set_grain(&s, 0, a, 0, s.drum.R - ra - gap0, 0, 0, v, 0);
  } else if (kind == PLATE_PLUS) {
    tb_sim_set_grain(&s, 0, a, s.drum.hl - ra - gap0, 0, 0, v, 0, 0);
  } else {
    tb_sim_set_grain(&s, 0, a, -s.drum.hl + ra + gap0, 0, 0, -v, 0, 0);
  }
  int rc = -1;
  if (tb_sim_start(&s, &err)) goto done;
  double gap, approach, v_in, t_start = -1, t_end = -1;
  measure(&s, kind, &gap, &approach);
  v_in = approach;
  int state = 0; /* 0 approaching, 1 overlapping, 2 separated */
  const long max_steps = 20 + (long)(10 * law_of(&s.model, kind, a, b)->contact_time / dt);
  for (long k = 0; k < max_steps && state < 2; k++) {
    const double gap_prev = gap, approach_prev = approach, t_prev = tb_sim_time(&s);
    if (tb_sim_run(&s, 1, &err)) goto done;
    measure(&s, kind, &gap, &approach);
    /* free flight before and after the contact is exact in velocity Verlet, so the touching
     * instants follow from the last gap before and the first gap after the overlap */
    if (state == 0 && gap <= 0)
      t_start = t_prev + gap_prev / approach_prev, state = 1;
    else if (state == 1 && gap > 0)
      t_end = tb_sim_time(&s) + gap / approach, state = 2;
  }
  if (state < 2) {
    fprintf(stderr, "%s %s-%s: no separation after %ld steps\n", kind_name[kind], sp_name[a],
            sp_name[b], max_steps);
    goto done;
  }
  if (tb_sim_run(&s, 1, &err)) goto done; /* one more step of free flight: the outgoing velocity */
  measure(&s, kind, &gap, &approach);
  const tb_pair_law *law = law_of(&s.model, kind, a, b);
  out->e = -approach / v_in;
  out->tc = t_end - t_start;
  out->dt = dt;
  exact_clamped(law, &out->e_exact, &out->tc_exact);
  out->e_linear = law->restitution;
  out->tc_linear = law->contact_time;
  rc = 0;
done:
  if (rc && err.code) fprintf(stderr, "run: %s\n", err.msg);
  tb_sim_free(&s);
  return rc;
}

typedef struct scase {
  int kind, a, b;
} scase;

static const scase cases[] = {
    {PAIR, TB_SMALL, TB_SMALL},        {PAIR, TB_SMALL, TB_LARGE},
    {PAIR, TB_LARGE, TB_LARGE},        {CYLINDER, TB_SMALL, TB_SMALL},
    {PLATE_PLUS, TB_SMALL, TB_SMALL},  {PLATE_MINUS, TB_SMALL, TB_SMALL},
    {CYLINDER, TB_LARGE, TB_LARGE},    {PLATE_PLUS, TB_LARGE, TB_LARGE},
    {PLATE_MINUS, TB_LARGE, TB_LARGE},
};
#define NCASES (int)(sizeof cases / sizeof cases[0])

/* The contact table of the impact profile with both species present, and case c's law in it. */
static const tb_pair_law *case_law(const scase *c, double e, tb_contact_model *m) {
  tb_profile prof;
  impact_profile(&prof, e);
  const int present[TB_NSPECIES] = {1, 1};
  tb_contact_model_init(m, &prof.p, present);
  return law_of(m, c->kind, c->a, c->b);
}

static void case_label(const scase *c, char *buf, size_t len) {
  if (c->kind == PAIR)
    snprintf(buf, len, "%s-%s", sp_name[c->a], sp_name[c->b]);
  else
    snprintf(buf, len, "%s-%s", sp_name[c->a], kind_name[c->kind]);
}

/* The per-pair table against the numbers printed in SPEC §2 (e = 0.9, corrected stiffness law). */
static void check_table(void) {
  tb_profile prof;
  impact_profile(&prof, 0.9);
  tb_contact_model m;
  const int present[TB_NSPECIES] = {1, 1};
  tb_contact_model_init(&m, &prof.p, present);
  const struct {
    const tb_pair_law *law;
    double k, gamma, tc;
    const char *what;
  } rows[] = {
      {&m.pair[0][0], 125, 3.321e-3, 1.246e-3, "small-small"},
      {&m.pair[0][1], 166.7, 5.113e-3, 1.439e-3, "small-large"},
      {&m.pair[1][1], 250, 1.328e-2, 2.492e-3, "large-large"},
      {&m.wall[0], 250, 6.642e-3, 1.246e-3, "small-wall"},
      {&m.wall[1], 500, 2.657e-2, 2.492e-3, "large-wall"},
  };
  for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
    char what[64];
    snprintf(what, sizeof what, "%s k (N/m)", rows[i].what);
    CHECK_REL(rows[i].law->k, rows[i].k, 1e-3, what);
    snprintf(what, sizeof what, "%s gamma_n (kg/s)", rows[i].what);
    CHECK_REL(rows[i].law->gamma_n, rows[i].gamma, 1e-3, what);
    snprintf(what, sizeof what, "%s contact time (s)", rows[i].what);
    CHECK_REL(rows[i].law->contact_time, rows[i].tc, 1e-3, what);
    /* the table reports the rebound of the clamped law, which the linear rule of SPEC §2 puts
     * 0.22 % above the set e */
    double e_star, tc_star;
    exact_clamped(rows[i].law, &e_star, &tc_star);
    snprintf(what, sizeof what, "%s table restitution (clamped law)", rows[i].what);
    CHECK_REL(rows[i].law->restitution, e_star, 1e-9, what);
    CHECK_REL(rows[i].law->restitution, 0.9, 3e-3, what);
  }
  CHECK_REL(m.dt, 1.246e-3 / 30, 1e-3, "default dt = shortest contact time / 30 (s)");
  /* contact.damping = clamped: gamma_n solved so that the clamped law rebounds with the set e */
  for (int k = 0; k < 3; k++) {
    const double e = (double[]){0.9, 0.5, 0.2}[k];
    tb_profile prof2;
    impact_profile(&prof2, e);
    prof2.p.damping = TB_DAMP_CLAMPED;
    tb_contact_model m2;
    tb_contact_model_init(&m2, &prof2.p, present);
    double e_star, tc_star;
    exact_clamped(&m2.pair[0][1], &e_star, &tc_star);
    char what[64];
    snprintf(what, sizeof what, "damping = clamped, e = %g: exact clamped rebound", e);
    CHECK_REL(e_star, e, 1e-9, what);
    CHECK_REL(m2.wall[1].restitution, e, 1e-9, what);
  }
}

/* Accuracy at 30 steps per contact of the pair (dt = t_c / 30), for onsets at four places between
 * two steps. Tolerances (analytic, SPEC §5): t_c within 1 % of pi/omega; e within 1 % of the set
 * e = 0.9. The restitution error is first order in dt and signed by the onset phase (the dashpot
 * force jumps from 0 to gamma v_in at first touch, see the convergence check below), so e = 0.5,
 * whose jump 2 zeta = 0.43 of the peak force is six times that of e = 0.9, is held to the measured
 * bound of 3 % of the exact clamped value, and e = 0.9 to 1 % of it as well. */
static void check_accuracy(double e, double tol_exact, int against_set) {
  const double phases[] = {0.1, 0.37, 0.63, 0.9};
  for (int c = 0; c < NCASES; c++) {
    char label[64], what[256];
    case_label(&cases[c], label, sizeof label);
    tb_contact_model m;
    const double dt = case_law(&cases[c], e, &m)->contact_time / 30;
    double emin = INFINITY, emax = -INFINITY, tmax = 0;
    for (int ph = 0; ph < 4; ph++) {
      impact r;
      if (run_impact(cases[c].kind, cases[c].a, cases[c].b, e, dt, phases[ph], &r)) {
        CHECK(0, "%s e=%g: the impact did not run", label, e);
        continue;
      }
      /* below e ~ 0.2 the clamp ends the force well before the overlap: the overlap lasts the
       * exact clamped time (its force phase plus the free flight out of the remaining overlap),
       * no longer pi/omega */
      const int clamp_time = e < 0.2;
      snprintf(what, sizeof what, "%s e=%g phase %.2f: contact time vs %s (30 steps)", label, e,
               phases[ph], clamp_time ? "the exact clamped one" : "pi/omega");
      CHECK_REL(r.tc, clamp_time ? r.tc_exact : r.tc_linear, 0.01, what);
      snprintf(what, sizeof what, "%s e=%g phase %.2f: restitution vs exact clamped (30 steps)",
               label, e, phases[ph]);
      CHECK_REL(r.e, r.e_exact, tol_exact, what);
      if (against_set) {
        snprintf(what, sizeof what, "%s e=%g phase %.2f: restitution vs the set e (30 steps)",
                 label, e, phases[ph]);
        CHECK_REL(r.e, e, 0.01, what);
      }
      emin = fmin(emin, r.e / e - 1), emax = fmax(emax, r.e / e - 1);
      tmax = fmax(tmax, fabs(r.tc / r.tc_linear - 1));
      if (ph == 0)
        printf("%-20s e=%.2f  exact clamped e* = %.6f (%+.3f %% of set)  t_c* = %.6e s\n", label, e,
               r.e_exact, 100 * (r.e_exact / e - 1), r.tc_exact);
    }
    printf("%-20s e=%.2f  30 steps: e/e_set - 1 in [%+.3e, %+.3e], |t_c/t_c0 - 1| <= %.3e\n", label,
           e, emin, emax, tmax);
  }
}

/* Convergence. The error is taken against the exact clamped solution above. With velocity Verlet
 * two non-smooth instants matter: the onset, where the dashpot force jumps by gamma v_in, and the
 * clamp, where the force has a kink. A jump at a generic place between two steps gives a first
 * order, phase-signed error in e (measured: at 30/60/120 steps, onset 1/4 step after a step,
 * +1.4e-3, +4.9e-4, +3.8e-4, ratios 2.8, 1.3). Both are put half way between two steps, where the
 * kick of the next step starts exactly (onset at (10 + 1/2) dt, and dt = t* / N, N = 29, 58, 116,
 * so the clamp at t* falls half way too); then the scheme shows its order: ratios of successive
 * errors in e and t_c must be 4 (3 ... 5.5) and the fitted order 2 +- 0.4. */
static void check_convergence(double e, int with_tc) {
  for (int c = 0; c < NCASES; c++) {
    char label[64], what[256];
    case_label(&cases[c], label, sizeof label);
    tb_contact_model m;
    const tb_pair_law *law = case_law(&cases[c], e, &m);
    const double beta = law->gamma_n / (2 * law->m_eff), w0 = sqrt(law->k / law->m_eff);
    const double w = sqrt(w0 * w0 - beta * beta), t_star = (PI - 2 * atan(beta / w)) / w;
    const double n0 = round(30 * t_star / law->contact_time);
    double err_e[3], err_t[3], spc[3];
    int ok = 1;
    for (int i = 0; i < 3; i++) {
      impact r;
      const double dt = t_star / (n0 * (1 << i));
      if (run_impact(cases[c].kind, cases[c].a, cases[c].b, e, dt, 0.5, &r)) {
        ok = 0;
        break;
      }
      err_e[i] = fabs(r.e / r.e_exact - 1);
      err_t[i] = fabs(r.tc / r.tc_exact - 1);
      spc[i] = law->contact_time / dt;
    }
    CHECK(ok, "%s e=%g: convergence runs failed", label, e);
    if (!ok) continue;
    const double re1 = err_e[0] / err_e[1], re2 = err_e[1] / err_e[2];
    const double order_e = log(err_e[0] / err_e[2]) / log(4.0);
    printf("%-20s e=%.1f  steps/contact %.1f %.1f %.1f: |e/e*-1| %.3e %.3e %.3e ratios %.2f %.2f "
           "order %.2f",
           label, e, spc[0], spc[1], spc[2], err_e[0], err_e[1], err_e[2], re1, re2, order_e);
    snprintf(what, sizeof what, "%s e=%g: restitution error ratio 30->60 steps", label, e);
    CHECK(re1 > 3 && re1 < 5.5, "%s: %.3f, want 4 (3 ... 5.5)", what, re1);
    snprintf(what, sizeof what, "%s e=%g: restitution error ratio 60->120 steps", label, e);
    CHECK(re2 > 3 && re2 < 5.5, "%s: %.3f, want 4 (3 ... 5.5)", what, re2);
    CHECK(fabs(order_e - 2) < 0.4, "%s e=%g: restitution order %.3f, want 2 +- 0.4", label, e,
          order_e);
    if (with_tc) {
      const double rt1 = err_t[0] / err_t[1], rt2 = err_t[1] / err_t[2];
      const double order_t = log(err_t[0] / err_t[2]) / log(4.0);
      printf("  |t/t*-1| %.3e %.3e %.3e ratios %.2f %.2f order %.2f", err_t[0], err_t[1], err_t[2],
             rt1, rt2, order_t);
      CHECK(rt1 > 3 && rt1 < 5.5, "%s e=%g: contact time error ratio 30->60: %.3f, want 3 ... 5.5",
            label, e, rt1);
      CHECK(rt2 > 3 && rt2 < 5.5, "%s e=%g: contact time error ratio 60->120: %.3f, want 3 ... 5.5",
            label, e, rt2);
      CHECK(fabs(order_t - 2) < 0.4, "%s e=%g: contact time order %.3f, want 2 +- 0.4", label, e,
            order_t);
    }
    printf("\n");
    /* the errors must also be small in absolute terms: 30 steps per contact is the default */
    CHECK(err_e[0] < 0.01, "%s e=%g: restitution error %.3e at 30 steps, want < 1 %%", label, e,
          err_e[0]);
    CHECK(err_t[0] < 0.01, "%s e=%g: contact time error %.3e at 30 steps, want < 1 %%", label, e,
          err_t[0]);
  }
}

int main(void) {
  check_table();
  check_accuracy(0.9, 0.01, 1);
  check_accuracy(0.5, 0.03, 0);
  /* the extremes (issue 10): nearly plastic and perfectly elastic. At e = 1 there is no dashpot
   * (gamma_n = 0) and velocity Verlet conserves the energy of a contact: e to 1e-3 */
  /* At e = 0.05 the linear rule gives zeta = 0.69 and the clamped law rebounds at 0.214 (tumble
   * check warns); the onset jump 2 zeta = 1.4 of the peak force makes the first-order, phase-signed
   * error large at 30 steps (measured +6.1 % .. -9.6 %): held to 12 %. */
  check_accuracy(0.05, 0.12, 0);
  check_accuracy(1.0, 1e-3, 1);
  check_convergence(0.9, 1);
  /* at e = 0.5 the overlap-time error nearly cancels between the two ends of the contact (5e-5,
   * 6e-6, 5e-7 relative), so only the restitution is held to the order there */
  check_convergence(0.5, 0);
  TEST_DONE();
}
