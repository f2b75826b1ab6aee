/* The general contact laws against analytic values and an independent integration.
 *
 * 1. Hertz head-on impacts (two small grains, a small grain on an end plate), undamped (e = 1):
 *    contact time t_c = 2.8683 (m*^2 / (R* E*^2 v))^(1/5), peak overlap
 *    d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), peak force 4/3 E* sqrt(R*) d_max^(3/2)
 *    (Johnson, Contact Mechanics, 1985, section 11.4); and damped (e = 0.9): the rebound is the set
 * e (the damping c of laws.c is solved for it) and the time with a force equals the table's.
 * 2. Oblique impacts on an end plate (a flat wall), after Chung & Ooi's (Granular Matter 13, 2011)
 *    tests 6-7: a sphere without spin, normal speed v_n, tangential v_t; e_t is the ratio of the
 *    contact point's tangential velocity after and before.
 *    Sliding regime (gross sliding, v_t > 7/2 mu (1 + e) v_n): the friction impulse is
 *    mu (1 + e) m v_n, so e_t = 1 - 7/2 mu (1 + e) v_n / v_t (e the measured normal rebound),
 *    for the paper's dashpot, the linear spring and Hertz-Mindlin, with the alumina sphere of Chung
 *    & Ooi's test 6 (E = 380 GPa, nu = 0.23, rho = 4000 kg/m^3, d = 5 mm, e = 0.98, mu = 0.092,
 *    3.9 m/s; the plate here is of the same material) at 60 and 75 degrees incidence.
 *    Sticking regime (mu = 1e3, no sliding): the contact point is a damped oscillator
 *    m_t u' = -k_t xi - gamma_t u, xi' = u (m_t = 2/7 m), so with the linear spring
 *    u(t) = u0 e^(-b t) (cos w t - b/w sin w t), b = gamma_t / (2 m_t), w^2 = k_t/m_t - b^2, until
 *    the normal force ends at w_n t* = pi - 2 atan(b_n / w_n): e_t = u(t*) / u0, negative (the
 *    tangential velocity reverses, as in the small-angle regime of Maw, Barber & Fawcett 1976).
 *    With Hertz-Mindlin (k_t = 8 G* sqrt(R* d) changes with the overlap) against an RK4
 *    integration of the same equations at 200 000 steps per contact (its coefficients checked
 *    against E* and G* computed here). There the tangential oscillation is faster than the
 *    normal one (omega_t / omega_n ~ sqrt(7/2 S_t/S_n) = 1.7 for nu = 0.23) and the contact point
 *    comes out with e_t = +0.95, not reversed: the reversal belongs to the linear spring with
 *    k_t = 2/7 k_n, whose tangential half-period equals the contact time.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "tumble/engine/sim.h"

#define PI 3.14159265358979323846

typedef struct result {
  double e;         /* normal rebound -v_n' / v_n */
  double et;        /* tangential rebound of the contact point */
  double t_overlap; /* s, time with geometric overlap */
  double t_force;   /* s, time with a force */
  double max_force; /* N */
  double max_delta; /* m */
  double dvt, dwz;  /* changes of the centre's tangential velocity and of the spin */
} result;

/* A small grain hitting the plate at +L/2 (normal speed vn along +x, tangential vt along y), or
 * (pair = 1, vt = 0) two small grains head-on at relative speed vn. */
static int impact(const tb_params *base, int pair, double vn, double vt, result *out) {
  tb_params p = *base;
  p.gravity = 0, p.rotation_rate = 0;
  p.drum_radius = 0.02, p.drum_length = 0.06;
  const int present[TB_NSPECIES] = {1, 0};
  tb_sim s;
  tb_err err;
  tb_err_clear(&err);
  if (tb_sim_init_custom(&s, &p, pair ? 2 : 1, present, &err)) {
    fprintf(stderr, "init: %s\n", err.msg);
    return -1;
  }
  const double r = s.model.radius[0], gap = 5 * vn * s.dt;
  if (pair) {
    tb_sim_set_grain(&s, 0, 0, -r - 0.5 * gap, 0, 0, 0.5 * vn, 0, 0);
    tb_sim_set_grain(&s, 1, 0, r + 0.5 * gap, 0, 0, -0.5 * vn, 0, 0);
  } else {
    tb_sim_set_grain(&s, 0, 0, s.drum.hl - r - gap, 0, 0, vn, vt, 0);
  }
  int rc = -1;
  if (tb_sim_start(&s, &err)) goto done;
  *out = (result){0};
  long in_overlap = 0, in_force = 0;
  int touched = 0;
  for (long k = 0; k < 1000000; k++) {
    if (tb_sim_run(&s, 1, &err)) goto done;
    size_t a = s.g.id[0] == 0 ? 0 : 1;
    double delta, f;
    if (pair) {
      const size_t b = 1 - a;
      delta = 2 * r - (s.g.x[b] - s.g.x[a]);
      f = fabs(tb_grains_force(&s.g, a)[TB_FX]);
    } else {
      delta = s.g.x[0] + r - s.drum.hl;
      f = fabs(tb_grains_force(&s.g, 0)[TB_FX]);
    }
    if (delta > 0) in_overlap++, touched = 1;
    if (f > 0) in_force++;
    if (f > out->max_force) out->max_force = f;
    if (delta > out->max_delta) out->max_delta = delta;
    if (touched && delta <= 0) break;
  }
  out->t_overlap = in_overlap * s.dt, out->t_force = in_force * s.dt;
  if (pair) {
    const size_t a = s.g.id[0] == 0 ? 0 : 1;
    out->e = -(s.g.vx[a] - s.g.vx[1 - a]) / vn;
  } else {
    out->e = -s.g.vx[0] / vn;
    /* contact point at +r x from the centre: tangential velocity v_y + r w_z */
    out->et = vt != 0 ? (s.g.vy[0] + r * s.g.wz[0]) / vt : 0;
    out->dvt = s.g.vy[0] - vt, out->dwz = s.g.wz[0];
  }
  rc = 0;
done:
  if (rc) fprintf(stderr, "run: %s\n", err.msg);
  tb_sim_free(&s);
  return rc;
}

/* The small-small (pair) or small-wall law of profile p, as tb_sim_init_custom derives it. */
static tb_pair_law law_of(const tb_params *p, int pair) {
  tb_sim s;
  tb_err err;
  tb_err_clear(&err);
  const int present[TB_NSPECIES] = {1, 0};
  tb_sim_init_custom(&s, p, 1, present, &err);
  const tb_pair_law l = pair ? s.model.pair[0][0] : s.model.wall[0];
  tb_sim_free(&s);
  return l;
}

static void hertz_params(tb_profile *prof, double e, double spc) {
  tb_params_defaults(prof);
  prof->p.normal = TB_NORMAL_HERTZ;
  prof->p.tangential = TB_TANG_SPRING;
  prof->p.youngs = 1e7, prof->p.poisson = 0.3;
  prof->p.restitution = e;
  prof->p.impact_speed = 0.5;
  prof->p.steps_per_contact = spc;
}

static void check_hertz_normal(void) {
  for (int pair = 1; pair >= 0; pair--) {
    tb_profile prof;
    hertz_params(&prof, 1.0, 400);
    const double v = 0.5, nu = prof.p.poisson, E = prof.p.youngs;
    const double es = E / (2 * (1 - nu * nu)); /* grains and plate: one material */
    const double m = 600 * PI / 6 * pow(0.005, 3), r = 0.0025;
    const double ms = pair ? m / 2 : m, rs = pair ? r / 2 : r;
    const double tc = 2.8683 * pow(ms * ms / (rs * es * es * v), 0.2);
    const double dmax = pow(15 * ms * v * v / (16 * es * sqrt(rs)), 0.4);
    const double fmax = 4.0 / 3.0 * es * sqrt(rs) * pow(dmax, 1.5);
    result res;
    CHECK(impact(&prof.p, pair, v, 0, &res) == 0, "Hertz impact ran");
    const char *what = pair ? "two small grains" : "small grain on a plate";
    printf("Hertz e=1, %s: t_c %.6e s (analytic %.6e, %+.2e), peak overlap %.6e m (%+.2e), peak "
           "force %.6e N (%+.2e), rebound %.6f\n",
           what, res.t_overlap, tc, res.t_overlap / tc - 1, res.max_delta, res.max_delta / dmax - 1,
           res.max_force, res.max_force / fmax - 1, res.e);
    CHECK(fabs(res.t_overlap / tc - 1) < 5e-3, "%s: Hertz contact time %.6e vs %.6e", what,
          res.t_overlap, tc);
    CHECK(fabs(res.max_delta / dmax - 1) < 1e-3, "%s: peak overlap %.6e vs %.6e", what,
          res.max_delta, dmax);
    CHECK(fabs(res.max_force / fmax - 1) < 2e-3, "%s: peak force %.6e vs %.6e", what, res.max_force,
          fmax);
    CHECK(fabs(res.e - 1) < 1e-4, "%s: undamped rebound %.6f", what, res.e);
    /* damped: e = 0.9 set, the rebound and the time with a force from the table */
    hertz_params(&prof, 0.9, 400);
    const double tc_law = law_of(&prof.p, pair).contact_time;
    CHECK(impact(&prof.p, pair, v, 0, &res) == 0, "damped Hertz impact ran");
    printf("Hertz e=0.9, %s: rebound %.6f, time with a force %.6e s (table %.6e, %+.2e)\n", what,
           res.e, res.t_force, tc_law, res.t_force / tc_law - 1);
    CHECK(fabs(res.e - 0.9) < 2e-3, "%s: damped Hertz rebound %.6f, want the set 0.9", what, res.e);
    CHECK(fabs(res.t_force / tc_law - 1) < 5e-3, "%s: time with a force %.6e vs the table's %.6e",
          what, res.t_force, tc_law);
  }
}

/* Chung & Ooi test 6's alumina sphere, on a plate of the same material. */
static void alumina(tb_profile *prof, int normal, int tangential, double mu) {
  tb_params_defaults(prof);
  prof->p.normal = normal, prof->p.tangential = tangential;
  prof->p.density = 4000, prof->p.d_small = 0.005, prof->p.d_large = 0.005;
  prof->p.youngs = 3.8e11, prof->p.poisson = 0.23;
  prof->p.restitution = 0.98, prof->p.mu = mu;
  prof->p.impact_speed = 3.9;
  prof->p.steps_per_contact = 100;
  if (normal == TB_NORMAL_LINEAR) { /* the paper's law with the same contact time at 3.9 m/s */
    prof->p.k0 = 2.5e7, prof->p.r0 = 0.0025;
  }
  prof->p.max_overlap = 0.5;
}

static void check_sliding(void) {
  const char *names[] = {"dashpot (explicit)", "linear spring", "Hertz-Mindlin"};
  const int normals[] = {TB_NORMAL_LINEAR, TB_NORMAL_LINEAR, TB_NORMAL_HERTZ};
  const int tangs[] = {TB_TANG_EXPLICIT, TB_TANG_SPRING, TB_TANG_SPRING};
  const double angles[] = {60, 75};
  for (int l = 0; l < 3; l++)
    for (int a = 0; a < 2; a++) {
      tb_profile prof;
      alumina(&prof, normals[l], tangs[l], 0.092);
      if (tangs[l] == TB_TANG_EXPLICIT) prof.p.gamma_t = 1e3; /* slides at once */
      const double V = 3.9, th = angles[a] * PI / 180, vn = V * cos(th), vt = V * sin(th);
      result res;
      CHECK(impact(&prof.p, 0, vn, vt, &res) == 0, "oblique impact ran");
      const double mu = prof.p.mu, r = 0.0025;
      const double et = 1 - 3.5 * mu * (1 + res.e) * vn / vt;
      const double dv = -mu * (1 + res.e) * vn, dw = 2.5 * mu * (1 + res.e) * vn / r;
      printf("sliding, %s, %.0f deg: e_n %.4f, e_t %.5f (analytic %.5f, %+.2e), dv_t %.5f "
             "(%+.2e), spin %.2f rad/s (%+.2e)\n",
             names[l], angles[a], res.e, res.et, et, res.et - et, res.dvt, res.dvt / dv - 1,
             -res.dwz, -res.dwz / dw - 1);
      CHECK(fabs(res.et - et) < 5e-3, "%s at %.0f deg: e_t %.5f vs %.5f", names[l], angles[a],
            res.et, et);
      CHECK(fabs(res.dvt / dv - 1) < 1e-2 && fabs(-res.dwz / dw - 1) < 1e-2,
            "%s at %.0f deg: friction impulse: dv %.5f vs %.5f, spin %.3f vs %.3f", names[l],
            angles[a], res.dvt, dv, -res.dwz, dw);
    }
}

/* RK4 of a Hertz-Mindlin sticking impact on the plate (no Coulomb limit) with the pair law l:
 * returns e_t. */
static double mindlin_reference(const tb_pair_law *l, double vn, double vt) {
  const double m = l->m_eff, mt = l->m_t;
  double y[4] = {0, vn, 0, vt}; /* overlap, its rate, xi, u */
  const double h = l->contact_time / 200000;
  for (long it = 0; it < 10000000; it++) {
    double k[4][4];
    for (int q = 0; q < 4; q++) {
      double z[4];
      for (int c = 0; c < 4; c++)
        z[c] = y[c] + (q == 0 ? 0 : (q == 3 ? h : 0.5 * h) * k[q - 1][c]);
      const double d = z[0] > 0 ? z[0] : 0, sd = sqrt(d), qd = sqrt(sd);
      const double fn = l->kh * sd * d + l->ch * qd * z[1];
      k[q][0] = z[1];
      k[q][1] = -fn / m;
      k[q][2] = z[3];
      k[q][3] = (-l->kth * sd * z[2] - l->gth * qd * z[3]) / mt;
    }
    for (int c = 0; c < 4; c++)
      y[c] += h / 6 * (k[0][c] + 2 * k[1][c] + 2 * k[2][c] + k[3][c]);
    const double d = y[0] > 0 ? y[0] : 0;
    if (it > 10 && l->kh * sqrt(d) * d + l->ch * sqrt(sqrt(d)) * y[1] <= 0) break;
  }
  return y[3] / vt;
}

static void check_sticking(void) {
  /* the linear spring with the paper's stiffness (k0 = 400 N/m), e = 0.9: closed form */
  {
    tb_profile prof;
    tb_params_defaults(&prof);
    prof.p.tangential = TB_TANG_SPRING;
    prof.p.mu = 1e3;
    prof.p.restitution = 0.9;
    prof.p.steps_per_contact = 200;
    prof.p.gravity = 0, prof.p.rotation_rate = 0;
    const tb_pair_law l = law_of(&prof.p, 0);
    const double bn = l.gamma_n / (2 * l.m_eff), wn = sqrt(l.k / l.m_eff - bn * bn);
    const double tstar = (PI - 2 * atan(bn / wn)) / wn;
    const double b = l.gts / (2 * l.m_t), w = sqrt(l.kt / l.m_t - b * b);
    const double et = exp(-b * tstar) * (cos(w * tstar) - b / w * sin(w * tstar));
    for (int q = 0; q < 2; q++) {
      const double vn = 0.2, vt = q ? 0.05 : 0.01;
      result res;
      CHECK(impact(&prof.p, 0, vn, vt, &res) == 0, "sticking impact ran");
      printf("sticking, linear spring, v_t/v_n = %.2f: e_t %.5f (closed form %.5f, %+.2e), e_n "
             "%.4f\n",
             vt / vn, res.et, et, res.et - et, res.e);
      CHECK(res.et < 0 && fabs(res.et - et) < 5e-3, "linear spring sticking: e_t %.5f vs %.5f",
            res.et, et);
    }
  }
  /* Hertz-Mindlin, alumina, against the RK4 reference */
  for (int q = 0; q < 2; q++) {
    tb_profile prof;
    alumina(&prof, TB_NORMAL_HERTZ, TB_TANG_SPRING, 1e3);
    prof.p.steps_per_contact = 200;
    const tb_pair_law l = law_of(&prof.p, 0);
    const double E = 3.8e11, nu = 0.23, R = 0.0025;
    const double es = E / (2 * (1 - nu * nu)), gs = E / (2 * (1 + nu)) / (2 * (2 - nu));
    CHECK(fabs(l.kh / (4.0 / 3.0 * es * sqrt(R)) - 1) < 1e-12 &&
              fabs(l.kth / (8 * gs * sqrt(R)) - 1) < 1e-12,
          "Hertz and Mindlin coefficients: kh %.6e, kth %.6e", l.kh, l.kth);
    const double vn = 3.9 * cos(q ? 0.2 : 0.05), vt = 3.9 * sin(q ? 0.2 : 0.05);
    const double ref = mindlin_reference(&l, vn, vt);
    result res;
    CHECK(impact(&prof.p, 0, vn, vt, &res) == 0, "Mindlin sticking impact ran");
    printf("sticking, Hertz-Mindlin, v_t/v_n = %.3f: e_t %.5f (RK4 %.5f, %+.2e), e_n %.4f\n",
           vt / vn, res.et, ref, res.et - ref, res.e);
    CHECK(fabs(res.et - ref) < 2e-3, "Mindlin sticking: e_t %.5f vs RK4 %.5f", res.et, ref);
  }
}

/* Every contact's spring displacement, keyed by (lower id, higher id) and oriented from the lower
 * id: a sorted array of (key, xi). */
typedef struct spring_rec {
  uint64_t key;
  double xi[3];
} spring_rec;

static int cmp_rec(const void *a, const void *b) {
  const uint64_t x = ((const spring_rec *)a)->key, y = ((const spring_rec *)b)->key;
  return x < y ? -1 : x > y;
}

static size_t springs_by_id(const tb_sim *s, spring_rec *out) {
  size_t m = 0;
  for (size_t k = 0; k < s->nl.npairs; k++) {
    const double *x = s->nl.state + 3 * k;
    if (x[0] == 0 && x[1] == 0 && x[2] == 0) continue;
    uint32_t a = s->g.id[s->nl.i[k]], b = s->g.id[s->nl.j[k]];
    const double sign = a < b ? 1.0 : -1.0;
    if (a > b) {
      const uint32_t t = a;
      a = b, b = t;
    }
    out[m].key = (uint64_t)a << 32 | b;
    for (int c = 0; c < 3; c++)
      out[m].xi[c] = sign * x[c];
    m++;
  }
  qsort(out, m, sizeof *out, cmp_rec);
  return m;
}

/* History across a forced list rebuild with a reorder: the demo bed (2 464 grains falling into a
 * bed) with Hertz-Mindlin for 600 steps, then a rebuild with a larger skin (another list, the
 * grains re-sorted from where they now are): every contact keeps its displacement exactly, found
 * by its grains' ids. */
static void check_rebuild(void) {
  tb_profile prof;
  tb_params_defaults(&prof);
  prof.p.drum_length = 0.1, prof.p.pulse_length = 0.02, prof.p.pulse_count = 1648;
  prof.p.normal = TB_NORMAL_HERTZ, prof.p.tangential = TB_TANG_SPRING;
  tb_sim *s = malloc(sizeof *s);
  tb_err err;
  tb_err_clear(&err);
  CHECK(tb_sim_init(s, &prof.p, &err) == 0 && tb_sim_run(s, 600, &err) == 0, "demo bed: %s",
        err.msg);
  spring_rec *a = malloc(s->nl.npairs * sizeof *a), *b = NULL;
  const size_t na = springs_by_id(s, a);
  uint32_t *before = malloc(s->g.n * sizeof *before);
  memcpy(before, s->g.id, s->g.n * sizeof *before);
  const size_t pairs_before = s->nl.npairs;
  s->nl.skin *= 1.5;
  CHECK(tb_nlist_build(&s->nl, &s->cells, &s->g, s->step, &err) == 0, "rebuild: %s", err.msg);
  size_t moved = 0;
  for (size_t i = 0; i < s->g.n; i++)
    moved += before[i] != s->g.id[i];
  b = malloc(s->nl.npairs * sizeof *b);
  const size_t nb = springs_by_id(s, b);
  int same = na == nb;
  for (size_t k = 0; same && k < na; k++)
    same = a[k].key == b[k].key && memcmp(a[k].xi, b[k].xi, sizeof a[k].xi) == 0;
  printf(
      "forced rebuild: %zu contacts with a spring, %zu grains reordered, list %zu -> %zu pairs\n",
      na, moved, pairs_before, s->nl.npairs);
  CHECK(na > 1000 && moved > 100 && s->nl.npairs > pairs_before,
        "the case means something: %zu springs, %zu reordered", na, moved);
  CHECK(same, "every spring displacement carried exactly across the rebuild (%zu vs %zu)", na, nb);
  free(a), free(b), free(before);
  tb_sim_free(s);
  free(s);
}

int main(void) {
  check_rebuild();
  check_hertz_normal();
  check_sliding();
  check_sticking();
  TEST_DONE();
}
