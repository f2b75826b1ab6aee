/* Allocation and reordering of the structure-of-arrays grain storage. */
#define _POSIX_C_SOURCE 200809L
#include "tumble/engine/grains.h"

#include <omp.h>
#include <stdlib.h>
#if defined(__AVX512F__)
#include "tumble/engine/avx512.h"
#elif defined(__AVX2__)
#include "tumble/engine/avx2.h"
#endif
#include <string.h>

#define TB_ALIGN 64

/* A zeroed buffer of at least bytes, registered in g for tb_grains_free. Every buffer starts at
 * its own offset modulo 4 KiB (a multiple of 64 bytes: 64 distinct L1 sets for up to 64 buffers).
 * Without it, element i of every array falls in the same cache set once the arrays are large
 * enough to come page-aligned from mmap (more than ~16 000 grains), and the ~27 arrays that one
 * sweep streams together thrash the 12-way L1: measured on this machine, 21 arrays of 30 292
 * doubles updated in place took 3.98 ms page-aligned and 0.28 ms skewed. */
static void *buffer(tb_grains *g, size_t bytes) {
  if (g->nraw == g->capraw) {
    const int cap = g->capraw ? 2 * g->capraw : 48;
    void **r = realloc(g->raw, (size_t)cap * sizeof *r);
    if (!r) return NULL;
    g->raw = r, g->capraw = cap;
  }
  const size_t skew = (size_t)(g->nraw * 5 % 64) * TB_ALIGN;
  const size_t sz = (bytes + TB_ALIGN - 1) / TB_ALIGN * TB_ALIGN + skew;
  void *p = NULL;
  if (posix_memalign(&p, 4096, sz ? sz : 4096) != 0) return NULL;
  memset(p, 0, sz ? sz : 4096);
  g->raw[g->nraw++] = p;
  return (char *)p + skew;
}

size_t tb_grains_bytes_per_grain(void) {
  size_t nd = 0;
#define COUNT(f) nd++;
  TB_GRAINS_DOUBLE_FIELDS(COUNT)
#undef COUNT
  /* + xr, pq, the force record */
  return (nd + 12 + TB_FORCE_RECORD) * sizeof(double) + sizeof(uint32_t) + sizeof(uint8_t);
}

void tb_grains_mirror(tb_grains *g, size_t i0, size_t i1) {
  const double *restrict x = g->x, *restrict y = g->y, *restrict z = g->z, *restrict r = g->rad;
  const double *restrict px = g->px, *restrict py = g->py, *restrict pz = g->pz;
  const double *restrict qx = g->qx, *restrict qy = g->qy, *restrict qz = g->qz;
  double *restrict xr = g->xr, *restrict pq = g->pq;
  size_t i = i0;
#if defined(__AVX512F__)
  /* 8 grains at a time: the fields' rows transposed into the grains' records */
  const __m512i lo = _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11);
  const __m512i hi = _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15);
  const __m512i ra = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11);
  const __m512i rb = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
  for (; i + 8 <= i1; i += 8) {
    /* xr: (x y) and (z r) interleaved, then 128-bit pairs: records of 4 */
    const __m512d X = _mm512_loadu_pd(x + i), Y = _mm512_loadu_pd(y + i);
    const __m512d Z = _mm512_loadu_pd(z + i), R = _mm512_loadu_pd(r + i);
    const __m512d xy0 = _mm512_permutex2var_pd(X, lo, Y), xy1 = _mm512_permutex2var_pd(X, hi, Y);
    const __m512d zr0 = _mm512_permutex2var_pd(Z, lo, R), zr1 = _mm512_permutex2var_pd(Z, hi, R);
    /* xy0 = x0 y0 x1 y1 x2 y2 x3 y3, zr0 = z0 r0 z1 r1 ...: grain k's record is the k-th pair
     * of each, side by side */
    double *o = xr + 4 * i;
    _mm512_storeu_pd(o, _mm512_permutex2var_pd(xy0, ra, zr0));      /* grains 0, 1 */
    _mm512_storeu_pd(o + 8, _mm512_permutex2var_pd(xy0, rb, zr0));  /* grains 2, 3 */
    _mm512_storeu_pd(o + 16, _mm512_permutex2var_pd(xy1, ra, zr1)); /* grains 4, 5 */
    _mm512_storeu_pd(o + 24, _mm512_permutex2var_pd(xy1, rb, zr1)); /* grains 6, 7 */
    /* pq: the transpose of rows px, py, pz, qx, qy, qz, 0, 0: column k is grain k's record */
    const __m512d zero = _mm512_setzero_pd();
    const __m512d rows[8] = {_mm512_loadu_pd(px + i), _mm512_loadu_pd(py + i),
                             _mm512_loadu_pd(pz + i), _mm512_loadu_pd(qx + i),
                             _mm512_loadu_pd(qy + i), _mm512_loadu_pd(qz + i), zero, zero};
    __m512d rec[8];
    tb_transpose8_pd(rows, rec);
    for (int k = 0; k < 8; k++)
      _mm512_storeu_pd(pq + 8 * (i + (size_t)k), rec[k]);
  }
#elif defined(__AVX2__)
  /* 4 grains at a time: 4 x 4 transposes (xr; pq in two halves) */
  for (; i + 4 <= i1; i += 4) {
    __m256d c[4];
    double *o = xr + 4 * i, *w = pq + 8 * i;
    tb_transpose4(_mm256_loadu_pd(x + i), _mm256_loadu_pd(y + i), _mm256_loadu_pd(z + i),
                  _mm256_loadu_pd(r + i), &c[0], &c[1], &c[2], &c[3]);
    for (int k = 0; k < 4; k++)
      _mm256_storeu_pd(o + 4 * k, c[k]);
    tb_transpose4(_mm256_loadu_pd(px + i), _mm256_loadu_pd(py + i), _mm256_loadu_pd(pz + i),
                  _mm256_loadu_pd(qx + i), &c[0], &c[1], &c[2], &c[3]);
    for (int k = 0; k < 4; k++)
      _mm256_storeu_pd(w + 8 * k, c[k]);
    const __m256d zero = _mm256_setzero_pd();
    tb_transpose4(_mm256_loadu_pd(qy + i), _mm256_loadu_pd(qz + i), zero, zero, &c[0], &c[1],
                  &c[2], &c[3]);
    for (int k = 0; k < 4; k++)
      _mm256_storeu_pd(w + 8 * k + 4, c[k]);
  }
#endif
  for (; i < i1; i++) {
    double *o = xr + 4 * i, *w = pq + 8 * i;
    o[0] = x[i], o[1] = y[i], o[2] = z[i], o[3] = r[i];
    w[0] = px[i], w[1] = py[i], w[2] = pz[i], w[3] = qx[i], w[4] = qy[i], w[5] = qz[i];
    w[6] = w[7] = 0.0;
  }
}

int tb_grains_alloc(tb_grains *g, size_t cap, tb_err *err) {
  memset(g, 0, sizeof *g);
  g->cap = cap;
  int ok = 1;
  /* + 8: the pair loop (pairs.c) loads 8 consecutive entries from any grain's index */
#define ALLOC(f) ok &= (g->f = buffer(g, (cap + 8) * sizeof(double))) != NULL;
  TB_GRAINS_DOUBLE_FIELDS(ALLOC)
#undef ALLOC
  ok &= (g->species = buffer(g, cap + 8)) != NULL; /* +8: pairs.c reads bytes as 32-bit words */
  ok &= (g->xr = buffer(g, (cap + 8) * 4 * sizeof(double))) != NULL;
  ok &= (g->pq = buffer(g, (cap + 8) * 8 * sizeof(double))) != NULL;
  ok &= (g->f = buffer(g, (cap + 8) * TB_FORCE_RECORD * sizeof(double))) != NULL;
  ok &= (g->id = buffer(g, cap * sizeof(uint32_t))) != NULL;
  ok &= (g->spare_d = buffer(g, (cap + 8) * sizeof(double))) != NULL; /* swapped with fields */
  ok &= (g->spare_u32 = buffer(g, cap * sizeof(uint32_t))) != NULL;
  ok &= (g->spare_u8 = buffer(g, cap + 8)) != NULL;
  if (!ok) {
    tb_err_add(err, TB_EXIT_INPUT, "out of memory allocating %zu grains (%zu bytes each)", cap,
               tb_grains_bytes_per_grain());
    tb_grains_free(g);
    return -1;
  }
  return 0;
}

int tb_grains_alloc_history(tb_grains *g, tb_err *err) {
  int ok = 1;
#define ALLOC(f) ok &= (g->f = buffer(g, (g->cap + 8) * sizeof(double))) != NULL;
  TB_GRAINS_HISTORY_FIELDS(ALLOC)
#undef ALLOC
  if (!ok) return tb_err_add(err, TB_EXIT_INPUT, "out of memory (wall contact history)"), -1;
  return 0;
}

void tb_grains_free(tb_grains *g) {
  for (int k = 0; k < g->nraw; k++) /* every array and spare, whichever field holds it now */
    free(g->raw[k]);
  free(g->raw);
  free(g->spare_t);
  free(g->moved);
  memset(g, 0, sizeof *g);
}

void tb_grains_copy(tb_grains *dst, const tb_grains *src) {
  const size_t n = src->n;
  dst->n = n;
#define COPY(f) memcpy(dst->f, src->f, n * sizeof(double));
  TB_GRAINS_DOUBLE_FIELDS(COPY)
#undef COPY
  memcpy(dst->f, src->f, n * TB_FORCE_RECORD * sizeof(double));
#define COPYH(f)                                                                                   \
  if (dst->f && src->f) memcpy(dst->f, src->f, n * sizeof(double));
  TB_GRAINS_HISTORY_FIELDS(COPYH)
#undef COPYH
  memcpy(dst->id, src->id, n * sizeof(uint32_t));
  memcpy(dst->species, src->species, n);
  tb_grains_mirror(dst, 0, n);
}

/* Is any bit of record r set (-0 included)? */
static int record_set(const double *r) {
  uint64_t any = 0;
  for (int c = 0; c < 6; c++) {
    uint64_t u;
    memcpy(&u, r + c, sizeof u);
    any |= u;
  }
  return any != 0;
}

/* The force records permuted in place. Between steps nearly every record is 0 (the sweep zeroes
 * them and adds only the walls': about a tenth of the grains), so only the others move: listed
 * with their new index (inv, in the scratch: new index k of old grain perm[k]) and zeroed,
 * then written at their new places. Exact, whatever the records hold (a list built with pair
 * forces in them moves them all); the list is kept in g->moved for the next time. Where the list
 * cannot grow, a column at a time through the scratch instead (slower: six passes). */
static void permute_forces(tb_grains *g, const uint32_t *perm, void *scratch) {
  const size_t n = g->n;
  uint32_t *inv = scratch; /* allocated storage: its type is what is stored last */
  double *rec = g->f;
  for (size_t k = 0; k < n; k++)
    inv[perm[k]] = (uint32_t)k;
  size_t m = 0;
  int whole = 1; /* every set record listed */
  for (size_t i = 0; i < n; i++) {
    double *r = rec + TB_FORCE_RECORD * i;
    if (!record_set(r)) continue;
    if (m == g->nmoved_cap) {
      const size_t cap = g->nmoved_cap ? 2 * g->nmoved_cap : 1024;
      tb_moved_force *mv = realloc(g->moved, cap * sizeof *mv);
      if (!mv) {
        whole = 0;
        break;
      }
      g->moved = mv, g->nmoved_cap = cap;
    }
    tb_moved_force *mv = &g->moved[m++];
    mv->k = inv[i];
    memcpy(mv->f, r, sizeof mv->f);
    memset(r, 0, sizeof mv->f);
  }
  if (whole) {
    for (size_t e = 0; e < m; e++)
      memcpy(rec + TB_FORCE_RECORD * (size_t)g->moved[e].k, g->moved[e].f, sizeof g->moved[e].f);
    return;
  }
  /* out of memory: put the listed records back, then the columns through the scratch */
  for (size_t e = 0; e < m; e++)
    memcpy(rec + TB_FORCE_RECORD * (size_t)perm[g->moved[e].k], g->moved[e].f,
           sizeof g->moved[e].f);
  double *col = scratch; /* it holds n doubles */
  for (int c = 0; c < 6; c++) {
    for (size_t k = 0; k < n; k++)
      col[k] = rec[TB_FORCE_RECORD * (size_t)perm[k] + (size_t)c];
    for (size_t k = 0; k < n; k++)
      rec[TB_FORCE_RECORD * k + (size_t)c] = col[k];
  }
}

/* Gather into the spare array, then swap pointers: the old array becomes the next spare. The
 * arrays are shared out between the threads of one parallel region (no barrier between arrays),
 * each thread with its own spare; a permutation is exact, so the result is the same on any number
 * of threads. */
void tb_grains_permute(tb_grains *g, const uint32_t *perm) {
  const size_t n = g->n;
  const int nt = omp_get_max_threads();
  if (nt - 1 > g->nspare_t) {
    double **sp = realloc(g->spare_t, (size_t)(nt - 1) * sizeof *sp);
    if (sp) {
      g->spare_t = sp;
      for (; g->nspare_t < nt - 1; g->nspare_t++)
        if (!(sp[g->nspare_t] = buffer(g, (g->cap + 8) * sizeof(double)))) break;
    }
  }
  double **fields[] = {
#define REF(f) &g->f,
      TB_GRAINS_DOUBLE_FIELDS(REF) TB_GRAINS_HISTORY_FIELDS(REF)
#undef REF
  };
  int nf = (int)(sizeof fields / sizeof fields[0]);
  if (!g->hcx) nf -= 8; /* no wall history: the last eight are NULL */
#pragma omp parallel if (nt - 1 <= g->nspare_t)
  {
    const int t = omp_get_thread_num();
    double **mine = t == 0 ? &g->spare_d : &g->spare_t[t - 1];
#pragma omp for schedule(dynamic, 1)
    for (int f = 0; f < nf + 3; f++) {
      if (f < nf) {
        double *src = *fields[f], *dst = *mine;
        for (size_t k = 0; k < n; k++)
          dst[k] = src[perm[k]];
        *fields[f] = dst;
        *mine = src;
      } else if (f == nf) {
        uint32_t *src = g->id, *dst = g->spare_u32;
        for (size_t k = 0; k < n; k++)
          dst[k] = src[perm[k]];
        g->id = dst;
        g->spare_u32 = src;
      } else if (f == nf + 1) {
        permute_forces(g, perm, *mine);
      } else {
        uint8_t *src = g->species, *dst = g->spare_u8;
        for (size_t k = 0; k < n; k++)
          dst[k] = src[perm[k]];
        g->species = dst;
        g->spare_u8 = src;
      }
    }
  }
}
