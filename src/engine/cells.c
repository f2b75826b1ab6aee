/* Cell grid and Morton-order counting sort (see cells.h). */
#define _POSIX_C_SOURCE 200809L
#include "tumble/engine/cells.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

static uint64_t spread2(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 16) & 0x0000ffff0000ffffULL;
  v = (v | v << 8) & 0x00ff00ff00ff00ffULL;
  v = (v | v << 4) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | v << 2) & 0x3333333333333333ULL;
  v = (v | v << 1) & 0x5555555555555555ULL;
  return v;
}

uint64_t tb_cells_order_key(uint32_t ix, uint32_t iy, uint32_t iz) {
  const uint64_t cls = (iy >> TB_TILE_SHIFT & 1) | (iz >> TB_TILE_SHIFT & 1) << 1;
  return (uint64_t)ix << 44 | cls << 42 | spread2(iy) | spread2(iz) << 1;
}

typedef struct keyed {
  uint64_t key;
  uint32_t cell;
} keyed;

static int by_key(const void *a, const void *b) {
  const keyed *p = a, *q = b;
  return p->key < q->key ? -1 : p->key > q->key;
}

int tb_cells_init(tb_cells *c, double half_len, double radius, double range, size_t cap,
                  tb_err *err) {
  memset(c, 0, sizeof *c);
  /* one cell of margin beyond each wall: grains overlapping a wall stay in range */
  c->h = range;
  c->inv_h = 1.0 / range;
  const double lo[3] = {-half_len, -radius, -radius}, hi[3] = {half_len, radius, radius};
  for (int d = 0; d < 3; d++) {
    c->origin[d] = lo[d] - 0.5 * range;
    c->n[d] = (int)ceil((hi[d] - lo[d] + range) * c->inv_h);
    if (c->n[d] < 1) c->n[d] = 1;
  }
  c->ncell = (size_t)c->n[0] * c->n[1] * c->n[2];
  if (c->n[0] >= (1 << 20) || c->n[1] >= (1 << 21) || c->ncell > UINT32_MAX / 2) {
    tb_err_add(err, TB_EXIT_INPUT, "cell grid %d x %d x %d is too large (cell %g m)", c->n[0],
               c->n[1], c->n[2], range);
    return -1;
  }
  c->cap = cap;
  c->parallel_sort_min = TB_CELLS_PARALLEL_SORT_MIN;
  c->rank_of_cell = malloc(c->ncell * sizeof(uint32_t));
  c->start = calloc(c->ncell + 1, sizeof(uint32_t));
  c->gcell = malloc((cap ? cap : 1) * sizeof(uint32_t));
  c->perm = malloc((cap ? cap : 1) * sizeof(uint32_t));
  c->scratch = malloc((cap ? cap : 1) * sizeof(uint32_t));
  keyed *k = malloc(c->ncell * sizeof(keyed));
  if (!c->rank_of_cell || !c->start || !c->gcell || !c->perm || !c->scratch || !k) {
    free(k);
    tb_cells_free(c);
    tb_err_add(err, TB_EXIT_INPUT, "out of memory for the cell grid (%zu cells)", c->ncell);
    return -1;
  }
  for (int iz = 0; iz < c->n[2]; iz++)
    for (int iy = 0; iy < c->n[1]; iy++)
      for (int ix = 0; ix < c->n[0]; ix++) {
        uint32_t lin = (uint32_t)(ix + c->n[0] * (iy + c->n[1] * iz));
        k[lin].key = tb_cells_order_key((uint32_t)ix, (uint32_t)iy, (uint32_t)iz);
        k[lin].cell = lin;
      }
  qsort(k, c->ncell, sizeof *k, by_key);
  for (size_t r = 0; r < c->ncell; r++)
    c->rank_of_cell[k[r].cell] = (uint32_t)r;
  free(k);
  /* the tiles of a layer (the same in every layer): runs of consecutive ranks in one tile */
  const int ny = c->n[1], nz = c->n[2];
  const size_t cpl = (size_t)ny * (size_t)nz;
  c->tile_rank = malloc((cpl + 1) * sizeof *c->tile_rank);
  if (!c->tile_rank) {
    tb_cells_free(c);
    tb_err_add(err, TB_EXIT_INPUT, "out of memory for the cell grid (%zu cells)", c->ncell);
    return -1;
  }
  int64_t prev = -1;
  int nt = 0;
  for (int q = 0; q <= 4; q++)
    c->class_tile[q] = -1;
  /* layer 0's cells by rank (its ranks are 0 .. cpl - 1) */
  uint32_t *yz = malloc(cpl * sizeof *yz);
  if (!yz) {
    tb_cells_free(c);
    tb_err_add(err, TB_EXIT_INPUT, "out of memory for the cell grid (%zu cells)", c->ncell);
    return -1;
  }
  for (int iz = 0; iz < nz; iz++)
    for (int iy = 0; iy < ny; iy++)
      yz[c->rank_of_cell[(size_t)c->n[0] * (size_t)(iy + ny * iz)]] = (uint32_t)(iy + ny * iz);
  for (size_t r = 0; r < cpl; r++) {
    const int iy = (int)(yz[r] % (uint32_t)ny), iz = (int)(yz[r] / (uint32_t)ny);
    const int64_t tile = (int64_t)(iy >> TB_TILE_SHIFT) | (int64_t)(iz >> TB_TILE_SHIFT) << 32;
    if (tile != prev) {
      const int cls = (iy >> TB_TILE_SHIFT & 1) | (iz >> TB_TILE_SHIFT & 1) << 1;
      for (int q = cls; q >= 0 && c->class_tile[q] < 0; q--)
        c->class_tile[q] = nt;
      c->tile_rank[nt++] = (uint32_t)r;
      prev = tile;
    }
  }
  free(yz);
  c->tile_rank[nt] = (uint32_t)cpl;
  c->ntile = nt;
  for (int q = 0; q <= 4; q++)
    if (c->class_tile[q] < 0) c->class_tile[q] = nt;
  return 0;
}

void tb_cells_free(tb_cells *c) {
  free(c->rank_of_cell);
  free(c->tile_rank);
  free(c->start);
  free(c->gcell);
  free(c->perm);
  free(c->scratch);
  free(c->bucket);
  free(c->hist);
  memset(c, 0, sizeof *c);
}

size_t tb_cells_bytes(const tb_cells *c) {
  return c->ncell * 2 * sizeof(uint32_t) + c->cap * (c->bucket ? 4 : 3) * sizeof(uint32_t) +
         c->hist_len * sizeof(uint32_t);
}

/* The stable counting sort of items [lo, hi) (grain indices items[k], or k itself when items is
 * NULL) by rank into c->perm[lo, hi), for the cells of rank [r0, r0 + ncells): their starts into
 * c->start[r0 ..]. The order inside a cell is kept. Used for all grains at once on one thread,
 * and per layer by the parallel sort. */
static void place_by_cell(tb_cells *c, const uint32_t *rank, const uint32_t *items, uint32_t lo,
                          uint32_t hi, size_t r0, size_t ncells) {
  uint32_t *st = c->start + r0;
  memset(st, 0, ncells * sizeof *st);
  for (uint32_t k = lo; k < hi; k++) { /* counts, shifted by one cell */
    const size_t r = rank[items ? items[k] : k] + 1 - r0;
    if (r < ncells) st[r]++;
  }
  st[0] = lo;
  for (size_t r = 1; r < ncells; r++)
    st[r] += st[r - 1];
  /* place with a cursor per cell, then restore the starts */
  for (uint32_t k = lo; k < hi; k++) {
    const uint32_t i = items ? items[k] : k;
    c->perm[st[rank[i] - r0]++] = i;
  }
  for (size_t r = ncells - 1; r > 0; r--)
    st[r] = st[r - 1];
  st[0] = lo;
}

/* The same permutation and starts in parallel (issue 20: the serial part of the sort limited
 * the scaling model at 16+ threads). Ranks are layer-major (cells.h), so the sort is done in two
 * stable passes: each thread's contiguous chunk of grains into per-layer buckets (offsets from
 * per-thread layer counts, layer-major then thread-minor, so a bucket keeps the original order),
 * then each layer's bucket counting-sorted by cell on its own. Grains of one cell stay in their
 * original order in both passes, so the result is the one-thread sort's for any thread count. */
static int ensure_hist(tb_cells *c, int nt) {
  const size_t need = ((size_t)nt + 1) * (size_t)c->n[0];
  if (need <= c->hist_len && c->bucket) return 0;
  uint32_t *h = realloc(c->hist, need * sizeof *h);
  if (!h) return -1;
  c->hist = h, c->hist_len = need;
  if (!c->bucket) c->bucket = malloc((c->cap ? c->cap : 1) * sizeof(uint32_t));
  return c->bucket ? 0 : -1;
}

static void sort_parallel(tb_cells *c, size_t n, const uint32_t *rank, int nt) {
  const int nx = c->n[0];
  const size_t cpl = (size_t)c->n[1] * (size_t)c->n[2]; /* cells per layer */
  uint32_t *hist = c->hist, *layer_start = c->hist + (size_t)nt * nx;
#pragma omp parallel num_threads(nt)
  {
    /* the team may be smaller than asked (nested, thread limits): chunks of the team's size */
    const int t = omp_get_thread_num(), tn = omp_get_num_threads();
    const size_t i0 = n * (size_t)t / (size_t)tn, i1 = n * ((size_t)t + 1) / (size_t)tn;
    uint32_t *h = hist + (size_t)t * nx;
    memset(h, 0, (size_t)nx * sizeof *h);
    for (size_t i = i0; i < i1; i++)
      h[rank[i] / cpl]++;
#pragma omp barrier
#pragma omp single
    { /* cursors: layer-major, thread-minor */
      uint32_t sum = 0;
      for (int l = 0; l < nx; l++) {
        layer_start[l] = sum;
        for (int u = 0; u < tn; u++) {
          const uint32_t k = hist[(size_t)u * nx + l];
          hist[(size_t)u * nx + l] = sum;
          sum += k;
        }
      }
    } /* implied barrier */
    for (size_t i = i0; i < i1; i++)
      c->bucket[h[rank[i] / cpl]++] = (uint32_t)i;
#pragma omp barrier
    /* each thread the layers that begin in its own chunk (the grains come nearly sorted, so those
     * are the buckets it has just written; the last thread also the empty layers at the end) */
    for (int l = 0; l < nx; l++) {
      const uint32_t lo = layer_start[l], hi = l + 1 < nx ? layer_start[l + 1] : (uint32_t)n;
      if (!(lo >= i0 && (lo < i1 || t == tn - 1))) continue;
      place_by_cell(c, rank, c->bucket, lo, hi, (size_t)l * cpl, cpl);
    }
  } /* implied barrier */
  c->start[c->ncell] = (uint32_t)n;
}

void tb_cells_sort(tb_cells *c, size_t n, const double *x, const double *y, const double *z) {
  uint32_t *rank = c->scratch;
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; i++) {
    c->gcell[i] = tb_cells_index(c, x[i], y[i], z[i]);
    rank[i] = c->rank_of_cell[c->gcell[i]];
  }
  const int nt = omp_get_max_threads();
  if (nt >= c->parallel_sort_min && c->n[0] > 1 && ensure_hist(c, nt) == 0)
    sort_parallel(c, n, rank, nt);
  else
    place_by_cell(c, rank, NULL, 0, (uint32_t)n, 0, c->ncell), c->start[c->ncell] = (uint32_t)n;
  /* gcell in the new order */
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k < n; k++)
    rank[k] = c->gcell[c->perm[k]];
  uint32_t *t = c->gcell;
  c->gcell = rank;
  c->scratch = t;
}
