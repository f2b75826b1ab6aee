/* The tiled schedule (tiles.h): units, their order, list scheduling, and the check. */
#include "tumble/engine/tiles.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GROW(ptr, cap, need, fail)                                                                 \
  do {                                                                                             \
    if ((size_t)(need) > (size_t)(cap)) {                                                          \
      const size_t nc_ = (size_t)(need) + (size_t)(need) / 2 + 16;                                 \
      void *np_ = realloc((ptr), nc_ * sizeof *(ptr));                                             \
      if (!np_) goto fail;                                                                         \
      (ptr) = np_, (cap) = nc_;                                                                    \
    }                                                                                              \
  } while (0)

/* ---- a binary heap of unit indices with a key ---- */
typedef struct heap {
  int *a;
  int n;
  const double *key; /* smaller first, then the smaller index */
} heap;

static int less(const heap *h, int u, int v) {
  if (h->key[u] != h->key[v]) return h->key[u] < h->key[v];
  return u < v;
}
static void hpush(heap *h, int u) {
  int k = h->n++;
  h->a[k] = u;
  while (k > 0 && less(h, h->a[k], h->a[(k - 1) / 2])) {
    const int p = (k - 1) / 2, x = h->a[p];
    h->a[p] = h->a[k], h->a[k] = x, k = p;
  }
}
static int hpop(heap *h) {
  const int top = h->a[0];
  h->a[0] = h->a[--h->n];
  for (int k = 0;;) {
    const int l = 2 * k + 1, r = l + 1;
    int m = k;
    if (l < h->n && less(h, h->a[l], h->a[m])) m = l;
    if (r < h->n && less(h, h->a[r], h->a[m])) m = r;
    if (m == k) break;
    const int x = h->a[m];
    h->a[m] = h->a[k], h->a[k] = x, k = m;
  }
  return top;
}

/* ---- the units ---- */

typedef struct stage { /* a run of units [u0, u1) */
  int u0, u1;
} stage;

static int add_unit(tb_tiles *s, tb_unit u) {
  GROW(s->unit, s->ucap, s->nunits + 1, fail);
  s->unit[s->nunits++] = u;
  return 0;
fail:
  return -1;
}

/* Units of block b's class q: chunks of whole tiles of about target work each. */
static int class_units(tb_tiles *s, const tb_cells *c, const uint32_t *row, int b, int q,
                       double target) {
  const size_t cpl = (size_t)c->n[1] * (size_t)c->n[2], base = (size_t)b * cpl;
  const int t0 = c->class_tile[q], t1 = c->class_tile[q + 1];
  uint32_t g0 = c->start[base + c->tile_rank[t0]];
  for (int t = t0; t < t1; t++) {
    const uint32_t e = c->start[base + c->tile_rank[t + 1]];
    const uint64_t pairs = row[e] - row[g0];
    if (t + 1 == t1 || 3.0 * (double)pairs >= target) {
      if (pairs > 0 &&
          add_unit(s, (tb_unit){TB_OP_PAIRS, b, q, g0, e, 3 * pairs}))
        return -1;
      g0 = e;
    }
  }
  return 0;
}

static int add_pred(tb_tiles *s, size_t *np, int p) {
  GROW(s->pred, s->pcap, *np + 1, fail);
  s->pred[(*np)++] = p;
  return 0;
fail:
  return -1;
}

/* The order of a unit in its home thread's pass: the range schedule's wavefront (schedule.c):
 * the even blocks at the ends of the home range first, then even block b, odd block b - 1 and the
 * sweeps of layers b - 1 and b, ...; a block's classes and chunks in row order. */
static double wave_key(const tb_unit *x, const int *part, const int *home_of_block) {
  const int b = x->layer, h = home_of_block[b];
  if (x->kind == TB_OP_PAIRS) {
    if (!(b & 1) && (b == part[h] || b == part[h + 1] - 1)) return -1.0 + x->cls / 8.0;
    const int pos = b & 1 ? 2 * (b + 1) + 1 : 2 * b;
    return pos + x->cls / 8.0;
  }
  /* layer L is final after the later of blocks L - 1 and L: the odd one */
  return (b & 1 ? 2 * (b + 1) + 1 : 2 * b + 1) + 0.75;
}

int tb_tiles_build(tb_tiles *s, const tb_cells *c, const uint32_t *row, int nt,
                   const double *speed, const int *part, tb_err *err) {
  const int nb = c->n[0];
  stage *cls = NULL;
  int *last = NULL, *succ_start = NULL, *succ = NULL, *left = NULL;
  double *bl = NULL, *ready = NULL, *negbl = NULL, *free_at = NULL;
  int *order = NULL, *seen = NULL, *thread_units = NULL, *tu_start = NULL;
  heap fut = {0}, av = {0};
  heap *home = NULL;
  int *home_of_block = NULL, *hbuf = NULL;
  double *wkey = NULL;
  char *taken = NULL;
  if (nt < 1) return tb_err_add(err, TB_EXIT_GUARD, "tiles: %d threads", nt), -1;
  s->nthreads = nt, s->nunits = 0;
  /* the target work of a chunk */
  const uint32_t n = tb_cells_layer_begin(c, nb);
  const double total = 3.0 * (double)row[n] + 4.0 * (double)n;
  const double target = total / ((double)nt * TB_TILES_CHUNKS_PER_THREAD);
  cls = malloc((size_t)(4 * nb + 1) * sizeof *cls);
  last = malloc((size_t)(nb + 1) * sizeof *last);
  if (!cls || !last) goto oom;
  for (int b = 0; b < nb; b++)
    for (int q = 0; q < 4; q++) {
      cls[4 * b + q].u0 = s->nunits;
      if (class_units(s, c, row, b, q, target)) goto oom;
      cls[4 * b + q].u1 = s->nunits;
    }
  for (int L = 0; L < nb; L++) { /* sweeps: chunks of whole vectors of 8 grains */
    const uint32_t a = tb_cells_layer_begin(c, L), e = tb_cells_layer_begin(c, L + 1);
    uint32_t step = (uint32_t)(target / 4.0);
    step = step < 8 ? 8 : (step + 7) & ~7u;
    for (uint32_t g0 = a; g0 < e;) {
      uint32_t g1 = g0 + step > e || e - (g0 + step) < step / 2 ? e : g0 + step;
      if (add_unit(s, (tb_unit){TB_OP_SWEEP, L, 4, g0, g1, 4 * (uint64_t)(g1 - g0)})) goto oom;
      g0 = g1;
    }
  }
  /* each block's last non-empty class (-1: none) */
  for (int b = 0; b < nb; b++) {
    last[b] = -1;
    for (int q = 0; q < 4; q++)
      if (cls[4 * b + q].u1 > cls[4 * b + q].u0) last[b] = q;
  }
  const int U = s->nunits;
  GROW(s->pred_start, s->pscap, U + 1, oom);
  GROW(s->owner, s->oncap, U ? U : 1, oom);
  size_t np = 0;
#define PRED_STAGE(st)                                                                             \
  do {                                                                                             \
    for (int p_ = (st).u0; p_ < (st).u1; p_++)                                                     \
      if (add_pred(s, &np, p_)) goto oom;                                                          \
  } while (0)
  for (int u = 0; u < U; u++) {
    s->pred_start[u] = (int)np;
    const tb_unit x = s->unit[u];
    if (x.kind == TB_OP_PAIRS) {
      const int b = x.layer;
      int prev = -1;
      for (int q = x.cls - 1; q >= 0 && prev < 0; q--)
        if (cls[4 * b + q].u1 > cls[4 * b + q].u0) prev = q;
      if (prev >= 0)
        PRED_STAGE(cls[4 * b + prev]);
      else if (b & 1)
        for (int d = -1; d <= 1; d += 2)
          if (b + d >= 0 && b + d < nb && last[b + d] >= 0) PRED_STAGE(cls[4 * (b + d) + last[b + d]]);
    } else {
      for (int b = x.layer - 1; b <= x.layer; b++)
        if (b >= 0 && last[b] >= 0) PRED_STAGE(cls[4 * b + last[b]]);
    }
  }
  s->pred_start[U] = (int)np;
#undef PRED_STAGE
  /* successors (CSR), a topological order (Kahn), bottom levels */
  succ_start = calloc((size_t)U + 1, sizeof *succ_start);
  succ = malloc((np ? np : 1) * sizeof *succ);
  left = malloc((size_t)(U > nt ? U : nt) * sizeof *left); /* also the threads' cursors */
  order = malloc((size_t)(U ? U : 1) * sizeof *order);
  bl = malloc((size_t)(U ? U : 1) * sizeof *bl);
  negbl = malloc((size_t)(U ? U : 1) * sizeof *negbl);
  ready = malloc((size_t)(U ? U : 1) * sizeof *ready);
  free_at = malloc((size_t)nt * sizeof *free_at);
  fut.a = malloc((size_t)(U ? U : 1) * sizeof(int));
  av.a = malloc((size_t)(U ? U : 1) * sizeof(int));
  thread_units = malloc((size_t)(U ? U : 1) * sizeof *thread_units);
  tu_start = calloc((size_t)nt + 1, sizeof *tu_start);
  seen = malloc((size_t)(U ? U : 1) * sizeof *seen);
  home = calloc((size_t)nt, sizeof *home);
  home_of_block = malloc((size_t)(nb ? nb : 1) * sizeof *home_of_block);
  hbuf = malloc((size_t)(U ? U : 1) * sizeof *hbuf);
  wkey = malloc((size_t)(U ? U : 1) * sizeof *wkey);
  taken = calloc((size_t)(U ? U : 1), 1);
  if (!succ_start || !succ || !left || !order || !bl || !negbl || !ready || !free_at || !fut.a ||
      !av.a || !thread_units || !tu_start || !seen || !home || !home_of_block || !hbuf || !wkey ||
      !taken)
    goto oom;
  /* each unit's home: the thread whose range of blocks (part) holds its block or layer */
  for (int t = 0, b = 0; t < nt; t++)
    for (; b < part[t + 1] && b < nb; b++)
      home_of_block[b] = t;
  {
    int *cnt = tu_start; /* reused (zeroed below): units per home */
    for (int u = 0; u < U; u++)
      cnt[home_of_block[s->unit[u].layer] + 1]++;
    for (int t = 0; t < nt; t++) {
      home[t].a = hbuf + cnt[t];
      cnt[t + 1] += cnt[t];
      home[t].key = wkey;
    }
    memset(cnt, 0, ((size_t)nt + 1) * sizeof *cnt);
  }
  for (int u = 0; u < U; u++)
    wkey[u] = wave_key(&s->unit[u], part, home_of_block);
  for (size_t k = 0; k < np; k++)
    succ_start[s->pred[k] + 1]++;
  for (int u = 0; u < U; u++)
    succ_start[u + 1] += succ_start[u];
  for (int u = 0; u < U; u++) left[u] = succ_start[u];
  for (int u = 0; u < U; u++)
    for (int k = s->pred_start[u]; k < s->pred_start[u + 1]; k++)
      succ[left[s->pred[k]]++] = u;
  int head = 0, tail = 0;
  for (int u = 0; u < U; u++) {
    left[u] = s->pred_start[u + 1] - s->pred_start[u];
    if (!left[u]) order[tail++] = u;
  }
  while (head < tail) {
    const int u = order[head++];
    for (int k = succ_start[u]; k < succ_start[u + 1]; k++)
      if (--left[succ[k]] == 0) order[tail++] = succ[k];
  }
  if (tail != U) {
    tb_err_add(err, TB_EXIT_GUARD, "tiles: the units' order has a cycle (a bug)");
    goto fail;
  }
  for (int k = U - 1; k >= 0; k--) {
    const int u = order[k];
    double m = 0;
    for (int j = succ_start[u]; j < succ_start[u + 1]; j++)
      m = bl[succ[j]] > m ? bl[succ[j]] : m;
    bl[u] = (double)s->unit[u].work + m;
    negbl[u] = -bl[u];
  }
  /* list scheduling: the earliest free thread takes its own ready unit that comes first in its
   * wavefront, or else (stealing) the ready unit of the longest path of work after it */
  fut.key = ready, av.key = negbl;
  for (int u = 0; u < U; u++) {
    ready[u] = 0;
    left[u] = s->pred_start[u + 1] - s->pred_start[u];
    if (!left[u]) hpush(&fut, u);
  }
  for (int t = 0; t < nt; t++)
    free_at[t] = 0;
  double *fin = bl; /* reused: bottom levels are no longer needed once a unit is taken */
  s->makespan = 0;
  int *assigned = order; /* reused: the units in the order taken */
  for (int k = 0; k < U; k++) {
    int t = 0;
    for (int v = 1; v < nt; v++)
      if (free_at[v] < free_at[t]) t = v;
    double at = free_at[t];
    int u = -1;
    for (;;) {
      while (fut.n && ready[fut.a[0]] <= at) {
        const int v = hpop(&fut);
        hpush(&av, v), hpush(&home[home_of_block[s->unit[v].layer]], v);
      }
      while (home[t].n && taken[home[t].a[0]]) /* taken by another thread */
        hpop(&home[t]);
      while (av.n && taken[av.a[0]])
        hpop(&av);
      if (home[t].n) {
        u = hpop(&home[t]);
        break;
      }
      if (av.n) {
        u = hpop(&av);
        break;
      }
      at = ready[fut.a[0]]; /* idle until the next unit is ready */
    }
    taken[u] = 1;
    const double sp = speed ? speed[t] : 1.0;
    fin[u] = at + (double)s->unit[u].work / (sp > 0 ? sp : 1.0);
    free_at[t] = fin[u];
    s->makespan = fin[u] > s->makespan ? fin[u] : s->makespan;
    s->owner[u] = t;
    assigned[k] = u;
    tu_start[t + 1]++;
    for (int j = succ_start[u]; j < succ_start[u + 1]; j++) {
      const int v = succ[j];
      ready[v] = fin[u] > ready[v] ? fin[u] : ready[v];
      if (--left[v] == 0) hpush(&fut, v);
    }
  }
  /* each thread's units in the order taken (their simulated start) */
  for (int t = 0; t < nt; t++)
    tu_start[t + 1] += tu_start[t];
  if (nt > s->tcap) {
    double *tw = realloc(s->thread_work, (size_t)nt * sizeof *tw);
    if (tw) s->thread_work = tw;
    int *st = realloc(s->start, (size_t)(nt + 1) * sizeof *st);
    if (st) s->start = st;
    if (!tw || !st) goto oom;
    s->tcap = nt;
  }
  for (int t = 0; t < nt; t++)
    left[t] = tu_start[t], s->thread_work[t] = 0;
  for (int k = 0; k < U; k++) {
    const int u = assigned[k], t = s->owner[u];
    thread_units[left[t]++] = u;
    s->thread_work[t] += (double)s->unit[u].work;
  }
  /* the operations: the waits for other threads' predecessors, the unit, its signal */
  size_t no = 0;
  for (int u = 0; u < U; u++)
    seen[u] = -1;
  for (int t = 0; t < nt; t++) {
    s->start[t] = (int)no;
    for (int k = tu_start[t]; k < tu_start[t + 1]; k++) {
      const int u = thread_units[k];
      for (int j = s->pred_start[u]; j < s->pred_start[u + 1]; j++) {
        const int p = s->pred[j];
        if (s->owner[p] == t || seen[p] == t) continue;
        seen[p] = t;
        GROW(s->ops, s->ocap, no + 1, oom);
        s->ops[no++] = (tb_op){TB_OP_WAIT, p};
      }
      GROW(s->ops, s->ocap, no + 1, oom);
      s->ops[no++] = (tb_op){s->unit[u].kind, u};
      for (int j = succ_start[u]; j < succ_start[u + 1]; j++)
        if (s->owner[succ[j]] != t) {
          GROW(s->ops, s->ocap, no + 1, oom);
          s->ops[no++] = (tb_op){TB_OP_SIGNAL, u};
          break;
        }
    }
  }
  s->start[nt] = (int)no;
  int rc = 0;
  if (0) {
  oom:
    tb_err_add(err, TB_EXIT_GUARD, "out of memory (tiled schedule)");
  fail:
    rc = -1;
  }
  free(cls), free(last), free(succ_start), free(succ), free(left);
  free(order), free(bl), free(negbl), free(ready), free(free_at), free(fut.a), free(av.a);
  free(thread_units), free(tu_start), free(seen);
  free(home), free(home_of_block), free(hbuf), free(wkey), free(taken);
  return rc;
}

void tb_tiles_free(tb_tiles *s) {
  free(s->unit), free(s->pred_start), free(s->pred), free(s->owner), free(s->thread_work);
  free(s->start), free(s->ops), free(s->vc), free(s->unit_op), free(s->op_thread), free(s->op_pos);
  memset(s, 0, sizeof *s);
}

double tb_tiles_range_makespan(const uint64_t *w, const int *part, int nt, const double *speed) {
  double m = 0;
  for (int t = 0; t < nt; t++) {
    double x = 0;
    for (int b = part[t]; b < part[t + 1]; b++)
      x += (double)w[b];
    x /= speed && speed[t] > 0 ? speed[t] : 1.0;
    m = x > m ? x : m;
  }
  return m;
}

/* ---- the check ---- */

int tb_tiles_before(const tb_tiles *s, int a, int b) {
  if (a == b || !s->vc) return 0;
  const int oa = s->unit_op[a], ob = s->unit_op[b];
  return s->vc[(size_t)ob * s->nthreads + s->op_thread[oa]] > s->op_pos[oa];
}

int tb_tiles_check(tb_tiles *s, char *why, size_t len) {
  const int nt = s->nthreads, U = s->nunits, no = s->start[nt];
  int rc = -1;
  int *pc = malloc((size_t)nt * sizeof *pc), *sig_op = malloc((size_t)(U ? U : 1) * sizeof(int));
  tb_tiles *w = s; /* the clocks, kept for tb_tiles_before */
  free(w->vc), free(w->unit_op), free(w->op_thread), free(w->op_pos);
  w->vc = calloc((size_t)(no ? no : 1) * (size_t)nt, sizeof(int));
  w->unit_op = malloc((size_t)(U ? U : 1) * sizeof(int));
  w->op_thread = malloc((size_t)(no ? no : 1) * sizeof(int));
  w->op_pos = malloc((size_t)(no ? no : 1) * sizeof(int));
  if (!pc || !sig_op || !w->vc || !w->unit_op || !w->op_thread || !w->op_pos) {
    snprintf(why, len, "out of memory");
    goto done;
  }
  for (int u = 0; u < U; u++)
    w->unit_op[u] = sig_op[u] = -1;
  for (int t = 0; t < nt; t++)
    for (int x = s->start[t]; x < s->start[t + 1]; x++) {
      w->op_thread[x] = t, w->op_pos[x] = x - s->start[t];
      const tb_op o = s->ops[x];
      if (o.arg < 0 || o.arg >= U) {
        snprintf(why, len, "thread %d: unit %d does not exist", t, o.arg);
        goto done;
      }
      if (o.kind == TB_OP_PAIRS || o.kind == TB_OP_SWEEP) {
        if (s->unit[o.arg].kind != o.kind || w->unit_op[o.arg] >= 0 || s->owner[o.arg] != t) {
          snprintf(why, len, "thread %d: unit %d %s", t, o.arg,
                   s->unit[o.arg].kind != o.kind ? "is of another kind"
                   : w->unit_op[o.arg] >= 0      ? "is done twice"
                                                 : "is not its own");
          goto done;
        }
        w->unit_op[o.arg] = x;
      } else if (o.kind == TB_OP_SIGNAL) {
        if (w->unit_op[o.arg] < 0 || w->op_thread[w->unit_op[o.arg]] != t || sig_op[o.arg] >= 0) {
          snprintf(why, len, "thread %d signals unit %d before doing it, or twice", t, o.arg);
          goto done;
        }
        sig_op[o.arg] = x;
      } else if (o.kind != TB_OP_WAIT) {
        snprintf(why, len, "thread %d: unknown operation %d", t, o.kind);
        goto done;
      }
    }
  for (int u = 0; u < U; u++)
    if (w->unit_op[u] < 0) {
      snprintf(why, len, "unit %d is never done", u);
      goto done;
    }
  /* run it abstractly: each thread goes on until a wait for a signal not yet given */
  for (int t = 0; t < nt; t++)
    pc[t] = s->start[t];
  for (int progress = 1; progress;) {
    progress = 0;
    for (int t = 0; t < nt; t++)
      for (; pc[t] < s->start[t + 1]; pc[t]++) {
        const int x = pc[t];
        int *v = w->vc + (size_t)x * nt;
        if (x > s->start[t]) memcpy(v, v - nt, (size_t)nt * sizeof *v);
        const tb_op o = s->ops[x];
        if (o.kind == TB_OP_WAIT) {
          const int g = sig_op[o.arg];
          if (g < 0) {
            snprintf(why, len, "thread %d waits for unit %d, which is never signalled", t, o.arg);
            goto done;
          }
          if (pc[w->op_thread[g]] <= g) break; /* not yet given */
          const int *gv = w->vc + (size_t)g * nt;
          for (int k = 0; k < nt; k++)
            v[k] = gv[k] > v[k] ? gv[k] : v[k];
        }
        v[t] = w->op_pos[x] + 1;
        progress = 1;
      }
  }
  for (int t = 0; t < nt; t++)
    if (pc[t] < s->start[t + 1]) {
      snprintf(why, len, "deadlock: thread %d waits for unit %d forever", t,
               s->ops[pc[t]].arg);
      goto done;
    }
  for (int u = 0; u < U; u++)
    for (int k = s->pred_start[u]; k < s->pred_start[u + 1]; k++)
      if (!tb_tiles_before(s, s->pred[k], u)) {
        snprintf(why, len, "unit %d may run before its predecessor %d", u, s->pred[k]);
        goto done;
      }
  /* the rules, on the units themselves */
  for (int a = 0; a < U; a++)
    for (int b = 0; b < U; b++) {
      const tb_unit x = s->unit[a], y = s->unit[b];
      if (x.kind != TB_OP_PAIRS) continue;
      const char *rule = NULL;
      if (y.kind == TB_OP_SWEEP && (x.layer == y.layer || x.layer == y.layer - 1))
        rule = "the sweep of a layer after every unit of blocks L - 1 and L";
      else if (y.kind == TB_OP_PAIRS && y.layer == x.layer && y.cls > x.cls)
        rule = "a class of a block after its lower classes";
      else if (y.kind == TB_OP_PAIRS && (y.layer & 1) && !(x.layer & 1) &&
               (x.layer == y.layer - 1 || x.layer == y.layer + 1))
        rule = "an odd block after the even blocks beside it";
      if (rule && !tb_tiles_before(s, a, b)) {
        snprintf(why, len, "unit %d (block %d, class %d) may not run before unit %d (%s %d): %s",
                 a, x.layer, x.cls, b, y.kind == TB_OP_PAIRS ? "block" : "sweep of layer",
                 y.layer, rule);
        goto done;
      }
    }
  rc = 0;
done:
  free(pc), free(sig_op);
  return rc;
}
