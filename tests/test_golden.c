/* Same bits, one set for every build: a fixed scene (the demo, realisation seed 3: 2 464 grains
 * falling from the grid into a bed, thousands of contacts, list rebuilds and Morton reorders),
 * 1 500 steps, for the paper's law and the three other laws (linear + tangential spring, Hertz +
 * dashpot, Hertz-Mindlin), and two with the rolling part on, on 1, 2 and 3 threads. The checksum (FNV-1a over the bits of every
 * grain's position, velocity and angular velocity in id order, then of every listed pair's
 * spring displacement by the pair's ids) must equal the stored one.
 *
 * Why the stored sums hold on any host: every build compiles with -ffp-contract=off (no fused
 * multiply-add is introduced by the compiler: ISO C11 mode does not contract, and CMakeLists.txt
 * says so explicitly) and every vector path (AVX-512
 * intrinsics, omp simd, scalar) computes each pair with the same IEEE operations in the same
 * order, so the AVX-512 build, a -march=x86-64-v3 build and a baseline x86-64 build give the
 * same bits (checked when the sums were stored, and by CI's portable build, scripts/test.sh).
 * A physics change moves them: the test fails unless the sums are stored anew, on purpose
 * (test_golden --print prints them in this file's format).
 * The binary's other vector paths (engine/isa.h: x86-64, x86-64-v3, x86-64-v4, chosen at run time)
 * that this CPU runs go through every law too, on 2 threads: the same sums as the path in use.
 * TUMBLE_GOLDEN_SKIP=1 skips the comparison (a build with other flags, e.g. the sanitizers). */
#define _POSIX_C_SOURCE 200809L
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beds.h"
#include "check.h"
#include "tumble/model/params.h"
#include "tumble/engine/isa.h"
#include "tumble/engine/sim.h"

static const struct {
  const char *name, *normal, *tangential, *rolling; /* rolling: contact.rolling_friction */
  uint64_t sum; /* stored: see the header */
} LAWS[] = {
    /* stored 2026-12-21 (issue 34: the cells' order by tile colour inside a layer, cells.h, a new
     * summation order) from the dispatch build's three paths (x86-64, x86-64-v3, x86-64-v4: the
     * same sums) on an AMD EPYC Zen 5, and from the range and the tiled schedules alike */
    {"paper", "linear", "explicit", "0", 0x27d7d79c262c8ca9ULL},
    {"linear+spring", "linear", "spring", "0", 0xe6f1035a72cecfffULL},
    {"hertz", "hertz", "explicit", "0", 0xd4017caae7f97eefULL},
    {"hertz-mindlin", "hertz", "spring", "0", 0xe505d4490942fa38ULL},
    /* the rolling part (issue 32) */
    {"paper+rolling", "linear", "explicit", "0.05", 0x1af626c91801da74ULL},
    {"mindlin+rolling", "hertz", "spring", "0.05", 0xc8186aa192a56c3dULL},
};
enum { NLAWS = sizeof LAWS / sizeof LAWS[0], STEPS = 1500 };

static uint64_t fnv(uint64_t h, const void *p, size_t n) {
  const unsigned char *c = p;
  for (size_t i = 0; i < n; i++)
    h = (h ^ c[i]) * 0x100000001b3ULL;
  return h;
}

typedef struct pairsum {
  uint32_t a, b;
  double x[3];
} pairsum;
static int pair_cmp(const void *u, const void *v) {
  const pairsum *p = u, *q = v;
  if (p->a != q->a) return p->a < q->a ? -1 : 1;
  return p->b < q->b ? -1 : p->b > q->b;
}

static uint64_t checksum(const tb_sim *s) {
  const tb_grains *g = &s->g;
  const size_t n = g->n;
  double *st = malloc(9 * n * sizeof *st);
  const double *f[9] = {g->x, g->y, g->z, g->vx, g->vy, g->vz, g->wx, g->wy, g->wz};
  for (size_t i = 0; i < n; i++)
    for (int q = 0; q < 9; q++)
      st[9 * (size_t)g->id[i] + q] = f[q][i];
  uint64_t h = fnv(0xcbf29ce484222325ULL, st, 9 * n * sizeof *st);
  free(st);
  const tb_nlist *nl = &s->nl;
  if (nl->state_width == 3 && nl->npairs) { /* every contact's spring displacement, by ids */
    pairsum *ps = malloc(nl->npairs * sizeof *ps);
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
      for (uint32_t k = nl->start[i]; k < nl->start[i + 1]; k++) {
        const double *x = nl->state + 3 * (size_t)k;
        if (x[0] == 0 && x[1] == 0 && x[2] == 0) continue;
        uint32_t a = g->id[i], b = g->id[nl->j[k]];
        double sgn = 1;
        if (a > b) { /* one orientation: the smaller id first, the vector from its side */
          const uint32_t t = a;
          a = b, b = t, sgn = -1;
        }
        ps[m++] = (pairsum){a, b, {sgn * x[0], sgn * x[1], sgn * x[2]}};
      }
    qsort(ps, m, sizeof *ps, pair_cmp);
    for (size_t k = 0; k < m; k++)
      h = fnv(h, &ps[k], sizeof ps[k]);
    h = fnv(h, &m, sizeof m);
    free(ps);
  }
  return h;
}

/* prefetch: 1 forces the pair blocks' bulk prefetch of their force lines (a bed of
 * TB_PREFETCH_LAYERS_MIN grains turns it on; this one is smaller), which must change no bit;
 * tiles: 1 runs the tiled schedule (tiles.h) on every partition, which must change no bit
 * either (and must have run: checked) */
static uint64_t run_kind(int law, int threads, int prefetch, int tiles, size_t *contacts) {
  tb_profile prof;
  demo_bed(&prof);
  prof.p.seed = 3;
  tb_err err;
  tb_err_clear(&err);
  char set[80];
  snprintf(set, sizeof set, "contact.normal=%s", LAWS[law].normal);
  tb_params_set(&prof, set, &err);
  snprintf(set, sizeof set, "contact.tangential=%s", LAWS[law].tangential);
  tb_params_set(&prof, set, &err);
  snprintf(set, sizeof set, "contact.rolling_friction=%s", LAWS[law].rolling);
  tb_params_set(&prof, set, &err);
  tb_params_set(&prof, "run.max_overlap=0.2", &err);
  omp_set_num_threads(threads);
  tb_sim *s = malloc(sizeof *s);
  uint64_t h = 0;
  if (tiles) setenv("TUMBLE_SCHEDULE", "tiles", 1);
  int bad = err.count || tb_sim_init(s, &prof.p, &err);
  unsetenv("TUMBLE_SCHEDULE");
  if (!bad) {
    s->force_prefetch_layers = prefetch;
    bad = tb_sim_run(s, STEPS, &err);
  }
  if (bad) {
    CHECK(0, "%s, %d threads: %s", LAWS[law].name, threads, err.msg);
  } else {
    if (tiles)
      CHECK(s->use_tiles && s->tiles.nunits > 4 * threads,
            "%s, %d threads: the tiled schedule did not run (%d units)", LAWS[law].name, threads,
            s->tiles.nunits);
    h = checksum(s);
    *contacts = s->contacts;
    tb_sim_free(s);
  }
  free(s);
  return h;
}

static uint64_t run(int law, int threads, int prefetch, size_t *contacts) {
  return run_kind(law, threads, prefetch, 0, contacts);
}

int main(int argc, char **argv) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  const int print = argc > 1 && strcmp(argv[1], "--print") == 0;
  const char *skip = getenv("TUMBLE_GOLDEN_SKIP");
  uint64_t first[NLAWS];
  const char *path0 = tb_isa_name();
  printf("vector path %s (%s)\n", path0, tb_isa_what());
  for (int law = 0; law < NLAWS; law++) {
    uint64_t h1 = 0;
    for (int t = 1; t <= 3; t++) {
      size_t contacts = 0;
      const uint64_t h = run(law, t, 0, &contacts);
      printf("%-14s %d thread%s: %zu contacts, checksum 0x%016llxULL\n", LAWS[law].name, t,
             t > 1 ? "s" : " ", contacts, (unsigned long long)h);
      if (t == 1) h1 = h;
      CHECK(h == h1, "%s: %d threads give 0x%016llx, 1 thread 0x%016llx", LAWS[law].name, t,
            (unsigned long long)h, (unsigned long long)h1);
    }
    { /* the big beds' prefetch of the blocks' force lines, forced on: the same bits */
      size_t contacts = 0;
      const uint64_t h = run(law, 2, 1, &contacts);
      printf("%-14s 2 threads, force lines prefetched: checksum 0x%016llxULL\n", LAWS[law].name,
             (unsigned long long)h);
      CHECK(h == h1, "%s: the prefetch of the force lines changes the bits (0x%016llx, without "
            "0x%016llx)", LAWS[law].name, (unsigned long long)h, (unsigned long long)h1);
    }
    for (int t = 1; t <= 7; t += t < 3 ? 1 : 4) { /* the tiled schedule on 1, 2, 3, 7 threads */
      size_t contacts = 0;
      const uint64_t h = run_kind(law, t, 0, 1, &contacts);
      printf("%-14s %d thread%s, tiled schedule: checksum 0x%016llxULL\n", LAWS[law].name, t,
             t > 1 ? "s" : " ", (unsigned long long)h);
      CHECK(h == h1, "%s: the tiled schedule on %d threads gives 0x%016llx, the ranges on 1 "
            "0x%016llx", LAWS[law].name, t, (unsigned long long)h, (unsigned long long)h1);
    }
    first[law] = h1;
    if (print)
      printf("    {\"%s\", \"%s\", \"%s\", \"%s\", 0x%016llxULL},\n", LAWS[law].name,
             LAWS[law].normal, LAWS[law].tangential, LAWS[law].rolling, (unsigned long long)h1);
    else if (skip && strcmp(skip, "1") == 0)
      printf("%s: the stored checksum not compared (TUMBLE_GOLDEN_SKIP=1)\n", LAWS[law].name);
    else
      CHECK(h1 == LAWS[law].sum,
            "%s: checksum 0x%016llx, stored 0x%016llx: the bits changed (a physics or an order "
            "change; store the new sums with test_golden --print only if that was the intent)",
            LAWS[law].name, (unsigned long long)h1, (unsigned long long)LAWS[law].sum);
  }
  /* the other paths this CPU runs: the same bits as the one in use */
  const char *names[TB_ISA_MAX];
  int runs[TB_ISA_MAX];
  const int np = tb_isa_paths(names, runs);
  int others = 0;
  for (int k = 0; k < np; k++) {
    if (strcmp(names[k], path0) == 0) continue;
    if (!runs[k]) {
      printf("vector path %s: not on this CPU, not tested here\n", names[k]);
      continue;
    }
    tb_err err;
    tb_err_clear(&err);
    CHECK(tb_isa_select(names[k], &err) == 0, "selecting %s: %s", names[k], err.msg);
    CHECK(strcmp(tb_isa_name(), names[k]) == 0, "selected %s, in use %s", names[k], tb_isa_name());
    others++;
    for (int law = 0; law < NLAWS; law++) {
      size_t contacts = 0;
      const uint64_t h = run(law, 2, 0, &contacts);
      printf("%-14s 2 threads, vector path %s: checksum 0x%016llxULL\n", LAWS[law].name,
             names[k], (unsigned long long)h);
      CHECK(h == first[law], "%s: path %s gives 0x%016llx, path %s 0x%016llx", LAWS[law].name,
            names[k], (unsigned long long)h, path0, (unsigned long long)first[law]);
    }
  }
  if (np > 1) {
    tb_err err;
    tb_err_clear(&err);
    CHECK(tb_isa_select(path0, &err) == 0, "back to %s: %s", path0, err.msg);
    CHECK(tb_isa_select("x86-64-v9", &err) == -1 && err.code == TB_EXIT_INPUT,
          "an unknown path is refused");
    printf("%d other vector path%s checked against %s\n", others, others == 1 ? "" : "s", path0);
  }
  TEST_DONE();
}
