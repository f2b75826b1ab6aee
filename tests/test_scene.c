/* Scene builder against SPEC §1: exact grain counts of the paper's scenes (pulse L = 60, 150, 420
 * d_S; self-diffusion drums of small or large grains, L = 60 d_S), and for the built L = 60 d_S
 * pulse: no initial overlap (all pairs, brute force), every grain inside the drum, a pulse
 * symmetric about x = 0, ids in creation order, and dt = shortest contact time / 30 = 4.15e-5 s.
 * Realisations (scene.seed >= 1) of pulse-L60 and pulse-L420: the same grid (every grain at the
 * same site, so the same counts per species and per side, the same pulse bounds, the mirror image
 * of every grain present), another microstate (velocities drawn from the seed: rms
 * scene.agitation, different for every seed, none at seed 0); scene.jitter is another scene. */
#include <math.h>
#include <stdint.h>
#include <string.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "tumble/contact/laws.h"
#include "tumble/engine/grains.h"
#include "tumble/model/params.h"
#include "tumble/engine/scene.h"
#include "tumble/engine/sim.h"

/* Count a scene set up in code (no profile file). */
static void count_scene(const tb_params *p, size_t count[TB_NSPECIES]) {
  tb_err err;
  tb_err_clear(&err);
  count[0] = count[1] = 0;
  int rc = tb_scene_count(p, count, &err);
  CHECK(rc == 0, "tb_scene_count failed: %s", err.msg);
}

static tb_params paper_defaults(void) {
  tb_profile prof;
  tb_params_defaults(&prof);
  return prof.p; /* d_S 5 mm, d_L 10 mm, R 0.1 m, fill 0.08 m, pulse 25 d_S, 10 300 small */
}

/* |got - spec| <= 1 % of spec, and got == this builder's exact count */
static void check_count(const char *what, size_t got, size_t exact, double spec) {
  CHECK(got == exact, "%s: %zu grains, this builder gives %zu", what, got, exact);
  CHECK(fabs((double)got - spec) <= 0.01 * spec, "%s: %zu grains, SPEC says ~%.0f (+-1 %%)", what,
        got, spec);
  printf("%-28s %6zu grains (SPEC ~%.0f)\n", what, got, spec);
}

static void test_counts(void) {
  size_t c[TB_NSPECIES];
  tb_params p = paper_defaults();
  p.scene_kind = TB_SCENE_PULSE;

  p.drum_length = 0.3; /* 60 d_S */
  count_scene(&p, c);
  check_count("pulse L = 60 d_S", c[0] + c[1], 11932, 11900);
  CHECK(c[TB_SMALL] == 10300, "pulse L = 60 d_S: %zu small grains, want 10300", c[TB_SMALL]);
  CHECK(c[TB_LARGE] == 1632, "pulse L = 60 d_S: %zu large grains, want 1632 (16 layers of 102)",
        c[TB_LARGE]);

  p.drum_length = 0.75; /* 150 d_S */
  count_scene(&p, c);
  check_count("pulse L = 150 d_S", c[0] + c[1], 16624, 16600);
  CHECK(c[TB_SMALL] == 10300, "pulse L = 150 d_S: %zu small grains", c[TB_SMALL]);

  p.drum_length = 2.1; /* 420 d_S */
  count_scene(&p, c);
  check_count("pulse L = 420 d_S", c[0] + c[1], 30292, 30300);
  CHECK(c[TB_SMALL] == 10300, "pulse L = 420 d_S: %zu small grains", c[TB_SMALL]);

  p = paper_defaults();
  p.drum_length = 0.3;
  p.scene_kind = TB_SCENE_MONO;
  p.mono_species = TB_SMALL;
  count_scene(&p, c);
  check_count("mono small L = 60 d_S", c[0] + c[1], 26400, 26400);
  CHECK(c[TB_LARGE] == 0, "mono small: %zu large grains", c[TB_LARGE]);
  p.mono_species = TB_LARGE;
  count_scene(&p, c);
  check_count("mono large L = 60 d_S", c[0] + c[1], 3060, 3060);
  CHECK(c[TB_SMALL] == 0, "mono large: %zu small grains", c[TB_SMALL]);
}

static void test_built_pulse(void) {
  tb_params p = paper_defaults();
  p.drum_length = 0.3;
  p.scene_kind = TB_SCENE_PULSE;
  tb_err err;
  tb_err_clear(&err);
  size_t c[TB_NSPECIES];
  count_scene(&p, c);
  const size_t n = c[0] + c[1];
  const int present[TB_NSPECIES] = {1, 1};
  tb_contact_model m;
  tb_contact_model_init(&m, &p, present);
  tb_grains g;
  if (tb_grains_alloc(&g, n, &err) || tb_scene_build(&p, &m, &g, &err)) {
    CHECK(0, "building the L = 60 d_S pulse failed: %s", err.msg);
    return;
  }
  CHECK(g.n == n, "built %zu grains, counted %zu", g.n, n);

  /* dt = shortest contact time / 30 (small-small and small-wall, 1.246e-3 s) */
  CHECK_REL(m.dt, 4.15e-5, 0.005, "dt of the pulse scene (s)");

  /* ids in creation order, initial position = position, radius from the species */
  size_t bad_id = 0, bad_x0 = 0, bad_rad = 0;
  for (size_t i = 0; i < n; i++) {
    bad_id += g.id[i] != (uint32_t)i;
    bad_x0 += g.x0[i] != g.x[i] || g.y0[i] != g.y[i] || g.z0[i] != g.z[i];
    bad_rad += g.rad[i] != m.radius[g.species[i]];
  }
  CHECK(bad_id == 0, "%zu grains with id != creation index", bad_id);
  CHECK(bad_x0 == 0, "%zu grains with x0 != x", bad_x0);
  CHECK(bad_rad == 0, "%zu grains with a radius not of their species", bad_rad);

  /* every grain fully inside the drum (touching a wall at most) */
  const double R = p.drum_radius, hl = 0.5 * p.drum_length, tol = 1e-12;
  size_t outside = 0;
  for (size_t i = 0; i < n; i++) {
    const double r = g.rad[i], rho = sqrt(g.y[i] * g.y[i] + g.z[i] * g.z[i]);
    if (rho + r > R + tol || fabs(g.x[i]) + r > hl + tol) {
      if (outside < 5)
        fprintf(stderr, "grain %zu at (%g, %g, %g) r = %g sticks out of the drum\n", i, g.x[i],
                g.y[i], g.z[i], r);
      outside++;
    }
  }
  CHECK(outside == 0, "%zu grains not inside the drum", outside);

  /* no two grains overlap: all n(n-1)/2 pairs (grid neighbours touch: distance = R_i + R_j up to
   * rounding, so allow 1e-9 of a small diameter) */
  size_t overlaps = 0;
  double worst = 0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++) {
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], dz = g.z[i] - g.z[j];
      const double rs = g.rad[i] + g.rad[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 < rs * rs) {
        const double ov = rs - sqrt(d2);
        if (ov > worst) worst = ov;
        if (ov > 1e-9 * p.d_small) overlaps++;
      }
    }
  CHECK(overlaps == 0, "%zu overlapping pairs initially (largest overlap %g m)", overlaps, worst);
  printf("L60 pulse: largest initial overlap %.3g m (rounding), %zu grains outside\n", worst,
         outside);

  /* small grains in the slab |x| < l/2 and large grains outside it; the pulse symmetric about x = 0
   */
  double sx[TB_NSPECIES] = {0, 0}, sy = 0;
  size_t ns[TB_NSPECIES] = {0, 0}, misplaced = 0;
  const double hp = 0.5 * p.pulse_length;
  for (size_t i = 0; i < n; i++) {
    const int s = g.species[i];
    sx[s] += g.x[i], ns[s]++;
    if (s == TB_SMALL) sy += g.y[i];
    const double ax = fabs(g.x[i]);
    if (s == TB_SMALL ? ax + g.rad[i] > hp + tol : ax - g.rad[i] < hp - tol) misplaced++;
  }
  CHECK(misplaced == 0, "%zu grains on the wrong side of the pulse boundary |x| = %g m", misplaced,
        hp);
  CHECK(ns[TB_SMALL] == 10300 && ns[TB_LARGE] == 1632, "species counts %zu small, %zu large",
        ns[TB_SMALL], ns[TB_LARGE]);
  const double mx_small = sx[TB_SMALL] / (double)ns[TB_SMALL];
  const double mx_large = sx[TB_LARGE] / (double)ns[TB_LARGE];
  const double my_small = sy / (double)ns[TB_SMALL];
  CHECK(fabs(mx_small) < 1e-9, "mean x of the small grains %g m, want 0 (symmetric pulse)",
        mx_small);
  CHECK(fabs(mx_large) < 1e-9, "mean x of the large grains %g m, want 0", mx_large);
  CHECK(fabs(my_small) < 1e-9,
        "mean y of the small grains %g m, want 0 (rows filled from the middle)", my_small);
  printf("L60 pulse: mean x small %.3g m, large %.3g m; mean y small %.3g m; dt = %.6g s\n",
         mx_small, mx_large, my_small, m.dt);
  tb_grains_free(&g);

  /* the same scene through tb_sim_init: no contact and no overlap at t = 0 */
  tb_sim *s = malloc(sizeof *s);
  tb_err_clear(&err);
  if (!s || tb_sim_init(s, &p, &err)) {
    CHECK(0, "tb_sim_init of the L = 60 d_S pulse failed: %s", err.msg);
    free(s);
    return;
  }
  CHECK(s->g.n == 11932, "tb_sim_init built %zu grains", s->g.n);
  CHECK_REL(s->dt, 4.15e-5, 0.005, "tb_sim dt (s)");
  CHECK(s->max_overlap_ratio < 1e-9, "largest overlap at t = 0: %g of a diameter",
        s->max_overlap_ratio);
  tb_sim_free(s);
  free(s);
}

/* Build a scene into g (allocated here); 0 on success. */
static int build_scene(const tb_params *p, tb_grains *g) {
  tb_err err;
  tb_err_clear(&err);
  size_t c[TB_NSPECIES];
  count_scene(p, c);
  const int present[TB_NSPECIES] = {1, 1};
  tb_contact_model m;
  tb_contact_model_init(&m, p, present);
  if (tb_grains_alloc(g, c[0] + c[1], &err) || tb_scene_build(p, &m, g, &err)) {
    CHECK(0, "building the scene failed: %s", err.msg);
    return -1;
  }
  return 0;
}

typedef struct site {
  int s;
  double x, y, z;
} site;
static int site_cmp(const void *a, const void *b) {
  const site *u = a, *v = b;
  if (u->s != v->s) return u->s - v->s;
  if (u->x != v->x) return u->x < v->x ? -1 : 1;
  if (u->y != v->y) return u->y < v->y ? -1 : 1;
  return u->z < v->z ? -1 : u->z > v->z;
}

/* The grid of g is its own mirror image in x: the sorted sites of (s, x, y, z) and (s, -x, y, z)
 * agree exactly (the layers are placed outwards from the middle, so -x is computed, not rounded
 * differently). */
static size_t mirror_mismatches(const tb_grains *g) {
  site *a = malloc(g->n * sizeof *a), *b = malloc(g->n * sizeof *b);
  for (size_t i = 0; i < g->n; i++) {
    a[i] = (site){g->species[i], g->x[i], g->y[i], g->z[i]};
    b[i] = (site){g->species[i], -g->x[i], g->y[i], g->z[i]};
    if (b[i].x == 0) b[i].x = 0; /* -0 == 0 */
    if (a[i].x == 0) a[i].x = 0;
  }
  qsort(a, g->n, sizeof *a, site_cmp);
  qsort(b, g->n, sizeof *b, site_cmp);
  size_t bad = 0;
  for (size_t i = 0; i < g->n; i++)
    bad += site_cmp(&a[i], &b[i]) != 0 && fabs(a[i].x - b[i].x) > 1e-15;
  free(a), free(b);
  return bad;
}

static void test_realisations(const char *name, double length, size_t n_small, size_t n_large) {
  tb_params p = paper_defaults();
  p.scene_kind = TB_SCENE_PULSE;
  p.drum_length = length;
  CHECK(p.seed == 0, "%s: the default scene.seed is %lld, want 0 (the grid at rest)", name,
        (long long)p.seed);
  tb_grains ref;
  if (build_scene(&p, &ref)) return;
  size_t side[TB_NSPECIES][3] = {{0}}; /* x < 0, x == 0, x > 0 */
  double lo = 1e9, hi = -1e9, v0 = 0;
  for (size_t i = 0; i < ref.n; i++) {
    const int s = ref.species[i];
    side[s][ref.x[i] < 0 ? 0 : ref.x[i] == 0 ? 1 : 2]++;
    if (s == TB_SMALL) lo = fmin(lo, ref.x[i] - ref.rad[i]), hi = fmax(hi, ref.x[i] + ref.rad[i]);
    v0 += fabs(ref.vx[i]) + fabs(ref.vy[i]) + fabs(ref.vz[i]);
  }
  CHECK(side[TB_SMALL][0] + side[TB_SMALL][1] + side[TB_SMALL][2] == n_small &&
            side[TB_LARGE][0] + side[TB_LARGE][1] + side[TB_LARGE][2] == n_large,
        "%s seed 0: %zu small, %zu large", name,
        side[TB_SMALL][0] + side[TB_SMALL][1] + side[TB_SMALL][2],
        side[TB_LARGE][0] + side[TB_LARGE][1] + side[TB_LARGE][2]);
  CHECK(side[TB_SMALL][0] == side[TB_SMALL][2] && side[TB_LARGE][0] == side[TB_LARGE][2],
        "%s seed 0: small %zu | %zu | %zu, large %zu | %zu | %zu on x < 0 | = 0 | > 0", name,
        side[0][0], side[0][1], side[0][2], side[1][0], side[1][1], side[1][2]);
  CHECK(fabs(lo + 0.5 * p.pulse_length) < 1e-12 && fabs(hi - 0.5 * p.pulse_length) < 1e-12,
        "%s seed 0: pulse from %.9g to %.9g m, want -+%g", name, lo, hi, 0.5 * p.pulse_length);
  CHECK(v0 == 0, "%s seed 0: the grid is not at rest (sum |v| = %g)", name, v0);
  size_t mm = mirror_mismatches(&ref);
  CHECK(mm == 0, "%s seed 0: %zu grains without a mirror image in x", name, mm);
  printf("%s: %zu small (%zu | %zu | %zu on x < 0 | = 0 | > 0), %zu large (%zu | %zu), pulse "
         "[%.4f, %.4f] m, mirror-symmetric\n",
         name, n_small, side[0][0], side[0][1], side[0][2], n_large, side[1][0], side[1][2], lo, hi);
  double *vprev = NULL;
  for (int seed = 1; seed <= 3; seed++) {
    p.seed = seed;
    tb_grains g;
    if (build_scene(&p, &g)) break;
    size_t moved = 0, same_v = 0;
    double v2 = 0, vm[3] = {0, 0, 0};
    CHECK(g.n == ref.n, "%s seed %d: %zu grains, the grid has %zu", name, seed, g.n, ref.n);
    for (size_t i = 0; i < g.n && g.n == ref.n; i++) {
      moved += g.x[i] != ref.x[i] || g.y[i] != ref.y[i] || g.z[i] != ref.z[i] ||
               g.species[i] != ref.species[i];
      v2 += g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i];
      vm[0] += g.vx[i], vm[1] += g.vy[i], vm[2] += g.vz[i];
      if (vprev) same_v += g.vx[i] == vprev[i];
    }
    const double rms = sqrt(v2 / (3.0 * (double)g.n));
    /* the mean of n uniform velocities has a standard error rms/sqrt(n): 5 of them */
    const double se = p.agitation / sqrt((double)g.n);
    CHECK(moved == 0, "%s seed %d: %zu grains not on the grid's site or species", name, seed,
          moved);
    CHECK(fabs(rms - p.agitation) < 0.02 * p.agitation,
          "%s seed %d: rms velocity component %g m/s, want scene.agitation %g", name, seed, rms,
          p.agitation);
    CHECK(fabs(vm[0] / g.n) < 5 * se && fabs(vm[1] / g.n) < 5 * se && fabs(vm[2] / g.n) < 5 * se,
          "%s seed %d: mean velocity (%g, %g, %g) m/s, more than 5 standard errors (%g)", name,
          seed, vm[0] / g.n, vm[1] / g.n, vm[2] / g.n, se);
    CHECK(!vprev || same_v == 0, "%s seed %d: %zu grains with the previous seed's velocity", name,
          seed, same_v);
    printf("%s seed %d: same %zu sites, rms velocity %.5f m/s, mean vx %.2g m/s\n", name, seed,
           g.n - moved, rms, vm[0] / g.n);
    free(vprev);
    vprev = malloc(g.n * sizeof *vprev);
    memcpy(vprev, g.vx, g.n * sizeof *vprev);
    tb_grains_free(&g);
  }
  free(vprev);
  /* jitter widens the grid: another scene (fewer grains), which is why it is not a realisation */
  p.seed = 2, p.jitter = 2e-4;
  size_t c[TB_NSPECIES];
  count_scene(&p, c);
  CHECK(c[TB_LARGE] != n_large, "%s jitter 2e-4: %zu large grains, the same as the grid", name,
        c[TB_LARGE]);
  printf("%s jitter 2e-4 (another scene): %zu small, %zu large\n", name, c[0], c[1]);
  tb_grains_free(&ref);
}

/* kind = mixture set by its fill (scene.fill_fraction 0.3, small_volume_fraction 0.5) with each
 * start: the same counts for every start, no overlap, all inside; end: the small grains in
 * x < 0 but for the layer at the interface, the large ones in x > 0 likewise; core: the small
 * grains nearer the bed's centre in (y, z) than the large ones (mean distance under 0.7 of
 * theirs); random: neither. */
static void test_segregated_starts(void) {
  static const char *name[3] = {"random", "end", "core"};
  size_t n0[2] = {0, 0};
  for (int start = 0; start < 3; start++) {
    tb_params p = paper_defaults();
    p.drum_length = 0.1;
    p.scene_kind = TB_SCENE_MIXTURE;
    p.fill_fraction = 0.3, p.small_volume_fraction = 0.5, p.start = start;
    tb_grains g;
    if (build_scene(&p, &g)) return;
    size_t n[2] = {0, 0}, wrong[2] = {0, 0}, outside = 0, overlaps = 0;
    double cy = 0, cz = 0, dist[2] = {0, 0};
    const double R = p.drum_radius, hl = 0.5 * p.drum_length;
    for (size_t i = 0; i < g.n; i++)
      cy += g.y[i], cz += g.z[i];
    cy /= (double)g.n, cz /= (double)g.n;
    for (size_t i = 0; i < g.n; i++) {
      const int sp = g.species[i];
      n[sp]++;
      /* the wrong side of x = 0, beyond the interface's layer (one large diameter) */
      wrong[sp] += sp == TB_SMALL ? g.x[i] > p.d_large : g.x[i] < -p.d_large;
      dist[sp] += hypot(g.y[i] - cy, g.z[i] - cz);
      outside += hypot(g.y[i], g.z[i]) + g.rad[i] > R + 1e-12 ||
                 fabs(g.x[i]) + g.rad[i] > hl + 1e-12;
      for (size_t j = i + 1; j < g.n; j++) {
        const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], dz = g.z[i] - g.z[j];
        const double rs = g.rad[i] + g.rad[j];
        overlaps += dx * dx + dy * dy + dz * dz < rs * rs * (1 - 1e-9);
      }
    }
    const double ratio = (dist[0] / (double)n[0]) / (dist[1] / (double)n[1]);
    printf("mixture by fill, start %s: %zu small, %zu large; beyond the interface %zu small, %zu "
           "large; small / large mean distance from the centre %.3f; %zu outside, %zu overlaps\n",
           name[start], n[0], n[1], wrong[0], wrong[1], ratio, outside, overlaps);
    if (start == 0) n0[0] = n[0], n0[1] = n[1];
    CHECK(n[0] == n0[0] && n[1] == n0[1], "start %s: counts %zu %zu, random's %zu %zu",
          name[start], n[0], n[1], n0[0], n0[1]);
    CHECK(outside == 0 && overlaps == 0, "start %s: %zu outside, %zu overlaps", name[start],
          outside, overlaps);
    if (start == TB_START_END)
      CHECK(wrong[0] == 0 && wrong[1] == 0, "end: %zu small and %zu large on the wrong side",
            wrong[0], wrong[1]);
    else
      CHECK(wrong[0] > n[0] / 4, "start %s: only %zu small grains in x > 0", name[start], wrong[0]);
    if (start == TB_START_CORE)
      CHECK(ratio < 0.7, "core: small / large mean distance %.3f", ratio);
    else
      CHECK(ratio > 0.85, "start %s: small / large mean distance %.3f", name[start], ratio);
    tb_grains_free(&g);
  }
}

/* scene.bed = poured (a mixture by fill 0.3, half the grain volume small): the grid's counts
 * exactly, no overlap (all pairs), every grain inside the drum and below the height where the
 * grains fill pour_packing of the drum beneath it, the places not on a lattice (the x's spread
 * over more distinct values than the grid's layers), each species spread over the whole length
 * (mean x within 0.05 L of the middle), another seed another bed, the same seed the same bits. */
static void test_poured(void) {
  tb_params p = paper_defaults();
  p.drum_length = 0.1;
  p.scene_kind = TB_SCENE_MIXTURE;
  p.fill_fraction = 0.3, p.small_volume_fraction = 0.5, p.seed = 3;
  size_t grid[TB_NSPECIES];
  count_scene(&p, grid);
  p.bed = TB_BED_POURED, p.pour_packing = 0.25;
  tb_grains g, g2, g3;
  if (build_scene(&p, &g)) return;
  size_t n[2] = {0, 0}, outside = 0, overlaps = 0, above = 0, distinct = 0;
  double mx[2] = {0, 0}, vg = 0, zmax = -1;
  const double R = p.drum_radius, hl = 0.5 * p.drum_length;
  for (size_t i = 0; i < g.n; i++) {
    const int sp = g.species[i];
    n[sp]++, mx[sp] += g.x[i];
    vg += 4.0 / 3.0 * TB_PI * g.rad[i] * g.rad[i] * g.rad[i];
    outside += hypot(g.y[i], g.z[i]) + g.rad[i] > R + 1e-12 || fabs(g.x[i]) + g.rad[i] > hl + 1e-12;
    if (g.z[i] > zmax) zmax = g.z[i];
    int seen = 0;
    for (size_t j = 0; j < i && !seen; j++)
      seen = g.x[j] == g.x[i];
    distinct += !seen;
    for (size_t j = i + 1; j < g.n; j++) {
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], dz = g.z[i] - g.z[j];
      const double rs = g.rad[i] + g.rad[j];
      overlaps += dx * dx + dy * dy + dz * dz < rs * rs;
    }
  }
  /* the region's top: the segment of the drum whose volume is vg / pour_packing */
  double lo = 0, hi = 2 * R;
  for (int it = 0; it < 80; it++) {
    const double h = 0.5 * (lo + hi), c = R - h;
    const double area = R * R * acos(c / R) - c * sqrt(2 * R * h - h * h);
    if (area * p.drum_length * p.pour_packing < vg) lo = h; else hi = h;
  }
  for (size_t i = 0; i < g.n; i++)
    above += g.z[i] > -R + hi + 1e-12;
  printf("poured: %zu small, %zu large (the grid's %zu, %zu), %zu outside, %zu overlaps, %zu above "
         "the pour's top %.4f m (highest centre %.4f m), %zu distinct x of %zu, mean x %.4f / %.4f m\n",
         n[0], n[1], grid[0], grid[1], outside, overlaps, above, -R + hi, zmax, distinct, g.n,
         mx[0] / (double)n[0], mx[1] / (double)n[1]);
  CHECK(n[0] == grid[0] && n[1] == grid[1], "poured: counts %zu %zu, the grid's %zu %zu", n[0],
        n[1], grid[0], grid[1]);
  CHECK(outside == 0 && overlaps == 0 && above == 0, "poured: %zu outside, %zu overlaps, %zu above",
        outside, overlaps, above);
  CHECK(zmax > -R + 0.9 * hi, "poured: the highest centre %.4f m, the region's top %.4f m", zmax,
        -R + hi);
  CHECK(distinct > g.n / 2, "poured: only %zu distinct x among %zu grains", distinct, g.n);
  for (int sp = 0; sp < 2; sp++)
    CHECK(fabs(mx[sp] / (double)n[sp]) < 0.05 * p.drum_length, "poured: species %d mean x %.4f m",
          sp, mx[sp] / (double)n[sp]);
  if (build_scene(&p, &g2) == 0) {
    size_t diff = 0;
    for (size_t i = 0; i < g.n; i++)
      diff += g.x[i] != g2.x[i] || g.y[i] != g2.y[i] || g.z[i] != g2.z[i];
    CHECK(g2.n == g.n && diff == 0, "poured: the same seed, %zu grains elsewhere", diff);
    tb_grains_free(&g2);
  }
  p.seed = 4;
  if (build_scene(&p, &g3) == 0) {
    size_t diff = 0;
    for (size_t i = 0; i < g.n && i < g3.n; i++)
      diff += g.x[i] != g3.x[i];
    CHECK(g3.n == g.n && diff > g.n * 9 / 10, "poured seed 4: %zu of %zu grains elsewhere", diff,
          g.n);
    tb_grains_free(&g3);
  }
  /* a pour that cannot fit is refused, by name */
  p.fill_fraction = 0.9, p.pour_packing = 0.34;
  tb_err err;
  tb_err_clear(&err);
  size_t c[TB_NSPECIES];
  CHECK(tb_scene_count(&p, c, &err) != 0 && strstr(err.msg, "pour_packing"),
        "poured at fill 0.9: %s", err.count ? err.msg : "accepted");
  tb_grains_free(&g);
}

/* kind = mixture: the pulse-L60 scene's grains (10 300 small, 1 632 large) mixed at random over the
 * whole drum: the same counts, no overlap (all pairs), all inside, the small grains spread along
 * the whole drum (not in the pulse's slab), another mixture for another seed. */
static void test_mixture(void) {
  tb_params p = paper_defaults();
  p.drum_length = 0.3;
  p.scene_kind = TB_SCENE_MIXTURE;
  tb_grains g;
  if (build_scene(&p, &g)) return;
  size_t ns = 0, nl = 0, outside = 0, overlaps = 0, beyond = 0;
  double mx = 0, zmax = -1;
  const double R = p.drum_radius, hl = 0.5 * p.drum_length;
  for (size_t i = 0; i < g.n; i++) {
    const int s = g.species[i];
    ns += s == TB_SMALL, nl += s == TB_LARGE;
    const double r = g.rad[i];
    outside += hypot(g.y[i], g.z[i]) + r > R + 1e-12 || fabs(g.x[i]) + r > hl + 1e-12;
    if (s == TB_SMALL) mx += g.x[i], beyond += fabs(g.x[i]) > 0.5 * p.pulse_length;
    if (g.z[i] + r > zmax) zmax = g.z[i] + r;
    for (size_t j = i + 1; j < g.n; j++) {
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], dz = g.z[i] - g.z[j];
      const double rs = g.rad[i] + g.rad[j];
      overlaps += dx * dx + dy * dy + dz * dz < rs * rs * (1 - 1e-9);
    }
  }
  mx /= (double)ns;
  const double share = (double)beyond / (double)ns, want = 1 - p.pulse_length / p.drum_length;
  printf("mixture L = 60 d_S: %zu small, %zu large, %zu outside, %zu overlaps, small grains' mean "
         "x %.4f m, %.3f of them beyond the pulse's slab (uniform: %.3f), bed top %.4f m above "
         "the axis\n", ns, nl, outside, overlaps, mx, share, want, zmax);
  CHECK(ns == 10300 && nl == 1632, "mixture: %zu small, %zu large, want 10300 and 1632", ns, nl);
  CHECK(outside == 0 && overlaps == 0, "mixture: %zu outside, %zu overlapping pairs", outside,
        overlaps);
  CHECK(fabs(share - want) < 0.05, "mixture: %.3f of the small grains beyond |x| = l/2, want %.3f",
        share, want);
  CHECK(fabs(mx) < 0.01, "mixture: the small grains' mean x %.4f m", mx);
  p.seed = 2;
  tb_grains g2;
  if (build_scene(&p, &g2) == 0) {
    size_t diff = 0;
    for (size_t i = 0; i < g.n && i < g2.n; i++)
      diff += g.x[i] != g2.x[i] || g.y[i] != g2.y[i] || g.z[i] != g2.z[i];
    CHECK(g2.n == g.n && diff > g.n / 4, "mixture seed 2: %zu of %zu grains elsewhere", diff, g.n);
    tb_grains_free(&g2);
  }
  tb_grains_free(&g);
}

/* grains.polydispersity = 0.05 on pulse-L60: every diameter within d (1 +- 0.05) of its species
 * and spread over that range, each grain's 1/m and 1/I those of its own diameter, no overlap on
 * the widened grid, all inside; and tb_sim_init accepts the bed and steps it (the sweep's
 * per-grain path) with no grain lost. */
static void test_poly(void) {
  tb_params p = paper_defaults();
  p.drum_length = 0.3;
  p.scene_kind = TB_SCENE_PULSE;
  p.polydispersity = 0.05;
  tb_grains g;
  if (build_scene(&p, &g)) return;
  size_t out_of_bounds = 0, bad_mass = 0, overlaps = 0, outside = 0, ns = 0;
  double lo[2] = {1, 1}, hi[2] = {0, 0};
  const double d0[2] = {p.d_small, p.d_large}, R = p.drum_radius, hl = 0.5 * p.drum_length;
  for (size_t i = 0; i < g.n; i++) {
    const int s = g.species[i];
    const double d = 2 * g.rad[i], m = p.density * 3.14159265358979323846 / 6 * d * d * d;
    ns += s == TB_SMALL;
    lo[s] = fmin(lo[s], d / d0[s]), hi[s] = fmax(hi[s], d / d0[s]);
    out_of_bounds += fabs(d / d0[s] - 1) > 0.05 * (1 + 1e-12);
    bad_mass += fabs(g.inv_mass[i] * m - 1) > 1e-12 || fabs(g.inv_inertia[i] * 0.1 * m * d * d - 1) > 1e-12;
    outside += hypot(g.y[i], g.z[i]) + g.rad[i] > R + 1e-12 || fabs(g.x[i]) + g.rad[i] > hl + 1e-12;
    for (size_t j = i + 1; j < g.n; j++) {
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], dz = g.z[i] - g.z[j];
      const double rs = g.rad[i] + g.rad[j];
      overlaps += dx * dx + dy * dy + dz * dz < rs * rs * (1 - 1e-9);
    }
  }
  printf("polydisperse pulse L = 60 d_S: %zu grains (%zu small); d/d_S in [%.4f, %.4f], d/d_L in "
         "[%.4f, %.4f]; %zu out of bounds, %zu with another grain's mass, %zu overlaps, %zu "
         "outside\n", g.n, ns, lo[0], hi[0], lo[1], hi[1], out_of_bounds, bad_mass, overlaps,
         outside);
  CHECK(ns == 10300, "polydisperse pulse: %zu small grains, want 10300", ns);
  CHECK(out_of_bounds == 0 && bad_mass == 0, "polydisperse: %zu radii out of bounds, %zu masses "
        "not their own", out_of_bounds, bad_mass);
  CHECK(lo[0] < 0.96 && hi[0] > 1.04 && lo[1] < 0.96 && hi[1] > 1.04,
        "polydisperse: diameters not spread over +-5 %%: [%g, %g], [%g, %g]", lo[0], hi[0], lo[1],
        hi[1]);
  CHECK(overlaps == 0 && outside == 0, "polydisperse: %zu overlaps, %zu outside", overlaps,
        outside);
  tb_grains_free(&g);
  tb_sim *s = malloc(sizeof *s);
  tb_err err;
  tb_err_clear(&err);
  if (tb_sim_init(s, &p, &err) || tb_sim_run(s, 500, &err)) {
    CHECK(0, "polydisperse pulse: %s", err.msg);
  } else {
    size_t moved = 0;
    for (size_t i = 0; i < s->g.n; i++)
      moved += s->g.z[i] != s->g.z0[i];
    CHECK(moved > s->g.n / 2, "polydisperse pulse: only %zu grains moved in 500 steps", moved);
    tb_sim_free(s);
  }
  free(s);
}

#ifndef TUMBLE_SOURCE_DIR
#define TUMBLE_SOURCE_DIR "."
#endif
/* Issue 29's candidate scenes, read from their shipped profiles: the exact grain counts each
 * profile promises; the same species' sites as a mirror image in x (the pulse centred, as many
 * grains of each species on each side) and in y (rows filled from the middle outwards, a cut top
 * row included); the pulse's bounds; no overlap (all pairs) and every grain inside; only the named
 * ingredient differs from pulse-L60.ini; and the bed's grain volume against the shipped scene's,
 * which sets the fill after compaction at the same packing (the shipped one compacts to 27.4 %:
 * the fill itself is measured by bench/fill_check.py). */
static void test_candidate(const char *name, const char *ref, size_t n_small, size_t n_large,
                           double pulse_length, double vol_lo, double vol_hi, int plates) {
  char path[1024];
  snprintf(path, sizeof path, "%s/profiles/%s.ini", TUMBLE_SOURCE_DIR, name);
  tb_profile prof, ship;
  tb_err err;
  tb_err_clear(&err);
  tb_params_defaults(&prof), tb_params_defaults(&ship);
  char spath[1024];
  snprintf(spath, sizeof spath, "%s/profiles/%s.ini", TUMBLE_SOURCE_DIR, ref);
  if (tb_params_read_file(&prof, path, &err) || tb_params_validate(&prof, &err) ||
      tb_params_read_file(&ship, spath, &err)) {
    CHECK(0, "%s: %s", name, err.msg);
    return;
  }
  const tb_params *p = &prof.p;
  CHECK(p->drum_length == ship.p.drum_length && p->drum_radius == ship.p.drum_radius &&
            p->rotation_rate == ship.p.rotation_rate && p->d_small == ship.p.d_small &&
            p->d_large == ship.p.d_large && p->k0 == ship.p.k0 && p->mu == ship.p.mu &&
            p->restitution == ship.p.restitution && p->seed == 0 && p->jitter == 0,
        "%s: the drum, the grains or the law differ from %s.ini", name, ref);
  CHECK(p->plates == plates && p->plate_mu == ship.p.plate_mu, "%s: plates %d (mu %g), want %d",
        name, p->plates, p->plate_mu, plates);
  const int mono = p->scene_kind == TB_SCENE_MONO;
  CHECK(mono == (pulse_length == 0) && p->scene_kind == ship.p.scene_kind,
        "%s: scene kind %d, %s's %d", name, p->scene_kind, ref, ship.p.scene_kind);
  CHECK(mono || fabs(p->pulse_length - pulse_length) < 1e-12, "%s: pulse length %g m, want %g",
        name, p->pulse_length, pulse_length);
  tb_grains g;
  if (build_scene(p, &g)) return;
  size_t ns[TB_NSPECIES] = {0, 0}, side[TB_NSPECIES][2] = {{0}}, outside = 0, overlaps = 0;
  double my[TB_NSPECIES] = {0, 0}, lo = 1, hi = -1, vol = 0;
  const double R = p->drum_radius, hl = 0.5 * p->drum_length, pi = 3.14159265358979323846;
  for (size_t i = 0; i < g.n; i++) {
    const int s = g.species[i];
    const double r = g.rad[i];
    ns[s]++, my[s] += g.y[i], vol += 4.0 / 3.0 * pi * r * r * r;
    if (g.x[i] != 0) side[s][g.x[i] > 0]++;
    if (s == TB_SMALL) lo = fmin(lo, g.x[i] - r), hi = fmax(hi, g.x[i] + r);
    outside += hypot(g.y[i], g.z[i]) + r > R + 1e-12 || fabs(g.x[i]) + r > hl + 1e-12;
    for (size_t j = i + 1; j < g.n; j++) {
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], dz = g.z[i] - g.z[j];
      const double rs = r + g.rad[j];
      overlaps += dx * dx + dy * dy + dz * dz < rs * rs * (1 - 1e-9);
    }
  }
  CHECK(ns[TB_SMALL] == n_small && ns[TB_LARGE] == n_large, "%s: %zu small, %zu large, want %zu "
        "and %zu", name, ns[TB_SMALL], ns[TB_LARGE], n_small, n_large);
  CHECK(side[0][0] == side[0][1] && side[1][0] == side[1][1], "%s: small %zu | %zu, large %zu | "
        "%zu on x < 0 | x > 0", name, side[0][0], side[0][1], side[1][0], side[1][1]);
  const size_t xmm = mirror_mismatches(&g);
  CHECK(xmm == 0, "%s: %zu grains without a mirror image in x", name, xmm);
  /* mirror in y: swap the roles of x and y for the same comparison */
  for (size_t i = 0; i < g.n; i++) {
    const double t = g.x[i];
    g.x[i] = g.y[i], g.y[i] = t;
  }
  size_t ymm = mirror_mismatches(&g);
  CHECK(ymm == 0, "%s: %zu grains without a mirror image in y", name, ymm);
  CHECK(fabs(my[0]) < 1e-9 * (double)g.n && fabs(my[1]) < 1e-9 * (double)g.n,
        "%s: mean y %g (small), %g (large)", name, my[0], my[1]);
  CHECK(mono || (fabs(lo + 0.5 * pulse_length) < 1e-12 && fabs(hi - 0.5 * pulse_length) < 1e-12),
        "%s: pulse from %.9g to %.9g m, want -+%g", name, lo, hi, 0.5 * pulse_length);
  CHECK(outside == 0 && overlaps == 0, "%s: %zu outside, %zu overlapping pairs", name, outside,
        overlaps);
  tb_grains_free(&g);
  /* the reference scene's grain volume, from its own counts */
  size_t rc[TB_NSPECIES];
  count_scene(&ship.p, rc);
  const double vs = pi / 6 * ship.p.d_small * ship.p.d_small * ship.p.d_small;
  const double v_ship = (double)rc[TB_SMALL] * vs + (double)rc[TB_LARGE] * 8 * vs;
  const double ratio = vol / v_ship;
  CHECK(ratio >= vol_lo && ratio <= vol_hi, "%s: grain volume %.4f of the shipped scene's, want "
        "[%.3f, %.3f]", name, ratio, vol_lo, vol_hi);
  printf("%s: %zu small (%zu | %zu), %zu large (%zu | %zu), pulse [%.4f, %.4f] m, %zu and %zu "
         "grains without a mirror image in x and y, grain volume %.4f x "
         "%s.ini's\n", name, ns[0], side[0][0], side[0][1], ns[1], side[1][0], side[1][1], lo, hi,
         xmm, ymm, ratio, ref);
}

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  test_counts();
  test_built_pulse();
  test_realisations("pulse L = 60 d_S", 0.3, 10300, 1632);
  test_realisations("pulse L = 420 d_S", 2.1, 10300, 19992);
  test_mixture();
  test_segregated_starts();
  test_poured();
  test_poly();
  /* 37 % keeping l: 25 layers of 556 small grains, 16 large layers of 138 (pulse-L60 compacts to
   * 27.4 %: 37/27.4 = 1.350) */
  test_candidate("pulse-L60-fill37-l", "pulse-L60", 13900, 2208, 0.125, 1.345, 1.355,
                 TB_PLATES_TURNING);
  /* 37 % keeping N: 17 layers of 542 and the middle one of 544, 20 large layers cut to 132 */
  test_candidate("pulse-L60-fill37-n", "pulse-L60", 10300, 2640, 0.095, 1.340, 1.350,
                 TB_PLATES_TURNING);
  test_candidate("pulse-L60-plates-fixed", "pulse-L60", 10300, 1632, 0.125, 0.9999, 1.0001,
                 TB_PLATES_FIXED);
  /* the same two in L = 420 d_S, large layers cut to 132 (pulse-L420: 28.4 %, 37/28.4 = 1.303) */
  test_candidate("pulse-L420-fill37-l", "pulse-L420", 13900, 25872, 0.125, 1.293, 1.303,
                 TB_PLATES_TURNING);
  test_candidate("pulse-L420-fill37-n", "pulse-L420", 10300, 26400, 0.095, 1.296, 1.306,
                 TB_PLATES_TURNING);
  /* self-diffusion at 37 %: 60 layers of 540 small (self-small-L60: 30.2 %, 37/30.2 = 1.225), 30
   * layers of 132 large (self-large-L60: 28.6 %, 37/28.6 = 1.294) */
  test_candidate("self-small-L60-fill37", "self-small-L60", 32400, 0, 0, 1.222, 1.230,
                 TB_PLATES_TURNING);
  test_candidate("self-large-L60-fill37", "self-large-L60", 0, 3960, 0, 1.290, 1.298,
                 TB_PLATES_TURNING);
  TEST_DONE();
}
