/* The in-situ measurements (analysis/sample.c) on beds built by hand, where each is known:
 *  1. a half-filled drum (grains on a fine lattice over the lower half of every cross-section,
 *     two grains, one of each species, at every site): the free surface through the axis
 *     (surface_dist 0, fill_area 1/2, within the lattice's resolution), the grain volume against
 *     the drum's exactly, the species' depths equal (segregation 1 to rounding), the counts per
 *     slice the test's own binning;
 *  2. the same sites with the small grains on the deeper half and the large ones above (a
 *     segregated core): segregation = the small grains' mean depth over all grains', computed here
 *     from the sites against the surface z = 0, and > 1; the opposite bed gives < 1 (one mass
 *     per site: the surface from the centre of mass assumes a uniform bulk density, see build);
 *     2b. the small grains on the sites nearer the bed's centre than the median (a core with large
 *     grains at the surface and the wall): the core index (small / large mean distance from the
 *     centre of mass) from the sites and below 0.6, where the depth index stays near 1;
 *  3. the bed tilted by 30 degrees about the axis: the dynamic angle reads 30;
 *  4. tracked grains (a pulse scene's small grains) moved by known amounts: <x - x0> and
 *     <(x - x0)^2> exactly; known velocities: the kinetic energy exactly; one grain put outside
 *     the drum: inside = n - 1. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "tumble/analysis/sample.h"
#include "tumble/sys/consts.h"

typedef struct bed {
  tb_sim s;
  tb_sampler a;
  tb_sample q;
  tb_snapshot snap;
  size_t n;
} bed;

/* sites: the lower half of the cross-section on a square lattice of spacing h, at each slice's
 * centre along x; two grains per site (small then large) when both, else one by the rule */
enum { BOTH, SMALL_DEEP, SMALL_HIGH, SMALL_CORE };

static size_t sites(const tb_params *p, double h, double *yz) {
  const double R = p->drum_radius - 1e-9;
  size_t m = 0;
  for (double z = -R + 0.5 * h; z < 0; z += h)
    for (double y = -R + 0.5 * h; y < R; y += h)
      if (y * y + z * z < R * R) {
        if (yz) yz[2 * m] = y, yz[2 * m + 1] = z;
        m++;
      }
  return m;
}

static int cmp_double(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static int build(bed *B, const tb_params *p, int rule, double tilt_deg) {
  memset(B, 0, sizeof *B);
  const double h = p->drum_radius / 30;
  const size_t m = sites(p, h, NULL);
  double *yz = malloc(2 * m * sizeof *yz);
  sites(p, h, yz);
  /* the sites' centre (y, z) and their median distance from it: SMALL_CORE's split */
  double cy = 0, cz = 0, rmed = 0;
  for (size_t k = 0; k < m; k++) cy += yz[2 * k], cz += yz[2 * k + 1];
  cy /= (double)m, cz /= (double)m;
  {
    double *rr = malloc(m * sizeof *rr);
    for (size_t k = 0; k < m; k++) rr[k] = hypot(yz[2 * k] - cy, yz[2 * k + 1] - cz);
    qsort(rr, m, sizeof *rr, cmp_double);
    rmed = rr[m / 2];
    free(rr);
  }
  /* the median depth (-z) splits the sites in two for the segregated beds */
  double zmed = 0;
  {
    double *zz = malloc(m * sizeof *zz);
    for (size_t k = 0; k < m; k++) zz[k] = yz[2 * k + 1];
    for (size_t i = 1; i < m; i++) /* insertion sort: m is a few thousand */
      for (size_t j = i; j > 0 && zz[j - 1] > zz[j]; j--) {
        const double t = zz[j]; zz[j] = zz[j - 1], zz[j - 1] = t;
      }
    zmed = zz[m / 2];
    free(zz);
  }
  const int nsl = (int)ceil(p->drum_length / p->d_small - 1e-9);
  const size_t per = rule == BOTH ? 2 : 1, n = per * m * (size_t)nsl;
  const int present[TB_NSPECIES] = {1, 1};
  tb_err err;
  tb_err_clear(&err);
  if (tb_sim_init_custom(&B->s, p, n, present, &err)) return fprintf(stderr, "%s\n", err.msg), -1;
  const double c = cos(tilt_deg * TB_PI / 180), sn = sin(tilt_deg * TB_PI / 180);
  size_t i = 0;
  for (int k = 0; k < nsl; k++) {
    const double x = -0.5 * p->drum_length + (k + 0.5) * p->d_small;
    for (size_t j = 0; j < m; j++) {
      const double y0 = yz[2 * j], z0 = yz[2 * j + 1];
      /* the bed carried up on the +y side by tilt: rotate (y, z) about x */
      const double y = c * y0 - sn * z0, z = sn * y0 + c * z0;
      if (rule == BOTH) {
        tb_sim_set_grain(&B->s, i++, TB_SMALL, x, y, z, 0, 0, 0);
        tb_sim_set_grain(&B->s, i++, TB_LARGE, x, y, z, 0, 0, 0);
      } else if (rule == SMALL_CORE) {
        const int in = hypot(y0 - cy, z0 - cz) < rmed;
        tb_sim_set_grain(&B->s, i++, in ? TB_SMALL : TB_LARGE, x, y, z, 0, 0, 0);
      } else {
        const int deep = z0 < zmed;
        const int sp = (rule == SMALL_DEEP) == deep ? TB_SMALL : TB_LARGE;
        tb_sim_set_grain(&B->s, i++, sp, x, y, z, 0, 0, 0);
      }
    }
  }
  free(yz);
  B->n = n;
  /* one mass per site: the free surface comes from the bed's centre of mass, which stands for
   * the bed's shape where the bulk density is uniform (a packed bed: fewer large grains per
   * volume); on a lattice of one grain per site the large grains, 8 times heavier, would move
   * it, so every grain here weighs the same (the species keep their radii) */
  for (size_t q = 0; q < n; q++) B->s.g.inv_mass[q] = 1.0 / B->s.model.mass[TB_SMALL];
  if (tb_sampler_init(&B->a, &B->s, &err) || tb_sample_alloc(&B->a, &B->q, &err))
    return fprintf(stderr, "%s\n", err.msg), -1;
  tb_grains *g = &B->s.g;
  B->snap = (tb_snapshot){.n = n, .what = TB_SNAP_SAMPLE, .step = 100, .time = 0.5,
                          .id = g->id, .x = g->x, .y = g->y, .z = g->z, .vx = g->vx, .vy = g->vy,
                          .vz = g->vz, .wx = g->wx, .wy = g->wy, .wz = g->wz};
  return 0;
}

static void measure(bed *B) {
  tb_sampler_load(&B->a, &B->snap);
  tb_sampler_measure(&B->a, &B->snap, &B->q);
}

static void drop(bed *B) {
  tb_sample_free(&B->q);
  tb_sampler_free(&B->a);
  tb_sim_free(&B->s);
}

int main(void) {
  tb_profile prof;
  tb_params_defaults(&prof);
  tb_params *p = &prof.p;
  p->drum_length = 8 * p->d_small; /* 8 slices */
  static bed B;
  const double R = p->drum_radius, L = p->drum_length;
  /* 1. half filled, both species at every site */
  if (build(&B, p, BOTH, 0)) return 1;
  measure(&B);
  const double res = R / 30; /* the lattice spacing */
  CHECK(fabs(B.q.surface_dist) < 0.5 * res, "surface %.3g m from the axis, want 0 (lattice %.3g m)",
        B.q.surface_dist, res);
  CHECK(fabs(B.q.fill_area - 0.5) < 0.02, "fill_area %.4f, want 0.5", B.q.fill_area);
  double vol = 0;
  for (size_t i = 0; i < B.n; i++) vol += 4.0 / 3.0 * TB_PI * pow(B.s.g.rad[i], 3);
  CHECK_REL(B.q.volume_fraction, vol / (TB_PI * R * R * L), 1e-12, "volume fraction");
  CHECK(fabs(B.q.segregation - 1) < 1e-12, "both species at the same sites: segregation %.15g",
        B.q.segregation);
  CHECK(fabs(B.q.segregation_core - 1) < 1e-12, "both species at the same sites: the core index "
        "%.15g", B.q.segregation_core);
  CHECK(fabs(B.q.depth[TB_SMALL] - B.q.depth[TB_LARGE]) < 1e-15,
        "equal depths: %.17g and %.17g", B.q.depth[TB_SMALL], B.q.depth[TB_LARGE]);
  CHECK(fabs(B.q.angle_deg) < 1e-3, "a level bed's angle %.3g degrees", B.q.angle_deg);
  const size_t m = B.n / 2 / (size_t)B.a.nslices;
  int counts_ok = B.a.nslices == 8;
  for (int k = 0; k < B.a.nslices; k++)
    counts_ok &= B.q.count[TB_SMALL][k] == (int32_t)m && B.q.count[TB_LARGE][k] == (int32_t)m;
  CHECK(counts_ok, "counts per slice: want %zu of each species in each of 8 slices", m);
  CHECK(B.q.inside == (long)B.n, "inside %ld of %zu", B.q.inside, B.n);
  printf("half-filled bed of %zu grains: surface %.2g m from the axis, fill_area %.4f, segregation "
         "%.15g\n", B.n, B.q.surface_dist, B.q.fill_area, B.q.segregation);
  /* 4. on the same bed: tracked grains moved, velocities set, one grain outside */
  {
    tb_grains *g = &B.s.g;
    double want_dx = 0, want_dx2 = 0, ke = 0;
    long nt = 0;
    for (size_t i = 0; i < B.n; i++) {
      const double d = (g->species[i] == TB_SMALL) ? ((i % 4 == 0) ? 3e-4 : -1e-4) : 5e-4;
      g->x[i] += d;
      if (g->species[i] == TB_SMALL) want_dx += d, want_dx2 += d * d, nt++;
      g->vx[i] = 0.01 * (double)(i % 7), g->vz[i] = -0.02;
      ke += 0.5 / g->inv_mass[i] * (g->vx[i] * g->vx[i] + g->vz[i] * g->vz[i]);
    }
    g->y[5] = 2 * R;
    measure(&B);
    CHECK(B.q.tracked[TB_SMALL] == nt && B.q.tracked[TB_LARGE] == 0, "tracked %ld, %ld",
          B.q.tracked[TB_SMALL], B.q.tracked[TB_LARGE]);
    CHECK_REL(B.q.mean_dx[TB_SMALL], want_dx / (double)nt, 1e-9, "<x - x0>");
    CHECK_REL(B.q.msd[TB_SMALL], want_dx2 / (double)nt, 1e-9, "<(x - x0)^2>");
    CHECK_REL(B.q.ke_trans, ke, 1e-12, "kinetic energy");
    CHECK(B.q.inside == (long)B.n - 1, "one grain outside: inside %ld of %zu", B.q.inside, B.n);
  }
  drop(&B);
  /* 2. segregated: the small grains on the deeper half, then on the upper half */
  double seg[2];
  for (int r = 0; r < 2; r++) {
    if (build(&B, p, r == 0 ? SMALL_DEEP : SMALL_HIGH, 0)) return 1;
    measure(&B);
    double ds = 0, da = 0;
    long ns = 0;
    for (size_t i = 0; i < B.n; i++) {
      const double dep = -B.s.g.z[i]; /* below the surface z = 0 */
      da += dep;
      if (B.s.g.species[i] == TB_SMALL) ds += dep, ns++;
    }
    const double want = (ds / (double)ns) / (da / (double)B.n);
    seg[r] = B.q.segregation;
    CHECK(fabs(B.q.segregation - want) < 0.03 * want,
          "%s: segregation %.4f, from the sites against z = 0: %.4f",
          r == 0 ? "small grains deep" : "small grains high", B.q.segregation, want);
    printf("%s: segregation %.4f (from the sites: %.4f)\n",
           r == 0 ? "small grains on the deeper half" : "small grains on the upper half",
           B.q.segregation, want);
    drop(&B);
  }
  CHECK(seg[0] > 1.2 && seg[1] < 0.8, "a core of small grains reads > 1 (%.3f), the opposite < 1 "
        "(%.3f)", seg[0], seg[1]);
  /* 2b. a core: the small grains on the sites nearer the bed's centre than the median, the large
   * ones outside (at the surface and at the wall alike): the core index from the sites, < 1,
   * where the depth index stays near 1 */
  if (build(&B, p, SMALL_CORE, 0)) return 1;
  measure(&B);
  {
    double rs = 0, rl = 0;
    long ns = 0, nl = 0;
    const double cy = B.q.com[1], cz = B.q.com[2];
    for (size_t i = 0; i < B.n; i++) {
      const double r = hypot(B.s.g.y[i] - cy, B.s.g.z[i] - cz);
      if (B.s.g.species[i] == TB_SMALL) rs += r, ns++; else rl += r, nl++;
    }
    const double want = (rs / (double)ns) / (rl / (double)nl);
    printf("a core of small grains: core index %.4f (from the sites: %.4f), depth index %.4f\n",
           B.q.segregation_core, want, B.q.segregation);
    CHECK_REL(B.q.segregation_core, want, 1e-12, "core index");
    CHECK(B.q.segregation_core < 0.6 && fabs(B.q.segregation - 1) < 0.15,
          "a core: core index %.3f (want < 0.6), depth index %.3f (want near 1)",
          B.q.segregation_core, B.q.segregation);
  }
  drop(&B);
  /* 3. tilted by 30 degrees */
  if (build(&B, p, BOTH, 30)) return 1;
  measure(&B);
  CHECK(fabs(B.q.angle_deg - 30) < 0.5, "tilted bed: angle %.3f degrees, want 30", B.q.angle_deg);
  CHECK(fabs(B.q.fill_area - 0.5) < 0.02, "tilted bed: fill_area %.4f", B.q.fill_area);
  printf("tilted by 30 degrees: angle %.3f, fill_area %.4f\n", B.q.angle_deg, B.q.fill_area);
  drop(&B);
  TEST_DONE();
}
