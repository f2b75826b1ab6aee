/* The derived table of `tumble check` (run/derived.c) against hand values, from the printed text:
 *  1. the pulse-L60 defaults' small-small row: Reff = d_S / 4, m_eff = m_S / 2, k = k0 Reff / R0
 *     (the corrected stiffness), the contact time pi / sqrt(k / m_eff - (gamma_n / 2 m_eff)^2) of
 *     the linear spring-dashpot, steps per contact = t_c / dt = time.steps_per_contact for the
 *     shortest contact, the wall row's Reff = the grain's radius, m_eff its mass;
 *  2. the warnings: a drum turning past Froude 1 warns that the bed will centrifuge and that
 *     impacts at the wall's speed overlap by v sqrt(m_eff / k) / d (14.9 % at 3 rev/s), too few
 *     steps per contact warn, the defaults warn only of the explicit tangential dashpot;
 *  3. tb_derived_check_dt refuses fewer steps per contact than time.min_steps_per_contact. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "tumble/run/derived.h"
#include "tumble/sys/consts.h"

static char *table(const tb_params *p, const tb_contact_model *m, int *warnings) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  const size_t count[TB_NSPECIES] = {100, 10};
  *warnings = tb_derived_print(p, m, count, f);
  fclose(f);
  return buf;
}

/* the numbers of the row named NAME: Reff(mm) m_eff k gamma_n e_eff t_c steps/tc */
static int row(const char *text, const char *name, double v[7]) {
  char key[40];
  snprintf(key, sizeof key, "\n  %s ", name);
  const char *at = strstr(text, key);
  if (!at) return -1;
  return sscanf(at + strlen(key), "%lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3], &v[4],
                &v[5], &v[6]) == 7 ? 0 : -1;
}

int main(void) {
  tb_profile prof;
  tb_params_defaults(&prof);
  tb_params *p = &prof.p;
  const int present[TB_NSPECIES] = {1, 1};
  tb_contact_model m;
  tb_contact_model_init(&m, p, present);
  int w = 0;
  char *t = table(p, &m, &w);
  double v[7];
  CHECK(row(t, "small-small", v) == 0, "no small-small row in:\n%s", t);
  const double mS = p->density * TB_PI / 6 * pow(p->d_small, 3);
  const double reff = p->d_small / 4, meff = mS / 2, k = p->k0 * reff / p->r0;
  CHECK_REL(v[0], reff * 1e3, 1e-3, "small-small Reff (mm)");
  CHECK_REL(v[1], meff, 1e-3, "small-small m_eff");
  CHECK_REL(v[2], k, 1e-3, "small-small k = k0 Reff / R0");
  const double tc = TB_PI / sqrt(v[2] / v[1] - pow(v[3] / (2 * v[1]), 2));
  CHECK_REL(v[5], tc, 2e-3, "small-small contact time of the spring-dashpot");
  CHECK_REL(v[6], p->steps_per_contact, 2e-3, "steps per shortest contact");
  CHECK_REL(v[5] / m.dt, v[6], 2e-3, "steps per contact = t_c / dt");
  CHECK(row(t, "small-wall", v) == 0, "no small-wall row");
  CHECK_REL(v[0], p->d_small / 2 * 1e3, 1e-3, "small-wall Reff: the grain's radius");
  CHECK_REL(v[1], mS, 1e-3, "small-wall m_eff: the grain's mass");
  const int w0 = w;
  CHECK(w0 == 1 && strstr(t, "tangential dashpot is too stiff"),
        "the defaults: %d warnings, want only the explicit dashpot's", w0);
  printf("small-small: Reff %.4g mm, k %.4g N/m, t_c %.4g s (hand: %.4g), %d warning(s)\n",
         reff * 1e3, k, tc, tc, w0);
  {
    const char *fr = strstr(t, "Froude number omega^2 R / g = ");
    double v_fr = NAN;
    if (fr) sscanf(fr + strlen("Froude number omega^2 R / g = "), "%lf", &v_fr);
    const double om = 2 * TB_PI * p->rotation_rate;
    CHECK_REL(v_fr, om * om * p->drum_radius / p->gravity, 5e-3,
              "the regime line's Froude number (3 digits)");
  }
  free(t);
  /* a drum past Froude 1 */
  p->rotation_rate = 3.0; /* omega^2 R / g = (6 pi)^2 0.1 / 9.81 = 3.6 */
  t = table(p, &m, &w);
  CHECK(w > w0 && strstr(t, "Froude number 3.62 > 1") && strstr(t, "centrifuge"),
        "Froude > 1: %d warnings, none of them the centrifuge's (Froude 3.62):\n%s", w, t);
  { /* and the wall speed's impacts: overlap v sqrt(m_eff / k) / d = 14.9 % for small-small */
    const double vw = 2 * TB_PI * 3.0 * p->drum_radius;
    const double ov = vw * sqrt(meff / k) / p->d_small;
    char want[160];
    snprintf(want, sizeof want, "small-small impacts at the wall speed %.2g m/s would overlap by "
             "about %.1f%%", vw, 100 * ov);
    CHECK(strstr(t, want) != NULL, "no '%s' in the warnings", want);
  }
  free(t);
  p->rotation_rate = 0.5;
  /* too few steps per contact */
  p->steps_per_contact = 5;
  tb_contact_model_init(&m, p, present);
  t = table(p, &m, &w);
  CHECK(strstr(t, "WARNING: only") != NULL && w > w0, "5 steps per contact: no warning (%d)", w);
  free(t);
  tb_err err;
  tb_err_clear(&err);
  const int rc = tb_derived_check_dt(p, &m, &err);
  CHECK(rc != 0 && err.code == TB_EXIT_INPUT, "5 steps per contact not refused (rc %d: %s)", rc,
        err.msg);
  p->steps_per_contact = 30;
  tb_contact_model_init(&m, p, present);
  tb_err_clear(&err);
  CHECK(tb_derived_check_dt(p, &m, &err) == 0, "30 steps per contact refused: %s", err.msg);
  TEST_DONE();
}
