/* The step's schedule as data (engine/schedule.h, and the tiled one of engine/tiles.h against
 * brute force on the beds' own lists: check_tiles), for 1 to 64 threads on every shipped scene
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
#include "tumble/engine/tiles.h"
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

/* The tiled schedule against brute force: every two pair units that write one grain (found
 * from the list itself, not from the rules) ordered as one thread's pass over the list orders
 * them (the same block: the lower rows first; blocks b, b + 1: the even one first), and every
 * grain's sweep after every unit that touches it; every grain swept exactly once. Returns the
 * number of ordered unit pairs checked, -1 on a violation (in why). */
static long tiles_brute(const tb_tiles *ts, const tb_sim *s, char *why, size_t len) {
  const size_t n = s->g.n;
  const int U = ts->nunits;
  int *last = malloc(n * sizeof *last), *sweep = malloc(n * sizeof *sweep);
  size_t *cnt = calloc(n + 1, sizeof *cnt);
  long checked = 0;
  for (size_t i = 0; i < n; i++)
    last[i] = -1, sweep[i] = -1;
  for (int u = 0; u < U; u++) /* incidences, once per unit and grain */
    if (ts->unit[u].kind == TB_OP_PAIRS) {
      for (uint32_t k = s->nl.start[ts->unit[u].i0]; k < s->nl.start[ts->unit[u].i1]; k++)
        for (int e = 0; e < 2; e++) {
          const uint32_t g = e ? s->nl.j[k] : s->nl.i[k];
          if (last[g] != u) last[g] = u, cnt[g + 1]++;
        }
    } else {
      for (uint32_t g = ts->unit[u].i0; g < ts->unit[u].i1; g++) {
        if (sweep[g] >= 0) {
          snprintf(why, len, "grain %u swept by units %d and %d", g, sweep[g], u);
          checked = -1;
        }
        sweep[g] = u;
      }
    }
  for (size_t i = 0; i < n; i++)
    cnt[i + 1] += cnt[i], last[i] = -1;
  int *inc = malloc((cnt[n] ? cnt[n] : 1) * sizeof *inc);
  size_t *cur = malloc((n + 1) * sizeof *cur);
  memcpy(cur, cnt, (n + 1) * sizeof *cur);
  for (int u = 0; u < U; u++)
    if (ts->unit[u].kind == TB_OP_PAIRS)
      for (uint32_t k = s->nl.start[ts->unit[u].i0]; k < s->nl.start[ts->unit[u].i1]; k++)
        for (int e = 0; e < 2; e++) {
          const uint32_t g = e ? s->nl.j[k] : s->nl.i[k];
          if (last[g] != u) last[g] = u, inc[cur[g]++] = u;
        }
  for (size_t g = 0; g < n && checked >= 0; g++) {
    if (sweep[g] < 0) {
      snprintf(why, len, "grain %zu is never swept", g);
      checked = -1;
      break;
    }
    for (size_t x = cnt[g]; x < cnt[g + 1] && checked >= 0; x++) {
      const int a = inc[x];
      if (!tb_tiles_before(ts, a, sweep[g])) {
        snprintf(why, len, "grain %zu: its sweep (unit %d) may run before unit %d, which touches it",
                 g, sweep[g], a);
        checked = -1;
      }
      for (size_t y = x + 1; y < cnt[g + 1] && checked >= 0; y++) {
        const int b = inc[y]; /* a < b */
        const int la = ts->unit[a].layer, lb = ts->unit[b].layer;
        const int first = la == lb ? a : ((la & 1) == 0 ? a : b), second = first == a ? b : a;
        if (!tb_tiles_before(ts, first, second)) {
          snprintf(why, len, "grain %zu: unit %d (block %d) may not run before unit %d (block %d)",
                   g, first, ts->unit[first].layer, second, ts->unit[second].layer);
          checked = -1;
        }
        checked += checked >= 0;
      }
    }
  }
  free(last), free(sweep), free(cnt), free(inc), free(cur);
  return checked;
}

/* The tiled schedule for 1-64 threads: valid, against brute force, and faults refused. */
static void check_tiles(const char *name, const tb_sim *s, const uint64_t *w) {
  tb_tiles ts = {0};
  tb_err err;
  tb_err_clear(&err);
  double speed[64];
  int ok = 0, runs = 0, faults_seen = 0, faults_made = 0;
  long pairs_checked = 0;
  int units16 = 0;
  static const int NT[] = {1, 2, 3, 4, 5, 7, 8, 13, 16, 24, 32, 64};
  for (size_t q = 0; q < sizeof NT / sizeof NT[0]; q++)
    for (int variant = 0; variant < 2; variant++) {
      const int nt = NT[q];
      for (int t = 0; t < nt; t++)
        speed[t] = variant == 0 ? 1.0 : 0.25 + 3.75 * urand();
      runs++;
      int part[65];
      tb_partition_cut(w, s->nblocks, speed, nt, part);
      if (tb_tiles_build(&ts, &s->cells, s->nl.start, nt, speed, part, &err)) {
        CHECK(0, "%s, %d threads: %s", name, nt, err.msg);
        continue;
      }
      if (nt == 16 && variant == 0) units16 = ts.nunits;
      char why[256] = "";
      if (tb_tiles_check(&ts, why, sizeof why)) {
        CHECK(0, "%s, tiled, %d threads (speeds %s): %s", name, nt, variant ? "random" : "equal",
              why);
        continue;
      }
      const long c = tiles_brute(&ts, s, why, sizeof why);
      if (c < 0) {
        CHECK(0, "%s, tiled, %d threads: brute force: %s", name, nt, why);
        continue;
      }
      pairs_checked += c, ok++;
      /* faults: a thread's waits deleted; a unit moved before the wait that precedes it */
      for (int which = 0; which < 2 && variant == 0 && nt > 1; which++) {
        const int no = ts.start[nt];
        int x = 0;
        while (x < no && ts.ops[x].kind != TB_OP_WAIT)
          x++;
        if (x == no || x + 1 >= no) continue;
        tb_op *keep = malloc((size_t)no * sizeof *keep);
        int *kst = malloc((size_t)(nt + 1) * sizeof *kst);
        memcpy(keep, ts.ops, (size_t)no * sizeof *keep);
        memcpy(kst, ts.start, (size_t)(nt + 1) * sizeof *kst);
        if (which == 0) { /* every wait of the thread of op x deleted (one alone may be
                           * implied by another's) */
          int t0 = 0;
          while (ts.start[t0 + 1] <= x)
            t0++;
          int m = ts.start[t0];
          for (int y = ts.start[t0]; y < ts.start[t0 + 1]; y++)
            if (ts.ops[y].kind != TB_OP_WAIT) ts.ops[m++] = ts.ops[y];
          const int gone = ts.start[t0 + 1] - m;
          memmove(ts.ops + m, ts.ops + ts.start[t0 + 1],
                  (size_t)(no - ts.start[t0 + 1]) * sizeof *ts.ops);
          for (int t = t0 + 1; t <= nt; t++)
            ts.start[t] -= gone;
        } else { /* the wait's unit (the next unit operation) moved before it */
          int y = x + 1;
          while (y < no && ts.ops[y].kind == TB_OP_WAIT)
            y++;
          const tb_op o = ts.ops[y];
          memmove(ts.ops + x + 1, ts.ops + x, (size_t)(y - x) * sizeof *ts.ops);
          ts.ops[x] = o;
        }
        faults_made++;
        if (tb_tiles_check(&ts, why, sizeof why) != 0)
          faults_seen++;
        else
          CHECK(0, "%s, tiled, %d threads: fault %d not seen by the check", name, nt, which);
        memcpy(ts.ops, keep, (size_t)no * sizeof *keep);
        memcpy(ts.start, kst, (size_t)(nt + 1) * sizeof *kst);
        free(keep), free(kst);
      }
    }
  printf("%s: tiled schedule: %d of %d (1-64 threads, equal and random speeds) valid and ordered "
         "as brute force says (%ld unit pairs sharing a grain); %d of %d injected faults refused; "
         "16 threads: %d units\n",
         name, ok, runs, pairs_checked, faults_seen, faults_made, units16);
  CHECK(faults_made >= 10, "%s: only %d faults injected into the tiled schedule", name, faults_made);
  tb_tiles_free(&ts);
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
    check_tiles(argv[a], s, w);
    free(w);
    tb_sim_free(s);
    free(s);
    scenes++;
  }
  CHECK(scenes > 0, "no scene given");
  TEST_DONE();
}
