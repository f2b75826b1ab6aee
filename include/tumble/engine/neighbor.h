/* Verlet neighbour list with a skin: a half list (each pair once, j > i in the sorted order) in
 * compressed rows, built from the cell grid. It is rebuilt (and the grains re-sorted) as soon as
 * the two largest displacements since the last build sum to more than the skin: two grains approach
 * by at most the sum of their displacements, so no pair can come within R_i + R_j unseen (a grain
 * moving skin/2 at most, the older criterion, is the special case of equal displacements).
 * Per-contact state (state_width doubles per pair; none for the laws of SPEC §2) is carried across
 * a rebuild and reorder by matching the partners' permanent ids, as LAMMPS fix neigh/history does.
 */
#ifndef TUMBLE_NEIGHBOR_H
#define TUMBLE_NEIGHBOR_H

#include <stddef.h>
#include <stdint.h>

#include "tumble/engine/cells.h"
#include "tumble/sys/error.h"
#include "tumble/engine/grains.h"

/* the parts of a build, in its order: the Morton sort (cells), the permutation of every grain
 * array, the scan of the layers into thread buffers, the rows (capacity check and prefix sums),
 * the layers' copy into place, the per-contact state carried, the reference positions and the
 * pair pass's records */
enum {
  TB_NLIST_PART_SORT,
  TB_NLIST_PART_PERMUTE,
  TB_NLIST_PART_SCAN,
  TB_NLIST_PART_ROWS,
  TB_NLIST_PART_COPY,
  TB_NLIST_PART_CARRY,
  TB_NLIST_PART_MIRROR,
  TB_NLIST_PARTS
};
/* their names, an initialiser (the engine's files are compiled once per vector path) */
#define TB_NLIST_PART_NAMES {"sort", "permute", "scan", "rows", "copy", "carry", "mirror"}

typedef struct tb_nlist {
  size_t npairs, cap_pairs;
  uint32_t *start; /* n + 1: pairs of grain i are [start[i], start[i+1]) */
  uint32_t *j;     /* partner index (j > i) */
  uint32_t *i;     /* first grain of each pair (i of pair k: start[i] <= k < start[i+1]), so that
                    * the pair loop reads a block's pairs as two contiguous slices */
  uint8_t *t;      /* law of each pair, TB_NSPECIES species_i + species_j (set at the build, so
                    * that the pair loop loads it instead of gathering two species per contact;
                    * cap_i entries and 16 bytes of padding for vector loads) */
  size_t cap_i;    /* entries of i and t (their own: j is swapped with old_j while state is
                    * carried) */
  int state_width; /* doubles of per-contact state per pair */
  double *state;   /* npairs * state_width */
  /* previous list, kept while state is transferred */
  uint32_t *old_start, *old_j;
  double *old_state;
  size_t old_cap;
  double skin;       /* m */
  int max_per_grain; /* capacity guard */
  long builds;       /* number of builds so far */
  double time_sort;  /* s, accumulated wall time of the Morton sort and permutation */
  /* s, accumulated wall time of each part of the build (TB_NLIST_PART_*: what the scaling model
   * partitions as the code does, bench/scaling_model.py) */
  double time_part[TB_NLIST_PARTS];
  /* one-pass build: each thread scans whole cell layers into its own buffer, then the layers are
   * copied into j in order (the list does not depend on the thread count) */
  int nbuf;          /* thread buffers allocated */
  uint32_t **buf;    /* per thread */
  size_t *buf_cap;   /* per thread, entries */
  size_t *layer_src; /* per layer: thread, offset, count (3 entries) */
  int nlayers;
  size_t n; /* grains the list was built for */
} tb_nlist;

int tb_nlist_init(tb_nlist *nl, size_t n, double skin, int max_per_grain, int state_width,
                  tb_err *err);
void tb_nlist_free(tb_nlist *nl);
/* Sort the grains by cell (permuting every grain array), then rebuild the list. On a capacity
 * problem the error names the grain and what to change. */
int tb_nlist_build(tb_nlist *nl, tb_cells *c, tb_grains *g, long step, tb_err *err);
/* The pair of grains a and b (indices in the list's order) in either orientation: its index, with
 * *swapped = 1 when it is stored as (b, a) (a vector state then changes sign), or -1 if it is not
 * listed. old: in the previous list (kept while a build carries the state; its indices are the
 * order before that build's sort), else in the current one (a restart restoring state by id). */
long tb_nlist_find(const tb_nlist *nl, int old, uint32_t a, uint32_t b, int *swapped);
/* Add a squared displacement to a running top two (*m1 >= *m2, both 0 to start), branch-free;
 * the top two of a union is the top two of its parts' top twos added one by one. */
static inline void tb_top2_add(double d2, double *m1, double *m2) {
  const double lo = d2 < *m1 ? d2 : *m1;
  *m2 = lo > *m2 ? lo : *m2;
  *m1 = d2 > *m1 ? d2 : *m1;
}
/* The largest and the second largest squared displacement (of two different grains; 0 if n < 2)
 * since the last build. */
void tb_nlist_top2_disp2(const tb_grains *g, double *m1, double *m2);
/* Whether the list must be rebuilt, from the two largest squared displacements since the last
 * build: |d_1| + |d_2| > skin. */
static inline int tb_nlist_needs_rebuild(double m1, double m2, double skin) {
  return __builtin_sqrt(m1) + __builtin_sqrt(m2) > skin;
}
size_t tb_nlist_bytes_per_grain(const tb_nlist *nl);

#endif
