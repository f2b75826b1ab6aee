/* Energy conservation with e = 1 (gamma_n = 0, so F_n = k delta is a conservative spring) and
 * mu = 0: the kinetic energy sum m v^2 / 2 must be the same in every free flight, to 1e-6 relative
 * over >= 1000 collisions (small-small, large-large, and both species on both end plates). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "tumble/engine/sim.h"

/* The scene: many independent chains parallel to the drum axis, each two grains of one species
 * placed mirror-symmetric about x = 0 between the end plates. Every normal is along x, so each
 * chain stays one-dimensional; each grain shuttles between its plate and its partner with a flight
 * leg (6.5 mm small, 1.5 mm large) several times the distance it travels during a contact, so no
 * grain ever touches two things at once (checked). Chains sit on a square grid of pitch 11.5 mm in
 * (y, z), more than a large diameter plus the skin, so they never meet; about 320 chains collide in
 * parallel, which keeps the step count, and the run time (dominated by the per-step cost), small.
 * Each chain's energy is read in each of its free flights (all three gaps open), where velocity
 * Verlet moves the grains exactly; the change between two free flights is the error of the
 * collision(s) in between. Those errors, each relative to its own chain's energy and summed in time
 * order over all chains, are what one system with all these collisions in series would accumulate:
 * that sum is the drift tested (and the whole drum's energy too, which is a weaker test).
 *
 * Why steps per contact matters so much. The force k delta H(delta) has a kink at first touch and
 * at separation; velocity Verlet's error from each kink is O(dt^2) and signed by where the kink
 * falls between two steps. When the contact lasts a whole number of steps both kinks fall at the
 * same place and cancel to O(dt^3): that holds here (small-small and small-wall contacts last
 * exactly t_c = 1.2458 ms, large ones exactly 2 t_c, dt = t_c / steps_per_contact). For a generic
 * ratio it does not: a small-large contact at the default dt lasts 34.64 steps, and there a single
 * impact's energy error is O(dt^2) (checked below with steps_per_contact = 60.5, 120.5). */
#define PITCH    0.0115 /* m, grid of the chains in (y, z) */
#define RADIUS   0.12   /* m, drum radius */
#define LENGTH   0.023  /* m, between the plates */
#define MAXCHAIN 512

typedef struct chain {
  uint32_t a, b; /* ids: a at x < 0, b at x > 0 */
  int species;
  double e0, e_last; /* J, energy at the start and in the last free flight */
  int was_free;
  int touching[3]; /* a-plate(-L/2), a-b, b-plate(+L/2) */
  int in_event;    /* contact starts since the last free flight */
} chain;

typedef struct energy_result {
  long collisions;         /* contact starts followed by a free flight */
  long three_body;         /* steps where one grain touched two things (must be 0) */
  double sum_rel;          /* per-event errors / chain energy, summed in time order */
  double max_rel_event;    /* largest single |error| */
  double max_rel_chain;    /* largest |E - E0| / E0 of one chain */
  double total_rel;        /* |sum E - sum E0| / sum E0 of the whole drum */
  double rms[TB_NSPECIES]; /* rms per-event error, chains of each species */
  double dt, steps_per_contact;
  long steps;
} energy_result;

static double lcg(uint64_t *state) { /* uniform in [0, 1) */
  *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*state >> 11) / 9007199254740992.0;
}

static double chain_energy(const tb_grains *g, size_t i, size_t j, double mi, double mj) {
  return 0.5 * (mi * (g->vx[i] * g->vx[i] + g->vy[i] * g->vy[i] + g->vz[i] * g->vz[i]) +
                mj * (g->vx[j] * g->vx[j] + g->vy[j] * g->vy[j] + g->vz[j] * g->vz[j]));
}

static int run_energy(double steps_per_contact, long want_collisions, energy_result *res) {
  tb_profile prof;
  tb_params_defaults(&prof);
  prof.p.gravity = 0;
  prof.p.rotation_rate = 0;
  prof.p.mu = 0;
  prof.p.restitution = 1;
  prof.p.drum_radius = RADIUS;
  prof.p.drum_length = LENGTH;
  prof.p.steps_per_contact = steps_per_contact;
  double sy[MAXCHAIN], sz[MAXCHAIN];
  int sp[MAXCHAIN], nchain = 0;
  for (int i = -12; i <= 12; i++)
    for (int j = -12; j <= 12; j++) {
      const double y = i * PITCH, z = j * PITCH;
      if (sqrt(y * y + z * z) < RADIUS - 0.006 && nchain < MAXCHAIN)
        sy[nchain] = y, sz[nchain] = z, sp[nchain] = ((i + j) & 1) ? TB_LARGE : TB_SMALL, nchain++;
    }
  const int present[TB_NSPECIES] = {1, 1};
  tb_sim s;
  tb_err err;
  tb_err_clear(&err);
  chain ch[MAXCHAIN] = {{0}};
  size_t *where = malloc(2 * (size_t)nchain * sizeof *where);
  if (!where || tb_sim_init_custom(&s, &prof.p, 2 * (size_t)nchain, present, &err)) {
    fprintf(stderr, "init: %s\n", err.msg);
    free(where);
    return -1;
  }
  const double hl = s.drum.hl;
  uint64_t seed = 12345;
  for (int c = 0; c < nchain; c++) {
    const double r = s.model.radius[sp[c]], m = s.model.mass[sp[c]];
    const double leg = hl - 2 * r; /* free travel between the partner and the plate */
    /* speeds: peak overlap <= 6.5 % of a diameter; random start and speed so that the chains'
     * collisions fall at unrelated places between two steps and their errors are independent */
    const double v = (sp[c] == TB_SMALL ? 0.2 + 0.2 * lcg(&seed) : 0.15 + 0.15 * lcg(&seed)) *
                     (lcg(&seed) < 0.5 ? -1 : 1);
    const double x = r + leg * (0.1 + 0.8 * lcg(&seed));
    ch[c].a = (uint32_t)(2 * c), ch[c].b = (uint32_t)(2 * c + 1), ch[c].species = sp[c];
    tb_sim_set_grain(&s, ch[c].a, sp[c], -x, sy[c], sz[c], v, 0, 0);
    tb_sim_set_grain(&s, ch[c].b, sp[c], x, sy[c], sz[c], -v, 0, 0);
    ch[c].e0 = ch[c].e_last = m * v * v;
    ch[c].was_free = 1;
  }
  int rc = -1;
  if (tb_sim_start(&s, &err)) goto done;
  res->dt = s.dt;
  res->steps_per_contact = s.model.pair[TB_SMALL][TB_SMALL].contact_time / s.dt;
  res->collisions = res->three_body = 0;
  res->sum_rel = res->max_rel_event = res->max_rel_chain = 0;
  double sum_sq[TB_NSPECIES] = {0, 0};
  long events[TB_NSPECIES] = {0, 0};
  const long max_steps = 2000000;
  long step;
  for (step = 0; step < max_steps && res->collisions < want_collisions; step++) {
    if (tb_sim_run(&s, 1, &err)) goto done;
    const tb_grains *g = &s.g;
    for (size_t i = 0; i < g->n; i++)
      where[g->id[i]] = i;
    for (int c = 0; c < nchain; c++) {
      const size_t a = where[ch[c].a], b = where[ch[c].b];
      const double r = s.model.radius[ch[c].species], m = s.model.mass[ch[c].species];
      const double gap[3] = {g->x[a] - r + hl, g->x[b] - g->x[a] - 2 * r, hl - g->x[b] - r};
      int is_free = 1;
      for (int q = 0; q < 3; q++) {
        const int t = gap[q] <= 0;
        if (t && !ch[c].touching[q]) ch[c].in_event++;
        ch[c].touching[q] = t;
        if (t) is_free = 0;
      }
      if (ch[c].touching[1] && (ch[c].touching[0] || ch[c].touching[2])) res->three_body++;
      if (is_free && !ch[c].was_free) {
        const double e = chain_energy(g, a, b, m, m), rel = (e - ch[c].e_last) / ch[c].e0;
        res->collisions += ch[c].in_event;
        res->sum_rel += rel;
        sum_sq[ch[c].species] += rel * rel;
        events[ch[c].species]++;
        if (fabs(rel) > res->max_rel_event) res->max_rel_event = fabs(rel);
        const double drift = fabs(e - ch[c].e0) / ch[c].e0;
        if (drift > res->max_rel_chain) res->max_rel_chain = drift;
        ch[c].e_last = e;
        ch[c].in_event = 0;
      }
      ch[c].was_free = is_free;
    }
  }
  res->steps = step;
  if (res->collisions < want_collisions) {
    fprintf(stderr, "only %ld collisions in %ld steps\n", res->collisions, step);
    goto done;
  }
  double e0 = 0, e1 = 0;
  for (int c = 0; c < nchain; c++)
    e0 += ch[c].e0, e1 += ch[c].e_last;
  res->total_rel = fabs(e1 - e0) / e0;
  for (int k = 0; k < TB_NSPECIES; k++)
    res->rms[k] = events[k] ? sqrt(sum_sq[k] / (double)events[k]) : 0;
  rc = 0;
done:
  if (rc && err.code) fprintf(stderr, "run: %s\n", err.msg);
  tb_sim_free(&s);
  free(where);
  return rc;
}

static void report(const energy_result *r) {
  printf("%7.2f steps per small contact (dt = %.4g s), %ld steps, %ld collisions: summed error "
         "%+.3e, whole drum %.3e, worst chain %.3e, largest event %.3e, rms per event small %.3e "
         "large %.3e, three-body %ld\n",
         r->steps_per_contact, r->dt, r->steps, r->collisions, r->sum_rel, r->total_rel,
         r->max_rel_chain, r->max_rel_event, r->rms[TB_SMALL], r->rms[TB_LARGE], r->three_body);
}

int main(void) {
  energy_result r;
  /* 1. The target: 1e-6 over >= 1000 collisions. With random phases the per-collision error at
   * n steps per contact is ~ 2.6e-8 (450 / n)^3 rms, so 1000 of them random-walk to ~8e-7 at 450:
   * 600 steps per contact (dt = 2.08e-6 s) gives ~3e-7 expected, a 3x margin (measured: summed
   * drift -3.2e-8 over 1001 collisions, rms per event 1.1e-8 small, 1.3e-9 large). */
  int rc = run_energy(600, 1000, &r);
  CHECK(rc == 0, "the 600-step run did not finish");
  if (rc == 0) {
    report(&r);
    CHECK(r.three_body == 0, "%ld steps with a grain touching two things", r.three_body);
    CHECK(fabs(r.sum_rel) < 1e-6, "drift summed over %ld collisions %.3e, want < 1e-6",
          r.collisions, r.sum_rel);
    CHECK(r.total_rel < 1e-6, "whole-drum drift %.3e, want < 1e-6", r.total_rel);
    CHECK(r.max_rel_chain < 1e-6, "worst chain drift %.3e, want < 1e-6", r.max_rel_chain);
  }
  /* 2. The default dt (30 steps per contact): measured summed drift over 1001 collisions +8.6e-5
   * (rms per event 8.4e-5 for small chains, 1.1e-5 large, largest 1.5e-4; the sum is a random
   * walk of ~600 events, so ~2e-3 is as likely), held to the stated bound 1e-2 (1e-3 per event). */
  rc = run_energy(30, 1000, &r);
  CHECK(rc == 0, "the 30-step run did not finish");
  if (rc == 0) {
    report(&r);
    CHECK(fabs(r.sum_rel) < 1e-2,
          "drift summed over %ld collisions at 30 steps per contact %.3e, "
          "want < 1e-2",
          r.collisions, r.sum_rel);
    CHECK(r.max_rel_event < 1e-3, "largest single-event error at 30 steps %.3e, want < 1e-3",
          r.max_rel_event);
  }
  /* 3. Order of the per-collision error: O(dt^3) for a whole number of steps per contact (ratio
   * 8 when dt halves), O(dt^2) otherwise (ratio 4; 60.5 and 120.5 steps per small contact, while
   * the large chains' contacts, 121 and 241 steps, stay whole: only the small chains are used). */
  energy_result q[4];
  const double spc[4] = {60, 120, 60.5, 120.5};
  int ok = 1;
  for (int i = 0; i < 4; i++)
    ok &= run_energy(spc[i], 1000, &q[i]) == 0;
  CHECK(ok, "the order runs did not finish");
  if (ok) {
    for (int i = 0; i < 4; i++)
      report(&q[i]);
    const double whole = q[0].rms[TB_SMALL] / q[1].rms[TB_SMALL];
    const double frac = q[2].rms[TB_SMALL] / q[3].rms[TB_SMALL];
    const double frac_want = pow(120.5 / 60.5, 2);
    printf("rms ratio 60 -> 120 steps: %.2f (dt^3: 8); 60.5 -> 120.5: %.2f (dt^2: %.2f); "
           "60.5 / 60: %.1f\n",
           whole, frac, frac_want, q[2].rms[TB_SMALL] / q[0].rms[TB_SMALL]);
    CHECK(whole > 5.5 && whole < 11, "whole steps per contact: rms ratio %.3f, want 8 (5.5 ... 11)",
          whole);
    CHECK(frac > 0.75 * frac_want && frac < 1.4 * frac_want,
          "fractional steps per contact: rms ratio %.3f, want %.3f (dt^2)", frac, frac_want);
  }
  TEST_DONE();
}
