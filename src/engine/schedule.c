/* The step's schedule as data (schedule.h): built at each list build, checked by the tests. */
#include "tumble/engine/schedule.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int push(tb_schedule *s, size_t *n, int kind, int arg, tb_err *err) {
  if (*n == s->cap) {
    const size_t cap = s->cap ? 2 * s->cap : 64;
    tb_op *o = realloc(s->ops, cap * sizeof *o);
    if (!o) return tb_err_add(err, TB_EXIT_GUARD, "out of memory (schedule)"), -1;
    s->ops = o, s->cap = cap;
  }
  s->ops[(*n)++] = (tb_op){kind, arg};
  return 0;
}

/* the thread whose range holds block c */
static int owner(const tb_schedule *s, int c) {
  for (int u = 0; u < s->nthreads; u++)
    if (c >= s->part[u] && c < s->part[u + 1]) return u;
  return -1;
}

int tb_schedule_build(tb_schedule *s, int nb, int nt, const int *part, tb_err *err) {
  if (nt < 1 || nb < 0) return tb_err_add(err, TB_EXIT_GUARD, "schedule: %d threads", nt), -1;
  if (nt != s->nthreads || !s->part) {
    int *p = realloc(s->part, (size_t)(nt + 1) * sizeof *p);
    int *st = realloc(s->start, (size_t)(nt + 1) * sizeof *st);
    if (p) s->part = p;
    if (st) s->start = st;
    if (!p || !st) return tb_err_add(err, TB_EXIT_GUARD, "out of memory (schedule)"), -1;
  }
  s->nthreads = nt, s->nblocks = nb;
  memcpy(s->part, part, (size_t)(nt + 1) * sizeof *part);
  size_t n = 0;
#define OP(k, a)                                                                                   \
  do {                                                                                             \
    if (push(s, &n, (k), (a), err)) return -1;                                                     \
  } while (0)
#define SWEEP(L)                                                                                   \
  do {                                                                                             \
    if ((L) < nb) OP(TB_OP_SWEEP, (L));                                                            \
  } while (0)
  for (int t = 0; t < nt; t++) {
    s->start[t] = (int)n;
    const int b0 = part[t], b1 = part[t + 1];
    const int lo_even = b0 < b1 && (b0 & 1) == 0, hi_even = b1 - 1 > b0 && ((b1 - 1) & 1) == 0;
    const int lo_odd = b0 < b1 && (b0 & 1) == 1, hi_odd = b1 - 1 > b0 && ((b1 - 1) & 1) == 1;
    /* the even blocks at the ends of the range first: a neighbour's odd block waits for them */
    if (lo_even) OP(TB_OP_PAIRS, b0);
    if (hi_even) OP(TB_OP_PAIRS, b1 - 1);
    if (nt > 1) OP(TB_OP_SIGNAL, -1);
    if (b0 == 0 && b1 > 0) SWEEP(0); /* layer 0 is final after block 0 */
    /* the interior as a wavefront: even block b, then odd block b - 1 (both its even neighbours
     * are done), after which layers b - 1 and b are final */
    for (int b = b0; b < b1; b++) {
      if ((b & 1) == 0 && !(b == b0 && lo_even) && !(b == b1 - 1 && hi_even)) OP(TB_OP_PAIRS, b);
      const int o = b - 1;
      if (o >= b0 && (o & 1) == 1 && !(o == b0 && lo_odd) && !(o == b1 - 1 && hi_odd)) {
        OP(TB_OP_PAIRS, o);
        SWEEP(o);
        SWEEP(o + 1);
      }
    }
    /* the odd blocks at the ends: after the neighbours' even blocks next to them */
    for (int e = 0; e < 2; e++) {
      const int b = e == 0 ? (lo_odd ? b0 : -1) : (hi_odd ? b1 - 1 : -1);
      if (b < 0) continue;
      for (int d = -1; d <= 1; d += 2) {
        const int c = b + d;
        if (c >= 0 && c < nb && (c < b0 || c >= b1)) OP(TB_OP_WAIT, owner(s, c));
      }
      OP(TB_OP_PAIRS, b);
      SWEEP(b);
      SWEEP(b + 1);
    }
  }
  s->start[nt] = (int)n;
#undef OP
#undef SWEEP
  return 0;
}

void tb_schedule_free(tb_schedule *s) {
  free(s->part), free(s->start), free(s->ops);
  memset(s, 0, sizeof *s);
}

/* ---- the check ---- */

typedef struct graph {
  const tb_schedule *s;
  int *thread; /* per operation: its thread */
  int *seen;   /* per operation: the query that last reached it */
  int *stack;
  int query;
} graph;

/* Whether operation b happens after operation a: b reachable from a along each thread's order
 * and from a thread's SIGNAL to every WAIT for that thread. */
static int after(graph *G, int a, int b) {
  const tb_schedule *s = G->s;
  if (a == b) return 0;
  G->query++;
  int top = 0;
  G->stack[top++] = a;
  G->seen[a] = G->query;
  while (top) {
    const int x = G->stack[--top];
    const int t = G->thread[x];
    if (x == b) return 1;
    if (x + 1 < s->start[t + 1] && G->seen[x + 1] != G->query)
      G->seen[x + 1] = G->query, G->stack[top++] = x + 1;
    if (s->ops[x].kind == TB_OP_SIGNAL)
      for (int y = 0; y < s->start[s->nthreads]; y++)
        if (s->ops[y].kind == TB_OP_WAIT && s->ops[y].arg == t && G->seen[y] != G->query)
          G->seen[y] = G->query, G->stack[top++] = y;
  }
  return 0;
}

int tb_schedule_check(const tb_schedule *s, char *why, size_t len) {
  const int nb = s->nblocks, nt = s->nthreads, n = s->start[nt];
  int *pairs = malloc((size_t)(nb + 1) * sizeof *pairs),
      *sweep = malloc((size_t)(nb + 1) * sizeof *sweep);
  int *signal = malloc((size_t)nt * sizeof *signal);
  graph G = {s, malloc((size_t)(n + 1) * sizeof(int)), calloc((size_t)(n + 1), sizeof(int)),
             malloc((size_t)(n + 1) * sizeof(int)), 0};
  int rc = -1;
  if (!pairs || !sweep || !signal || !G.thread || !G.seen || !G.stack) {
    snprintf(why, len, "out of memory");
    goto done;
  }
  for (int b = 0; b <= nb; b++)
    pairs[b] = sweep[b] = -1;
  if (s->part[0] != 0 || s->part[nt] != nb) {
    snprintf(why, len, "the ranges cover [%d, %d), not the %d blocks", s->part[0], s->part[nt], nb);
    goto done;
  }
  for (int t = 0; t < nt; t++) {
    signal[t] = -1;
    if (s->part[t] > s->part[t + 1]) {
      snprintf(why, len, "thread %d's range [%d, %d) is reversed", t, s->part[t], s->part[t + 1]);
      goto done;
    }
    for (int x = s->start[t]; x < s->start[t + 1]; x++) {
      G.thread[x] = t;
      const tb_op o = s->ops[x];
      if (o.kind == TB_OP_PAIRS || o.kind == TB_OP_SWEEP) {
        int *seen = o.kind == TB_OP_PAIRS ? pairs : sweep;
        if (o.arg < 0 || o.arg >= nb || seen[o.arg] >= 0) {
          snprintf(why, len, "thread %d: %s %d %s", t, o.kind == TB_OP_PAIRS ? "block" : "layer",
                   o.arg, o.arg < 0 || o.arg >= nb ? "does not exist" : "is done twice");
          goto done;
        }
        seen[o.arg] = x;
      } else if (o.kind == TB_OP_SIGNAL) {
        if (signal[t] >= 0) {
          snprintf(why, len, "thread %d signals twice", t);
          goto done;
        }
        signal[t] = x;
      } else if (o.kind == TB_OP_WAIT) {
        if (o.arg < 0 || o.arg >= nt || o.arg == t) {
          snprintf(why, len, "thread %d waits for thread %d", t, o.arg);
          goto done;
        }
        if (signal[t] < 0) { /* a wait before its own signal could deadlock a cycle */
          snprintf(why, len, "thread %d waits before it signals", t);
          goto done;
        }
      } else {
        snprintf(why, len, "thread %d: unknown operation %d", t, o.kind);
        goto done;
      }
    }
  }
  for (int x = 0; x < n; x++)
    if (s->ops[x].kind == TB_OP_WAIT && signal[s->ops[x].arg] < 0) {
      snprintf(why, len, "thread %d waits for thread %d, which never signals", G.thread[x],
               s->ops[x].arg);
      goto done;
    }
  for (int b = 0; b < nb; b++) {
    if (pairs[b] < 0 || sweep[b] < 0) {
      snprintf(why, len, "%s %d is never done", pairs[b] < 0 ? "block" : "layer", b);
      goto done;
    }
    /* layer b is final after blocks b - 1 and b */
    for (int w = b - 1; w <= b; w++)
      if (w >= 0 && !after(&G, pairs[w], sweep[b])) {
        snprintf(why, len, "layer %d (thread %d) may be swept before block %d (thread %d) is done",
                 b, G.thread[sweep[b]], w, G.thread[pairs[w]]);
        goto done;
      }
    /* blocks b and b + 1 share layer b + 1: the even one first */
    if (b + 1 < nb) {
      const int e = (b & 1) == 0 ? b : b + 1, o = (b & 1) == 0 ? b + 1 : b;
      if (!after(&G, pairs[e], pairs[o])) {
        snprintf(why, len, "odd block %d (thread %d) may run before even block %d (thread %d)", o,
                 G.thread[pairs[o]], e, G.thread[pairs[e]]);
        goto done;
      }
    }
  }
  rc = 0;
done:
  free(pairs), free(sweep), free(signal), free(G.thread), free(G.seen), free(G.stack);
  return rc;
}

void tb_partition_cut(const uint64_t *w, int nb, const double *speed, int nt, int *part) {
  double vsum = 0, total = 0;
  for (int t = 0; t < nt; t++)
    vsum += speed[t];
  for (int b = 0; b < nb; b++)
    total += (double)w[b];
  part[0] = 0;
  double share = 0, cum = 0;
  int b = 0;
  for (int k = 1; k < nt; k++) {
    share += speed[k - 1] / vsum;
    const double target = share * total;
    while (b < nb && cum + (double)w[b] <= target)
      cum += (double)w[b], b++;
    /* b: the last start at or before the target; b + 1 if that one is nearer */
    int cut = b;
    if (b < nb && target - cum > cum + (double)w[b] - target) cut = b + 1, cum += (double)w[b], b++;
    part[k] = cut < part[k - 1] ? part[k - 1] : cut;
  }
  part[nt] = nb;
}
