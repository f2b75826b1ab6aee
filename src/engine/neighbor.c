/* Half Verlet list from the cell grid, with per-contact state carried across rebuilds. */
#define _POSIX_C_SOURCE 200809L
#include "tumble/engine/neighbor.h"
#include "tumble/model/params.h"

#include <omp.h>
#if defined(__AVX512F__)
#include "tumble/engine/avx512.h"
#elif defined(__AVX2__)
#include "tumble/engine/avx2.h"
#endif
#include <stdlib.h>
#include <string.h>

int tb_nlist_init(tb_nlist *nl, size_t n, double skin, int max_per_grain, int state_width,
                  tb_err *err) {
  memset(nl, 0, sizeof *nl);
  nl->skin = skin;
  nl->max_per_grain = max_per_grain;
  nl->state_width = state_width;
  nl->n = n;
  nl->start = calloc(n + 1, sizeof(uint32_t));
  nl->old_start =
      state_width > 0 ? calloc(n + 1, sizeof(uint32_t)) : NULL; /* state transfer only */
  if (!nl->start || (state_width > 0 && !nl->old_start)) {
    tb_nlist_free(nl);
    tb_err_add(err, TB_EXIT_INPUT, "out of memory for the neighbour list (%zu grains)", n);
    return -1;
  }
  return 0;
}

void tb_nlist_free(tb_nlist *nl) {
  for (int t = 0; t < nl->nbuf; t++)
    free(nl->buf[t]);
  free(nl->buf);
  free(nl->buf_cap);
  free(nl->layer_src);
  free(nl->start);
  free(nl->j);
  free(nl->i);
  free(nl->t);
  free(nl->state);
  free(nl->old_start);
  free(nl->old_j);
  free(nl->old_state);
  memset(nl, 0, sizeof *nl);
}

size_t tb_nlist_bytes_per_grain(const tb_nlist *nl) {
  if (nl->n == 0) return 0;
  size_t per_pair = sizeof(uint32_t) + (size_t)nl->state_width * sizeof(double);
  const size_t lists = nl->state_width > 0 ? 2 : 1; /* the old list is kept only to carry state */
  size_t both = lists * (nl->cap_pairs * per_pair + (nl->n + 1) * sizeof(uint32_t));
  both += nl->cap_i * (sizeof(uint32_t) + sizeof(uint8_t));
  for (int t = 0; t < nl->nbuf; t++)
    both += nl->buf_cap[t] * sizeof(uint32_t);
  return both / nl->n;
}

void tb_nlist_top2_disp2(const tb_grains *g, double *m1, double *m2) {
  double a = 0.0, b = 0.0;
  for (size_t i = 0; i < g->n; i++) {
    const double dx = g->x[i] - g->xb[i], dy = g->y[i] - g->yb[i], dz = g->z[i] - g->zb[i];
    tb_top2_add(dx * dx + dy * dy + dz * dz, &a, &b);
  }
  *m1 = a, *m2 = b;
}

/* Grains of a 2 x 2 group of cells up to which the group shares one candidate buffer. */
#define TB_GROUP_MAX 8

/* Candidates shared by the grains of one cell: the grains of the cells (dx = 0, 1) x 3 x 3 around
 * it that can come after them (layer ix - 1 and the cells of layer ix with a lower rank hold only
 * earlier grains), copied contiguously in the order the stencil visits them, padded to a multiple
 * of 8 with grains far away. Each grain of the cell then scans one contiguous buffer: no per-cell
 * loop, short slices or masks per grain. */
typedef struct cand_buf {
  double *x, *y, *z, *r;
  uint32_t *idx;
  uint32_t *all; /* every grain of the stencil's slices, in order (the vector paths' fill) */
  size_t n, cap;
} cand_buf;

#if !defined(__AVX512F__) && defined(__AVX2__)
int32_t tb_avx2_left_pd[16][8], tb_avx2_left_pi[16][8];
void tb_avx2_tables(void) {
  static int done = 0;
  if (__atomic_load_n(&done, __ATOMIC_ACQUIRE)) return;
#pragma omp critical(tb_avx2_tables)
  if (!done) {
    for (int m = 0; m < 16; m++) {
      int k = 0;
      for (int l = 0; l < 4; l++)
        if (m >> l & 1)
          tb_avx2_left_pd[m][2 * k] = 2 * l, tb_avx2_left_pd[m][2 * k + 1] = 2 * l + 1,
                                 tb_avx2_left_pi[m][k] = l, k++;
      for (int r = k; r < 4; r++)
        tb_avx2_left_pd[m][2 * r] = 0, tb_avx2_left_pd[m][2 * r + 1] = 1, tb_avx2_left_pi[m][r] = 0;
      for (int r = 4; r < 8; r++)
        tb_avx2_left_pi[m][r] = 0;
    }
    __atomic_store_n(&done, 1, __ATOMIC_RELEASE);
  }
}
#endif

static void cand_free(cand_buf *cb) {
  free(cb->x), free(cb->y), free(cb->z), free(cb->r), free(cb->idx), free(cb->all);
  memset(cb, 0, sizeof *cb);
}

/* Fill cb for the grains [first, last) of layer ix that lie in the cells y0..y1 x z0..z1 of it
 * (one cell, or an aligned 2 x 2 group of cells: consecutive in the Morton order of the layer):
 * their stencil is the cells y0 - 1..y1 + 1 x z0 - 1..z1 + 1 of layers ix and ix + 1. Returns -1
 * when out of memory. */
static int cand_fill(const tb_cells *c, const tb_grains *g, double skin, int ix, int y0, int y1,
                     int z0, int z1, uint32_t first, uint32_t last, cand_buf *cb) {
  const int nx = c->n[0], ny = c->n[1], nz = c->n[2];
  uint32_t sb[32], se[32];
  int ns = 0;
  size_t total = 0;
  for (int cz = z0 - 1; cz <= z1 + 1; cz++) {
    if (cz < 0 || cz >= nz) continue;
    for (int cy = y0 - 1; cy <= y1 + 1; cy++) {
      if (cy < 0 || cy >= ny) continue;
      for (int dx = 0; dx <= 1; dx++) {
        const int cx = ix + dx;
        if (cx >= nx) continue;
        const uint32_t r = c->rank_of_cell[cx + nx * (cy + ny * cz)];
        uint32_t b = c->start[r];
        const uint32_t e = c->start[r + 1];
        if (e <= first) continue; /* only grains before this cell's */
        if (b < first) b = first;
        sb[ns] = b, se[ns] = e, ns++, total += e - b;
      }
    }
  }
  if (total + 16 > cb->cap) { /* + 16: vector stores past the end, padding */
    const size_t cap = total + total / 2 + 64;
    cand_free(cb);
    cb->x = malloc(cap * sizeof(double)), cb->y = malloc(cap * sizeof(double));
    cb->z = malloc(cap * sizeof(double)), cb->r = malloc(cap * sizeof(double));
    cb->idx = malloc(cap * sizeof(uint32_t)), cb->all = malloc(cap * sizeof(uint32_t));
    if (!cb->x || !cb->y || !cb->z || !cb->r || !cb->idx || !cb->all) return cand_free(cb), -1;
    cb->cap = cap;
  }
  size_t m = 0;
  /* Only the candidates that can reach some grain of the cell: nearer to the bounding box of the
   * cell's grains than R_max (of the cell) + R_j + skin. Exact, not a heuristic: a coordinate
   * difference to the box is at most the one to any grain inside it, and IEEE + and * are
   * monotonic, so every pair scan_grain would accept survives (the list does not change). */
  double lo[3] = {g->x[first], g->y[first], g->z[first]}, hi[3] = {lo[0], lo[1], lo[2]};
  double rmax = g->rad[first];
  for (uint32_t i = first + 1; i < last; i++) {
    const double p[3] = {g->x[i], g->y[i], g->z[i]};
    for (int d = 0; d < 3; d++)
      lo[d] = p[d] < lo[d] ? p[d] : lo[d], hi[d] = p[d] > hi[d] ? p[d] : hi[d];
    rmax = g->rad[i] > rmax ? g->rad[i] : rmax;
  }
#if defined(__AVX512F__) || defined(__AVX2__)
  /* the slices' grains listed in order (most slices hold 0-2 grains: a vector per slice would run
   * mostly empty), then read a vector at a time from their records (xr: x y z r, one 32-byte load
   * each) and transposed: the same values in the same order as the slices' arrays */
  uint32_t *restrict all = cb->all;
  size_t t = 0;
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7); /* 8 indices a store (AVX2) */
  for (int k = 0; k < ns; k++) /* (a loop by grain measured 10 % slower: its short trips) */
    for (uint32_t j = sb[k]; j < se[k]; j += 8) {
      _mm256_storeu_si256((__m256i *)(all + t), _mm256_add_epi32(_mm256_set1_epi32((int)j), lane));
      t += se[k] - j >= 8 ? 8 : se[k] - j;
    }
  for (int e = 0; e < 8; e++) /* a vector's dead lanes read a grain's record, never kept */
    all[t + (size_t)e] = first;
  const double *restrict xr = g->xr;
#endif
#if defined(__AVX512F__)
  const __m512d zero = _mm512_setzero_pd(), vrmax = _mm512_set1_pd(rmax),
                vskin = _mm512_set1_pd(skin);
  const __m512d lox = _mm512_set1_pd(lo[0]), loy = _mm512_set1_pd(lo[1]),
                loz = _mm512_set1_pd(lo[2]), hix = _mm512_set1_pd(hi[0]),
                hiy = _mm512_set1_pd(hi[1]), hiz = _mm512_set1_pd(hi[2]);
  for (size_t q = 0; q < t; q += 8) {
    const __mmask8 live = t - q >= 8 ? 0xff : (__mmask8)((1u << (t - q)) - 1);
    const __m256i idx = _mm256_loadu_si256((const __m256i *)(all + q));
    __m512d xj, yj, zj, rj;
    tb_load_xr8(xr, idx, &xj, &yj, &zj, &rj);
    const __m512d dx =
        _mm512_max_pd(_mm512_max_pd(_mm512_sub_pd(lox, xj), _mm512_sub_pd(xj, hix)), zero);
    const __m512d dy =
        _mm512_max_pd(_mm512_max_pd(_mm512_sub_pd(loy, yj), _mm512_sub_pd(yj, hiy)), zero);
    const __m512d dz =
        _mm512_max_pd(_mm512_max_pd(_mm512_sub_pd(loz, zj), _mm512_sub_pd(zj, hiz)), zero);
    const __m512d cut = _mm512_add_pd(_mm512_add_pd(vrmax, rj), vskin);
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
                                     _mm512_mul_pd(dz, dz));
    const __mmask8 keep = _mm512_mask_cmp_pd_mask(live, d2, _mm512_mul_pd(cut, cut), _CMP_LT_OQ);
    if (!keep) continue;
    _mm512_storeu_pd(cb->x + m, _mm512_maskz_compress_pd(keep, xj));
    _mm512_storeu_pd(cb->y + m, _mm512_maskz_compress_pd(keep, yj));
    _mm512_storeu_pd(cb->z + m, _mm512_maskz_compress_pd(keep, zj));
    _mm512_storeu_pd(cb->r + m, _mm512_maskz_compress_pd(keep, rj));
    _mm256_storeu_si256((__m256i *)(cb->idx + m), _mm256_maskz_compress_epi32(keep, idx));
    m += (size_t)__builtin_popcount(keep);
  }
#elif defined(__AVX2__)
  tb_avx2_tables();
  const __m256d zero = _mm256_setzero_pd(), vrmax = _mm256_set1_pd(rmax),
                vskin = _mm256_set1_pd(skin);
  const __m256d lox = _mm256_set1_pd(lo[0]), loy = _mm256_set1_pd(lo[1]),
                loz = _mm256_set1_pd(lo[2]), hix = _mm256_set1_pd(hi[0]),
                hiy = _mm256_set1_pd(hi[1]), hiz = _mm256_set1_pd(hi[2]);
  for (size_t q = 0; q < t; q += 4) {
    const __m256d live = tb_live4(t - q >= 4 ? 4 : (int)(t - q));
    const __m128i idx = _mm_loadu_si128((const __m128i *)(all + q));
    __m256d xj, yj, zj, rj;
    tb_load_xr4(xr, idx, &xj, &yj, &zj, &rj);
    const __m256d dx =
        _mm256_max_pd(_mm256_max_pd(_mm256_sub_pd(lox, xj), _mm256_sub_pd(xj, hix)), zero);
    const __m256d dy =
        _mm256_max_pd(_mm256_max_pd(_mm256_sub_pd(loy, yj), _mm256_sub_pd(yj, hiy)), zero);
    const __m256d dz =
        _mm256_max_pd(_mm256_max_pd(_mm256_sub_pd(loz, zj), _mm256_sub_pd(zj, hiz)), zero);
    const __m256d cut = _mm256_add_pd(_mm256_add_pd(vrmax, rj), vskin);
    const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                     _mm256_mul_pd(dz, dz));
    const int keep = _mm256_movemask_pd(
        _mm256_and_pd(_mm256_cmp_pd(d2, _mm256_mul_pd(cut, cut), _CMP_LT_OQ), live));
    if (!keep) continue;
    _mm256_storeu_pd(cb->x + m, tb_compress4_pd(keep, xj));
    _mm256_storeu_pd(cb->y + m, tb_compress4_pd(keep, yj));
    _mm256_storeu_pd(cb->z + m, tb_compress4_pd(keep, zj));
    _mm256_storeu_pd(cb->r + m, tb_compress4_pd(keep, rj));
    _mm_storeu_si128((__m128i *)(cb->idx + m), tb_compress4_epi32(keep, idx));
    m += (size_t)__builtin_popcount((unsigned)keep);
  }
#else
  for (int k = 0; k < ns; k++)
    for (uint32_t j = sb[k]; j < se[k]; j++) {
      const double p[3] = {g->x[j], g->y[j], g->z[j]};
      double d2 = 0;
      for (int d = 0; d < 3; d++) {
        const double a = lo[d] - p[d], b = p[d] - hi[d];
        const double e = a > b ? (a > 0 ? a : 0) : (b > 0 ? b : 0);
        d2 += e * e;
      }
      const double cut = rmax + g->rad[j] + skin;
      if (d2 < cut * cut)
        cb->x[m] = p[0], cb->y[m] = p[1], cb->z[m] = p[2], cb->r[m] = g->rad[j], cb->idx[m++] = j;
    }
#endif
  const size_t need = (m + 7) / 8 * 8;
  for (; m < need; m++) /* padding: never within range, and index 0 is never after i */
    cb->x[m] = 1e30, cb->y[m] = cb->z[m] = cb->r[m] = 0.0, cb->idx[m] = 0;
  cb->n = need;
  return 0;
}

/* The j > i within range of grain i among the candidates of its cell, in their order. Writes at
 * most limit partners to out (which has 8 entries of room past limit) and returns how many there
 * are. */
static uint32_t scan_grain(const cand_buf *cb, const tb_grains *g, double skin, uint32_t i,
                           uint32_t *out, uint32_t limit) {
  const double xi = g->x[i], yi = g->y[i], zi = g->z[i], ri = g->rad[i];
  uint32_t count = 0;
#if defined(__AVX512F__)
  const __m512d vxi = _mm512_set1_pd(xi), vyi = _mm512_set1_pd(yi), vzi = _mm512_set1_pd(zi),
                vri = _mm512_set1_pd(ri), vskin = _mm512_set1_pd(skin);
  const __m256i vi = _mm256_set1_epi32((int)i);
  for (size_t q = 0; q < cb->n; q += 8) {
    const __m512d ddx = _mm512_sub_pd(vxi, _mm512_loadu_pd(cb->x + q));
    const __m512d ddy = _mm512_sub_pd(vyi, _mm512_loadu_pd(cb->y + q));
    const __m512d ddz = _mm512_sub_pd(vzi, _mm512_loadu_pd(cb->z + q));
    const __m512d cut = _mm512_add_pd(_mm512_add_pd(vri, _mm512_loadu_pd(cb->r + q)), vskin);
    const __m512d d2 = _mm512_add_pd(
        _mm512_add_pd(_mm512_mul_pd(ddx, ddx), _mm512_mul_pd(ddy, ddy)), _mm512_mul_pd(ddz, ddz));
    const __m256i idx = _mm256_loadu_si256((const __m256i *)(cb->idx + q));
    const __mmask8 after = _mm256_cmpgt_epu32_mask(idx, vi);
    const __mmask8 hit = _mm512_mask_cmp_pd_mask(after, d2, _mm512_mul_pd(cut, cut), _CMP_LT_OQ);
    if (!hit) continue;
    if (count < limit)
      _mm256_storeu_si256((__m256i *)(out + count), _mm256_maskz_compress_epi32(hit, idx));
    count += (uint32_t)__builtin_popcount(hit);
  }
#elif defined(__AVX2__)
  const __m256d vxi = _mm256_set1_pd(xi), vyi = _mm256_set1_pd(yi), vzi = _mm256_set1_pd(zi),
                vri = _mm256_set1_pd(ri), vskin = _mm256_set1_pd(skin);
  const __m128i vi = _mm_set1_epi32((int)i); /* indices < 2^31 (sim.c): a signed compare */
  for (size_t q = 0; q < cb->n; q += 4) {
    const __m256d ddx = _mm256_sub_pd(vxi, _mm256_loadu_pd(cb->x + q));
    const __m256d ddy = _mm256_sub_pd(vyi, _mm256_loadu_pd(cb->y + q));
    const __m256d ddz = _mm256_sub_pd(vzi, _mm256_loadu_pd(cb->z + q));
    const __m256d cut = _mm256_add_pd(_mm256_add_pd(vri, _mm256_loadu_pd(cb->r + q)), vskin);
    const __m256d d2 = _mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(ddx, ddx), _mm256_mul_pd(ddy, ddy)), _mm256_mul_pd(ddz, ddz));
    const __m128i idx = _mm_loadu_si128((const __m128i *)(cb->idx + q));
    const __m256d after = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_cmpgt_epi32(idx, vi)));
    const int hit = _mm256_movemask_pd(
        _mm256_and_pd(after, _mm256_cmp_pd(d2, _mm256_mul_pd(cut, cut), _CMP_LT_OQ)));
    if (!hit) continue;
    if (count < limit) _mm_storeu_si128((__m128i *)(out + count), tb_compress4_epi32(hit, idx));
    count += (uint32_t)__builtin_popcount((unsigned)hit);
  }
#else
  for (size_t q = 0; q < cb->n; q++) {
    const double ddx = xi - cb->x[q], ddy = yi - cb->y[q], ddz = zi - cb->z[q];
    const double cut = ri + cb->r[q] + skin;
    if (cb->idx[q] > i && ddx * ddx + ddy * ddy + ddz * ddz < cut * cut) {
      if (count < limit) out[count] = cb->idx[q];
      count++;
    }
  }
#endif
  return count;
}

long tb_nlist_find(const tb_nlist *nl, int old, uint32_t a, uint32_t b, int *swapped) {
  const uint32_t *start = old ? nl->old_start : nl->start, *j = old ? nl->old_j : nl->j;
  for (uint32_t k = start[a]; k < start[a + 1]; k++)
    if (j[k] == b) return (*swapped = 0, (long)k);
  for (uint32_t k = start[b]; k < start[b + 1]; k++)
    if (j[k] == a) return (*swapped = 1, (long)k);
  return -1;
}

/* The current list becomes the old one (its state to be carried to the new list). */
static void swap_lists(tb_nlist *nl) {
  uint32_t *t = nl->old_start;
  nl->old_start = nl->start;
  nl->start = t;
  uint32_t *tj = nl->old_j;
  nl->old_j = nl->j;
  nl->j = tj;
  double *ts = nl->old_state;
  nl->old_state = nl->state;
  nl->state = ts;
  size_t tc = nl->old_cap;
  nl->old_cap = nl->cap_pairs;
  nl->cap_pairs = tc;
}

/* A buffer per thread and a source record per layer for nth threads and nlay layers. */
static int ensure_buffers(tb_nlist *nl, int nlay, int nth) {
  if (nth <= nl->nbuf && nlay <= nl->nlayers) return 0;
  uint32_t **nb = realloc(nl->buf, (size_t)nth * sizeof *nb);
  size_t *nc = nb ? realloc(nl->buf_cap, (size_t)nth * sizeof *nc) : NULL;
  size_t *ls = nc ? realloc(nl->layer_src, 4 * (size_t)nlay * sizeof *ls) : NULL;
  if (nb) nl->buf = nb;
  if (nc) nl->buf_cap = nc;
  if (ls) nl->layer_src = ls, nl->nlayers = nlay;
  if (!ls) return -1;
  for (int t = nl->nbuf; t < nth; t++)
    nl->buf[t] = NULL, nl->buf_cap[t] = 0;
  if (nth > nl->nbuf) nl->nbuf = nth;
  return 0;
}

/* The first grain i of a cell, and the end of what one candidate buffer serves from it: its cell,
 * or its aligned 2 x 2 group of cells in the layer when the group holds few grains (large
 * grains: ~2 per cell): one candidate buffer then serves the whole group, and filling it, not
 * scanning it, is what costs there. ix and the cell rows [y0, y1] x [z0, z1] for cand_fill. */
static uint32_t cell_group(const tb_cells *c, uint32_t i, int *ix, int *y0, int *y1, int *z0,
                           int *z1) {
  const uint32_t lin = c->gcell[i];
  const int nx = c->n[0], ny = c->n[1];
  *ix = (int)(lin % (uint32_t)nx);
  const int iy = (int)(lin / (uint32_t)nx % (uint32_t)ny),
            iz = (int)(lin / ((uint32_t)nx * (uint32_t)ny));
  *y0 = *y1 = iy, *z0 = *z1 = iz;
  uint32_t cell_end = c->start[c->rank_of_cell[lin] + 1];
  const int gy0 = iy & ~1, gz0 = iz & ~1; /* the group: consecutive ranks, lowest first */
  if (c->start[c->rank_of_cell[*ix + nx * (gy0 + ny * gz0)]] == i) { /* i is its first grain */
    const int gy1 = gy0 + 1 < ny ? gy0 + 1 : gy0, gz1 = gz0 + 1 < c->n[2] ? gz0 + 1 : gz0;
    uint32_t gend = cell_end;
    for (int cz = gz0; cz <= gz1; cz++)
      for (int cy = gy0; cy <= gy1; cy++) {
        const uint32_t e = c->start[c->rank_of_cell[*ix + nx * (cy + ny * cz)] + 1];
        gend = e > gend ? e : gend;
      }
    if (gend - i <= TB_GROUP_MAX) *y0 = gy0, *y1 = gy1, *z0 = gz0, *z1 = gz1, cell_end = gend;
  }
  return cell_end;
}

/* One pass over the cell layers (threads take whole layers): each grain's partners j > i into
 * the thread's buffer, its count into cnt[i] (counted past the limit, stored up to it), and per
 * layer where its partners lie. Returns 1 on out of memory. */
static int scan_layers(tb_nlist *nl, const tb_cells *c, const tb_grains *g, uint32_t *cnt) {
  const int nlay = c->n[0];
  const uint32_t limit = (uint32_t)nl->max_per_grain;
  int oom = 0;
#pragma omp parallel reduction(+ : oom)
  {
    const int t = omp_get_thread_num();
    size_t used = 0;
    cand_buf cb = {0};
#pragma omp for schedule(dynamic, 1)
    for (int b = 0; b < nlay; b++) {
      const size_t off = used;
      const uint32_t i0 = tb_cells_layer_begin(c, b), i1 = tb_cells_layer_begin(c, b + 1);
      for (uint32_t i = i0; i < i1 && !oom;) {
        int ix, y0, y1, z0, z1;
        const uint32_t cell_end = cell_group(c, i, &ix, &y0, &y1, &z0, &z1);
        if (cand_fill(c, g, nl->skin, ix, y0, y1, z0, z1, i, cell_end, &cb)) {
          oom = 1;
          break;
        }
        for (; i < cell_end; i++) {
          if (used + limit + 8 > nl->buf_cap[t]) { /* + 8: room for a vector store (scan_grain) */
            size_t cap = nl->buf_cap[t] + nl->buf_cap[t] / 4 + 1024 + limit;
            uint32_t *nb = realloc(nl->buf[t], cap * sizeof *nb);
            if (!nb) {
              oom = 1;
              break;
            }
            nl->buf[t] = nb, nl->buf_cap[t] = cap;
          }
          cnt[i] = scan_grain(&cb, g, nl->skin, i, nl->buf[t] + used, limit);
          used += cnt[i] < limit ? cnt[i] : limit;
        }
      }
      nl->layer_src[4 * b] = (size_t)t, nl->layer_src[4 * b + 1] = off;
      nl->layer_src[4 * b + 2] = used - off;
    }
    cand_free(&cb);
  }
  return oom != 0;
}

/* The grain with the most partners beyond the limit, named in the error; 0 if none. */
static int check_capacity(const tb_nlist *nl, const tb_grains *g, const uint32_t *cnt, long step,
                          tb_err *err) {
  const uint32_t limit = (uint32_t)nl->max_per_grain;
  const size_t n = g->n;
  uint32_t most = 0;
#pragma omp parallel for schedule(static) reduction(max : most)
  for (size_t i = 0; i < n; i++)
    if (cnt[i] > most) most = cnt[i];
  if (most <= limit) return 0;
  size_t worst = 0; /* the first grain with the most */
  while (cnt[worst] != most)
    worst++;
  tb_err_add(err, TB_EXIT_GUARD,
             "step %ld: grain %u at (%.4g, %.4g, %.4g) m has %u neighbours, more than "
             "neighbor.max_neighbors = %d: grains are piling into each other (raise "
             "time.steps_per_contact) or the capacity is too small (raise neighbor.max_neighbors)",
             step, g->id[worst], g->x[worst], g->y[worst], g->z[worst], most, nl->max_per_grain);
  return -1;
}

/* Thread t of tn's contiguous range of layers [*b0, *b1), cut so that each range holds about
 * 1/tn of the layers' weight (their grains, plus their pairs with pairs set: a pulse's layers
 * weigh ten times the rest). Contiguous, so that no two threads write next to each other's
 * layers (schedule(dynamic, 1) over layers measured 7.6 us a step slower on pulse-L420 at 2
 * threads, the rows' and copy's lines shared at every layer's edge); integer arithmetic, so that
 * thread t's end is thread t + 1's start. */
static uint64_t layer_weight(const tb_cells *c, const tb_nlist *nl, int pairs, int b) {
  return tb_cells_layer_begin(c, b + 1) - tb_cells_layer_begin(c, b) +
         (pairs ? nl->layer_src[4 * b + 2] : 0);
}

static void layer_range(const tb_cells *c, const tb_nlist *nl, int pairs, int t, int tn, int *b0,
                        int *b1) {
  const int nlay = c->n[0];
  uint64_t total = 0;
  for (int b = 0; b < nlay; b++)
    total += layer_weight(c, nl, pairs, b);
  const uint64_t lo = total * (uint64_t)t, hi = total * (uint64_t)(t + 1), ntn = (uint64_t)tn;
  uint64_t cum = 0;
  *b0 = *b1 = nlay;
  int found = 0;
  for (int b = 0; b < nlay; b++) {
    if (!found && cum * ntn >= lo) *b0 = b, found = 1;
    if (t + 1 < tn && cum * ntn >= hi) {
      *b1 = b;
      break;
    }
    cum += layer_weight(c, nl, pairs, b);
  }
  if (*b1 < *b0) *b1 = *b0;
}

/* The row starts from the counts, and room for npairs partners, their state and first grains. */
static int place_rows(tb_nlist *nl, const tb_cells *c, size_t n, long step, tb_err *err) {
  /* the prefix sum by layers: each layer's base from the layers' totals (scan_layers; every count
   * is within the limit here, check_capacity), then the layers' own sums in parallel */
  const int nlay = c->n[0];
  size_t base = 0;
  for (int b = 0; b < nlay; b++)
    nl->layer_src[4 * b + 3] = base, base += nl->layer_src[4 * b + 2];
  nl->start[0] = 0;
  /* each thread a contiguous range of layers balanced by grains (layer_range: static chunks of
   * layers do not balance a pulse at 16 threads, bench/scaling_model.py); each layer's sum is the
   * same on any thread */
#pragma omp parallel
  {
    int b0, b1;
    layer_range(c, nl, 0, omp_get_thread_num(), omp_get_num_threads(), &b0, &b1);
    for (int b = b0; b < b1; b++) {
      const uint32_t i0 = tb_cells_layer_begin(c, b), i1 = tb_cells_layer_begin(c, b + 1);
      uint32_t s = (uint32_t)nl->layer_src[4 * b + 3];
      for (uint32_t i = i0; i < i1; i++)
        s += nl->start[i + 1], nl->start[i + 1] = s;
    }
  }
  nl->npairs = nl->start[n];
  if (nl->npairs != base) { /* the layers' totals and the counts disagree: a defect, not input */
    tb_err_add(err, TB_EXIT_GUARD, "step %ld: neighbour rows sum to %zu pairs, layers to %zu",
               step, nl->npairs, base);
    return -1;
  }
  if (nl->npairs > nl->cap_pairs) {
    size_t cap = nl->npairs + nl->npairs / 4 + 64;
    uint32_t *nj = realloc(nl->j, cap * sizeof(uint32_t));
    double *ns =
        nl->state_width ? realloc(nl->state, cap * nl->state_width * sizeof(double)) : NULL;
    if (!nj || (nl->state_width && !ns)) {
      if (nj) nl->j = nj;
      if (ns) nl->state = ns;
      tb_err_add(err, TB_EXIT_GUARD, "step %ld: out of memory for %zu neighbour pairs", step,
                 nl->npairs);
      return -1;
    }
    nl->j = nj;
    nl->state = ns;
    nl->cap_pairs = cap;
  }
  if (nl->npairs > nl->cap_i) {
    size_t cap = nl->npairs + nl->npairs / 4 + 64;
    uint32_t *ni = realloc(nl->i, cap * sizeof(uint32_t));
    if (ni) nl->i = ni;
    uint8_t *nt = ni ? realloc(nl->t, cap + 16) : NULL;
    if (nt) nl->t = nt, memset(nt + nl->npairs, 0, cap + 16 - nl->npairs);
    if (!ni || !nt) {
      tb_err_add(err, TB_EXIT_GUARD, "step %ld: out of memory for %zu neighbour pairs", step,
                 nl->npairs);
      return -1;
    }
    nl->cap_i = cap;
  }
  return 0;
}

/* Each layer's partners from its thread's buffer into place, the pairs' first grains and laws
 * (each thread a contiguous range of layers balanced by grains and pairs, layer_range; the copy
 * is the same on any thread). */
static void copy_layers(tb_nlist *nl, const tb_cells *c, const tb_grains *g) {
  const uint8_t *sp = g->species;
#pragma omp parallel
  {
    int b0, b1;
    layer_range(c, nl, 1, omp_get_thread_num(), omp_get_num_threads(), &b0, &b1);
    for (int b = b0; b < b1; b++) {
      const size_t *src = nl->layer_src + 4 * b;
      const uint32_t i0 = tb_cells_layer_begin(c, b), i1 = tb_cells_layer_begin(c, b + 1);
      if (src[2])
        memcpy(nl->j + nl->start[i0], nl->buf[src[0]] + src[1], src[2] * sizeof(uint32_t));
      for (uint32_t i = i0; i < i1; i++)
        for (uint32_t k = nl->start[i]; k < nl->start[i + 1]; k++)
          nl->i[k] = i, nl->t[k] = (uint8_t)(TB_NSPECIES * sp[i] + sp[nl->j[k]]);
    }
  }
}

/* Per-contact state carried from the old list: new (i, j) was old (perm[i], perm[j]); a pair in
 * the other orientation negates its vector state; a new pair starts at zero. */
static void carry_state(tb_nlist *nl, const uint32_t *perm, size_t n, int keep) {
  const int w = nl->state_width;
  if (w <= 0) return;
#pragma omp parallel for schedule(dynamic, 256)
  for (size_t i = 0; i < n; i++) {
    for (uint32_t k = nl->start[i]; k < nl->start[i + 1]; k++) {
      double *s = nl->state + (size_t)k * w;
      int swapped = 0;
      long o = keep ? tb_nlist_find(nl, 1, perm[i], perm[nl->j[k]], &swapped) : -1;
      if (o < 0) {
        memset(s, 0, (size_t)w * sizeof(double));
      } else {
        const double *os = nl->old_state + (size_t)o * w;
        const double sign = swapped ? -1.0 : 1.0; /* vector state changes sign with the order */
        for (int q = 0; q < w; q++)
          s[q] = sign * os[q];
      }
    }
  }
}

/* the wall time since *t into part k, *t moved on */
static void lap(tb_nlist *nl, int k, double *t) {
  const double now = omp_get_wtime();
  nl->time_part[k] += now - *t;
  *t = now;
}

int tb_nlist_build(tb_nlist *nl, tb_cells *c, tb_grains *g, long step, tb_err *err) {
  const size_t n = g->n;
  /* 1. Morton sort and permutation of every grain array */
  const double t0 = omp_get_wtime();
  double t = t0;
  tb_cells_sort(c, n, g->x, g->y, g->z);
  lap(nl, TB_NLIST_PART_SORT, &t);
  tb_grains_permute(g, c->perm);
  lap(nl, TB_NLIST_PART_PERMUTE, &t);
  nl->time_sort += t - t0;
  /* the pair pass's copies in the new order, from which the scan reads its candidates */
#pragma omp parallel
  {
    const size_t nt = (size_t)omp_get_num_threads(), k = (size_t)omp_get_thread_num();
    tb_grains_mirror(g, n * k / nt, n * (k + 1) / nt);
  }
  lap(nl, TB_NLIST_PART_MIRROR, &t);
  const int keep = nl->state_width > 0 && nl->builds > 0;
  if (keep) swap_lists(nl);
  /* 2. one pass over the cell layers: thread buffers, then the layers copied into j in order */
  if (ensure_buffers(nl, c->n[0], omp_get_max_threads()) || scan_layers(nl, c, g, nl->start + 1))
    return tb_err_add(err, TB_EXIT_GUARD, "step %ld: out of memory (neighbour list)", step), -1;
  lap(nl, TB_NLIST_PART_SCAN, &t);
  if (check_capacity(nl, g, nl->start + 1, step, err) || place_rows(nl, c, n, step, err)) return -1;
  lap(nl, TB_NLIST_PART_ROWS, &t);
  /* 3. the layers into place; 4. the per-contact state carried */
  copy_layers(nl, c, g);
  lap(nl, TB_NLIST_PART_COPY, &t);
  carry_state(nl, c->perm, n, keep);
  lap(nl, TB_NLIST_PART_CARRY, &t);
  /* 5. reference positions for the displacement criterion */
#pragma omp parallel
  {
    const size_t nt = (size_t)omp_get_num_threads(), t = (size_t)omp_get_thread_num();
    const size_t a = n * t / nt, b = n * (t + 1) / nt;
    for (size_t i = a; i < b; i++) {
      g->xb[i] = g->x[i];
      g->yb[i] = g->y[i];
      g->zb[i] = g->z[i];
    }
  }
  lap(nl, TB_NLIST_PART_MIRROR, &t);
  nl->builds++;
  return 0;
}
