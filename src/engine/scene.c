/* Scene builder (see scene.h). */
#include "tumble/engine/scene.h"
#include "tumble/engine/drum.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

typedef struct placer {
  const tb_params *p;
  const tb_contact_model *m;
  tb_grains *g; /* NULL while counting */
  size_t count[TB_NSPECIES];
  double ztop; /* the highest centre placed so far */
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
  if (z > pl->ztop) pl->ztop = z;
  tb_grains *g = pl->g;
  if (!g) return;
  const tb_params *p = pl->p;
  const double d = s == TB_SMALL ? p->d_small : p->d_large; /* nominal */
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
  if (p->polydispersity > 0) { /* its own diameter, and the mass and inertia of it */
    const double di = d * (1 + p->polydispersity * (2 * uniform((uint64_t)p->seed, id, 9) - 1));
    const double mi = p->density * 0.5235987755982988 * di * di * di; /* pi/6 */
    g->rad[id] = 0.5 * di, g->inv_mass[id] = 1.0 / mi, g->inv_inertia[id] = 1.0 / (0.1 * mi * di * di);
  }
  g->species[id] = (uint8_t)s;
  g->id[id] = (uint32_t)id;
  g->n = id + 1;
}

static int build(placer *pl, tb_err *err);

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
  /* the largest diameter of the species (polydispersity): sites keep every grain inside */
  const double d = (s == TB_SMALL ? p->d_small : p->d_large) * (1.0 + p->polydispersity);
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

typedef struct site {
  double x, y, z;
  size_t order; /* creation order, for a stable sort by height */
} site;
static int site_lower(const void *a, const void *b) {
  const site *u = a, *v = b;
  if (u->z != v->z) return u->z < v->z ? -1 : 1;
  return u->order < v->order ? -1 : u->order > v->order;
}

/* A segregated start (scene.start = end | core): of the sites, lowest first, as many as the nl
 * large grains and nb small blocks take (a site where a block would stick out of the drum takes a
 * large grain only), the nb that fit and come first in the start's order take the small blocks:
 * end, the lowest x (an axially segregated bed, small grains at x = -L/2); core, the nearest to
 * the used sites' centre in (y, z) (a radially segregated one). small_here[i] = 1 for those. */
typedef struct ranked {
  double key;
  size_t i;
} ranked;
static int ranked_cmp(const void *a, const void *b) {
  const ranked *u = a, *v = b;
  if (u->key != v->key) return u->key < v->key ? -1 : 1;
  return u->i < v->i ? -1 : u->i > v->i;
}
static void segregated_sites(const site *st, const uint8_t *fit, size_t nsite, size_t nl,
                             size_t nb, int start, uint8_t *small_here) {
  size_t m = 0, nfit = 0, nunfit = 0;
  for (; m < nsite && (nfit + nunfit < nl + nb || nfit < nb); m++) {
    if (fit[m]) nfit++;
    else if (nunfit < nl) nunfit++;
  }
  double cy = 0, cz = 0;
  for (size_t i = 0; i < m; i++)
    cy += st[i].y, cz += st[i].z;
  cy /= (double)(m ? m : 1), cz /= (double)(m ? m : 1);
  ranked *r = malloc((m ? m : 1) * sizeof *r);
  if (!r) return;
  size_t k = 0;
  for (size_t i = 0; i < m; i++)
    if (fit[i])
      r[k++] = (ranked){start == TB_START_END ? st[i].x : hypot(st[i].y - cy, st[i].z - cz), i};
  qsort(r, k, sizeof *r, ranked_cmp);
  for (size_t j = 0; j < k && j < nb; j++)
    small_here[r[j].i] = 1;
  free(r);
}

/* The area of the drum's cross-section below height h above its lowest point. */
static double segment_area(double R, double h) {
  const double c = R - h;
  return R * R * acos(c / R) - c * sqrt(fmax(2 * R * h - h * h, 0));
}

/* A poured bed: want[s] grains of each species placed one by one (large first) at uniform random
 * places inside the drum and below the height where the grains' volume is pour_packing of the
 * drum's volume beneath it, each place redrawn until it overlaps no grain placed before (random
 * sequential addition, checked on a grid of cells one largest diameter wide). They start at rest
 * (or with a realisation's velocities, as the grid's) and fall and settle in the first moments. */
static int build_poured(placer *pl, const size_t want[TB_NSPECIES], tb_err *err) {
  const tb_params *p = pl->p;
  const tb_drum drum = tb_drum_of(p);
  const double R = drum.R, hl = drum.hl, len = 2 * hl;
  const double rs[TB_NSPECIES] = {0.5 * p->d_small, 0.5 * p->d_large};
  double vg = 0;
  for (int sp = 0; sp < TB_NSPECIES; sp++)
    vg += (double)want[sp] * 4.0 / 3.0 * TB_PI * rs[sp] * rs[sp] * rs[sp];
  double lo = 0, hi = 2 * R; /* the region's height: grain volume = pour_packing of it */
  for (int it = 0; it < 80; it++) {
    const double h = 0.5 * (lo + hi);
    if (segment_area(R, h) * len * p->pour_packing < vg)
      lo = h;
    else
      hi = h;
  }
  const double top = -R + hi; /* the highest centre */
  const double c = 2 * fmax(rs[0], rs[1]);
  const long nx = (long)ceil(len / c) + 1, ny = (long)ceil(2 * R / c) + 1, nz = ny;
  const size_t n = want[0] + want[1], ncell = (size_t)nx * (size_t)ny * (size_t)nz;
  long *head = malloc(ncell * sizeof *head), *next = malloc((n ? n : 1) * sizeof *next);
  double *pos = malloc((n ? n : 1) * 3 * sizeof *pos);
  uint8_t *spc = malloc(n ? n : 1);
  if (!head || !next || !pos || !spc) {
    free(head), free(next), free(pos), free(spc);
    return tb_err_add(err, TB_EXIT_INPUT, "out of memory building the poured bed"), -1;
  }
  for (size_t k = 0; k < ncell; k++)
    head[k] = -1;
  const uint64_t seed = (uint64_t)p->seed ^ 0x706f75726564ULL; /* "poured" */
  const long max_tries = 100000;
  size_t placed = 0;
  int rc = 0;
  for (int pass = 0; pass < TB_NSPECIES && !rc; pass++) {
    const int sp = pass == 0 ? TB_LARGE : TB_SMALL;
    const double r = rs[sp], rc_max = R - r;
    for (size_t k = 0; k < want[sp] && !rc; k++) {
      long t = 0;
      for (;; t++) {
        if (t == max_tries) {
          tb_err_add(err, TB_EXIT_INPUT,
                     "scene.bed = poured: grain %zu of %zu found no free place in %ld tries; "
                     "lower scene.pour_packing = %g or the fill",
                     placed + 1, n, max_tries, p->pour_packing);
          rc = -1;
          break;
        }
        const uint64_t a = placed, b = (uint64_t)t * 4;
        const double x = -hl + r + (len - 2 * r) * uniform(seed, a, b);
        const double y = rc_max * (2 * uniform(seed, a, b + 1) - 1);
        const double z = -rc_max + (fmin(top, rc_max) + rc_max) * uniform(seed, a, b + 2);
        if (y * y + z * z > rc_max * rc_max) continue;
        const long ix = (long)((x + hl) / c), iy = (long)((y + R) / c), iz = (long)((z + R) / c);
        int free_place = 1;
        for (long ax = ix - 1; ax <= ix + 1 && free_place; ax++)
          for (long ay = iy - 1; ay <= iy + 1 && free_place; ay++)
            for (long az = iz - 1; az <= iz + 1 && free_place; az++) {
              if (ax < 0 || ay < 0 || az < 0 || ax >= nx || ay >= ny || az >= nz) continue;
              for (long j = head[(ax * ny + ay) * nz + az]; j >= 0; j = next[j]) {
                const double dx = pos[3 * j] - x, dy = pos[3 * j + 1] - y, dz = pos[3 * j + 2] - z;
                const double dm = r + rs[spc[j]];
                if (dx * dx + dy * dy + dz * dz < dm * dm) {
                  free_place = 0;
                  break;
                }
              }
            }
        if (!free_place) continue;
        pos[3 * placed] = x, pos[3 * placed + 1] = y, pos[3 * placed + 2] = z;
        spc[placed] = (uint8_t)sp;
        const size_t cell = (size_t)((ix * ny + iy) * nz + iz);
        next[placed] = head[cell], head[cell] = (long)placed;
        placed++;
        break;
      }
    }
  }
  if (!rc) /* in the order placed: the large grains first */
    for (size_t k = 0; k < placed; k++)
      put(pl, spc[k], pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]);
  free(head), free(next), free(pos), free(spc);
  return rc;
}

/* kind = mixture: the grains of this profile's pulse scene (the same counts per species), or with
 * scene.fill_fraction the counts that fill that share of the drum at scene.packing, mixed at
 * random over the whole drum (scene.bed = poured: build_poured places them instead). The sites of the large grid (every layer along the drum, every site
 * of each cross-section), lowest first, each take one large grain or a block of q^3 small ones
 * (q = d_L / d_S rounded down: 8 for the paper's 2:1) at the small grid's offsets inside it, chosen
 * by draws from scene.seed with the exact counts left (so the mixture is uniform in expectation);
 * a site where a small block would stick out of the drum takes a large grain. */
static int build_mixture(placer *pl, tb_err *err) {
  const tb_params *p = pl->p;
  size_t want_s, want_l;
  const tb_drum drum = tb_drum_of(p);
  if (p->fill_fraction > 0) { /* the counts that fill fill_fraction of the drum when settled */
    const double vg = p->fill_fraction * p->packing * TB_PI * drum.R * drum.R * 2 * drum.hl;
    const double vs = TB_PI / 6 * p->d_small * p->d_small * p->d_small;
    const double vl = TB_PI / 6 * p->d_large * p->d_large * p->d_large;
    want_s = (size_t)llround(p->small_volume_fraction * vg / vs);
    want_l = (size_t)llround((1 - p->small_volume_fraction) * vg / vl);
  } else { /* the pulse scene's counts */
    tb_params pp = *p;
    pp.scene_kind = TB_SCENE_PULSE, pp.jitter = 0;
    placer probe = {&pp, pl->m, NULL, {0, 0}, -INFINITY};
    if (build(&probe, err)) return -1;
    want_s = probe.count[TB_SMALL], want_l = probe.count[TB_LARGE];
  }
  if (p->bed == TB_BED_POURED) {
    const size_t want[TB_NSPECIES] = {want_s, want_l};
    return build_poured(pl, want, err);
  }
  const double R = drum.R, hl = drum.hl, dS = p->d_small, dL = p->d_large;
  int q = (int)floor(dL / dS + 1e-9);
  if (q < 1) q = 1;
  const int nl = layer_count(-hl, hl, dL, dL);
  const size_t per = layer_sites(R, dL, dL, 2 * R, NULL);
  const size_t nsite = (size_t)nl * per;
  site *st = malloc((nsite ? nsite : 1) * sizeof *st);
  double *yz = malloc((per ? per : 1) * 2 * sizeof *yz);
  if (!st || !yz) {
    free(st), free(yz);
    return tb_err_add(err, TB_EXIT_INPUT, "out of memory building the scene"), -1;
  }
  layer_sites(R, dL, dL, 2 * R, yz);
  for (int l = 0; l < nl; l++)
    for (size_t k = 0; k < per; k++) {
      const size_t i = (size_t)l * per + k;
      st[i] = (site){-hl + 0.5 * dL + l * dL, yz[2 * k], yz[2 * k + 1], i};
    }
  free(yz);
  qsort(st, nsite, sizeof *st, site_lower);
  const double lim2 = (R - 0.5 * dS) * (R - 0.5 * dS) * (1 + 1e-12), o = 0.5 * (dL - dS) / (q > 1 ? q - 1 : 1);
  size_t left_s = want_s, left_l = want_l, used = 0;
  const size_t qs = (size_t)q * q * q;
  uint8_t *fit = malloc(nsite ? nsite : 1), *small_here = calloc(nsite ? nsite : 1, 1);
  if (!fit || !small_here) {
    free(st), free(fit), free(small_here);
    return tb_err_add(err, TB_EXIT_INPUT, "out of memory building the scene"), -1;
  }
  for (size_t i = 0; i < nsite; i++) { /* every small grain of a block at site i inside the drum */
    const site *c = &st[i];
    int fits = 1;
    for (int a = 0; a < q && fits; a++)
      for (int b = 0; b < q && fits; b++) {
        const double y = c->y + (q > 1 ? -0.5 * (dL - dS) + a * 2 * o : 0);
        const double z = c->z + (q > 1 ? -0.5 * (dL - dS) + b * 2 * o : 0);
        fits = y * y + z * z <= lim2;
      }
    fit[i] = (uint8_t)fits;
  }
  if (p->start != TB_START_RANDOM) /* a segregated start: which sites take the small blocks */
    segregated_sites(st, fit, nsite, want_l, (want_s + qs - 1) / qs, p->start, small_here);
  for (size_t i = 0; i < nsite && (left_s || left_l); i++) {
    const site *c = &st[i];
    const int fits = fit[i];
    const size_t blocks_s = (left_s + qs - 1) / qs;
    int large = p->start != TB_START_RANDOM
                    ? left_l > 0 && !small_here[i]
                    : left_l > 0 && (!fits || !blocks_s ||
                                     uniform((uint64_t)p->seed, i, 11) *
                                             (double)(left_l + blocks_s) <
                                         (double)left_l);
    if (p->start != TB_START_RANDOM && !large && !small_here[i]) continue; /* not a chosen site */
    if (!large && !fits) continue; /* no large grain left to put here */
    used++;
    if (large) {
      put(pl, TB_LARGE, c->x, c->y, c->z);
      left_l--;
      continue;
    }
    for (int a = 0; a < q && left_s; a++)
      for (int b = 0; b < q && left_s; b++)
        for (int e = 0; e < q && left_s; e++) {
          const double off = q > 1 ? -0.5 * (dL - dS) : 0, step = 2 * o;
          put(pl, TB_SMALL, c->x + off + e * step, c->y + off + a * step, c->z + off + b * step);
          left_s--;
        }
  }
  free(st), free(fit), free(small_here);
  if (left_s || left_l)
    return tb_err_add(err, TB_EXIT_INPUT,
                      "scene.kind = mixture: the drum's %zu sites of the large grid hold %zu small "
                      "and %zu large grains less than the %zu and %zu asked (%s)",
                      nsite, left_s, left_l, want_s, want_l,
                      p->fill_fraction > 0
                          ? "scene.fill_fraction: a site holds one large grain or a block of "
                            "small ones, the grain volume of a simple cubic packing (0.52); "
                            "lower the fill or the packing"
                          : "the pulse scene's counts"),
           -1;
  (void)used;
  return 0;
}

/* fill_region with every layer cut to cap grains (the lowest sites below fill_height, each row from
 * the middle outwards); cap <= 0: every site below fill_height. The key that set cap is named in
 * the error (scene.large_per_layer or scene.small_per_layer). */
static int capped_region(placer *pl, int s, double a, double b, int from_b, int cap, tb_err *err) {
  if (cap <= 0) return fill_region(pl, s, a, b, from_b, NULL, err);
  const tb_params *p = pl->p;
  const double d = (s == TB_SMALL ? p->d_small : p->d_large) * (1.0 + p->polydispersity);
  const double sp = d * (1.0 + p->jitter);
  const long nsl = (long)layer_sites(p->drum_radius, d, sp, p->fill_height, NULL);
  const char *key = s == TB_SMALL ? "small_per_layer" : "large_per_layer";
  if (cap > nsl)
    return tb_err_add(err, TB_EXIT_INPUT,
                      "scene.%s = %d does not fit: a layer holds %ld %s grains below "
                      "scene.fill_height = %g m; lower it or raise scene.fill_height",
                      key, cap, nsl, s == TB_SMALL ? "small" : "large", p->fill_height),
           -1;
  const int nl = layer_count(a, b, d, sp);
  long *per = malloc((size_t)(nl > 0 ? nl : 1) * sizeof(long));
  if (!per) return tb_err_add(err, TB_EXIT_INPUT, "out of memory"), -1;
  for (int l = 0; l < nl; l++)
    per[l] = cap;
  const int rc = fill_region(pl, s, a, b, from_b, per, err);
  free(per);
  return rc;
}

static int build(placer *pl, tb_err *err) {
  const tb_params *p = pl->p;
  const double hl = tb_drum_of(p).hl;
  if (p->scene_kind == TB_SCENE_MIXTURE) return build_mixture(pl, err);
  if (p->scene_kind == TB_SCENE_MONO)
    return capped_region(pl, p->mono_species, -hl, hl, 0,
                         p->mono_species == TB_SMALL ? p->small_per_layer : p->large_per_layer,
                         err);
  if (p->scene_kind == TB_SCENE_MIXED) {
    /* sites of the large grid; each is small with probability small_fraction */
    placer probe = {p, pl->m, NULL, {0, 0}, -INFINITY};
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
  const double spacing = p->d_small * (1.0 + p->jitter) * (1.0 + p->polydispersity);
  const int nl = layer_count(-hp, hp, p->d_small * (1.0 + p->polydispersity), spacing);
  if (nl < 1) {
    tb_err_add(err, TB_EXIT_INPUT, "scene.pulse_length = %g m holds no layer of small grains",
               p->pulse_length);
    return -1;
  }
  long *per = malloc((size_t)nl * sizeof(long));
  if (!per) return tb_err_add(err, TB_EXIT_INPUT, "out of memory"), -1;
  if (p->pulse_count > 0 && p->pulse_count % nl == 0) {
    for (int l = 0; l < nl; l++)
      per[l] = p->pulse_count / nl;
  } else if (p->pulse_count > 0) {
    /* a count the layers do not divide: the grains go in +-y pairs (a row fills from the middle
     * outwards, so an even count per layer keeps it symmetric in y), as evenly as they go, the
     * extra pairs from the middle layer outwards on both sides (symmetric in x). Only a count
     * that no such layout holds (odd, or 2 mod 4 over an even number of layers) leaves one
     * pair or grain without its mirror image, in the middle. */
    const long pairs = p->pulse_count / 2;
    long rem = pairs % nl;
    for (int l = 0; l < nl; l++)
      per[l] = 2 * (pairs / nl);
    if (nl % 2 && rem % 2) per[nl / 2] += 2, rem--;
    for (int k = 0; rem >= 2; k++, rem -= 2) { /* mirrored layers, nearest the middle first */
      const int a = (nl - 1) / 2 - k - (nl % 2), b = nl - 1 - a;
      per[a] += 2, per[b] += 2;
    }
    if (rem) per[(nl - 1) / 2] += 2;
    if (p->pulse_count % 2) per[nl / 2] += 1;
  } else {
    const long full = (long)layer_sites(p->drum_radius, p->d_small * (1.0 + p->polydispersity),
                                        spacing, p->fill_height, NULL);
    for (int l = 0; l < nl; l++)
      per[l] = full;
  }
  int rc = fill_region(pl, TB_SMALL, -hp, hp, 0, per, err);
  free(per);
  if (rc) return -1;
  if (capped_region(pl, TB_LARGE, -hl, -hp, 1, p->large_per_layer, err)) return -1;
  return capped_region(pl, TB_LARGE, hp, hl, 0, p->large_per_layer, err);
}

int tb_scene_count(const tb_params *p, size_t count[TB_NSPECIES], tb_err *err) {
  tb_contact_model m;
  const int present[TB_NSPECIES] = {1, 1};
  tb_contact_model_init(&m, p, present);
  placer pl = {p, &m, NULL, {0, 0}, -INFINITY};
  if (build(&pl, err)) return -1;
  count[0] = pl.count[0];
  count[1] = pl.count[1];
  return 0;
}

double tb_scene_top(const tb_params *p) {
  tb_contact_model m;
  const int present[TB_NSPECIES] = {1, 1};
  tb_contact_model_init(&m, p, present);
  placer pl = {p, &m, NULL, {0, 0}, -INFINITY};
  tb_err err;
  tb_err_clear(&err);
  return build(&pl, &err) ? NAN : pl.ztop;
}

int tb_scene_build(const tb_params *p, const tb_contact_model *m, tb_grains *g, tb_err *err) {
  placer pl = {p, m, g, {0, 0}, -INFINITY};
  g->n = 0;
  return build(&pl, err);
}
