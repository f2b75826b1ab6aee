/* Scene builder (see scene.h). */
#include "tumble/scene.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

typedef struct placer {
  const tb_params *p;
  const tb_contact_model *m;
  tb_grains *g; /* NULL while counting */
  size_t count[TB_NSPECIES];
} placer;

static uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
static double uniform(uint64_t seed, uint64_t a, uint64_t b) {
  return (double)(splitmix(splitmix(seed ^ splitmix(a)) + b) >> 11) * 0x1.0p-53;
}

static void put(placer *pl, int s, double x, double y, double z) {
  size_t id = pl->count[0] + pl->count[1];
  pl->count[s]++;
  tb_grains *g = pl->g;
  if (!g) return;
  const tb_params *p = pl->p;
  const double d = s == TB_SMALL ? p->d_small : p->d_large;
  if (p->jitter > 0) { /* offsets within the enlarged grid cell: never an initial overlap */
    x += p->jitter * d * (uniform((uint64_t)p->seed, id, 1) - 0.5);
    y += p->jitter * d * (uniform((uint64_t)p->seed, id, 2) - 0.5);
    z += p->jitter * d * (uniform((uint64_t)p->seed, id, 3) - 0.5);
  }
  if (p->seed > 0 && p->agitation > 0) {
    /* a realisation: the same site, a random velocity (uniform per component, rms agitation) */
    const double a = p->agitation * 1.7320508075688772; /* sqrt(3): rms of U(-a, a) is a/sqrt(3) */
    g->vx[id] = a * (2 * uniform((uint64_t)p->seed, id, 4) - 1);
    g->vy[id] = a * (2 * uniform((uint64_t)p->seed, id, 5) - 1);
    g->vz[id] = a * (2 * uniform((uint64_t)p->seed, id, 6) - 1);
  }
  g->x[id] = g->x0[id] = g->xb[id] = x;
  g->y[id] = g->y0[id] = g->yb[id] = y;
  g->z[id] = g->z0[id] = g->zb[id] = z;
  g->rad[id] = pl->m->radius[s];
  g->inv_mass[id] = 1.0 / pl->m->mass[s];
  g->inv_inertia[id] = 1.0 / pl->m->inertia[s];
  g->species[id] = (uint8_t)s;
  g->id[id] = (uint32_t)id;
  g->n = id + 1;
}

/* Sites of one cross-section, bottom row first and, within a row, from the middle outwards, so
 * that a partly filled top row stays symmetric. Returns the number of sites written to yz (pairs);
 * with yz NULL only counts. top: the highest allowed grain top above the drum bottom. */
static size_t layer_sites(double R, double d, double spacing, double top, double *yz) {
  const double r = 0.5 * d, lim2 = (R - r) * (R - r) * (1 + 1e-12);
  size_t n = 0;
  for (int k = 0;; k++) {
    const double z = -R + r + k * spacing;
    if (z + r > -R + top + 1e-9 * R || z > R - r) break;
    const int jmax = (int)(R / spacing) + 1;
    for (int j = 0; j < jmax; j++)
      for (int side = -1; side <= 1; side += 2) {
        const double y = side * (j + 0.5) * spacing;
        if (y * y + z * z <= lim2) {
          if (yz) yz[2 * n] = y, yz[2 * n + 1] = z;
          n++;
        }
      }
  }
  return n;
}

/* Layer centres of a species in [a, b] (grain fully inside), spacing s. */
static int layer_count(double a, double b, double d, double s) {
  const double len = b - a - d;
  return len < -1e-12 ? 0 : (int)floor(len / s + 1e-9) + 1;
}

/* Place (or count, when pl->g is NULL) one species over the layers in [a, b]. per_layer < 0: fill
 * every site below fill_height; otherwise per_layer[l] grains in layer l, bottom row first. */
static int fill_region(placer *pl, int s, double a, double b, int from_b, const long *per_layer,
                       tb_err *err) {
  const tb_params *p = pl->p;
  const double d = s == TB_SMALL ? p->d_small : p->d_large;
  const double spacing = d * (1.0 + p->jitter), R = p->drum_radius;
  const int nl = layer_count(a, b, d, spacing);
  const double top = per_layer ? 2 * R : p->fill_height;
  const size_t nsite = layer_sites(R, d, spacing, top, NULL);
  double *yz = malloc((nsite ? nsite : 1) * 2 * sizeof(double));
  if (!yz) {
    tb_err_add(err, TB_EXIT_INPUT, "out of memory building the scene");
    return -1;
  }
  layer_sites(R, d, spacing, top, yz);
  for (int l = 0; l < nl; l++) {
    /* layers start at the pulse side (from_b: at b, going to -x) so both sides mirror */
    const double x = from_b ? b - 0.5 * d - l * spacing : a + 0.5 * d + l * spacing;
    const size_t want = per_layer ? (size_t)per_layer[l] : nsite;
    if (want > nsite) {
      tb_err_add(err, TB_EXIT_INPUT,
                 "scene.pulse_count = %d does not fit: the pulse slab has %d layers of at most %zu "
                 "small grains (%zu in all); lower scene.pulse_count or lengthen "
                 "scene.pulse_length",
                 p->pulse_count, nl, nsite, (size_t)nl * nsite);
      free(yz);
      return -1;
    }
    for (size_t k = 0; k < want; k++)
      put(pl, s, x, yz[2 * k], yz[2 * k + 1]);
  }
  free(yz);
  return 0;
}

static int build(placer *pl, tb_err *err) {
  const tb_params *p = pl->p;
  const double hl = 0.5 * p->drum_length;
  if (p->scene_kind == TB_SCENE_MONO)
    return fill_region(pl, p->mono_species, -hl, hl, 0, NULL, err);
  if (p->scene_kind == TB_SCENE_MIXED) {
    /* sites of the large grid; each is small with probability small_fraction */
    placer probe = {p, pl->m, NULL, {0, 0}};
    if (fill_region(&probe, TB_LARGE, -hl, hl, 0, NULL, err)) return -1;
    const size_t nsite = probe.count[TB_LARGE];
    tb_grains *g = pl->g;
    if (fill_region(pl, TB_LARGE, -hl, hl, 0, NULL, err)) return -1;
    pl->count[TB_LARGE] = 0;
    for (size_t i = 0; i < nsite; i++) {
      const int s = uniform((uint64_t)p->seed, i, 7) < p->small_fraction ? TB_SMALL : TB_LARGE;
      pl->count[s]++;
      if (g) {
        g->species[i] = (uint8_t)s;
        g->rad[i] = pl->m->radius[s];
        g->inv_mass[i] = 1.0 / pl->m->mass[s];
        g->inv_inertia[i] = 1.0 / pl->m->inertia[s];
      }
    }
    return 0;
  }
  /* pulse: small grains in |x| < l/2, large grains beyond it on both sides */
  const double hp = 0.5 * p->pulse_length;
  const double spacing = p->d_small * (1.0 + p->jitter);
  const int nl = layer_count(-hp, hp, p->d_small, spacing);
  if (nl < 1) {
    tb_err_add(err, TB_EXIT_INPUT, "scene.pulse_length = %g m holds no layer of small grains",
               p->pulse_length);
    return -1;
  }
  long *per = malloc((size_t)nl * sizeof(long));
  if (!per) return tb_err_add(err, TB_EXIT_INPUT, "out of memory"), -1;
  if (p->pulse_count > 0) {
    for (int l = 0; l < nl; l++)
      per[l] = p->pulse_count / nl + (l < p->pulse_count % nl);
  } else {
    const long full = (long)layer_sites(p->drum_radius, p->d_small, spacing, p->fill_height, NULL);
    for (int l = 0; l < nl; l++)
      per[l] = full;
  }
  int rc = fill_region(pl, TB_SMALL, -hp, hp, 0, per, err);
  free(per);
  if (rc) return -1;
  if (fill_region(pl, TB_LARGE, -hl, -hp, 1, NULL, err)) return -1;
  return fill_region(pl, TB_LARGE, hp, hl, 0, NULL, err);
}

int tb_scene_count(const tb_params *p, size_t count[TB_NSPECIES], tb_err *err) {
  tb_contact_model m;
  const int present[TB_NSPECIES] = {1, 1};
  tb_contact_model_init(&m, p, present);
  placer pl = {p, &m, NULL, {0, 0}};
  if (build(&pl, err)) return -1;
  count[0] = pl.count[0];
  count[1] = pl.count[1];
  return 0;
}

int tb_scene_build(const tb_params *p, const tb_contact_model *m, tb_grains *g, tb_err *err) {
  placer pl = {p, m, g, {0, 0}};
  g->n = 0;
  return build(&pl, err);
}
