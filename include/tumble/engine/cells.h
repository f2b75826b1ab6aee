/* Cell grid over the drum's bounding box and the Morton sort of grains by cell.
 * Cells are at least the largest interaction range (2 R_max + skin) so that every neighbour lies
 * in the 27 cells around a grain. Grains are ordered by the rank of their cell with a stable
 * counting sort (O(n + cells), deterministic), which also yields each cell's slice of the grain
 * arrays. The rank orders the cells by layer along the drum axis (x) first, then in Morton (Z)
 * order of (y, z) inside the layer: each layer is one contiguous slice of the grain arrays (the
 * colored force loop works on layers, pairs.c) and neighbours stay close in memory. */
#ifndef TUMBLE_CELLS_H
#define TUMBLE_CELLS_H

#include <stddef.h>
#include <stdint.h>

#include "tumble/sys/error.h"

/* The counting sort runs in parallel from this many threads on (the same result on any count).
 * On the 2-core VM of issue 20 the parallel sort measured no faster on 2 threads than the serial
 * one (cross-core traffic; the sort is ~4 ns per grain there), so it starts where the serial
 * O(n) passes begin to weigh: a choice for larger machines, not yet measured on one. */
#define TB_CELLS_PARALLEL_SORT_MIN 4
/* Tiles of (1 << TB_TILE_SHIFT)^2 cells: at least 2 cells wide (see above). */
#define TB_TILE_SHIFT 1
_Static_assert(TB_TILE_SHIFT >= 1, "tiles of one cell: tiles of one colour class would write the "
                                   "same grains (tests/test_schedule.c's brute force shows it)");
typedef struct tb_cells {
  double origin[3]; /* m, lower corner of the grid */
  double h;         /* m, cell edge */
  double inv_h;     /* 1/m */
  int n[3];         /* cells along x, y, z */
  size_t ncell;
  uint32_t *rank_of_cell; /* linear index (ix + nx (iy + ny iz)) -> rank (layer, then Morton) */
  uint32_t *start;        /* by rank, ncell + 1 entries: grains [start[r], start[r+1]) */
  uint32_t *gcell;        /* per grain: linear cell index (valid after tb_cells_sort) */
  uint32_t *perm;         /* per grain: old index of new position k (last sort) */
  uint32_t *scratch;      /* per grain */
  uint32_t *bucket;       /* per grain: the parallel sort's layer buckets (allocated on first use) */
  uint32_t *hist;         /* the parallel sort's per-thread layer cursors, then layer starts */
  size_t hist_len;
  int parallel_sort_min;  /* threads from which the sort runs in parallel (tests lower it) */
  /* The tiles of a layer in rank order (the same in every layer): tile t holds the cells of local
   * ranks [tile_rank[t], tile_rank[t + 1]) (local: rank - layer * ny nz); colour class q the
   * tiles [class_tile[q], class_tile[q + 1]). */
  uint32_t *tile_rank;
  int ntile, class_tile[5];
  size_t cap;
} tb_cells;

/* Grid covering [-half_len, half_len] x [-radius, radius]^2 with cells of edge >= range. */
int tb_cells_init(tb_cells *c, double half_len, double radius, double range, size_t cap,
                  tb_err *err);
void tb_cells_free(tb_cells *c);
/* Linear cell index of a point (clamped into the grid). */
static inline uint32_t tb_cells_index(const tb_cells *c, double x, double y, double z) {
  /* clamped before the conversion: a coordinate far outside the grid must not overflow int
   * (undefined behaviour; found by tests/fuzz/fuzz_state) */
  const double fx = (x - c->origin[0]) * c->inv_h, fy = (y - c->origin[1]) * c->inv_h,
               fz = (z - c->origin[2]) * c->inv_h;
  const int ix = fx < 1 ? 0 : (fx >= c->n[0] ? c->n[0] - 1 : (int)fx);
  const int iy = fy < 1 ? 0 : (fy >= c->n[1] ? c->n[1] - 1 : (int)fy);
  const int iz = fz < 1 ? 0 : (fz >= c->n[2] ? c->n[2] - 1 : (int)fz);
  return (uint32_t)(ix + c->n[0] * (iy + c->n[1] * iz));
}
/* Compute each grain's cell and the permutation that sorts them by Morton rank (into c->perm);
 * fills c->start. The caller permutes the grains, then c->gcell is in the new order. */
void tb_cells_sort(tb_cells *c, size_t n, const double *x, const double *y, const double *z);
/* The key that orders the cells: layer ix in the top bits, then the colour of the (y, z) tile, then
 * the 2D Morton key of (iy, iz). */
uint64_t tb_cells_order_key(uint32_t ix, uint32_t iy, uint32_t iz);
/* First grain of x layer ix (after tb_cells_sort); layer ix holds [begin(ix), begin(ix + 1)). */
static inline uint32_t tb_cells_layer_begin(const tb_cells *c, int ix) {
  return c->start[(size_t)ix * (size_t)c->n[1] * (size_t)c->n[2]];
}
size_t tb_cells_bytes(const tb_cells *c);

#endif
