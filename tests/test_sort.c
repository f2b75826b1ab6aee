/* The Morton sort at every neighbour rebuild permutes all grain arrays together: every field keeps
 * its grain (checked by id through one build, and the cold fields through many builds of a moving
 * bed), ids stay a permutation of 0..n-1, and grains are in non-decreasing Morton rank of their
 * cell after each build. Also the per-contact state carry of the list: surviving pairs keep their
 * state (sign flipped when the pair's order swapped), new pairs start at 0. And the sort itself
 * against brute force on 1, 2, 3 and 7 threads: the permutation and the cell starts of a stable
 * sort by (rank, index), whatever the team (the parallel sort's two passes, cells.c). */
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beds.h"
#include "check.h"
#include "tumble/model/params.h"
#include "tumble/engine/scene.h"
#include "tumble/engine/sim.h"

#define W 3 /* doubles of per-contact state */

static uint64_t rng_state = 987654321;
static double rnd(void) { /* uniform in [0, 1) */
  rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(rng_state >> 11) * 0x1.0p-53;
}

/* Cold data as exact functions of the id (exact in double). */
static double fx0(uint32_t id) {
  return 1000.0 + id;
}
static double fy0(uint32_t id) {
  return -0.5 - 2.0 * id;
}
static double fz0(uint32_t id) {
  return 0.25 * id;
}
static uint8_t *species_of_id; /* species by id: the scene's, in the shuffled order of make_sim */
static int fspecies(uint32_t id) {
  return species_of_id[id];
}
/* Antisymmetric per-contact state: g(a, b) = -g(b, a), never 0 for a != b; integers below 2^53, so
 * exact however the compiler contracts the arithmetic. */
static double gstate(uint32_t a, uint32_t b, int q) {
  const int64_t d = (int64_t)a - (int64_t)b, sum = (int64_t)a + (int64_t)b;
  return (double)(d * (1 + q) * 65536 + d * sum);
}

/* Grains of a profile scene created in a shuffled order (so the first sort has work to do), with
 * x0 set from the id. */
static tb_sim *make_sim(const tb_params *p) {
  tb_err err;
  tb_err_clear(&err);
  size_t c[TB_NSPECIES];
  if (tb_scene_count(p, c, &err)) {
    CHECK(0, "count: %s", err.msg);
    return NULL;
  }
  const size_t n = c[0] + c[1];
  const int present[TB_NSPECIES] = {1, 1};
  tb_contact_model m;
  tb_contact_model_init(&m, p, present);
  tb_grains sites;
  if (tb_grains_alloc(&sites, n, &err) || tb_scene_build(p, &m, &sites, &err)) {
    CHECK(0, "build: %s", err.msg);
    return NULL;
  }
  uint32_t *order = malloc(n * sizeof *order);
  for (size_t i = 0; i < n; i++)
    order[i] = (uint32_t)i;
  for (size_t i = n - 1; i > 0; i--) {
    size_t k = (size_t)(rnd() * (double)(i + 1));
    uint32_t t = order[i];
    order[i] = order[k], order[k] = t;
  }
  free(species_of_id);
  species_of_id = malloc(n);
  for (size_t i = 0; i < n; i++)
    species_of_id[i] = sites.species[order[i]];
  tb_sim *s = malloc(sizeof *s);
  if (tb_sim_init_custom(s, p, n, present, &err)) {
    CHECK(0, "init: %s", err.msg);
    return NULL;
  }
  for (size_t i = 0; i < n; i++) {
    const size_t k = order[i];
    const double v = 0.2;
    tb_sim_set_grain(s, i, fspecies((uint32_t)i), sites.x[k], sites.y[k], sites.z[k],
                     v * (rnd() - 0.5), v * (rnd() - 0.5), v * (rnd() - 0.5));
    s->g.x0[i] = fx0((uint32_t)i), s->g.y0[i] = fy0((uint32_t)i), s->g.z0[i] = fz0((uint32_t)i);
  }
  free(order);
  tb_grains_free(&sites);
  return s;
}

/* Cold fields and the id permutation. Returns the number of bad grains. */
static size_t check_cold(const tb_sim *s, const char *when) {
  const tb_grains *g = &s->g;
  const size_t n = g->n;
  unsigned char *seen = calloc(n, 1);
  size_t bad = 0, bad_perm = 0;
  for (size_t i = 0; i < n; i++) {
    const uint32_t id = g->id[i];
    if (id >= n || seen[id]) {
      bad_perm++;
      continue;
    }
    seen[id] = 1;
    const int sp = fspecies(id);
    const int ok = g->x0[i] == fx0(id) && g->y0[i] == fy0(id) && g->z0[i] == fz0(id) &&
                   g->species[i] == sp && g->rad[i] == s->model.radius[sp] &&
                   g->inv_mass[i] == 1.0 / s->model.mass[sp] &&
                   g->inv_inertia[i] == 1.0 / s->model.inertia[sp];
    if (!ok && bad++ < 3)
      fprintf(stderr,
              "%s: grain at %zu (id %u): x0 %g, species %d, radius %g do not match the id\n", when,
              i, id, g->x0[i], g->species[i], g->rad[i]);
  }
  free(seen);
  CHECK(bad_perm == 0, "%s: ids are not a permutation of 0..n-1 (%zu repeats or out of range)",
        when, bad_perm);
  CHECK(bad == 0, "%s: %zu grains lost their cold data", when, bad);
  return bad + bad_perm;
}

/* Right after a build: grains in non-decreasing Morton rank of their cell; cell slices match. */
static void check_order(const tb_sim *s, const char *when) {
  const tb_grains *g = &s->g;
  const tb_cells *c = &s->cells;
  size_t bad = 0, bad_slice = 0, bad_gcell = 0;
  uint32_t prev = 0;
  for (size_t i = 0; i < g->n; i++) {
    const uint32_t lin = tb_cells_index(c, g->x[i], g->y[i], g->z[i]);
    const uint32_t r = c->rank_of_cell[lin];
    if (i > 0 && r < prev) bad++;
    if (!(c->start[r] <= i && i < c->start[r + 1])) bad_slice++;
    if (c->gcell[i] != lin) bad_gcell++;
    prev = r;
  }
  CHECK(bad == 0, "%s: %zu grains out of Morton order", when, bad);
  CHECK(bad_slice == 0, "%s: %zu grains outside their cell's slice", when, bad_slice);
  CHECK(bad_gcell == 0, "%s: %zu grains with a stale cells.gcell", when, bad_gcell);
  CHECK(c->start[c->ncell] == g->n, "%s: cell slices hold %u grains, not %zu", when,
        c->start[c->ncell], g->n);
}

/* 1. One build on a shuffled bed: every field (hot and cold) follows its grain. */
static void test_one_build(const tb_params *p) {
  tb_sim *s = make_sim(p);
  if (!s) return;
  tb_grains *g = &s->g;
  const size_t n = g->n;
  /* hot fields as functions of the id (positions stay those of the scene) */
#define HOT(X)                                                                                     \
  X(vx, 1)                                                                                         \
  X(vy, 2)                                                                                         \
  X(vz, 3) X(wx, 4) X(wy, 5) X(wz, 6) X(px, 7) X(py, 8) X(pz, 9) X(qx, 10) X(qy, 11) X(qz, 12)
#define SET(f, k) g->f[i] = (k)*1e3 + (double)g->id[i];
  for (size_t i = 0; i < n; i++) {
    HOT(SET)
    for (int c = 0; c < 6; c++) /* the force record's columns */
      tb_grains_force(g, i)[c] = (13 + c) * 1e3 + (double)g->id[i];
  }
  double *px = malloc(3 * n * sizeof(double));
  for (size_t i = 0; i < n; i++)
    px[3 * g->id[i]] = g->x[i], px[3 * g->id[i] + 1] = g->y[i], px[3 * g->id[i] + 2] = g->z[i];
  tb_err err;
  tb_err_clear(&err);
  CHECK(tb_nlist_build(&s->nl, &s->cells, g, 0, &err) == 0, "build: %s", err.msg);
  size_t moved = 0, bad_hot = 0, bad_xb = 0;
  for (size_t i = 0; i < n; i++) {
    const uint32_t id = g->id[i];
    moved += s->cells.perm[i] != i;
    if (id >= n) continue;
    if (g->x[i] != px[3 * id] || g->y[i] != px[3 * id + 1] || g->z[i] != px[3 * id + 2]) bad_hot++;
#define CMP(f, k)                                                                                  \
  if (g->f[i] != (k)*1e3 + (double)id) bad_hot++;
    HOT(CMP)
    for (int c = 0; c < 6; c++)
      if (tb_grains_force(g, i)[c] != (13 + c) * 1e3 + (double)id) bad_hot++;
    if (g->xb[i] != g->x[i] || g->yb[i] != g->y[i] || g->zb[i] != g->z[i]) bad_xb++;
  }
  CHECK(moved > n / 2, "the sort moved only %zu of %zu shuffled grains", moved, n);
  CHECK(bad_hot == 0, "%zu hot fields lost their grain in the sort", bad_hot);
  CHECK(bad_xb == 0, "%zu grains whose build position xb is not their position", bad_xb);
  check_cold(s, "after one build");
  check_order(s, "after one build");
  printf("one build: %zu of %zu grains moved by the sort\n", moved, n);
  free(px);
  tb_sim_free(s);
  free(s);
}

typedef struct pairset { /* the previous list by ids: oriented keys (id of i << 32 | id of j) */
  uint64_t *key;
  size_t n;
} pairset;
static int cmp_u64(const void *a, const void *b) {
  const uint64_t p = *(const uint64_t *)a, q = *(const uint64_t *)b;
  return p < q ? -1 : p > q;
}
static uint64_t okey(uint32_t a, uint32_t b) {
  return (uint64_t)a << 32 | b;
}
static int has(const pairset *ps, uint64_t key) {
  return bsearch(&key, ps->key, ps->n, sizeof key, cmp_u64) != NULL;
}
static void record_pairs(const tb_sim *s, pairset *ps) {
  ps->n = 0;
  for (size_t i = 0; i < s->g.n; i++)
    for (uint32_t k = s->nl.start[i]; k < s->nl.start[i + 1]; k++)
      ps->key[ps->n++] = okey(s->g.id[i], s->g.id[s->nl.j[k]]);
  qsort(ps->key, ps->n, sizeof *ps->key, cmp_u64);
}
/* state of the pair stored as (i, j) = g(id_i, id_j) */
static void set_states(tb_sim *s) {
  for (size_t i = 0; i < s->g.n; i++)
    for (uint32_t k = s->nl.start[i]; k < s->nl.start[i + 1]; k++)
      for (int q = 0; q < W; q++)
        s->nl.state[(size_t)k * W + q] = gstate(s->g.id[i], s->g.id[s->nl.j[k]], q);
}

/* 2. Many builds of a moving bed: cold data, order, and per-contact state carried by id. */
static void test_many_builds(const tb_params *p) {
  tb_sim *s = make_sim(p);
  if (!s) return;
  tb_err err;
  tb_err_clear(&err);
  const size_t n = s->g.n;
  /* the engine's list has no state (SPEC §2 laws): give it 3 doubles per pair */
  tb_nlist_free(&s->nl);
  CHECK(tb_nlist_init(&s->nl, n, s->p.skin, s->p.max_neighbors, W, &err) == 0, "%s", err.msg);
  if (tb_sim_start(s, &err)) {
    CHECK(0, "start: %s", err.msg);
    return;
  }
  check_cold(s, "after the first build");
  check_order(s, "after the first build");
  size_t zero_first = 0;
  for (size_t k = 0; k < s->nl.npairs * W; k++)
    zero_first += s->nl.state[k] == 0.0;
  CHECK(zero_first == s->nl.npairs * W, "first build: %zu of %zu state values not 0",
        s->nl.npairs * W - zero_first, s->nl.npairs * W);
  pairset prev = {malloc((size_t)s->p.max_neighbors * n * sizeof(uint64_t)), 0};
  record_pairs(s, &prev);
  set_states(s);
  long builds = s->nl.builds, checked_builds = 0;
  size_t kept = 0, swapped = 0, fresh = 0, bad_kept = 0, bad_fresh = 0;
  const long nsteps = 3000;
  for (long step = 0; step < nsteps && tb_test_failures == 0; step++) {
    if (tb_sim_run(s, 1, &err)) {
      CHECK(0, "run stopped at step %ld: %s", s->step, err.msg);
      break;
    }
    if (s->nl.builds == builds) continue;
    builds = s->nl.builds;
    checked_builds++;
    char when[64];
    snprintf(when, sizeof when, "build %ld (step %ld)", builds, s->step);
    if (check_cold(s, when)) break;
    check_order(s, when);
    for (size_t i = 0; i < n; i++)
      for (uint32_t k = s->nl.start[i]; k < s->nl.start[i + 1]; k++) {
        const uint32_t a = s->g.id[i], b = s->g.id[s->nl.j[k]];
        const double *st = s->nl.state + (size_t)k * W;
        const int same = has(&prev, okey(a, b)), swap = has(&prev, okey(b, a));
        int good = 1;
        if (same || swap) {
          /* stored before as (a, b) with g(a, b), or as (b, a) with g(b, a) = -g(a, b) and
           * flipped by the carry: either way the state of (a, b) is g(a, b) */
          kept++, swapped += swap;
          for (int q = 0; q < W; q++)
            good &= st[q] == gstate(a, b, q);
          if (!good && bad_kept++ < 3)
            fprintf(stderr, "%s: pair (%u, %u)%s carried state %g, want %g\n", when, a, b,
                    swap ? " (order swapped)" : "", st[0], gstate(a, b, 0));
        } else {
          fresh++;
          for (int q = 0; q < W; q++)
            good &= st[q] == 0.0;
          if (!good && bad_fresh++ < 3)
            fprintf(stderr, "%s: new pair (%u, %u) starts with state %g, want 0\n", when, a, b,
                    st[0]);
        }
      }
    record_pairs(s, &prev);
    set_states(s);
  }
  printf("%zu grains, %ld steps, %ld builds checked: %zu surviving pairs (%zu swapped order), "
         "%zu new pairs\n",
         n, s->step, checked_builds, kept, swapped, fresh);
  CHECK(checked_builds >= 20, "only %ld builds in %ld steps: the bed hardly moved", checked_builds,
        s->step);
  CHECK(kept > 1000 && swapped > 50 && fresh > 100,
        "too few surviving (%zu), swapped (%zu) or new (%zu) pairs to test the carry", kept,
        swapped, fresh);
  CHECK(bad_kept == 0, "%zu surviving pairs carried the wrong state", bad_kept);
  CHECK(bad_fresh == 0, "%zu new pairs did not start at 0", bad_fresh);
  free(prev.key);
  tb_sim_free(s);
  free(s);
}

typedef struct ranked {
  uint32_t rank, i;
} ranked;
static int by_rank_then_index(const void *a, const void *b) {
  const ranked *p = a, *q = b;
  if (p->rank != q->rank) return p->rank < q->rank ? -1 : 1;
  return p->i < q->i ? -1 : p->i > q->i;
}

/* 3. tb_cells_sort against a brute-force stable sort, for beds that leave layers empty, crowd one
 * cell, put grains outside the grid (clamped) and hold fewer grains than threads. */
static void test_sort_brute(void) {
  const size_t sizes[] = {0, 1, 5, 3000, 40000};
  for (size_t si = 0; si < sizeof sizes / sizeof *sizes; si++) {
    const size_t n = sizes[si];
    tb_cells c;
    tb_err err = {0};
    if (tb_cells_init(&c, 0.3, 0.1, 0.011, n, &err)) {
      CHECK(0, "tb_cells_init failed");
      return;
    }
    double *x = malloc((n + 1) * sizeof *x), *y = malloc((n + 1) * sizeof *y),
           *z = malloc((n + 1) * sizeof *z);
    ranked *want = malloc((n + 1) * sizeof *want);
    for (size_t i = 0; i < n; i++) {
      const double u = rnd();
      /* a third in x < -0.1 only (the rest of the layers sparse), some in one cell, a few outside */
      x[i] = u < 0.33 ? -0.3 + 0.2 * rnd() : (u < 0.4 ? 0.05 : -0.35 + 0.7 * rnd());
      y[i] = u < 0.4 && u >= 0.33 ? 0.01 : -0.12 + 0.24 * rnd();
      z[i] = -0.12 + 0.24 * rnd();
      want[i].rank = c.rank_of_cell[tb_cells_index(&c, x[i], y[i], z[i])], want[i].i = (uint32_t)i;
    }
    qsort(want, n, sizeof *want, by_rank_then_index);
    c.parallel_sort_min = 2; /* the parallel sort on 2, 3 and 7 threads, the serial one on 1 */
    const int teams[] = {1, 2, 3, 7};
    for (int ti = 0; ti < 4; ti++) {
      omp_set_num_threads(teams[ti]);
      tb_cells_sort(&c, n, x, y, z);
      size_t bad_perm = 0, bad_start = 0, bad_gcell = 0;
      for (size_t k = 0; k < n; k++) {
        if (c.perm[k] != want[k].i) bad_perm++;
        if (c.gcell[k] != tb_cells_index(&c, x[want[k].i], y[want[k].i], z[want[k].i])) bad_gcell++;
      }
      size_t k = 0; /* start[r] = the first sorted grain of rank >= r */
      for (size_t r = 0; r <= c.ncell; r++) {
        while (k < n && want[k].rank < r)
          k++;
        if (c.start[r] != k) bad_start++;
      }
      CHECK(bad_perm == 0 && bad_start == 0 && bad_gcell == 0,
            "sort of %zu grains on %d threads: %zu permutation entries, %zu cell starts, %zu cells "
            "differ from the brute-force stable sort",
            n, teams[ti], bad_perm, bad_start, bad_gcell);
    }
    omp_set_num_threads(1);
    free(x), free(y), free(z), free(want);
    tb_cells_free(&c);
  }
}

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  /* The bidisperse bed (beds.h), stirred with random velocities of up to 0.1 m/s: a rebuild every
   * few tens of steps. */
  tb_profile prof;
  tb_params_defaults(&prof);
  tb_params *p = &prof.p;
  bidisperse_bed(p);
  test_one_build(p);
  test_many_builds(p);
  test_sort_brute();
  free(species_of_id);
  TEST_DONE();
}
