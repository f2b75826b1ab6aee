/* The end plates' options of issue 18 (drum.plate_mu, drum.plates), on one small grain pressed
 * into the plate at +L/2 (overlap 1e-4 m, at z = -5 cm, clear of the cylinder), forces evaluated
 * once at t = 0, for the paper's law and for Hertz-Mindlin (the general kernel):
 *   turning, mu 0.3: the plate drags the grain along its own velocity omega (0, -z, y) = (0, 5 cm
 *       omega, 0): F_t = min(mu F_n, g_t v_s) along +y for the paper's law (its value checked),
 *       and a torque;
 *   plate_mu = 0: no tangential force and no torque, exactly;
 *   fixed: the plate at rest, so a grain at rest feels only F_n, and a grain moving along +y is
 *       braked along -y (against its own velocity, not the turning plate's);
 *   the cylinder keeps contact.mu whatever the plates have. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "tumble/model/params.h"
#include "tumble/engine/sim.h"

typedef struct forces {
  double fn, ft[3], t[3];
} forces;

static forces one_grain(const char *law, const char *plates, double plate_mu, double vy,
                        double x_of_plate, double z) {
  tb_profile prof;
  tb_params_defaults(&prof);
  tb_err err;
  tb_err_clear(&err);
  if (law) {
    tb_params_set(&prof, "contact.normal=hertz", &err);
    tb_params_set(&prof, "contact.tangential=spring", &err);
  }
  char set[64];
  snprintf(set, sizeof set, "drum.plates=%s", plates);
  tb_params_set(&prof, set, &err);
  snprintf(set, sizeof set, "drum.plate_mu=%g", plate_mu);
  tb_params_set(&prof, set, &err);
  CHECK(err.count == 0, "profile: %s", err.msg);
  tb_sim *s = malloc(sizeof *s);
  const int present[TB_NSPECIES] = {1, 0};
  forces out = {0, {0, 0, 0}, {0, 0, 0}};
  if (tb_sim_init_custom(s, &prof.p, 1, present, &err)) {
    CHECK(0, "init: %s", err.msg);
    free(s);
    return out;
  }
  const double r = 0.5 * prof.p.d_small, hl = 0.5 * prof.p.drum_length;
  const double x = x_of_plate > 0 ? hl - r + x_of_plate : 0;
  tb_sim_set_grain(s, 0, TB_SMALL, x, 0, z, 0, vy, 0);
  if (tb_sim_start(s, &err)) CHECK(0, "start: %s", err.msg);
  const tb_grains *g = &s->g;
  out.fn = -tb_grains_force(g, 0)[TB_FX];
  out.ft[0] = 0, out.ft[1] = tb_grains_force(g, 0)[TB_FY], out.ft[2] = tb_grains_force(g, 0)[TB_FZ];
  out.t[0] = tb_grains_force(g, 0)[TB_TX], out.t[1] = tb_grains_force(g, 0)[TB_TY], out.t[2] = tb_grains_force(g, 0)[TB_TZ];
  tb_sim_free(s);
  free(s);
  return out;
}

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  tb_profile prof;
  tb_params_defaults(&prof);
  const double om = 2 * 3.14159265358979323846 * prof.p.rotation_rate, z = -0.05;
  const double delta = 1e-4;
  for (int law = 0; law < 2; law++) {
    const char *name = law ? "Hertz-Mindlin" : "paper's law";
    const char *L = law ? "hertz" : NULL;
    const forces turn = one_grain(L, "turning", -1, 0, delta, z);
    const forces slip = one_grain(L, "turning", 0, 0, delta, z);
    const forces fixed0 = one_grain(L, "fixed", -1, 0, delta, z);
    const forces fixedv = one_grain(L, "fixed", -1, 0.01, delta, z);
    printf("%s: turning F_n %.4g N, F_t (%.3g, %.3g) N, |torque/R| %.3g; frictionless F_t (%g, %g),"
           " torque (%g, %g, %g); fixed at rest F_t (%g, %g); fixed, v_y = 1 cm/s: F_ty %.3g\n",
           name, turn.fn, turn.ft[1], turn.ft[2], fabs(turn.t[2]), slip.ft[1], slip.ft[2],
           slip.t[0], slip.t[1], slip.t[2], fixed0.ft[1], fixed0.ft[2], fixedv.ft[1]);
    CHECK(turn.fn > 0, "%s: no normal force from the plate", name);
    CHECK(turn.ft[1] > 0 && fabs(turn.ft[2]) < 1e-12 * turn.fn,
          "%s: the turning plate should drag the grain along +y: F_t (%g, %g)", name, turn.ft[1],
          turn.ft[2]);
    CHECK(slip.ft[1] == 0 && slip.ft[2] == 0 && slip.t[0] == 0 && slip.t[1] == 0 && slip.t[2] == 0,
          "%s: a frictionless plate gave F_t (%g, %g), torque (%g, %g, %g)", name, slip.ft[1],
          slip.ft[2], slip.t[0], slip.t[1], slip.t[2]);
    CHECK(slip.fn == turn.fn, "%s: the normal force changed with the plate's friction (%g vs %g)",
          name, slip.fn, turn.fn);
    CHECK(fixed0.ft[1] == 0 && fixed0.ft[2] == 0,
          "%s: a plate at rest dragged a grain at rest: F_t (%g, %g)", name, fixed0.ft[1],
          fixed0.ft[2]);
    CHECK(fixedv.ft[1] < 0, "%s: a plate at rest should brake a grain moving along +y: F_ty %g",
          name, fixedv.ft[1]);
    if (!law) { /* the paper's law: F_t = min(mu F_n, gamma_t v_s), v_s = omega |z| */
      const double want = fmin(prof.p.mu * turn.fn, prof.p.gamma_t * om * fabs(z));
      CHECK_REL(turn.ft[1], want, 1e-12, "turning plate: F_t = min(mu F_n, gamma_t v_s)");
      CHECK_REL(fixedv.ft[1], -fmin(prof.p.mu * fixedv.fn, prof.p.gamma_t * 0.01), 1e-12,
                "fixed plate: F_t = -min(mu F_n, gamma_t v_y)");
    }
    /* the cylinder keeps contact.mu: a grain pressed into it at the bottom, plates frictionless */
    tb_profile p2;
    tb_params_defaults(&p2);
    tb_err err;
    tb_err_clear(&err);
    if (law) {
      tb_params_set(&p2, "contact.normal=hertz", &err);
      tb_params_set(&p2, "contact.tangential=spring", &err);
    }
    tb_params_set(&p2, "drum.plate_mu=0", &err);
    tb_sim *s = malloc(sizeof *s);
    const int present[TB_NSPECIES] = {1, 0};
    if (tb_sim_init_custom(s, &p2.p, 1, present, &err) == 0) {
      tb_sim_set_grain(s, 0, TB_SMALL, 0, 0, -p2.p.drum_radius + 0.5 * p2.p.d_small - delta, 0, 0,
                       0);
      tb_sim_start(s, &err);
      CHECK(tb_grains_force(&s->g, 0)[TB_FY] > 0,
            "%s: the cylinder (contact.mu) lost its friction with frictionless "
            "plates: F_y %g",
            name, tb_grains_force(&s->g, 0)[TB_FY]);
      tb_sim_free(s);
    }
    free(s);
  }
  TEST_DONE();
}
