/* Results independent of the thread count, bit for bit: the demo scene (about 2 500 grains falling
 * from the grid into a bed, many contacts and neighbour rebuilds) run for 2 000 steps on 1, 2 and 3
 * threads, unpinned and pinned one thread per core, and on 7 threads unpinned, must give identical
 * positions, velocities and angular velocities of every grain (compared by id, with memcmp: no
 * tolerance). Also the same run in calls of 7 steps: inside one tb_sim_run call a step's second
 * half kick is fused with the next step's first (sim.c), and a call ends with the second kick
 * alone; both must give the same bits. The thread ranges are re-cut from each thread's measured
 * speed at every list build, so each multi-thread run also uses its own sequence of partitions.
 */
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "tumble/model/params.h"
#include "tumble/engine/sim.h"
#include "tumble/sys/topology.h"

enum { NF = 9 };

/* Run the scene on nthreads threads and return the state in id order (NF arrays of n). */
static double *run_once(const tb_params *p, int nthreads, int bind, long steps, long chunk,
                        size_t *n_out, long *builds, size_t *contacts) {
  tb_err err;
  tb_err_clear(&err);
  char pin[1024];
  tb_topology_bind_threads(nthreads, bind, pin, sizeof pin, NULL);
  omp_set_num_threads(nthreads);
  tb_sim *s = malloc(sizeof *s);
  int rc = tb_sim_init(s, p, &err);
  for (long done = 0; rc == 0 && done < steps; done += chunk)
    rc = tb_sim_run(s, steps - done < chunk ? steps - done : chunk, &err);
  if (rc) {
    CHECK(0, "%d threads: %s", nthreads, err.msg);
    free(s);
    return NULL;
  }
  /* the thread ranges (re-cut from measured speeds at every list build, so they differ from run
   * to run): contiguous, covering every block once, speeds within the clamp */
  if (nthreads > 1) {
    CHECK(s->part_nt == nthreads, "%d threads: the partition is for %d", nthreads, s->part_nt);
    if (s->part_nt == nthreads) {
      int ok = s->part[0] == 0 && s->part[nthreads] == s->nblocks;
      double vsum = 0;
      for (int t = 0; t < nthreads; t++) {
        ok &= s->part[t] <= s->part[t + 1];
        ok &= s->tstat[t].speed >= 0.25 && s->tstat[t].speed <= 4.0;
        vsum += s->tstat[t].speed;
      }
      CHECK(ok && vsum > 0.5 * nthreads && vsum < 2.0 * nthreads,
            "%d threads: bad partition (first %d, last %d of %d blocks, speeds sum %g)", nthreads,
            s->part[0], s->part[nthreads], s->nblocks, vsum);
    }
  }
  const tb_grains *g = &s->g;
  const size_t n = g->n;
  double *out = malloc(NF * n * sizeof *out);
  const double *f[NF] = {g->x, g->y, g->z, g->vx, g->vy, g->vz, g->wx, g->wy, g->wz};
  for (size_t i = 0; i < n; i++)
    for (int q = 0; q < NF; q++)
      out[q * n + g->id[i]] = f[q][i];
  *n_out = n, *builds = s->nl.builds, *contacts = s->contacts;
  printf("%d threads, pinning %s: %zu grains, step %ld, %ld builds, %zu contacts\n", nthreads, pin,
         n, s->step, s->nl.builds, s->contacts);
  tb_sim_free(s);
  free(s);
  return out;
}

/* Arguments: --set assignments over the demo scene, e.g. contact.tangential=spring (ctest runs
 * the paper's law and Hertz with the tangential spring, whose per-contact history is updated by
 * the thread that owns each pair's block and carried across every rebuild). */
int main(int argc, char **argv) {
  tb_profile prof;
  tb_err err;
  tb_err_clear(&err);
  tb_params_defaults(&prof);
  /* the demo scene (profiles/demo.ini) */
  const char *sets[] = {"drum.length=0.1", "scene.kind=pulse", "scene.pulse_length=0.02",
                        "scene.pulse_count=1648"};
  for (size_t k = 0; k < sizeof sets / sizeof *sets; k++)
    tb_params_set(&prof, sets[k], &err);
  for (int k = 1; k < argc; k++) {
    tb_params_set(&prof, argv[k], &err);
    printf("law: %s\n", argv[k]);
  }
  CHECK(err.count == 0, "profile: %s", err.msg);
  if (err.count) TEST_DONE();
  const long steps = 2000;
  size_t n0 = 0, n = 0, contacts = 0;
  long builds = 0;
  double *ref = run_once(&prof.p, 1, TB_BIND_NONE, steps, steps, &n0, &builds, &contacts);
  CHECK(ref != NULL, "reference run failed");
  if (!ref) TEST_DONE();
  /* the comparison means something only if the bed is dense and the list was rebuilt */
  CHECK(contacts > n0 / 2, "only %zu contacts among %zu grains", contacts, n0);
  CHECK(builds >= 5, "only %ld neighbour builds", builds);
  const char *names[NF] = {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"};
  /* 7 threads (unpinned only): ranges of one or two layers, so the ordering of the boundary blocks
   * (pairs.c) is exercised between every pair of neighbouring threads */
  const int threads[] = {1, 2, 3, 7};
  for (int bind = TB_BIND_NONE; bind <= TB_BIND_CORES + 1; bind++) /* last: 2 threads, chunks */
    for (int t = 0; t < 4; t++) {
      if (bind == TB_BIND_NONE && threads[t] == 1) continue; /* the reference */
      if (bind != TB_BIND_NONE && threads[t] == 7) continue;
      if (bind == TB_BIND_CORES + 1 && threads[t] != 2) continue;
      const int chunked = bind == TB_BIND_CORES + 1;
      double *got = run_once(&prof.p, threads[t], chunked ? TB_BIND_NONE : bind, steps,
                             chunked ? 7 : steps, &n, &builds, &contacts);
      if (!got) continue;
      CHECK(n == n0, "%zu grains, want %zu", n, n0);
      for (int q = 0; q < NF && n == n0; q++) {
        size_t diff = 0, first = 0;
        for (size_t i = 0; i < n; i++)
          if (memcmp(&got[q * n + i], &ref[q * n + i], sizeof(double)) != 0)
            if (diff++ == 0) first = i;
        CHECK(diff == 0,
              "%d threads, %s: %s differs from the 1-thread run for %zu grains (first: id %zu, "
              "%.17g vs %.17g)",
              threads[t],
              chunked ? "in calls of 7 steps"
              : bind  ? "pinned"
                      : "unpinned",
              names[q], diff, first, diff ? got[q * n + first] : 0.0,
              diff ? ref[q * n + first] : 0.0);
      }
      free(got);
    }
  free(ref);
  TEST_DONE();
}
