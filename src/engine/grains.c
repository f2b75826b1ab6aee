/* Allocation and reordering of the structure-of-arrays grain storage. */
#define _POSIX_C_SOURCE 200809L
#include "tumble/engine/grains.h"

#include <omp.h>
#include <stdlib.h>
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
  return nd * sizeof(double) + sizeof(uint32_t) + sizeof(uint8_t);
}

int tb_grains_alloc(tb_grains *g, size_t cap, tb_err *err) {
  memset(g, 0, sizeof *g);
  g->cap = cap;
  int ok = 1;
  /* + 8: the pair loop (forces.c) loads 8 consecutive entries from any grain's index */
#define ALLOC(f) ok &= (g->f = buffer(g, (cap + 8) * sizeof(double))) != NULL;
  TB_GRAINS_DOUBLE_FIELDS(ALLOC)
#undef ALLOC
  ok &= (g->species = buffer(g, cap + 8)) != NULL; /* +8: forces.c reads bytes as 32-bit words */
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
  memset(g, 0, sizeof *g);
}

void tb_grains_copy(tb_grains *dst, const tb_grains *src) {
  const size_t n = src->n;
  dst->n = n;
#define COPY(f) memcpy(dst->f, src->f, n * sizeof(double));
  TB_GRAINS_DOUBLE_FIELDS(COPY)
#undef COPY
#define COPYH(f)                                                                                   \
  if (dst->f && src->f) memcpy(dst->f, src->f, n * sizeof(double));
  TB_GRAINS_HISTORY_FIELDS(COPYH)
#undef COPYH
  memcpy(dst->id, src->id, n * sizeof(uint32_t));
  memcpy(dst->species, src->species, n);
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
    for (int f = 0; f < nf + 2; f++) {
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
