/* A bed in a drum at rest comes to rest: 8 rows of large grains (306) in a 3 cm drum that does not
 * turn. Checked: the kinetic energy falls below a tiny fraction of m g d per grain and keeps
 * falling, no grain leaves the drum, and the largest overlap is the static one (column weight /
 * stiffness). The default explicit dashpot never lets it rest: its chatter is bounded (case 4). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "tumble/analysis/bedstate.h"
#include "tumble/model/params.h"
#include "tumble/engine/sim.h"

/* Run the bed for t_end seconds; check the kinetic energy per grain (units of m g d) at t_end
 * against ke_max and against its value at 0.75 t_end, containment, and the static overlap. */
static void settle(const char *name, const tb_params *p, double t_end, double ke_max) {
  tb_err err;
  tb_err_clear(&err);
  tb_sim *s = malloc(sizeof *s);
  if (!s || tb_sim_init(s, p, &err)) {
    CHECK(0, "%s: tb_sim_init: %s", name, err.msg);
    free(s);
    return;
  }
  const int sp = TB_LARGE;
  const double m = s->model.mass[sp], d = 2 * s->model.radius[sp], g = p->gravity;
  const double unit = m * g * d; /* J: lifting a grain by its diameter */
  const size_t n = s->g.n;
  const long steps_end = (long)ceil(t_end / s->dt), steps_mid = (long)ceil(0.75 * t_end / s->dt);
  double ke[2] = {0, 0};
  tb_bed_state b;
  if (tb_sim_run(s, steps_mid, &err)) CHECK(0, "%s: run stopped: %s", name, err.msg);
  tb_bedstate_measure(&s->g, &s->drum, &b);
  ke[0] = (b.ke_trans + b.ke_rot) / (double)n / unit;
  if (tb_sim_run(s, steps_end - steps_mid, &err)) CHECK(0, "%s: run stopped: %s", name, err.msg);
  tb_bedstate_measure(&s->g, &s->drum, &b);
  ke[1] = (b.ke_trans + b.ke_rot) / (double)n / unit;
  const double ke_rot = b.ke_rot / (double)n / unit;
  /* static estimate: in the settled bed, of height H, the lowest contacts carry the weight of about
   * H/d - 1 grains above them (one column of a cubic-like packing); overlap / d as the engine
   * reports it. Force chains load some contacts more than the mean, hence the band 0.7 .. 1.6
   * below. */
  double zlo = 1e9, zhi = -1e9;
  for (size_t i = 0; i < n; i++) {
    if (s->g.z[i] < zlo) zlo = s->g.z[i];
    if (s->g.z[i] > zhi) zhi = s->g.z[i];
  }
  const double rows = (zhi - zlo) / d + 1.0;
  const double est = (rows - 1.0) * m * g / s->model.pair[sp][sp].k / d;
  printf("%s: %zu grains, %.2f rows, t = %.3g s: KE per grain / (m g d) = %.3g at %.3g s, %.3g at "
         "%.3g s (rotation %.3g); largest overlap %.4f d (static estimate %.4f d)\n",
         name, n, rows, tb_sim_time(s), ke[0], 0.75 * t_end, ke[1], t_end, ke_rot,
         s->max_overlap_ratio, est);
  CHECK(ke[1] < ke_max, "%s: kinetic energy per grain %.3g m g d at t = %.3g s, want below %.3g",
        name, ke[1], t_end, ke_max);
  CHECK(ke[1] < 0.1 * ke[0], "%s: kinetic energy not falling: %.3g m g d at %.3g s, %.3g at %.3g s",
        name, ke[0], 0.75 * t_end, ke[1], t_end);
  /* containment: the centre inside, and no grain further into a wall than a static overlap */
  size_t out = 0;
  const double R = p->drum_radius, hl = 0.5 * p->drum_length;
  for (size_t i = 0; i < n; i++) {
    const double r = s->g.rad[i], rho = hypot(s->g.y[i], s->g.z[i]);
    if (rho + r > R + 0.02 * d || fabs(s->g.x[i]) + r > hl + 0.02 * d) out++;
  }
  CHECK(out == 0 && b.inside == n, "%s: %zu grains out of the drum (%zu of %zu centres inside)",
        name, out, b.inside, n);
  /* the last force evaluation of a bed at rest: its largest overlap is the static one */
  CHECK(s->max_overlap_ratio > 0.7 * est && s->max_overlap_ratio < 1.6 * est,
        "%s: largest overlap %.4f d, static estimate %.4f d (want 0.7 .. 1.6 of it)", name,
        s->max_overlap_ratio, est);
  tb_sim_free(s);
  free(s);
}

/* Kinetic energy per grain (units of m g d of a large grain) after t_end seconds, no checks. */
static double settle_ke(const tb_params *p, double t_end) {
  tb_err err;
  tb_err_clear(&err);
  tb_sim *s = malloc(sizeof *s);
  double ke = -1;
  if (s && tb_sim_init(s, p, &err) == 0 && tb_sim_run(s, (long)ceil(t_end / s->dt), &err) == 0) {
    tb_bed_state b;
    tb_bedstate_measure(&s->g, &s->drum, &b);
    ke = (b.ke_trans + b.ke_rot) / (double)s->g.n /
         (s->model.mass[TB_LARGE] * p->gravity * 2 * s->model.radius[TB_LARGE]);
    tb_sim_free(s);
  }
  free(s);
  return ke;
}

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  tb_profile prof;
  tb_params_defaults(&prof);
  tb_params *p = &prof.p;
  p->drum_length = 0.03;
  p->scene_kind = TB_SCENE_MONO;
  p->mono_species = TB_LARGE;
  p->rotation_rate = 0;
  /* 1. Tangential viscosity low enough (gamma_t = 0.02 kg/s: gamma_t dt / m_t = 0.02 per pair) that
   * a grain stays inside the explicit bound of 2 with all its contacts together: nothing in the
   * model or the integrator may then keep the bed moving. The normal damping alone (e = 0.9, decay
   * rate zeta omega_0 = 42/s for large-large) takes an impact of ~0.1 m g d to 1e-9 in ~0.3 s. */
  p->gamma_t = 0.02;
  settle("gamma_t = 0.02 kg/s", p, 1.0, 1e-9);
  /* 2. The paper's friction (gamma_t = 6 kg/s, SPEC §2) with the stable treatments. A bed at rest
   * must come to rest here too: 1e-6 m g d per grain is an rms speed of ~1e-3 sqrt(2 g d) =
   * 0.4 mm/s, far above the floor of case 1. */
  p->gamma_t = 6.0;
  p->tangential = TB_TANG_IMPLICIT;
  settle("gamma_t = 6 kg/s (paper), implicit", p, 1.0, 1e-6);
  p->tangential = TB_TANG_LIMITED;
  settle("gamma_t = 6 kg/s (paper), limited", p, 1.0, 1e-6);
  /* 3. Regression (bug found in review): the implicit update sized for ONE contact
   * (contact.coordination = 1) keeps every pair below the explicit bound, but a grain with z
   * contacts sees about z times that damping on its spin and chatters: the bed never settles
   * (measured: 1.2e-5 m g d per grain after 1 s, 98 % of it rotation). The default coordination
   * of 6 bounds the sum for the contacts a grain has in a packing. */
  /* 4. The default, the paper's law as printed (explicit dashpot, gamma_t dt/m_t = 5.6 for
   * large-large): near sticking its force flips sign every step, bounded by mu F_n, so the bed never
   * comes to rest (measured: 2.4e-5 m g d per grain after 1 s, an rms speed of ~2 mm/s);
   * bounded is what is asserted: below 1e-3 m g d (11 mm/s), and the chatter is there (above 1e-6),
   * which is what docs/accuracy.md weighs against the creep of the stable treatments. */
  p->tangential = TB_TANG_EXPLICIT;
  const double ke_explicit = settle_ke(p, 1.0);
  printf("explicit (the default): KE per grain %.3g m g d after 1 s\n", ke_explicit);
  CHECK(ke_explicit > 1e-6 && ke_explicit < 1e-3,
        "explicit: KE per grain %.3g m g d after 1 s, expected the bounded chatter in (1e-6, 1e-3)",
        ke_explicit);
  p->tangential = TB_TANG_IMPLICIT;
  p->coordination = 1;
  const double ke_chatter = settle_ke(p, 1.0);
  CHECK(ke_chatter > 1e-7,
        "coordination = 1: expected the spin chatter (KE per grain > 1e-7 m g "
        "d), got %.3g: if this bed now settles, the treatment changed; update this test",
        ke_chatter);
  TEST_DONE();
}
