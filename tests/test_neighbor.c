/* The half Verlet list of a dense moving bed against an all-pairs brute force, at many checkpoints
 * (every 100 steps and every step close to a rebuild): the list is exactly the set of pairs within
 * R_i + R_j + skin at the last build (no missed, extra or repeated pair), every pair in contact now
 * is in the list, and the contact count of the force loop equals the brute-force count; the force
 * loop's largest overlap ratio (R_i + R_j - r) / (R_i + R_j) and its pair are brute force's bit for
 * bit (the vector paths divide only where a lane may exceed the largest so far). The same checks on
 * the general laws' path (Hertz-Mindlin with its tangential spring). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "beds.h"
#include "check.h"
#include "tumble/model/params.h"
#include "tumble/engine/scene.h"
#include "tumble/engine/sim.h"

static int cmp_u64(const void *a, const void *b) {
  const uint64_t p = *(const uint64_t *)a, q = *(const uint64_t *)b;
  return p < q ? -1 : p > q;
}

static uint64_t key_of(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t)a << 32 | b : (uint64_t)b << 32 | a;
}

typedef struct stats {
  int checks, near_rebuild;
  size_t max_pairs, max_contacts;
  double max_top;
} stats;

/* One checkpoint: compare the list with brute force. */
static void check_list(const tb_sim *s, uint64_t *keys, stats *st) {
  const tb_grains *g = &s->g;
  const tb_nlist *nl = &s->nl;
  const size_t n = g->n;
  const double skin = s->p.skin;
  st->checks++;
  /* structure: monotone rows, partner index in (i, n) */
  size_t bad_row = 0, bad_j = 0;
  CHECK(nl->start[0] == 0 && nl->start[n] == nl->npairs,
        "step %ld: start[0] = %u, start[n] = %u, "
        "npairs = %zu",
        s->step, nl->start[0], nl->start[n], nl->npairs);
  for (size_t i = 0; i < n; i++) {
    if (nl->start[i + 1] < nl->start[i])
      bad_row++;
    else
      for (uint32_t k = nl->start[i]; k < nl->start[i + 1]; k++)
        if (nl->j[k] <= i || nl->j[k] >= n) bad_j++;
  }
  CHECK(bad_row == 0 && bad_j == 0, "step %ld: %zu decreasing rows, %zu partners not in (i, n)",
        s->step, bad_row, bad_j);
  if (bad_row || bad_j) return;
  /* list pairs as sorted keys: a repeated pair (in either orientation) shows as equal neighbours */
  size_t np = 0;
  for (size_t i = 0; i < n; i++)
    for (uint32_t k = nl->start[i]; k < nl->start[i + 1]; k++)
      keys[np++] = key_of((uint32_t)i, nl->j[k]);
  qsort(keys, np, sizeof *keys, cmp_u64);
  size_t dup = 0;
  for (size_t k = 1; k < np; k++)
    dup += keys[k] == keys[k - 1];
  CHECK(dup == 0, "step %ld: %zu pairs appear twice in the list", s->step, dup);
  /* brute force over all pairs: at the build positions (xb) and now (x). A pair whose squared
   * distance is within 1e-12 (relative) of the cut-off is left to either side: the list and the
   * force loop may round it differently from this loop if the compiler contracts to FMA. */
  const double amb = 1e-12;
  size_t in_range_b = 0, missed_b = 0, extra_b = 0, contacts = 0, missed_contact = 0, edge = 0;
  double top = 0.0; /* the largest overlap ratio, as the force loop computes it, and its pair */
  uint32_t top_i = UINT32_MAX, top_j = UINT32_MAX;
  for (size_t i = 0; i < n; i++) {
    const double xi = g->x[i], yi = g->y[i], zi = g->z[i], ri = g->rad[i];
    const double xbi = g->xb[i], ybi = g->yb[i], zbi = g->zb[i];
    for (size_t j = i + 1; j < n; j++) {
      const double rs = ri + g->rad[j], cut = rs + skin;
      const double bx = xbi - g->xb[j], by = ybi - g->yb[j], bz = zbi - g->zb[j];
      const double dx = xi - g->x[j], dy = yi - g->y[j], dz = zi - g->z[j];
      const double b2 = bx * bx + by * by + bz * bz, d2 = dx * dx + dy * dy + dz * dz;
      const double c2 = cut * cut, r2 = rs * rs;
      const int near_b = b2 < c2 * (1 + amb), touch = d2 < r2 * (1 + amb);
      if (!near_b && !touch) continue;
      const uint64_t key = key_of((uint32_t)i, (uint32_t)j);
      const int listed = bsearch(&key, keys, np, sizeof *keys, cmp_u64) != NULL;
      if (near_b) {
        in_range_b += listed;
        if (!listed && b2 < c2 * (1 - amb)) missed_b++;
      }
      if (r2 - d2 > 0.0) { /* the force loop's test, expression and operation order */
        const double ratio = (rs - sqrt(d2)) / rs;
        if (ratio > top) top = ratio, top_i = g->id[i], top_j = g->id[j];
      }
      if (touch) {
        const int sure = d2 < r2 * (1 - amb);
        contacts += sure, edge += !sure;
        if (!listed && sure) {
          if (missed_contact < 5)
            fprintf(stderr, "step %ld: grains %u and %u in contact, not in the list\n", s->step,
                    g->id[i], g->id[j]);
          missed_contact++;
        }
      }
    }
  }
  extra_b = np - in_range_b; /* listed pairs not within range at the build */
  double loop_top = 0.0;
  uint32_t loop_i = UINT32_MAX, loop_j = UINT32_MAX;
  for (int b = 0; b < s->nblocks; b++)
    if (s->blocks[b].max_ratio > loop_top)
      loop_top = s->blocks[b].max_ratio, loop_i = g->id[s->blocks[b].i],
      loop_j = g->id[s->blocks[b].j];
  const int same_pair = (loop_i == top_i && loop_j == top_j) || (loop_i == top_j && loop_j == top_i);
  CHECK(loop_top == top && (top == 0.0 || same_pair),
        "step %ld: the force loop's largest overlap ratio is %.17g (grains %u, %u), brute force's "
        "%.17g (grains %u, %u)",
        s->step, loop_top, loop_i, loop_j, top, top_i, top_j);
  if (top > st->max_top) st->max_top = top;
  CHECK(missed_contact == 0, "step %ld: %zu pairs in contact missing from the list", s->step,
        missed_contact);
  CHECK(missed_b == 0, "step %ld: %zu pairs within R_i + R_j + skin at the last build not listed",
        s->step, missed_b);
  CHECK(extra_b == 0, "step %ld: %zu listed pairs were beyond R_i + R_j + skin at the last build",
        s->step, extra_b);
  CHECK(s->contacts >= contacts && s->contacts <= contacts + edge,
        "step %ld: brute force finds %zu contacts (+%zu at the rounding edge), the force loop %zu",
        s->step, contacts, edge, s->contacts);
  if (np > st->max_pairs) st->max_pairs = np;
  if (contacts > st->max_contacts) st->max_contacts = contacts;
}

/* The stirred bed (law: 0 the paper's, 1 Hertz-Mindlin with its spring) for nsteps, checked
 * every 100 steps and every step close to a rebuild. */
static void run_bed(int law, long nsteps) {
  /* The bidisperse bed (beds.h), stirred with random velocities of up to 0.3 m/s (impact overlap
   * v sqrt(m_eff/k) ~ 1 % of d_S, far below the 10 % guard), so that grains cross the skin every
   * few tens of steps while the bed stays dense. */
  tb_profile prof;
  tb_params_defaults(&prof);
  tb_params *p = &prof.p;
  bidisperse_bed(p);
  if (law == 1) p->normal = TB_NORMAL_HERTZ, p->tangential = TB_TANG_SPRING;
  tb_err err;
  tb_err_clear(&err);
  tb_sim *s = malloc(sizeof *s);
  if (!s || tb_sim_init(s, p, &err)) {
    CHECK(0, "tb_sim_init: %s", err.msg);
    free(s);
    return;
  }
  const size_t n = s->g.n;
  uint64_t seed = 12345;
  for (size_t i = 0; i < n; i++) {
    double v[3];
    for (int q = 0; q < 3; q++) {
      seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
      v[q] = 0.3 * ((double)(seed >> 11) * 0x1.0p-53 * 2.0 - 1.0) / sqrt(3.0);
    }
    s->g.vx[i] = v[0], s->g.vy[i] = v[1], s->g.vz[i] = v[2];
  }
  uint64_t *keys = malloc((size_t)s->p.max_neighbors * n * sizeof *keys);
  stats st = {0};
  const double skin = s->p.skin;
  check_list(s, keys, &st); /* right after the first build */
  for (long k = 1; k <= nsteps && tb_test_failures == 0; k++) {
    if (tb_sim_run(s, 1, &err)) {
      CHECK(0, "tb_sim_run stopped at step %ld: %s", s->step, err.msg);
      break;
    }
    /* states close to a rebuild (the two largest displacements since the build sum to more than
     * 0.9 skin, the build comes at 1) are the ones where a missed pair would show */
    double m1, m2;
    tb_nlist_top2_disp2(&s->g, &m1, &m2);
    const double md = sqrt(m1) + sqrt(m2);
    const int near = md > 0.9 * skin;
    if (near || k % 100 == 0) {
      st.near_rebuild += near;
      check_list(s, keys, &st);
    }
    CHECK(md <= skin,
          "step %ld: the two largest displacements since the last build sum to %g m, "
          "beyond the skin",
          s->step, md);
  }
  printf("%s: %zu grains, %ld steps, %ld builds, %d checkpoints (%d within 0.1 skin of a "
         "rebuild), up to %zu listed pairs and %zu contacts, largest overlap %.2f %%\n",
         law ? "Hertz-Mindlin" : "paper's law", n, s->step, s->nl.builds, st.checks,
         st.near_rebuild, st.max_pairs, st.max_contacts, 100 * st.max_top);
  /* the test means something only if the bed moved and was checked near rebuilds */
  CHECK(st.max_top > 0.001, "largest overlap %g: no contact was checked", st.max_top);
  CHECK(s->nl.builds >= 20, "only %ld neighbour builds in %ld steps", s->nl.builds, s->step);
  CHECK(st.near_rebuild >= 20, "only %d checkpoints close to a rebuild", st.near_rebuild);
  CHECK(st.max_contacts > n, "only %zu contacts among %zu grains: not a dense bed", st.max_contacts,
        n);
  free(keys);
  tb_sim_free(s);
  free(s);
}

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  run_bed(0, 3000);
  run_bed(1, 1000);
  TEST_DONE();
}
