/* The flowing layer (analysis/flow.c) on beds where it is known:
 *  1. a linear shear profile v_t = -u0 + (u0 / delta0) depth over a bed of grains spread evenly in
 *     depth: the thickness is delta0 exactly (the bins' means lie on the line), the surface
 *     velocity the top bin's mean of the line;
 *  2. solid-body rotation (v_t > 0 everywhere): thickness 0, surface velocity > 0;
 *     its velocity profile: the line at each bin's centre, NaN below the deepest grain;
 *  3. a bed flowing everywhere (v_t < 0): NaN; grains above the chord are not counted;
 *  4. in the sampler: a hand-built half-filled drum (surface through the axis, n = (0, -1))
 *     whose grains move with v_t(depth) of case 1 along t = (-n_z, n_y) = (1, 0), i.e. v_y: its
 *     series flow_thickness and surface_velocity read delta0 (less the chord's distance from
 *     the axis, about 0: depths count from the chord) and the top bin's mean. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "measure.h"
#include "tumble/analysis/flow.h"
#include "tumble/analysis/sample.h"

enum { N = 4000, NB = 200 };

static void sampler_bed(double u0, double delta0) {
  tb_profile prof;
  tb_params_defaults(&prof);
  prof.p.drum_length = 0.05;
  prof.p.scene_kind = TB_SCENE_MONO;
  prof.p.max_overlap = 0.9;
  const int present[TB_NSPECIES] = {1, 0};
  /* sites: the lower half of the cross-section on a lattice of h (as test_sample's), one slice */
  const double R = prof.p.drum_radius - 0.003, h = 0.004;
  size_t n = 0;
  static double yz[2 * 4000];
  for (int kz = 0; kz < 30; kz++) /* symmetric in y: the centre of mass straight below the axis */
    for (int ky = -30; ky < 30; ky++) {
      const double y = (ky + 0.5) * h, z = -(kz + 0.5) * h;
      if (y * y + z * z < R * R && n < 4000) yz[2 * n] = y, yz[2 * n + 1] = z, n++;
    }
  tb_err err;
  tb_err_clear(&err);
  tb_sim s;
  if (tb_sim_init_custom(&s, &prof.p, n, present, &err)) {
    CHECK(0, "init: %s", err.msg);
    return;
  }
  for (size_t i = 0; i < n; i++) {
    const double dep = -yz[2 * i + 1]; /* the surface z = 0, n = (0, -1): depth = -z */
    tb_sim_set_grain(&s, i, TB_SMALL, 0, yz[2 * i], yz[2 * i + 1], 0, -u0 + u0 / delta0 * dep, 0);
  }
  tb_sampler a;
  tb_sample q;
  if (tb_sim_start(&s, &err) || measure_now(&s, &a, &q, &err)) {
    CHECK(0, "setup: %s", err.msg);
    tb_sim_free(&s);
    return;
  }
  /* the top bin that holds grains (bins of d_S/2 from the chord): its sites' mean of the line */
  double sv = 0;
  int cnt = 0;
  for (int k = 0; k < 100 && cnt == 0; k++)
    for (size_t i = 0; i < n; i++) {
      const double dep = -yz[2 * i + 1] - q.surface_dist, b = 0.5 * prof.p.d_small;
      if (dep >= k * b && dep < (k + 1) * b) sv += -u0 + u0 / delta0 * -yz[2 * i + 1], cnt++;
    }
  printf("sampler: half-filled drum, surface at %.2e m from the axis: flow_thickness %.6f m "
         "(want %.6f), surface_velocity %.6f m/s (want %.6f)\n",
         q.surface_dist, q.flow_thickness, delta0 - q.surface_dist, q.surface_velocity,
         cnt ? sv / cnt : NAN);
  /* the chord from the centre of mass sits at surface_dist (about 0, the lattice's resolution):
   * depths are measured from it */
  CHECK(fabs(q.flow_thickness - (delta0 - q.surface_dist)) < 1e-9, "sampler: thickness %.9f",
        q.flow_thickness);
  CHECK(cnt > 0 && fabs(q.surface_velocity - sv / cnt) < 1e-12, "sampler: surface velocity %.9f",
        q.surface_velocity);
  /* the profile: its first bin with grains is the surface velocity, and it rises with depth
   * (the lattice of 4 mm leaves some bins of 2.5 mm empty: NaN) */
  int first = -1, rising = 1, filled = 0;
  double last = -INFINITY;
  for (int k = 0; k < TB_FLOW_PROFILE_BINS; k++) {
    if (isnan(q.flow_profile[k])) continue;
    if (first < 0) first = k;
    rising &= q.flow_profile[k] > last, last = q.flow_profile[k], filled++;
  }
  CHECK(first >= 0 && q.flow_profile[first] == q.surface_velocity && rising && filled > 10,
        "sampler: the profile (first bin %d of %d filled, rising %d) against the surface %g",
        first, filled, rising, q.surface_velocity);
  tb_sample_free(&q);
  tb_sampler_free(&a);
  tb_sim_free(&s);
}

int main(void) {
  static double dep[N], vt[N], scratch[3 * NB];
  const double bin = 0.0025, u0 = 0.2, delta0 = 0.0123;
  /* 1: depths evenly spread over [0, 0.05), 40 grains per bin */
  for (int i = 0; i < N; i++)
    dep[i] = 0.05 * (i + 0.5) / N, vt[i] = -u0 + u0 / delta0 * dep[i];
  tb_flow_layer f;
  tb_flow_layer_measure(N, dep, vt, bin, 0.1, scratch, NB, &f);
  double top = 0;
  int nt = 0;
  for (int i = 0; i < N; i++)
    if (dep[i] < bin) top += vt[i], nt++;
  printf("linear shear: thickness %.6f m (want %.6f), surface velocity %.6f m/s (want %.6f)\n",
         f.thickness, delta0, f.surface_velocity, top / nt);
  CHECK(fabs(f.thickness - delta0) < 1e-12, "shear: thickness %.12f", f.thickness);
  CHECK(fabs(f.surface_velocity - top / nt) < 1e-12, "shear: surface velocity");
  /* 1b: the velocity profile: each bin's mean of the line, i.e. the line at the bin's centre
   * (the depths spread evenly), bins 0 .. 19 holding grains (depths to 0.05 m), 20 .. 23 empty */
  int prof_ok = 1;
  for (int k = 0; k < TB_FLOW_PROFILE_BINS; k++) {
    const double want = k < 20 ? -u0 + u0 / delta0 * (k + 0.5) * bin : NAN;
    prof_ok &= k < 20 ? fabs(f.profile[k] - want) < 1e-12 : isnan(f.profile[k]);
  }
  printf("linear shear: profile %.6f %.6f ... %.6f m/s (the line at bins 0, 1, 19), bins 20-23 %g\n",
         f.profile[0], f.profile[1], f.profile[19], f.profile[20]);
  CHECK(prof_ok, "shear: the velocity profile is not the line at the bins' centres");
  /* 2 */
  for (int i = 0; i < N; i++)
    vt[i] = 3.14 * (0.05 + dep[i]);
  tb_flow_layer_measure(N, dep, vt, bin, 0.1, scratch, NB, &f);
  CHECK(f.thickness == 0 && f.surface_velocity > 0, "solid body: %g m, %g m/s", f.thickness,
        f.surface_velocity);
  /* 3 */
  for (int i = 0; i < N; i++)
    vt[i] = -1;
  dep[0] = -0.01, vt[0] = 5; /* a grain above the chord: not counted */
  tb_flow_layer_measure(N, dep, vt, bin, 0.1, scratch, NB, &f);
  CHECK(isnan(f.thickness) && f.surface_velocity == -1, "all flowing: %g m, %g m/s", f.thickness,
        f.surface_velocity);
  /* 4 */
  sampler_bed(u0, 0.02);
  TEST_DONE();
}
