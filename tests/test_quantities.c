/* The pooled quantities and their rules (analysis/quantities.c), on hand-made results:
 *  1. the table: names unique, every offset inside tb_record_result (and its standard error's);
 *  2. a result every rule passes (growth 5x, self-similar, steady, turning points, ...): no
 *     quantity is "not measurable"; each rule then broken alone names its quantity and only the
 *     quantities it governs: an exponent at its search's bound, a variance that grows 1.5x, a
 *     window past the onset of confinement, a window of 1.5 rotations for the widths, a collapse
 *     never self-similar, a run short of its steady state, no evidence for D(c), a file without
 *     <x - x0>, one turning point for the half-period, no axial mixing series (an older file);
 *  3. tb_quantity_value: the field itself, t_a_rotations in rotations, msd_end_over_inf a ratio;
 *  4. tb_record_same_scene: the same model, kind, species and lengths group; any one differing
 *     does not. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "tumble/analysis/quantities.h"

static int index_of(const char *name) {
  for (int q = 0; q < tb_nquantities; q++)
    if (strcmp(tb_quantities[q].name, name) == 0) return q;
  return -1;
}

static void good(tb_record *r, tb_record_result *o) {
  memset(r, 0, sizeof *r);
  memset(o, 0, sizeof *o);
  snprintf(r->kind, sizeof r->kind, "pulse");
  snprintf(r->model, sizeof r->model, "[drum]\nlength = 0.3\n");
  r->period = 2.0, r->length = 0.3, r->pulse_length = 0.05;
  static double mdx[4] = {0, 0, 0, 0};
  r->mdx = mdx;
  o->t_a = 4.0, o->t_b = 40.0; /* 18 rotations */
  o->var_growth = 5, o->collapse_growth = 5, o->t_s = 6.0, o->t0_rc = 0.1;
  o->t_conf = 100.0, o->plate_ratio_end = 0.05, o->end_over_relax = 5, o->dc_gain = 0.5;
  o->drift_nturn = 3;
  o->alpha = o->alpha_rc = o->alpha_rc_t0 = o->alpha_t0 = o->alpha_var = 0.5;
  o->alpha_v = o->alpha_v1 = o->alpha_v2 = o->alpha_cam = o->alpha_shadow = 0.5;
  o->beta_c = 1.0, o->drift_memory = 5, o->drift_rms = 1e-3;
  for (int k = 0; k < 3; k++)
    o->drift_acf[k] = 0.2;
}

/* the quantities that o makes not measurable, as a comma-separated list */
static void failing(const tb_record *r, const tb_record_result *o, char *out, size_t len) {
  out[0] = 0;
  for (int q = 0; q < tb_nquantities; q++) {
    char why[400];
    if (tb_quantity_not_measurable(r, o, q, why, sizeof why)) {
      const size_t n = strlen(out);
      snprintf(out + n, len - n, "%s%s", n ? "," : "", tb_quantities[q].name);
    }
  }
}

static void expect_only(const char *what, const tb_record *r, const tb_record_result *o,
                        const char *want) {
  char got[2000];
  failing(r, o, got, sizeof got);
  CHECK(strcmp(got, want) == 0, "%s: not measurable: {%s}, want {%s}", what, got, want);
}

int main(void) {
  /* 1 */
  for (int q = 0; q < tb_nquantities; q++) {
    CHECK(tb_quantities[q].off + sizeof(double) <= sizeof(tb_record_result),
          "%s: offset past the result", tb_quantities[q].name);
    CHECK(tb_quantities[q].se < 0 ||
              (size_t)tb_quantities[q].se + sizeof(double) <= sizeof(tb_record_result),
          "%s: its standard error's offset", tb_quantities[q].name);
    for (int p = 0; p < q; p++)
      CHECK(strcmp(tb_quantities[p].name, tb_quantities[q].name) != 0, "%s twice",
            tb_quantities[q].name);
  }
  CHECK(tb_nquantities > 40, "%d quantities", tb_nquantities);
  /* 2 */
  tb_record r;
  tb_record_result o;
  good(&r, &o);
  expect_only("a good result", &r, &o, "");
  good(&r, &o), o.alpha_rc_t0 = 0.05;
  expect_only("an exponent at the lower bound", &r, &o, "alpha_rc_t0");
  good(&r, &o), o.var_growth = 1.5;
  expect_only("a variance that grows 1.5x", &r, &o, "alpha_v,alpha_v1,alpha_v2,alpha_var");
  good(&r, &o), o.t_conf = 20.0, o.plate_ratio_end = 0.3;
  expect_only("a window past confinement", &r, &o,
              "beta_c,alpha_v,alpha_v1,alpha_v2,alpha_var");
  good(&r, &o), o.t_conf = NAN;
  expect_only("never confined", &r, &o, "t_conf_rotations");
  good(&r, &o), o.t_b = o.t_a + 3.0;
  expect_only("1.5 rotations", &r, &o, "fwhm_a,fwhm_b,kurtosis_a,kurtosis_b,kurtosis_b_constant_D");
  good(&r, &o), o.t_s = NAN;
  expect_only("never self-similar", &r, &o,
              "alpha_rc_t0,alpha_rc,alpha,alpha_t0,t0,alpha_camera,alpha_shadow");
  good(&r, &o), o.end_over_relax = 1.2;
  expect_only("short of the steady state", &r, &o, "msd_end_over_inf,end_drop");
  good(&r, &o), o.dc_gain = 0.004;
  expect_only("no evidence for D(c)", &r, &o, "Dc_m");
  good(&r, &o), o.drift_nturn = 1;
  expect_only("one turning point", &r, &o, "drift_half_period");
  good(&r, &o), o.mix_start = o.mix_end = o.bands_end = o.wavelength_end = NAN;
  expect_only("no axial mixing series", &r, &o,
              "mixing_start,mixing_end,bands_end,band_wavelength_end");
  good(&r, &o), o.flow_end = o.vsurf_end = NAN;
  expect_only("no flowing-layer series", &r, &o, "flow_thickness_end,surface_velocity_end");
  good(&r, &o), r.mdx = NULL;
  {
    char got[2000];
    failing(&r, &o, got, sizeof got);
    CHECK(strstr(got, "drift_b") && strstr(got, "drift_period") && !strstr(got, "alpha"),
          "no <x - x0>: {%s}", got);
  }
  /* the message says why */
  good(&r, &o), o.var_growth = 1.5;
  char why[400] = "";
  const char *msg = tb_quantity_not_measurable(&r, &o, index_of("alpha_v"), why, sizeof why);
  CHECK(msg && strstr(msg, "grows only 1.50x"), "alpha_v's reason: %s", msg ? msg : "(none)");
  /* 3 */
  good(&r, &o), o.msd_end = 3.0, o.msd_inf = 4.0;
  CHECK(tb_quantity_value(&r, &o, index_of("t_a_rotations")) == 2.0, "t_a in rotations");
  CHECK(tb_quantity_value(&r, &o, index_of("t_conf_rotations")) == 50.0, "t_conf in rotations");
  CHECK(tb_quantity_value(&r, &o, index_of("msd_end_over_inf")) == 0.75, "the MSD's ratio");
  o.D = 1.5e-5;
  CHECK(tb_quantity_value(&r, &o, index_of("D")) == 1.5e-5, "D itself");
  /* 4 */
  tb_record a, b;
  tb_record_result unused;
  good(&a, &unused), good(&b, &unused);
  CHECK(tb_record_same_scene(&a, &b), "two realisations of one scene");
  b.species = 1;
  CHECK(!tb_record_same_scene(&a, &b), "another tracked species");
  good(&b, &unused), b.length = 0.6;
  CHECK(!tb_record_same_scene(&a, &b), "another drum length");
  good(&b, &unused), snprintf(b.model, sizeof b.model, "[drum]\nlength = 0.6\n");
  CHECK(!tb_record_same_scene(&a, &b), "another model");
  good(&b, &unused), snprintf(b.kind, sizeof b.kind, "mono");
  CHECK(!tb_record_same_scene(&a, &b), "another kind");
  TEST_DONE();
}
