/* The axial mixing measurements (analysis/mixing.c) on beds where they are known:
 *  1. evenly mixed (every slice holds small and large grains in the bed's proportion): no band,
 *     Lacey's index s0^2 / (s0^2 - sR^2) exactly (the variance between bins is 0);
 *  2. segregated halves (small grains in x < 0, large in x > 0): Lacey 0, one band, the
 *     wavelength the drum's length;
 *  3. four small bands between large ones (slices by a square wave): 4 bands, wavelength L / 4,
 *     Lacey 0 (every bin pure); the same with the bins made twice as wide: still 4;
 *  4. a random mixture (each grain small with probability p, a fixed generator): Lacey within
 *     0.1 of 1, and under 0.1 spurious bands in the mean of 100 realisations (the 3-sigma rule;
 *     2 sigma gave 0.62);
 *  5. one species, or no grain: NaN;
 *  6. in the sampler (analysis/sample.c: the series the output writes): a bed built by hand with
 *     its small grains in x < 0 and its large ones in x > 0 reads mixing_axial 0 and bands 1. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "measure.h"
#include "tumble/analysis/mixing.h"
#include "tumble/analysis/sample.h"

enum { NS = 120 };

static unsigned long long rng = 2026122101ULL;
static double urand(void) {
  rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
  return ((rng >> 11) + 0.5) / 9007199254740992.0;
}

static void sampler_bed(void) {
  tb_profile prof;
  tb_params_defaults(&prof);
  prof.p.drum_length = 0.1; /* 20 slices */
  prof.p.scene_kind = TB_SCENE_MIXED;
  prof.p.band_bin = 2;
  prof.p.max_overlap = 0.9; /* the grains sit on a grid finer than the large ones: no run */
  const int present[TB_NSPECIES] = {1, 1};
  tb_err err;
  tb_err_clear(&err);
  tb_sim s;
  const size_t n = 400;
  if (tb_sim_init_custom(&s, &prof.p, n, present, &err)) {
    CHECK(0, "init: %s", err.msg);
    return;
  }
  /* a column of grains across the bed's bottom at each x, small where x < 0 */
  for (size_t i = 0; i < n; i++) {
    const double x = -0.0475 + 0.095 * (double)(i % 20) / 19.0;
    const double z = -0.09 + 0.012 * (double)(i / 20 % 5);
    const double y = -0.03 + 0.015 * (double)(i / 100);
    tb_sim_set_grain(&s, i, x < 0 ? TB_SMALL : TB_LARGE, x, y, z, 0, 0, 0);
  }
  tb_sampler a;
  tb_sample q;
  if (tb_sim_start(&s, &err) || measure_now(&s, &a, &q, &err)) {
    CHECK(0, "setup: %s", err.msg);
    tb_sim_free(&s);
    return;
  }
  printf("sampler: segregated halves: mixing_axial %.4g, bands %g, wavelength %g m\n",
         q.mixing_axial, q.bands, q.band_wavelength);
  CHECK(fabs(q.mixing_axial) < 1e-12, "sampler: mixing %g, want 0", q.mixing_axial);
  CHECK(q.bands == 1, "sampler: %g bands, want 1", q.bands);
  CHECK(fabs(q.band_wavelength - 0.1) < 1e-12, "sampler: wavelength %g m", q.band_wavelength);
  tb_sample_free(&q);
  tb_sampler_free(&a);
  tb_sim_free(&s);
}

int main(void) {
  int32_t sm[NS], lg[NS];
  tb_axial_mix m;
  const double L = 0.6;
  /* 1: 30 small and 60 large grains in every slice */
  for (int k = 0; k < NS; k++)
    sm[k] = 30, lg[k] = 60;
  tb_axial_mix_measure(sm, lg, NS, 4, L, &m);
  const double p = 1.0 / 3, s0 = p * (1 - p), sr = s0 / (4 * 90);
  printf("evenly mixed: Lacey %.6f (want %.6f), bands %g\n", m.lacey, s0 / (s0 - sr), m.bands);
  CHECK_REL(m.lacey, s0 / (s0 - sr), 1e-12, "evenly mixed: Lacey");
  CHECK(m.bands == 0 && isnan(m.wavelength), "evenly mixed: %g bands", m.bands);
  /* 2 */
  for (int k = 0; k < NS; k++)
    sm[k] = k < NS / 2 ? 90 : 0, lg[k] = k < NS / 2 ? 0 : 60;
  tb_axial_mix_measure(sm, lg, NS, 4, L, &m);
  printf("segregated halves: Lacey %.3g, bands %g, wavelength %g m\n", m.lacey, m.bands,
         m.wavelength);
  CHECK(fabs(m.lacey) < 1e-12, "halves: Lacey %g, want 0", m.lacey);
  CHECK(m.bands == 1 && fabs(m.wavelength - L) < 1e-12, "halves: %g bands, %g m", m.bands,
        m.wavelength);
  /* 3: bands of 16 slices, small in the odd ones (8 blocks of 15 slices: 4 small bands) */
  for (int k = 0; k < NS; k++) {
    const int small = (k / 15) % 2 == 1;
    sm[k] = small ? 90 : 0, lg[k] = small ? 0 : 60;
  }
  for (int bin = 1; bin <= 5; bin += 4) { /* 1 and 5 slices: bins inside the blocks */
    tb_axial_mix_measure(sm, lg, NS, bin, L, &m);
    printf("four bands, bins of %d: Lacey %.3g, bands %g, wavelength %g m\n", bin, m.lacey, m.bands,
           m.wavelength);
    CHECK(m.bands == 4 && fabs(m.wavelength - L / 4) < 1e-12, "four bands (bin %d): %g", bin,
          m.bands);
    CHECK(fabs(m.lacey) < 1e-12, "four bands (bin %d): Lacey %g, want 0", bin, m.lacey);
  }
  /* 4: random mixtures */
  double lsum = 0, bsum = 0;
  for (int r = 0; r < 100; r++) {
    for (int k = 0; k < NS; k++) {
      sm[k] = lg[k] = 0;
      for (int i = 0; i < 90; i++)
        (urand() < p ? sm : lg)[k]++;
    }
    tb_axial_mix_measure(sm, lg, NS, 4, L, &m);
    lsum += m.lacey, bsum += m.bands;
  }
  printf("random mixtures (100): mean Lacey %.4f, mean bands %.2f\n", lsum / 100, bsum / 100);
  CHECK(fabs(lsum / 100 - 1) < 0.1, "random: Lacey %g, want about 1", lsum / 100);
  CHECK(bsum / 100 < 0.1, "random: %g spurious bands on average", bsum / 100);
  /* 5 */
  for (int k = 0; k < NS; k++)
    sm[k] = 10, lg[k] = 0;
  tb_axial_mix_measure(sm, lg, NS, 4, L, &m);
  CHECK(isnan(m.lacey) && isnan(m.bands), "one species: %g %g", m.lacey, m.bands);
  memset(sm, 0, sizeof sm);
  tb_axial_mix_measure(sm, lg, NS, 4, L, &m);
  CHECK(isnan(m.lacey) && isnan(m.bands), "no grain: %g %g", m.lacey, m.bands);
  /* 6 */
  sampler_bed();
  TEST_DONE();
}
