/* The walls' batch (engine/walls.c, tb_walls_grains: vector loops) against the
 * grain-by-grain kernel (tb_walls_grain), bit for bit, on every vector path this CPU runs:
 * grains that touch the cylinder, a plate, both (the drum's corners) and neither (near, not
 * touching), both species, rotating and resting plates, each grain's force record holding a
 * force already (the pairs' or a -0 that a + 0 would turn into +0), batches of 1 to
 * TB_WALLS_BATCH grains in any order; for the paper's law and the general laws (Hertz-Mindlin,
 * linear + spring, Hertz + dashpot), the springs' wall histories read only when stamped in the
 * previous step or this one, and written and stamped once per contact. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "tumble/contact/laws.h"
#include "tumble/engine/drum.h"
#include "tumble/engine/isa.h"
#include "tumble/engine/kernels.h"
#include "tumble/model/params.h"

enum { N = 1500 };

static uint64_t rng = 0x9e3779b97f4a7c15ULL;
static double uni(void) { /* [0, 1) */
  rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
  return (double)(rng >> 11) * 0x1.0p-53;
}

/* N grains at and near the walls; counts of those touching the cylinder, a plate, both */
static void place(tb_grains *g, const tb_contact_model *m, const tb_drum *d, int touch[3]) {
  g->n = N;
  touch[0] = touch[1] = touch[2] = 0;
  for (size_t i = 0; i < N; i++) {
    const int sp = (int)(uni() < 0.5);
    const double r = m->radius[sp];
    g->species[i] = (uint8_t)sp, g->id[i] = (uint32_t)i, g->rad[i] = r;
    g->inv_mass[i] = 1 / m->mass[sp], g->inv_inertia[i] = 1 / m->inertia[sp];
    /* the centre within -0.5 r .. +0.4 r of touching the cylinder, a plate or both */
    const int where = (int)(4 * uni()); /* 0 cylinder, 1 plate, 2 corner, 3 inside, near */
    const double a = 2 * TB_PI * uni(), s = r * (0.4 - 0.9 * uni());
    double rho = (d->R - r + s), x = (2 * uni() - 1) * 0.8 * d->hl;
    if (where == 1 || where == 2) x = (uni() < 0.5 ? 1 : -1) * (d->hl - r + r * (0.4 - 0.9 * uni()));
    if (where == 1) rho = (d->R - 2 * r) * sqrt(uni());
    if (where == 3) rho = d->R - r - 0.01 * r, x = 0.5 * (2 * uni() - 1) * d->hl;
    g->x[i] = x, g->y[i] = rho * cos(a), g->z[i] = rho * sin(a);
    g->px[i] = 0.3 * (2 * uni() - 1), g->py[i] = 0.3 * (2 * uni() - 1), g->pz[i] = 0.3 * (2 * uni() - 1);
    g->qx[i] = 50 * (2 * uni() - 1), g->qy[i] = 50 * (2 * uni() - 1), g->qz[i] = 50 * (2 * uni() - 1);
    g->vx[i] = g->px[i], g->vy[i] = g->py[i], g->vz[i] = g->pz[i];
    g->wx[i] = g->qx[i], g->wy[i] = g->qy[i], g->wz[i] = g->qz[i];
    double *f = tb_grains_force(g, i);
    for (int c = 0; c < 6; c++) /* a force already there, or a -0 */
      f[c] = uni() < 0.3 ? -0.0 : 1e-3 * (2 * uni() - 1);
    if (g->hcx) { /* histories: displacements stamped at steps 0, 5 (ended: read as 0), 6 or 7
                   * (live, at the walls' step 7) */
      static const double stamps[4] = {0, 5, 6, 7};
      const double s = 1e-6 * r;
      double *hist[6] = {g->hcx, g->hcy, g->hcz, g->hpx, g->hpy, g->hpz};
      for (int c = 0; c < 6; c++)
        hist[c][i] = s * (2 * uni() - 1);
      g->hcs[i] = stamps[(int)(4 * uni())], g->hps[i] = stamps[(int)(4 * uni())];
    }
    const double rr = sqrt(g->y[i] * g->y[i] + g->z[i] * g->z[i]);
    const int cyl = rr + r > d->R, pl = fabs(x) + r > d->hl;
    touch[0] += cyl && !pl, touch[1] += pl && !cyl, touch[2] += cyl && pl;
  }
}

/* The two ways on copies of g, idx in a shuffled order cut into batches of up to `batch`: how many
 * of the arrays (ratios, force records, histories) differ in any bit */
static size_t compare(const tb_walls *w, const tb_grains *g, tb_grains *a, tb_grains *b,
                      int batch) {
  uint32_t idx[N];
  for (uint32_t i = 0; i < N; i++)
    idx[i] = i;
  for (int i = N - 1; i > 0; i--) { /* any order: each grain's walls are its own */
    const int j = (int)(uni() * (i + 1));
    const uint32_t t = idx[i];
    idx[i] = idx[j], idx[j] = t;
  }
  tb_grains_copy(a, g), tb_grains_copy(b, g);
  memcpy(a->f, g->f, N * TB_FORCE_RECORD * sizeof(double));
  memcpy(b->f, g->f, N * TB_FORCE_RECORD * sizeof(double));
  double ra[N], rb[N];
  for (int e = 0; e < N; e++)
    ra[e] = tb_walls_grain(w, a, idx[e]);
  for (int e0 = 0; e0 < N; e0 += batch)
    tb_walls_grains(w, b, idx + e0, N - e0 < batch ? N - e0 : batch, rb + e0);
  size_t bad = memcmp(ra, rb, sizeof ra) != 0;
  bad += memcmp(a->f, b->f, N * TB_FORCE_RECORD * sizeof(double)) != 0;
  if (a->hcx) {
#define SAME(f) bad += memcmp(a->f, b->f, N * sizeof(double)) != 0;
    TB_GRAINS_HISTORY_FIELDS(SAME)
#undef SAME
  }
  return bad;
}

int main(void) {
  const char *names[TB_ISA_MAX];
  int runs[TB_ISA_MAX];
  const int np = tb_isa_paths(names, runs);
  /* contact.normal, contact.tangential (NULL: the defaults, the paper's law) */
  static const char *laws[][3] = {{"the paper's", NULL, NULL},
                                  {"Hertz-Mindlin", "hertz", "spring"},
                                  {"linear + spring", "linear", "spring"},
                                  {"Hertz + dashpot", "hertz", NULL}};
  enum { NLAWS = sizeof laws / sizeof laws[0] };
  int paths = 0;
  for (int k = 0; k < np; k++) {
    if (!runs[k]) continue;
    tb_err err;
    tb_err_clear(&err);
    CHECK(tb_isa_select(names[k], &err) == 0, "selecting %s: %s", names[k], err.msg);
    paths++;
    for (int law = 0; law < NLAWS; law++)
      for (int fixed = 0; fixed < 2; fixed++) {
        tb_profile prof;
        tb_params_defaults(&prof);
        char set[64];
        if (laws[law][1]) {
          snprintf(set, sizeof set, "contact.normal=%s", laws[law][1]);
          CHECK(tb_params_set(&prof, set, &err) == 0, "%s: %s", laws[law][0], err.msg);
        }
        if (laws[law][2]) {
          snprintf(set, sizeof set, "contact.tangential=%s", laws[law][2]);
          CHECK(tb_params_set(&prof, set, &err) == 0, "%s: %s", laws[law][0], err.msg);
        }
        prof.p.plates = fixed ? TB_PLATES_FIXED : prof.p.plates;
        const int present[TB_NSPECIES] = {1, 1};
        tb_contact_model m;
        tb_contact_model_init(&m, &prof.p, present);
        const tb_drum d = tb_drum_of(&prof.p);
        static tb_grains g, a, b;
        CHECK(tb_grains_alloc(&g, N, &err) == 0 && tb_grains_alloc(&a, N, &err) == 0 &&
                  tb_grains_alloc(&b, N, &err) == 0,
              "alloc: %s", err.msg);
        if (m.history)
          CHECK(tb_grains_alloc_history(&g, &err) == 0 && tb_grains_alloc_history(&a, &err) == 0 &&
                    tb_grains_alloc_history(&b, &err) == 0,
                "history: %s", err.msg);
        int touch[3];
        place(&g, &m, &d, touch);
        const tb_walls w = {.drum = d, .dt = m.dt, .step = 7, .wall = m.wall, .plate = m.plate,
                            .law = m.law, .general = m.general, .history = m.history,
                            .rolling = m.rolling};
        const int batches[] = {1, 5, 8, 37, TB_WALLS_BATCH};
        for (int q = 0; q < 5; q++) {
          const size_t bad = compare(&w, &g, &a, &b, batches[q]);
          CHECK(bad == 0,
                "path %s, law %s, plates %s, batches of %d: %zu of the arrays (the ratios, the "
                "force records, the histories) differ from tb_walls_grain's",
                names[k], laws[law][0], fixed ? "at rest" : "turning", batches[q], bad);
        }
        CHECK(touch[0] > 100 && touch[1] > 100 && touch[2] > 50,
              "the grains cover the walls: %d on the cylinder, %d on a plate, %d on both",
              touch[0], touch[1], touch[2]);
        if (k == 0 && law == 0 && !fixed)
          printf("%d grains on the cylinder, %d on a plate, %d on both, %d near but apart\n",
                 touch[0], touch[1], touch[2], N - touch[0] - touch[1] - touch[2]);
        tb_grains_free(&g), tb_grains_free(&a), tb_grains_free(&b);
      }
    printf("vector path %s: the batch gives tb_walls_grain's bits (the paper's law, "
           "Hertz-Mindlin, linear + spring, Hertz + dashpot; plates turning and at rest)\n",
           names[k]);
  }
  CHECK(paths > 0, "no vector path runs here");
  TEST_DONE();
}
