/* Cell grid and Morton-order counting sort (see cells.h). */
#define _POSIX_C_SOURCE 200809L
#include "tumble/engine/cells.h"

#include <math.h>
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
  return (uint64_t)ix << 42 | spread2(iy) | spread2(iz) << 1;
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
  if (c->n[0] >= (1 << 21) || c->n[1] >= (1 << 21) || c->ncell > UINT32_MAX / 2) {
    tb_err_add(err, TB_EXIT_INPUT, "cell grid %d x %d x %d is too large (cell %g m)", c->n[0],
               c->n[1], c->n[2], range);
    return -1;
  }
  c->cap = cap;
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
  return 0;
}

void tb_cells_free(tb_cells *c) {
  free(c->rank_of_cell);
  free(c->start);
  free(c->gcell);
  free(c->perm);
  free(c->scratch);
  memset(c, 0, sizeof *c);
}

size_t tb_cells_bytes(const tb_cells *c) {
  return c->ncell * 2 * sizeof(uint32_t) + c->cap * 3 * sizeof(uint32_t);
}

void tb_cells_sort(tb_cells *c, size_t n, const double *x, const double *y, const double *z) {
  uint32_t *rank = c->scratch;
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; i++) {
    c->gcell[i] = tb_cells_index(c, x[i], y[i], z[i]);
    rank[i] = c->rank_of_cell[c->gcell[i]];
  }
  /* stable counting sort by rank: the order inside a cell is kept, so the result does not depend
   * on the thread count */
  memset(c->start, 0, (c->ncell + 1) * sizeof(uint32_t));
  for (size_t i = 0; i < n; i++)
    c->start[rank[i] + 1]++;
  for (size_t r = 0; r < c->ncell; r++)
    c->start[r + 1] += c->start[r];
  /* place; use start[r] as a running cursor, then shift back */
  for (size_t i = 0; i < n; i++)
    c->perm[c->start[rank[i]]++] = (uint32_t)i;
  for (size_t r = c->ncell; r > 0; r--)
    c->start[r] = c->start[r - 1];
  c->start[0] = 0;
  /* gcell in the new order */
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k < n; k++)
    rank[k] = c->gcell[c->perm[k]];
  uint32_t *t = c->gcell;
  c->gcell = rank;
  c->scratch = t;
}
