/* Allocation and reordering of the structure-of-arrays grain storage. */
#define _POSIX_C_SOURCE 200809L
#include "tumble/grains.h"

#include <stdlib.h>
#include <string.h>

#define TB_ALIGN 64

static void *aligned(size_t bytes) {
  void *p = NULL;
  size_t sz = (bytes + TB_ALIGN - 1) / TB_ALIGN * TB_ALIGN;
  if (posix_memalign(&p, TB_ALIGN, sz ? sz : TB_ALIGN) != 0) return NULL;
  memset(p, 0, sz ? sz : TB_ALIGN);
  return p;
}

/* The double arrays, in one list so that alloc, free and permute cannot miss one. */
#define TB_DOUBLE_FIELDS(X)                                                                        \
  X(x) X(y) X(z) X(vx) X(vy) X(vz) X(wx) X(wy) X(wz) X(px) X(py) X(pz) X(qx) X(qy) X(qz) X(fx)    \
      X(fy) X(fz) X(tx) X(ty) X(tz) X(rad) X(inv_mass) X(inv_inertia) X(x0) X(y0) X(z0) X(xb)     \
          X(yb) X(zb)

size_t tb_grains_bytes_per_grain(void) {
  size_t nd = 0;
#define COUNT(f) nd++;
  TB_DOUBLE_FIELDS(COUNT)
#undef COUNT
  return nd * sizeof(double) + sizeof(uint32_t) + sizeof(uint8_t);
}

int tb_grains_alloc(tb_grains *g, size_t cap, tb_err *err) {
  memset(g, 0, sizeof *g);
  g->cap = cap;
  int ok = 1;
#define ALLOC(f) ok &= (g->f = aligned(cap * sizeof(double))) != NULL;
  TB_DOUBLE_FIELDS(ALLOC)
#undef ALLOC
  ok &= (g->species = aligned(cap + 8)) != NULL; /* +8: forces.c reads bytes as 32-bit words */
  ok &= (g->id = aligned(cap * sizeof(uint32_t))) != NULL;
  ok &= (g->spare_d = aligned(cap * sizeof(double))) != NULL;
  ok &= (g->spare_u32 = aligned(cap * sizeof(uint32_t))) != NULL;
  ok &= (g->spare_u8 = aligned(cap + 8)) != NULL;
  if (!ok) {
    tb_err_add(err, TB_EXIT_INPUT, "out of memory allocating %zu grains (%zu bytes each)", cap,
               tb_grains_bytes_per_grain());
    tb_grains_free(g);
    return -1;
  }
  return 0;
}

void tb_grains_free(tb_grains *g) {
#define FREE(f) free(g->f);
  TB_DOUBLE_FIELDS(FREE)
#undef FREE
  free(g->species);
  free(g->id);
  free(g->spare_d);
  free(g->spare_u32);
  free(g->spare_u8);
  memset(g, 0, sizeof *g);
}

void tb_grains_copy(tb_grains *dst, const tb_grains *src) {
  const size_t n = src->n;
  dst->n = n;
#define COPY(f) memcpy(dst->f, src->f, n * sizeof(double));
  TB_DOUBLE_FIELDS(COPY)
#undef COPY
  memcpy(dst->id, src->id, n * sizeof(uint32_t));
  memcpy(dst->species, src->species, n);
}

/* Gather into the spare array, then swap pointers: the old array becomes the next spare. */
void tb_grains_permute(tb_grains *g, const uint32_t *perm) {
  const size_t n = g->n;
#define PERM(f)                                                                                    \
  {                                                                                                \
    double *src = g->f, *dst = g->spare_d;                                                         \
    _Pragma("omp parallel for schedule(static)") for (size_t k = 0; k < n; k++) dst[k] =           \
        src[perm[k]];                                                                              \
    g->f = dst;                                                                                    \
    g->spare_d = src;                                                                              \
  }
  TB_DOUBLE_FIELDS(PERM)
#undef PERM
  {
    uint32_t *src = g->id, *dst = g->spare_u32;
#pragma omp parallel for schedule(static)
    for (size_t k = 0; k < n; k++) dst[k] = src[perm[k]];
    g->id = dst;
    g->spare_u32 = src;
  }
  {
    uint8_t *src = g->species, *dst = g->spare_u8;
#pragma omp parallel for schedule(static)
    for (size_t k = 0; k < n; k++) dst[k] = src[perm[k]];
    g->species = dst;
    g->spare_u8 = src;
  }
}
