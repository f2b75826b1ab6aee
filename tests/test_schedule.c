/* The step's schedule as data (engine/schedule.h), for 1 to 64 threads on every shipped scene
 * (the profiles folder: the partition made from the real bed's block work, with equal thread speeds
 * and with random speeds in the partition's clamp 1/4..4): every block's pairs done exactly
 * once, every layer swept exactly once and only after the blocks that write it, of two blocks
 * that share a layer the even one first, every wait answered by a signal that cannot deadlock.
 * The checker is shown to see faults: a schedule with one wait removed, with two operations
 * swapped, with a block done twice, and with a layer never swept must each be refused.
 * Usage: test_schedule [PROFILE...] (default: every profile shipped in profiles/). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "tumble/engine/schedule.h"
#include "tumble/engine/sim.h"
#include "tumble/model/params.h"

static unsigned long long rng = 12345;
static double urand(void) {
  rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
  return ((rng >> 11) + 0.5) / 9007199254740992.0;
}

/* A copy of s (f owns its arrays) with operation x deleted (x < 0: none). */
static void copy_without(const tb_schedule *s, int x, tb_schedule *f) {
  const int n = s->start[s->nthreads], nt = s->nthreads;
  *f = *s;
  f->ops = malloc((size_t)(n + 1) * sizeof *f->ops);
  f->start = malloc((size_t)(nt + 1) * sizeof *f->start);
  f->part = malloc((size_t)(nt + 1) * sizeof *f->part);
  memcpy(f->part, s->part, (size_t)(nt + 1) * sizeof *f->part);
  int m = 0;
  for (int y = 0; y < n; y++)
    if (y != x) f->ops[m++] = s->ops[y];
  for (int u = 0; u <= nt; u++)
    f->start[u] = s->start[u] - (x >= 0 && s->start[u] > x);
}

/* A faulty copy of s: which = 0 the first wait deleted, 1 a block's pairs swapped with the sweep
 * that follows them, 2 one block done twice (another's PAIRS renamed), 3 a sweep deleted.
 * Returns 0 if s has no place for that fault. */
static int faulty(const tb_schedule *s, int which, tb_schedule *f) {
  const int n = s->start[s->nthreads];
  for (int x = 0; x < n; x++) {
    const tb_op o = s->ops[x];
    if ((which == 0 && o.kind == TB_OP_WAIT) || (which == 3 && o.kind == TB_OP_SWEEP)) {
      copy_without(s, x, f);
      return 1;
    }
    if (which == 1 && x + 1 < n && o.kind == TB_OP_PAIRS && s->ops[x + 1].kind == TB_OP_SWEEP &&
        s->ops[x + 1].arg == o.arg) {
      copy_without(s, -1, f);
      f->ops[x] = s->ops[x + 1], f->ops[x + 1] = o;
      return 1;
    }
    if (which == 2 && o.kind == TB_OP_PAIRS)
      for (int y = x + 1; y < n; y++)
        if (s->ops[y].kind == TB_OP_PAIRS) {
          copy_without(s, -1, f);
          f->ops[y].arg = o.arg;
          return 1;
        }
  }
  return 0;
}

#ifndef TUMBLE_SOURCE_DIR
#define TUMBLE_SOURCE_DIR "."
#endif
static const char *SHIPPED[] = {"demo",           "pulse-L60",      "pulse-L120",
                                "pulse-L150",     "pulse-L280",     "pulse-L420",
                                "self-small-L60", "self-large-L60", "big-drum"};
enum { NSHIPPED = sizeof SHIPPED / sizeof SHIPPED[0] };

int main(int argc, char **argv) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  int scenes = 0;
  char paths[NSHIPPED][1024];
  char *def[NSHIPPED + 1] = {argv[0]};
  if (argc == 1) {
    for (int k = 0; k < NSHIPPED; k++) {
      snprintf(paths[k], sizeof paths[k], "%s/profiles/%s.ini", TUMBLE_SOURCE_DIR, SHIPPED[k]);
      def[k + 1] = paths[k];
    }
    argc = NSHIPPED + 1, argv = def;
  }
  for (int a = 1; a < argc; a++) {
    tb_profile prof;
    tb_err err;
    tb_err_clear(&err);
    tb_params_defaults(&prof);
    if (tb_params_read_file(&prof, argv[a], &err) || tb_params_validate(&prof, &err)) {
      CHECK(0, "%s: %s", argv[a], err.msg);
      continue;
    }
    tb_sim *s = malloc(sizeof *s);
    if (tb_sim_init(s, &prof.p, &err)) {
      CHECK(0, "%s: %s", argv[a], err.msg);
      free(s);
      continue;
    }
    const int nb = s->nblocks;
    uint64_t *w = malloc((size_t)nb * sizeof *w);
    for (int b = 0; b < nb; b++)
      w[b] = tb_sim_block_work(s, b);
    int part[65];
    double speed[64];
    int ok = 0, runs = 0, faults_seen = 0, faults_made = 0;
    tb_schedule sc = {0};
    for (int nt = 1; nt <= 64; nt++)
      for (int variant = 0; variant < 3; variant++) {
        for (int t = 0; t < nt; t++)
          speed[t] = variant == 0 ? 1.0 : 0.25 + 3.75 * urand();
        tb_partition_cut(w, nb, speed, nt, part);
        char why[256] = "";
        runs++;
        if (tb_schedule_build(&sc, nb, nt, part, &err)) {
          CHECK(0, "%s, %d threads: %s", argv[a], nt, err.msg);
          continue;
        }
        if (tb_schedule_check(&sc, why, sizeof why) == 0)
          ok++;
        else
          CHECK(0, "%s, %d threads (speeds %s): %s", argv[a], nt, variant ? "random" : "equal",
                why);
        for (int which = 0; which < 4 && variant == 0 && (nt == 2 || nt == 7 || nt == 64);
             which++) {
          tb_schedule f;
          if (!faulty(&sc, which, &f)) continue;
          faults_made++;
          char fwhy[256] = "";
          if (tb_schedule_check(&f, fwhy, sizeof fwhy) != 0)
            faults_seen++;
          else
            CHECK(0, "%s, %d threads: fault %d not seen by the check", argv[a], nt, which);
          free(f.ops), free(f.start), free(f.part);
        }
      }
    const char *pr = getenv("TB_SCHEDULE_PRINT"); /* e.g. 2: that schedule, for the docs */
    if (pr && atoi(pr) > 0 && atoi(pr) <= 64) {
      const int nt = atoi(pr);
      for (int t = 0; t < nt; t++)
        speed[t] = 1.0;
      tb_partition_cut(w, nb, speed, nt, part);
      tb_schedule_build(&sc, nb, nt, part, &err);
      static const char *K[] = {"PAIRS", "SIGNAL", "WAIT", "SWEEP"};
      for (int t = 0; t < nt; t++) {
        printf("  t%d [%d, %d):", t, part[t], part[t + 1]);
        for (int x = sc.start[t]; x < sc.start[t + 1]; x++)
          sc.ops[x].kind == TB_OP_SIGNAL ? printf(" SIGNAL")
                                         : printf(" %s %d", K[sc.ops[x].kind], sc.ops[x].arg);
        printf("\n");
      }
    }
    int ops = sc.start[sc.nthreads];
    printf("%s: %d blocks; %d of %d schedules (1-64 threads, equal and random speeds) valid; "
           "%d of %d injected faults refused; 64 threads: %d operations\n",
           argv[a], nb, ok, runs, faults_seen, faults_made, ops);
    CHECK(faults_made >= 6, "%s: only %d faults could be injected", argv[a], faults_made);
    tb_schedule_free(&sc);
    free(w);
    tb_sim_free(s);
    free(s);
    scenes++;
  }
  CHECK(scenes > 0, "no scene given");
  TEST_DONE();
}
