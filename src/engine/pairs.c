/* Pair forces over the half neighbour list, in parallel without atomics.
 * Grains are sorted by cell layer along the drum axis (x), then in Morton order inside the layer
 * (cells.h), and the half list keeps a pair once with j > i, so the partner j of a grain in layer b
 * lies in layer b or b + 1. A pair is handled by the layer (block) of its first grain, which then
 * writes only to layers b and b + 1: the even blocks never touch each other, nor do the odd ones.
 * Two colors (even, odd), called by every thread of the step's team (sim.c); each thread does
 * the blocks of both colors in its contiguous range (tb_sim_thread_blocks), the even block of two
 * that share a layer first, and integrates each layer once its forces are final; only the two
 * blocks at a range boundary are ordered across threads (a flag, not a barrier). The
 * blocks do not depend on the thread count and a block is done by one thread in a fixed order, so
 * every grain's force is summed in the same order on any number of threads: results are identical
 * bit for bit. Inside a block the pairs go through in chunks, read in place from the list (its
 * per-pair first-grain array nl->i beside nl->j): a vector pass computes the overlaps of the
 * listed pairs and packs those in contact with what the law needs again (separation, distance^2,
 * radii; AVX-512: compress in a register), a vector pass evaluates the contact law of SPEC §2 on
 * them (the same operations as tb_contact_kernel, in the same order: IEEE sqrt and division are
 * exact in SIMD too, and C11 mode does not contract into FMA), and a pass adds the forces to both
 * grains' force records in list order (a transpose, then a vector add per grain and contact:
 * chunk_add). The first grains of 8 consecutive pairs nearly always lie within
 * 8 consecutive indices (the list is in i order), so their data are one load and a permute, not a
 * gather (take_first); the partners j's come from their records
 * (tb_grains xr, pq: one load each and a transpose, tb_load_xr8, load_pq8), prefetched from the list
 * TB_PREFETCH_AHEAD pairs ahead. docs/architecture.md gives the measurements behind this.
 */
#define _POSIX_C_SOURCE 200809L
#include <omp.h>
#include <sched.h>
#include <stddef.h>
#include <stdatomic.h>
#include <stdint.h>
#include <string.h>
#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
#endif

#include "tumble/contact/laws.h"
#include "tumble/engine/kernels.h"
#if defined(__AVX512F__)
#include "tumble/engine/avx512.h"
#endif

/* The pair laws come from tables indexed by TB_NSPECIES s_i + s_j (tb_pairs_tables); the vector
 * paths hold such a table in one register (4 doubles) and compute the index as s_i + s_i + s_j */
_Static_assert(TB_NSPECIES == 2, "the vector paths' law tables are 4 entries: 2 species");
/* pairs per chunk: the scratch (102 KiB, 71 of them touched by the paper's law) stays in L2; 256:
 * 4 % slower */
#define TB_CHUNK 512
/* Listed pairs ahead of the overlap test whose partners' records (xr, pq) are prefetched: the
 * partners of a pair block are scattered over two layers, so in a bed larger than the cache each
 * record is a miss that the hardware prefetchers cannot foresee; the list can. Measured
 * (docs/performance.md, 1 thread, medians of interleaved rounds): big drum +37 %, pulse-L420
 * +10 %, pulse-L60 +7 %; 32 ahead the same, 128 less; the partners' force lines prefetched as well
 * cost 10-15 % (too many prefetches). A prefetch changes no value: the same bits (test_golden). */
#define TB_PREFETCH_AHEAD 64

/* A chunk's scratch, laid out against 4 KiB aliasing: a load whose address matches an earlier,
 * still pending store in its low 12 bits waits for it as if they were the same address. The law's
 * loop (chunk_run) loads each contact's columns at q and stores its results at q, 8 lanes (64 B)
 * per vector, so where a result column lay one column above an input modulo 4 KiB, as it did, the
 * next vectors' loads waited for this vector's stores (perf put 15 % of the pair pass on one load).
 * Here, modulo 4096 bytes: the inputs kdx..krj at 0-320 (each column 520 doubles: 64 B further),
 * the words ki..kk at 640 (4096 B each, used to 520: they advance half as fast as the stores and
 * sweep 2 KiB of offsets over a chunk, which this place keeps clear of the results), the results
 * fx..ratio at 1024-1600, the springs' hx, hy, hz (loaded and stored) at 1664, 2176, 2688. The
 * offsets are checked below; no stored value moves (only where they lie). Measured in
 * docs/performance.md (round 7g). The scalar path's ov last. */
typedef struct chunk {
  double kdx[TB_CHUNK + 8], kdy[TB_CHUNK + 8], kdz[TB_CHUNK + 8]; /* their x_i - x_j */
  double kr2[TB_CHUNK + 8], kri[TB_CHUNK + 8], krj[TB_CHUNK + 8]; /* |x_i - x_j|^2, R_i, R_j */
  char pad_words[256];
  int32_t ki[1024], kj[1024]; /* pairs in contact (+8 past TB_CHUNK: vector stores) */
  int32_t kt[1024];           /* their law: 2 species_i + species_j */
  int32_t kk[1024];           /* their list index (general laws with state) */
  char pad_results[384];
  double fx[TB_CHUNK + 8], fy[TB_CHUNK + 8], fz[TB_CHUNK + 8];
  double tix[TB_CHUNK + 8], tiy[TB_CHUNK + 8], tiz[TB_CHUNK + 8];
  double tjx[TB_CHUNK + 8], tjy[TB_CHUNK + 8], tjz[TB_CHUNK + 8];
  double ratio[TB_CHUNK + 8];
  double hx[TB_CHUNK + 64], hy[TB_CHUNK + 64], hz[TB_CHUNK + 8]; /* the springs' displacements */
  double ov[TB_CHUNK]; /* (R_i + R_j)^2 - r^2 > 0 in contact (the scalar path) */
} chunk;
#define TB_CHUNK_AT(m, o) _Static_assert(offsetof(chunk, m) % 4096 == (o), "chunk: " #m " moved")
TB_CHUNK_AT(krj, 320);
TB_CHUNK_AT(ki, 640);
TB_CHUNK_AT(kk, 640);
TB_CHUNK_AT(fx, 1024);
TB_CHUNK_AT(ratio, 1600);
TB_CHUNK_AT(hx, 1664);
TB_CHUNK_AT(hy, 2176);
TB_CHUNK_AT(hz, 2688);
#undef TB_CHUNK_AT

#if defined(__AVX512F__)
/* The first grains of a chunk's pairs are non-decreasing (list order): when 8 consecutive ones
 * span fewer than 8 indices, a[i] for the 8 lanes is one load and a permute instead of a gather.
 * win: 1 when the span allows it; off: the lanes' offsets from base (64-bit lanes). */
static inline __m512d take_first(const double *restrict a, uint32_t base, int win, __m512i off,
                                 __m256i vi, __mmask8 live) {
  return win ? _mm512_permutexvar_pd(off, _mm512_loadu_pd(a + base))
             : _mm512_mask_i32gather_pd(_mm512_setzero_pd(), live, vi, a, 8);
}

/* The partners' predicted velocities and spins in 8 lanes from their records (tb_grains pq: one
 * cache line each): 8 loads and an 8 x 8 transpose of which 6 rows are kept, for 6 gathers. */
static inline void load_pq8(const double *restrict pq, __m256i vj, __m512d *px, __m512d *py,
                            __m512d *pz, __m512d *qx, __m512d *qy, __m512d *qz) {
  int32_t j[8];
  _mm256_storeu_si256((__m256i *)j, vj);
  __m512d r[8];
  for (int k = 0; k < 8; k++)
    r[k] = _mm512_loadu_pd(pq + 8 * (size_t)j[k]);
  __m512d c[8]; /* column c of the 8 records */
  tb_transpose8_pd(r, c);
  *px = c[0], *py = c[1], *pz = c[2], *qx = c[3], *qy = c[4], *qz = c[5];
}

/* The overlap ratios delta / rs of 8 contacts, for the block's largest overlap (chunk_add, which
 * keeps the first largest in list order): exact (IEEE division) in a vector where a lane may
 * exceed *top, the largest ratio so far, else 0. A lane whose ratio exceeds *top has
 * delta > *top rs exactly, so delta >= fl(*top rs): the test misses none, and a lane it leaves
 * at 0 could not have changed the largest in chunk_add (whose largest is >= *top by then). Once a
 * block's first contacts are done the division is left out of nearly every vector. */
static inline __m512d overlap_ratio8(__m512d delta, __m512d rs, __mmask8 live, double *top) {
  const __mmask8 may =
      _mm512_mask_cmp_pd_mask(live, delta, _mm512_mul_pd(_mm512_set1_pd(*top), rs), _CMP_GE_OQ);
  if (!may) return _mm512_setzero_pd();
  const __m512d r = _mm512_div_pd(delta, rs);
  const double m = _mm512_mask_reduce_max_pd(may, r);
  if (m > *top) *top = m;
  return r;
}
#endif

#if !defined(__AVX512F__) && defined(__AVX2__)
#include "tumble/engine/avx2.h"
/* overlap_ratio8's 4-lane form (see there) */
static inline __m256d overlap_ratio4(__m256d delta, __m256d rs, __m256d live, double *top) {
  const __m256d may =
      _mm256_and_pd(live, _mm256_cmp_pd(delta, _mm256_mul_pd(_mm256_set1_pd(*top), rs), _CMP_GE_OQ));
  if (!_mm256_movemask_pd(may)) return _mm256_setzero_pd();
  const __m256d r = _mm256_div_pd(delta, rs);
  const __m256d rm = _mm256_and_pd(may, r); /* ratios of contacts are > 0 */
  const __m128d h = _mm_max_pd(_mm256_castpd256_pd128(rm), _mm256_extractf128_pd(rm, 1));
  const double m = _mm_cvtsd_f64(_mm_max_sd(h, _mm_unpackhi_pd(h, h)));
  if (m > *top) *top = m;
  return r;
}
#endif

/* The vector operations of the laws' loops at the build's width, so that each law's body is
 * written once (pairs_paper.inc, pairs_general.inc) and each width gives it its intrinsics: LD a
 * masked load of the contacts' arrays at q, GI / GJ the first grains' / the partners' values, TB
 * the lane's coefficient from a 4-entry table, masks as __mmask8 (AVX-512) or all-ones lanes
 * (AVX2; BLEND(k, a, b) is k ? b : a in both, MASKZ_DIV(k, a, b) k ? a / b : 0). They name the
 * loop's own variables (live, q, vi, vj, base, win, off, t or tw, zero, one, sign). */
#if defined(__AVX512F__)
#define VD                 __m512d
#define VM                 __mmask8
#define LD(a)              _mm512_maskz_loadu_pd(live, (a) + q)
#define GJ(a)              _mm512_mask_i32gather_pd(zero, live, vj, (a), 8)
#define GI(a)              take_first((a), base, win, off, vi, live)
#define TB(v)              _mm512_permutexvar_pd(t, (v))
#define MUL                _mm512_mul_pd
#define ADD                _mm512_add_pd
#define SUB                _mm512_sub_pd
#define DIV                _mm512_div_pd
#define SQRT               _mm512_sqrt_pd
#define MAX                _mm512_max_pd
#define MIN                _mm512_min_pd
#define NEG(v)             _mm512_xor_pd((v), sign)
#define GT(a, b)           _mm512_cmp_pd_mask((a), (b), _CMP_GT_OQ)
#define NEQ(a, b)          _mm512_cmp_pd_mask((a), (b), _CMP_NEQ_UQ)
#define MAND(a, b)         ((a) & (b))
#define BLEND(k, a, b)     _mm512_mask_blend_pd((k), (a), (b))
#define MASKZ_DIV(k, a, b) _mm512_maskz_div_pd((k), (a), (b))
#define STORE              _mm512_storeu_pd
#define MSTORE(p, k, v)    _mm512_mask_storeu_pd((p), (k), (v))
#define LOAD_PQ            load_pq8
#define RATIO              overlap_ratio8
#define PAPER_DIST(d)      (d) /* dead lanes: distance 0, results never added */
#elif defined(__AVX2__)
#define VD                 __m256d
#define VM                 __m256d
#define LD(a)              _mm256_maskload_pd((a) + q, _mm256_castpd_si256(live))
#define GJ(a)              _mm256_mask_i32gather_pd(zero, (a), vj, live, 8)
#define GI(a)              tb_take_first4((a), base, win, off, vi, live)
#define TB(v)              _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), tw))
#define MUL                _mm256_mul_pd
#define ADD                _mm256_add_pd
#define SUB                _mm256_sub_pd
#define DIV                _mm256_div_pd
#define SQRT               _mm256_sqrt_pd
#define MAX                _mm256_max_pd
#define MIN                _mm256_min_pd
#define NEG(v)             _mm256_xor_pd((v), sign)
#define GT(a, b)           _mm256_cmp_pd((a), (b), _CMP_GT_OQ)
#define NEQ(a, b)          _mm256_cmp_pd((a), (b), _CMP_NEQ_UQ)
#define MAND(a, b)         _mm256_and_pd((a), (b))
#define BLEND(k, a, b)     _mm256_blendv_pd((a), (b), (k)) /* k ? b : a */
#define MASKZ_DIV(k, a, b) _mm256_and_pd((k), _mm256_div_pd((a), (b)))
#define STORE              _mm256_storeu_pd
#define MSTORE(p, k, v)    _mm256_maskstore_pd((p), _mm256_castpd_si256(k), (v))
#define LOAD_PQ            tb_load_pq4
#define RATIO              overlap_ratio4
#define PAPER_DIST(d)      BLEND(live, one, (d)) /* dead lanes: distance 1 */
#endif

/* The tangential springs' displacements (3 doubles per listed pair, contiguous, from s3) of one
 * vector of listed pairs taken into the chunk: those in contact (bit e of hit) packed into c->hx,
 * c->hy, c->hz from m on like the other columns, and all of them cleared in the state. A pair out
 * of contact has ended its contact (its displacement is 0 from now on); a pair in contact gets its
 * new displacement written back after the law (chunk_general). Plain loads, shuffles and stores
 * where the clearing took masked stores (slow on AMD cores with AVX2) and the packing a scalar
 * loop by the contacts' list indices; the same values. take_states: the scalar form, for the
 * scalar build and a vector's tail (its lanes past nl belong to the next block, another thread's:
 * neither read nor written). */
static inline void take_states(double *restrict s3, unsigned hit, int nl, chunk *restrict c,
                               int m) {
  for (int e = 0; e < nl; e++) { /* branch-free: m advances only past a contact */
    double *x = s3 + 3 * e;
    c->hx[m] = x[0], c->hy[m] = x[1], c->hz[m] = x[2];
    x[0] = x[1] = x[2] = 0.0;
    m += (int)((hit >> e) & 1u);
  }
}
#if defined(__AVX512F__)
static inline void take_states8(double *restrict s3, __mmask8 hit, chunk *restrict c, int m) {
  const __m512d zero = _mm512_setzero_pd();
  if (!hit) { /* none in contact: only the clearing */
    _mm512_storeu_pd(s3, zero), _mm512_storeu_pd(s3 + 8, zero), _mm512_storeu_pd(s3 + 16, zero);
    return;
  }
  const __m512d a0 = _mm512_loadu_pd(s3), a1 = _mm512_loadu_pd(s3 + 8),
                a2 = _mm512_loadu_pd(s3 + 16); /* x0 y0 z0 x1 ... z7 */
  _mm512_storeu_pd(s3, zero), _mm512_storeu_pd(s3 + 8, zero), _mm512_storeu_pd(s3 + 16, zero);
  /* component k of lane e is element 3e + k of a0 a1 a2: below 16 (lanes 0-5 of x, 0-4 of y
   * and z) from a0 a1, the rest from a2 */
  const __m512i lo_x = _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0),
                hi_x = _mm512_setr_epi64(0, 0, 0, 0, 0, 0, 2, 5);
  const __m512i lo_y = _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0),
                hi_y = _mm512_setr_epi64(0, 0, 0, 0, 0, 0, 3, 6);
  const __m512i lo_z = _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0),
                hi_z = _mm512_setr_epi64(0, 0, 0, 0, 0, 1, 4, 7);
  const __m512d vx =
      _mm512_mask_permutexvar_pd(_mm512_permutex2var_pd(a0, lo_x, a1), 0xc0, hi_x, a2);
  const __m512d vy =
      _mm512_mask_permutexvar_pd(_mm512_permutex2var_pd(a0, lo_y, a1), 0xe0, hi_y, a2);
  const __m512d vz =
      _mm512_mask_permutexvar_pd(_mm512_permutex2var_pd(a0, lo_z, a1), 0xe0, hi_z, a2);
  _mm512_storeu_pd(c->hx + m, _mm512_maskz_compress_pd(hit, vx));
  _mm512_storeu_pd(c->hy + m, _mm512_maskz_compress_pd(hit, vy));
  _mm512_storeu_pd(c->hz + m, _mm512_maskz_compress_pd(hit, vz));
}
#elif defined(__AVX2__)
static inline void take_states4(double *restrict s3, int hit, chunk *restrict c, int m) {
  /* [x0 y0 | x2 y2], [z0 x1 | z2 x3], [y1 z1 | y3 z3]: 128-bit halves of the 12 values */
  const __m256d zero = _mm256_setzero_pd();
  if (!hit) { /* none in contact: only the clearing */
    _mm256_storeu_pd(s3, zero), _mm256_storeu_pd(s3 + 4, zero), _mm256_storeu_pd(s3 + 8, zero);
    return;
  }
#define HALVES(o)                                                                                  \
  _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(s3 + (o))), _mm_loadu_pd(s3 + (o) + 6), \
                       1)
  const __m256d a = HALVES(0), b = HALVES(2), d = HALVES(4);
#undef HALVES
  _mm256_storeu_pd(s3, zero), _mm256_storeu_pd(s3 + 4, zero), _mm256_storeu_pd(s3 + 8, zero);
  _mm256_storeu_pd(c->hx + m, tb_compress4_pd(hit, _mm256_shuffle_pd(a, b, 0xa)));
  _mm256_storeu_pd(c->hy + m, tb_compress4_pd(hit, _mm256_shuffle_pd(a, d, 0x5)));
  _mm256_storeu_pd(c->hz + m, tb_compress4_pd(hit, _mm256_shuffle_pd(b, d, 0xa)));
}
#endif

/* Steps 1 and 2 of a chunk: the overlaps of the listed pairs ci[0..n), cj[0..n) with their laws
 * ct[0..n) (slices of the list from index kbase: ci non-decreasing) and the packing of those in
 * contact; returns how many.
 * With st (the tangential spring's state), the contacts' list indices go to c->kk and a listed
 * pair out of contact has its displacement cleared: that contact has ended. Inlined into both
 * callers, so the paper's law (st = NULL) compiles without the state code. */
static inline int chunk_pack(tb_grains *restrict g, chunk *restrict c, const uint32_t *restrict ci,
                             const uint32_t *restrict cj, const uint8_t *restrict ct, int n,
                             uint32_t kbase, double *restrict st, uint32_t ahead) {
  const double *restrict x = g->x, *restrict y = g->y, *restrict z = g->z, *restrict rad = g->rad;
  int m = 0;
#if defined(__AVX512F__)
  /* 1+2. overlaps of the listed pairs and packing of those in contact, 8 pairs per vector:
   * gathers, a compare, and a compress in a register (a compressing store to memory is slow on
   * some cores); the stores may write up to 8 lanes past m, which the chunk leaves room for */
  const __m512d zero = _mm512_setzero_pd();
  for (int q = 0; q < n; q += 8) {
    const __mmask8 live = n - q >= 8 ? 0xff : (__mmask8)((1u << (n - q)) - 1);
    const __m256i vi = _mm256_maskz_loadu_epi32(live, ci + q);
    const __m256i vj = _mm256_maskz_loadu_epi32(live, cj + q);
    const uint32_t base = ci[q], last = ci[q + (n - q >= 8 ? 7 : n - q - 1)];
    const int win = last - base < 8;
    const __m512i off = _mm512_cvtepu32_epi64(_mm256_sub_epi32(vi, _mm256_set1_epi32((int)base)));
    if ((uint32_t)q + TB_PREFETCH_AHEAD + 8 <= ahead) /* into the next chunk too, not the block's */
      for (int e = 0; e < 8; e++) {
        const size_t jp = cj[q + TB_PREFETCH_AHEAD + e];
        _mm_prefetch((const char *)(g->xr + 4 * jp), _MM_HINT_T0);
        _mm_prefetch((const char *)(g->pq + 8 * jp), _MM_HINT_T0);
      }
    __m512d xj, yj, zj, rj;
    tb_load_xr8(g->xr, vj, &xj, &yj, &zj, &rj);
    const __m512d dx = _mm512_sub_pd(take_first(x, base, win, off, vi, live), xj);
    const __m512d dy = _mm512_sub_pd(take_first(y, base, win, off, vi, live), yj);
    const __m512d dz = _mm512_sub_pd(take_first(z, base, win, off, vi, live), zj);
    const __m512d ri = take_first(rad, base, win, off, vi, live);
    const __m512d rs = _mm512_add_pd(ri, rj);
    const __m512d r2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
                                     _mm512_mul_pd(dz, dz));
    const __m512d ov = _mm512_sub_pd(_mm512_mul_pd(rs, rs), r2);
    const __mmask8 hit = _mm512_mask_cmp_pd_mask(live, ov, zero, _CMP_GT_OQ);
    if (st) {
      double *s3 = st + 3 * (size_t)(kbase + (uint32_t)q); /* the 8 pairs' 24 values */
      if (live == 0xff)
        take_states8(s3, hit, c, m);
      else
        take_states(s3, hit, n - q, c, m);
      const __m256i kv = _mm256_add_epi32(_mm256_set1_epi32((int)(kbase + (uint32_t)q)),
                                          _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
      _mm256_storeu_si256((__m256i *)(c->kk + m), _mm256_maskz_compress_epi32(hit, kv));
    }
    if (!hit) continue;
    /* the pairs' laws: 8 bytes of the list (padded past its end), widened */
    const __m256i kt = _mm256_cvtepu8_epi32(_mm_loadl_epi64((const __m128i *)(ct + q)));
    _mm256_storeu_si256((__m256i *)(c->ki + m), _mm256_maskz_compress_epi32(hit, vi));
    _mm256_storeu_si256((__m256i *)(c->kj + m), _mm256_maskz_compress_epi32(hit, vj));
    _mm256_storeu_si256((__m256i *)(c->kt + m), _mm256_maskz_compress_epi32(hit, kt));
    /* what the contact law needs again, so that it reads only the velocities */
    _mm512_storeu_pd(c->kdx + m, _mm512_maskz_compress_pd(hit, dx));
    _mm512_storeu_pd(c->kdy + m, _mm512_maskz_compress_pd(hit, dy));
    _mm512_storeu_pd(c->kdz + m, _mm512_maskz_compress_pd(hit, dz));
    _mm512_storeu_pd(c->kr2 + m, _mm512_maskz_compress_pd(hit, r2));
    _mm512_storeu_pd(c->kri + m, _mm512_maskz_compress_pd(hit, ri));
    _mm512_storeu_pd(c->krj + m, _mm512_maskz_compress_pd(hit, rj));
    m += __builtin_popcount(hit);
  }
#elif defined(__AVX2__)
  /* the same, 4 pairs per vector (gathers, a compare, compress by permutation tables) */
  tb_avx2_tables();
  for (int q = 0; q < n; q += 4) {
    const int nl = n - q >= 4 ? 4 : n - q;
    const __m256d live = tb_live4(nl);
    const __m128i lm = tb_live4_epi32(nl);
    const __m128i vi = _mm_maskload_epi32((const int *)(ci + q), lm);
    const __m128i vj = _mm_maskload_epi32((const int *)(cj + q), lm);
    const uint32_t base = ci[q], last = ci[q + nl - 1];
    const int win = last - base < 4;
    const __m256i off = tb_word_offsets(vi, base);
    const __m256d zero = _mm256_setzero_pd();
    if ((uint32_t)q + TB_PREFETCH_AHEAD + 4 <= ahead) /* as in the AVX-512 loop */
      for (int e = 0; e < 4; e++) {
        const size_t jp = cj[q + TB_PREFETCH_AHEAD + e];
        _mm_prefetch((const char *)(g->xr + 4 * jp), _MM_HINT_T0);
        _mm_prefetch((const char *)(g->pq + 8 * jp), _MM_HINT_T0);
      }
    __m256d xj, yj, zj, rj;
    tb_load_xr4(g->xr, vj, &xj, &yj, &zj, &rj);
    const __m256d dx = _mm256_sub_pd(tb_take_first4(x, base, win, off, vi, live), xj);
    const __m256d dy = _mm256_sub_pd(tb_take_first4(y, base, win, off, vi, live), yj);
    const __m256d dz = _mm256_sub_pd(tb_take_first4(z, base, win, off, vi, live), zj);
    const __m256d ri = tb_take_first4(rad, base, win, off, vi, live);
    const __m256d rs = _mm256_add_pd(ri, rj);
    const __m256d r2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                     _mm256_mul_pd(dz, dz));
    const __m256d ov = _mm256_sub_pd(_mm256_mul_pd(rs, rs), r2);
    const int hit = _mm256_movemask_pd(_mm256_and_pd(_mm256_cmp_pd(ov, zero, _CMP_GT_OQ), live));
    if (st) {
      double *s3 = st + 3 * (size_t)(kbase + (uint32_t)q);
      if (nl == 4)
        take_states4(s3, hit, c, m);
      else
        take_states(s3, (unsigned)hit, nl, c, m);
      const __m128i kv =
          _mm_add_epi32(_mm_set1_epi32((int)(kbase + (uint32_t)q)), _mm_setr_epi32(0, 1, 2, 3));
      _mm_storeu_si128((__m128i *)(c->kk + m), tb_compress4_epi32(hit, kv));
    }
    if (!hit) continue;
    /* the pairs' laws: 4 bytes of the list (padded past its end), widened */
    int32_t t4;
    memcpy(&t4, ct + q, sizeof t4);
    const __m128i kt = _mm_cvtepu8_epi32(_mm_cvtsi32_si128(t4));
    _mm_storeu_si128((__m128i *)(c->ki + m), tb_compress4_epi32(hit, vi));
    _mm_storeu_si128((__m128i *)(c->kj + m), tb_compress4_epi32(hit, vj));
    _mm_storeu_si128((__m128i *)(c->kt + m), tb_compress4_epi32(hit, kt));
    _mm256_storeu_pd(c->kdx + m, tb_compress4_pd(hit, dx));
    _mm256_storeu_pd(c->kdy + m, tb_compress4_pd(hit, dy));
    _mm256_storeu_pd(c->kdz + m, tb_compress4_pd(hit, dz));
    _mm256_storeu_pd(c->kr2 + m, tb_compress4_pd(hit, r2));
    _mm256_storeu_pd(c->kri + m, tb_compress4_pd(hit, ri));
    _mm256_storeu_pd(c->krj + m, tb_compress4_pd(hit, rj));
    m += __builtin_popcount((unsigned)hit);
  }
#else
  (void)ahead; /* no records read here: the partners' arrays, 10 lines each, not prefetched */
  /* 1. overlaps of the listed pairs (vector, gathers) */
#pragma omp simd
  for (int q = 0; q < n; q++) {
    const uint32_t i = ci[q], j = cj[q];
    const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
    const double rs = rad[i] + rad[j];
    c->ov[q] = rs * rs - (dx * dx + dy * dy + dz * dz);
  }
  /* 2. pack the pairs in contact (branch-free) */
  for (int q = 0; q < n; q++) {
    const uint32_t i = ci[q], j = cj[q];
    const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
    c->ki[m] = (int32_t)i, c->kj[m] = (int32_t)j, c->kt[m] = ct[q];
    c->kdx[m] = dx, c->kdy[m] = dy, c->kdz[m] = dz, c->kr2[m] = dx * dx + dy * dy + dz * dz;
    c->kri[m] = rad[i], c->krj[m] = rad[j];
    if (st) {
      c->kk[m] = (int32_t)(kbase + (uint32_t)q);
      take_states(st + 3 * (size_t)(kbase + (uint32_t)q), c->ov[q] > 0.0, 1, c, m);
    }
    m += c->ov[q] > 0.0;
  }
#endif
  return m;
}

/* Step 4 of a chunk: the contacts' forces and torques added to both grains' force records in list
 * order, the first grain's then the partner's (i and j repeat inside a chunk). Each contact's two
 * rows (f, t_i for i; -f, t_j for j) come from transposes of a vector of contacts' columns, and
 * each is one vector add into a record (two halves with AVX2), where the six arrays took 12
 * scalar read-modify-writes: the same additions in the same order (a - b is a + (-b) in IEEE
 * arithmetic), so the same bits. add_rows8 / add_rows4: the nl live lanes of one vector. (Called
 * from the law's registers instead of the chunk's columns, for the paper's law, it measured the
 * same: 1.003 and 0.977 of this, 8 interleaved rounds each, AVX-512 and AVX2.) */
#if defined(__AVX512F__)
static inline void add_rows8(double *restrict F, const int32_t *ki, const int32_t *kj, int nl,
                             __m512d fx, __m512d fy, __m512d fz, __m512d tix, __m512d tiy,
                             __m512d tiz, __m512d tjx, __m512d tjy, __m512d tjz) {
  const __m512d zero = _mm512_setzero_pd();
  const __m512d sign = _mm512_castsi512_pd(_mm512_set1_epi64((long long)0x8000000000000000ULL));
  const __m512d ci[8] = {fx, fy, fz, tix, tiy, tiz, zero, zero};
  const __m512d cj[8] = {_mm512_xor_pd(fx, sign),
                         _mm512_xor_pd(fy, sign),
                         _mm512_xor_pd(fz, sign),
                         tjx,
                         tjy,
                         tjz,
                         zero,
                         zero};
  __m512d ri[8], rj[8]; /* lane e's rows */
  tb_transpose8_pd(ci, ri);
  tb_transpose8_pd(cj, rj);
  for (int e = 0; e < nl; e++) {
    double *pi = F + TB_FORCE_RECORD * (size_t)ki[e];
    _mm512_store_pd(pi, _mm512_add_pd(_mm512_load_pd(pi), ri[e]));
    double *pj = F + TB_FORCE_RECORD * (size_t)kj[e];
    _mm512_store_pd(pj, _mm512_add_pd(_mm512_load_pd(pj), rj[e]));
  }
}
#elif defined(__AVX2__)
/* rows (f, t_x) and (t_y, t_z, 0, 0), the second half's low 128 bits */
static inline void add_rows4(double *restrict F, const int32_t *ki, const int32_t *kj, int nl,
                             __m256d fx, __m256d fy, __m256d fz, __m256d tix, __m256d tiy,
                             __m256d tiz, __m256d tjx, __m256d tjy, __m256d tjz) {
  const __m256d zero = _mm256_setzero_pd();
  const __m256d sign = _mm256_castsi256_pd(_mm256_set1_epi64x((long long)0x8000000000000000ULL));
  __m256d ia[4], ib[4], ja[4], jb[4];
  tb_transpose4(fx, fy, fz, tix, &ia[0], &ia[1], &ia[2], &ia[3]);
  tb_transpose4(tiy, tiz, zero, zero, &ib[0], &ib[1], &ib[2], &ib[3]);
  tb_transpose4(_mm256_xor_pd(fx, sign), _mm256_xor_pd(fy, sign), _mm256_xor_pd(fz, sign), tjx,
                &ja[0], &ja[1], &ja[2], &ja[3]);
  tb_transpose4(tjy, tjz, zero, zero, &jb[0], &jb[1], &jb[2], &jb[3]);
  for (int e = 0; e < nl; e++) {
    double *pi = F + TB_FORCE_RECORD * (size_t)ki[e];
    _mm256_store_pd(pi, _mm256_add_pd(_mm256_load_pd(pi), ia[e]));
    _mm_store_pd(pi + 4, _mm_add_pd(_mm_load_pd(pi + 4), _mm256_castpd256_pd128(ib[e])));
    double *pj = F + TB_FORCE_RECORD * (size_t)kj[e];
    _mm256_store_pd(pj, _mm256_add_pd(_mm256_load_pd(pj), ja[e]));
    _mm_store_pd(pj + 4, _mm_add_pd(_mm_load_pd(pj + 4), _mm256_castpd256_pd128(jb[e])));
  }
}
#endif

/* The block's largest overlap ratio (the first largest in list order) and the contact count.
 * top: on the vector paths, the largest ratio the law's loop saw (RATIO keeps it exactly: no
 * lane above it is left out), so only a chunk where it rose is searched, for the first contact
 * that holds it: the scalar loop's value and pair. */
static inline void chunk_diag(const chunk *restrict c, int m, double top, tb_block_diag *d) {
#if defined(__AVX512F__) || defined(__AVX2__)
  if (top > d->max_ratio)
    for (int q = 0; q < m; q++)
      if (c->ratio[q] == top) {
        d->max_ratio = top, d->i = (uint32_t)c->ki[q], d->j = (uint32_t)c->kj[q];
        break;
      }
#else
  (void)top;
  for (int q = 0; q < m; q++)
    if (c->ratio[q] > d->max_ratio)
      d->max_ratio = c->ratio[q], d->i = (uint32_t)c->ki[q], d->j = (uint32_t)c->kj[q];
#endif
  d->contacts += (uint32_t)m;
}

/* Step 4 from the chunk's columns, then the diagnostics (top: chunk_diag). The columns are read
 * a vector at a time from q, a multiple of the width below m <= TB_CHUNK, so inside the chunk;
 * the lanes past m are not added. */
static inline void chunk_add(tb_grains *restrict g, const chunk *restrict c, int m, double top,
                             tb_block_diag *d) {
  double *restrict F = g->f;
#if defined(__AVX512F__)
#define COL(a) _mm512_loadu_pd(c->a + q)
  for (int q = 0; q < m; q += 8)
    add_rows8(F, c->ki + q, c->kj + q, m - q >= 8 ? 8 : m - q, COL(fx), COL(fy), COL(fz), COL(tix),
              COL(tiy), COL(tiz), COL(tjx), COL(tjy), COL(tjz));
#undef COL
#elif defined(__AVX2__)
#define COL(a) _mm256_loadu_pd(c->a + q)
  for (int q = 0; q < m; q += 4)
    add_rows4(F, c->ki + q, c->kj + q, m - q >= 4 ? 4 : m - q, COL(fx), COL(fy), COL(fz), COL(tix),
              COL(tiy), COL(tiz), COL(tjx), COL(tjy), COL(tjz));
#undef COL
#else
  for (int q = 0; q < m; q++) {
    double *restrict pi = F + TB_FORCE_RECORD * (size_t)c->ki[q];
    double *restrict pj = F + TB_FORCE_RECORD * (size_t)c->kj[q];
    pi[TB_FX] += c->fx[q], pi[TB_FY] += c->fy[q], pi[TB_FZ] += c->fz[q];
    pi[TB_TX] += c->tix[q], pi[TB_TY] += c->tiy[q], pi[TB_TZ] += c->tiz[q];
    pj[TB_FX] -= c->fx[q], pj[TB_FY] -= c->fy[q], pj[TB_FZ] -= c->fz[q];
    pj[TB_TX] += c->tjx[q], pj[TB_TY] += c->tjy[q], pj[TB_TZ] += c->tjz[q];
  }
#endif
  chunk_diag(c, m, top, d);
}

static void chunk_run(tb_grains *restrict g, const tb_pairs *restrict L, chunk *restrict c,
                      const uint32_t *restrict ci, const uint32_t *restrict cj,
                      const uint8_t *restrict ct, int n, uint32_t ahead, tb_block_diag *d) {
  const int m = chunk_pack(g, c, ci, cj, ct, n, 0, NULL, ahead);
  if (m == 0) return;
  double top = d->max_ratio; /* the block's largest overlap ratio so far (overlap_ratio8) */
#if defined(__AVX512F__)
  const __m512d zero = _mm512_setzero_pd();
#endif
  /* 3. the contact law (vector); see tb_contact_kernel for the equations */
  const double *restrict px = g->px, *restrict py = g->py, *restrict pz = g->pz;
  const double *restrict qx = g->qx, *restrict qy = g->qy, *restrict qz = g->qz;
#if defined(__AVX512F__)
  /* 8 contacts per vector, the operations of the portable loop below in the same order; the law
   * of each lane picked from the 4-entry tables by a permute; the first grain's velocities by
   * take_first (the contacts keep the list order) */
  const __m512d Lk = _mm512_castpd256_pd512(_mm256_loadu_pd(L->k)),
                Lgn = _mm512_castpd256_pd512(_mm256_loadu_pd(L->gn)),
                Lmu = _mm512_castpd256_pd512(_mm256_loadu_pd(L->mu)),
                Lgt = _mm512_castpd256_pd512(_mm256_loadu_pd(L->gt));
  const __m512d one = _mm512_set1_pd(1.0);
  for (int q = 0; q < m; q += 8) {
    const int nl = m - q >= 8 ? 8 : m - q;
    const __mmask8 live = (__mmask8)((1u << nl) - 1);
    const __m256i vi = _mm256_maskz_loadu_epi32(live, c->ki + q);
    const __m256i vj = _mm256_maskz_loadu_epi32(live, c->kj + q);
    const uint32_t base = (uint32_t)c->ki[q], last = (uint32_t)c->ki[q + nl - 1];
    const int win = last - base < 8;
    const __m512i off = _mm512_cvtepu32_epi64(_mm256_sub_epi32(vi, _mm256_set1_epi32((int)base)));
    const __m512i t = _mm512_cvtepi32_epi64(_mm256_maskz_loadu_epi32(live, c->kt + q));
#include "pairs_paper.inc"
  }
#elif defined(__AVX2__)
  /* 4 contacts per vector, the operations of tb_contact_kernel in the same order; the law of
   * each lane picked from the 4-entry tables by a permute of 32-bit words */
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d Lk = _mm256_loadu_pd(L->k), Lgn = _mm256_loadu_pd(L->gn),
                Lmu = _mm256_loadu_pd(L->mu), Lgt = _mm256_loadu_pd(L->gt);
  for (int q = 0; q < m; q += 4) {
    const int nl = m - q >= 4 ? 4 : m - q;
    const __m256d live = tb_live4(nl);
    const __m128i lm = tb_live4_epi32(nl);
    const __m128i vi = _mm_maskload_epi32(c->ki + q, lm);
    const __m128i vj = _mm_maskload_epi32(c->kj + q, lm);
    const uint32_t base = (uint32_t)c->ki[q], last = (uint32_t)c->ki[q + nl - 1];
    const int win = last - base < 4;
    const __m256i off = tb_word_offsets(vi, base);
    const __m256i tw = tb_word_offsets(_mm_maskload_epi32(c->kt + q, lm), 0); /* table words */
#include "pairs_paper.inc"
  }
#else
  /* the paper's law through its scalar kernel (tb_contact_kernel), one contact per lane */
#pragma omp simd
  for (int q = 0; q < m; q++) {
    const int32_t i = c->ki[q], j = c->kj[q];
    const double ri = c->kri[q], rj = c->krj[q], rs = ri + rj;
    const double dist = sqrt(c->kr2[q]), inv = 1.0 / dist, delta = rs - dist;
    const double nx = c->kdx[q] * inv, ny = c->kdy[q] * inv, nz = c->kdz[q] * inv;
    const int32_t t = c->kt[q];
    const tb_v3 vr = {px[i] - px[j], py[i] - py[j], pz[i] - pz[j]};
    const tb_v3 cw = {ri * qx[i] + rj * qx[j], ri * qy[i] + rj * qy[j], ri * qz[i] + rj * qz[j]};
    const tb_ft r = tb_contact_kernel((tb_paper_law){L->k[t], L->gn[t], L->mu[t], L->gt[t]}, nx, ny,
                                      nz, delta, vr, cw);
    c->fx[q] = r.fx, c->fy[q] = r.fy, c->fz[q] = r.fz;
    c->tix[q] = ri * r.tx, c->tiy[q] = ri * r.ty, c->tiz[q] = ri * r.tz;
    c->tjx[q] = rj * r.tx, c->tjy[q] = rj * r.ty, c->tjz[q] = rj * r.tz;
    c->ratio[q] = delta / rs; /* overlap over the pair's mean diameter */
  }
#endif
  chunk_add(g, c, m, top, d);
}

/* A chunk of every other law (Hertz, the tangential springs): the same packing and accumulation
 * as chunk_run, the law's composition (contact/parts.h) evaluated contact by contact on the packed
 * contacts, one loop per composition (chosen once per chunk, outside the loop); the spring's
 * displacement of contact q lives at st + 3 kk[q], packed into hx, hy, hz by chunk_pack (which
 * clears the state of the chunk's listed pairs) and written back after the loop. */
#define GENERAL_CONTACT(LAWFN, SPRING, ROLL)                                                           \
  for (int q = 0; q < m; q++) {                                                                    \
    const int32_t i = c->ki[q], j = c->kj[q];                                                      \
    const double ri = c->kri[q], rj = c->krj[q], rs = ri + rj;                                     \
    const double dist = sqrt(c->kr2[q]), inv = 1.0 / dist, delta = rs - dist;                      \
    const double nx = c->kdx[q] * inv, ny = c->kdy[q] * inv, nz = c->kdz[q] * inv;                 \
    const tb_v3 vr = {g->px[i] - g->px[j], g->py[i] - g->py[j], g->pz[i] - g->pz[j]};              \
    const tb_v3 cw = {ri * g->qx[i] + rj * g->qx[j], ri * g->qy[i] + rj * g->qy[j],                \
                      ri * g->qz[i] + rj * g->qz[j]};                                              \
    const tb_v3 ur = {g->vx[i] - g->vx[j], g->vy[i] - g->vy[j], g->vz[i] - g->vz[j]};              \
    const tb_v3 uw = {ri * g->wx[i] + rj * g->wx[j], ri * g->wy[i] + rj * g->wy[j],                \
                      ri * g->wz[i] + rj * g->wz[j]};                                              \
    const tb_v3 xi = SPRING ? (tb_v3){c->hx[q], c->hy[q], c->hz[q]} : (tb_v3){0, 0, 0};            \
    const tb_law_coef law = tb_law_coef_at(T, c->kt[q]);                                           \
    const tb_ft r = LAWFN(law, dt, nx, ny, nz, delta, vr, cw, ur, uw, xi);                         \
    if (SPRING) c->hx[q] = r.xx, c->hy[q] = r.xy, c->hz[q] = r.xz;                                 \
    c->fx[q] = r.fx, c->fy[q] = r.fy, c->fz[q] = r.fz;                                             \
    if (ROLL) { /* the rolling part: +tr on i, -tr on j */                                         \
      const tb_v3 dw = {g->qx[i] - g->qx[j], g->qy[i] - g->qy[j], g->qz[i] - g->qz[j]};             \
      const tb_v3 tr = tb_rolling_viscous(&law, r.fn, nx, ny, nz, dw, ri * rj / rs);               \
      c->tix[q] = ri * r.tx + tr.x, c->tiy[q] = ri * r.ty + tr.y, c->tiz[q] = ri * r.tz + tr.z;    \
      c->tjx[q] = rj * r.tx - tr.x, c->tjy[q] = rj * r.ty - tr.y, c->tjz[q] = rj * r.tz - tr.z;    \
    } else {                                                                                       \
      c->tix[q] = ri * r.tx, c->tiy[q] = ri * r.ty, c->tiz[q] = ri * r.tz;                         \
      c->tjx[q] = rj * r.tx, c->tjy[q] = rj * r.ty, c->tjz[q] = rj * r.tz;                         \
    }                                                                                              \
    c->ratio[q] = delta / rs;                                                                      \
  }
/* The compositions of contact/parts.h in vector intrinsics: the same operations in the same order
 * as the scalar parts (tests/test_contact_parts.c compares them bit for bit), the first grains'
 * data by take_first, the partners' by records and gathers, the coefficients of each lane's
 * species pair by permutes of 4-entry tables. HERTZ: the Hertz normal part (else the linear one);
 * SPRING: the tangential spring (Mindlin's with HERTZ, else the constant one; else the dashpot).
 * Inlined with constant flags: one loop per law. The loop's body is pairs_general.inc, written
 * once over the vector width; general_avx512 (8 contacts per vector) and general_avx2 (4; masks
 * as all-ones lanes) give it their operations. */
#if defined(__AVX512F__)
static inline __attribute__((always_inline)) void
general_avx512(const double *restrict L, tb_grains *restrict g, chunk *restrict c, int m, double dt,
               double *restrict top, const int HERTZ, const int SPRING, const int ROLL) {
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  const __m512d sign = _mm512_castsi512_pd(_mm512_set1_epi64((long long)0x8000000000000000ULL));
#define TABLE(f) const __m512d L_##f = _mm512_castpd256_pd512(_mm256_loadu_pd(L + 4 * TB_COEF_##f));
  TB_LAW_COEF_FIELDS(TABLE) /* L_k, L_kh, ...: each coefficient's 4 entries (parts.h) */
#undef TABLE
  const __m512d vdt = _mm512_set1_pd(dt);
  const double *restrict px = g->px, *restrict py = g->py, *restrict pz = g->pz;
  const double *restrict qx = g->qx, *restrict qy = g->qy, *restrict qz = g->qz;
  const double *restrict vx = g->vx, *restrict vy = g->vy, *restrict vz = g->vz;
  const double *restrict wx = g->wx, *restrict wy = g->wy, *restrict wz = g->wz;
  for (int q = 0; q < m; q += 8) {
    const int nl = m - q >= 8 ? 8 : m - q;
    const __mmask8 live = (__mmask8)((1u << nl) - 1);
    const __m256i vi = _mm256_maskz_loadu_epi32(live, c->ki + q);
    const __m256i vj = _mm256_maskz_loadu_epi32(live, c->kj + q);
    const uint32_t base = (uint32_t)c->ki[q], last = (uint32_t)c->ki[q + nl - 1];
    const int win = last - base < 8;
    const __m512i off = _mm512_cvtepu32_epi64(_mm256_sub_epi32(vi, _mm256_set1_epi32((int)base)));
    const __m512i t = _mm512_cvtepi32_epi64(_mm256_maskz_loadu_epi32(live, c->kt + q));
#include "pairs_general.inc"
  }
}
#endif

#if !defined(__AVX512F__) && defined(__AVX2__)
static inline __attribute__((always_inline)) void
general_avx2(const double *restrict L, tb_grains *restrict g, chunk *restrict c, int m, double dt,
             double *restrict top, const int HERTZ, const int SPRING, const int ROLL) {
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d sign = _mm256_castsi256_pd(_mm256_set1_epi64x((long long)0x8000000000000000ULL));
#define TABLE(f) const __m256d L_##f = _mm256_loadu_pd(L + 4 * TB_COEF_##f);
  TB_LAW_COEF_FIELDS(TABLE) /* L_k, L_kh, ...: each coefficient's 4 entries (parts.h) */
#undef TABLE
  const __m256d vdt = _mm256_set1_pd(dt);
  const double *restrict px = g->px, *restrict py = g->py, *restrict pz = g->pz;
  const double *restrict qx = g->qx, *restrict qy = g->qy, *restrict qz = g->qz;
  const double *restrict vx = g->vx, *restrict vy = g->vy, *restrict vz = g->vz;
  const double *restrict wx = g->wx, *restrict wy = g->wy, *restrict wz = g->wz;
  for (int q = 0; q < m; q += 4) {
    const int nl = m - q >= 4 ? 4 : m - q;
    const __m256d live = tb_live4(nl);
    const __m128i lm = tb_live4_epi32(nl);
    const __m128i vi = _mm_maskload_epi32(c->ki + q, lm);
    const __m128i vj = _mm_maskload_epi32(c->kj + q, lm);
    const uint32_t base = (uint32_t)c->ki[q], last = (uint32_t)c->ki[q + nl - 1];
    const int win = last - base < 4;
    const __m256i off = tb_word_offsets(vi, base);
    const __m256i tw = tb_word_offsets(_mm_maskload_epi32(c->kt + q, lm), 0); /* table words */
#include "pairs_general.inc"
  }
}
#endif

__attribute__((noinline)) static void chunk_general(const tb_pairs *restrict K,
                                                    tb_grains *restrict g, chunk *restrict c,
                                                    const uint32_t *restrict ci,
                                                    const uint32_t *restrict cj,
                                                    const uint8_t *restrict ct, int n,
                                                    uint32_t kbase, uint32_t ahead,
                                                    tb_block_diag *d) {
  double *restrict st = K->state;
  const int m = chunk_pack(g, c, ci, cj, ct, n, kbase, st, ahead);
  if (m == 0) return;
  const double dt = K->dt;
  /* the laws of the species pairs as tables indexed by TB_NSPECIES s_i + s_j, 4 entries per
   * coefficient in parts.h's order (TB_LAW_COEF_FIELDS) */
  double T[4 * TB_NCOEF];
  tb_law_coef_tables(K->coef, T);
  double top = d->max_ratio; /* the block's largest overlap ratio so far (the vector paths) */
#if defined(__AVX512F__) || defined(__AVX2__)
#if defined(__AVX512F__)
#define GENERAL_VECTOR general_avx512
#else
#define GENERAL_VECTOR general_avx2
#endif
  {
#define LOOP_ROLL(LAWFN, HERTZ, SPRING) GENERAL_VECTOR(T, g, c, m, dt, &top, HERTZ, SPRING, 1);
#define LOOP(LAWFN, HERTZ, SPRING)      GENERAL_VECTOR(T, g, c, m, dt, &top, HERTZ, SPRING, 0);
    if (K->rolling) {
      TB_LAW_SWITCH(K->law, LOOP_ROLL)
    } else {
      TB_LAW_SWITCH(K->law, LOOP)
    }
#undef LOOP_ROLL
#undef LOOP
  }
#undef GENERAL_VECTOR
  (void)dt;
  if (0)
#endif
  /* the paper's law too, in its composed form (its fast path is chunk_run) */
#define CONTACTS_ROLL(LAWFN, HERTZ, SPRING) _Pragma("omp simd") GENERAL_CONTACT(LAWFN, SPRING, 1)
#define CONTACTS(LAWFN, HERTZ, SPRING)      _Pragma("omp simd") GENERAL_CONTACT(LAWFN, SPRING, 0)
  {
    if (K->rolling) {
      TB_LAW_SWITCH(K->law, CONTACTS_ROLL)
    } else {
      TB_LAW_SWITCH(K->law, CONTACTS)
    }
  }
#undef CONTACTS_ROLL
#undef CONTACTS
  if (st) /* the contacts' new displacements (chunk_pack cleared all, and those out of contact
           * stay 0) */
    for (int q = 0; q < m; q++) {
      double *x = st + 3 * (size_t)c->kk[q];
      x[0] = c->hx[q], x[1] = c->hy[q], x[2] = c->hz[q];
    }
  chunk_add(g, c, m, top, d);
}
#undef GENERAL_CONTACT

void tb_pairs_tables(tb_pairs *k, const tb_contact_model *m) {
  for (int a = 0; a < TB_NSPECIES; a++)
    for (int b = 0; b < TB_NSPECIES; b++) {
      const tb_pair_law *law = &m->pair[a][b];
      const int t = TB_NSPECIES * a + b;
      k->k[t] = law->k, k->gn[t] = law->gamma_n, k->mu[t] = law->mu, k->gt[t] = law->g_t;
      k->coef[t] = tb_law_coef_of(law);
    }
  k->law = m->law;
  k->general = m->general;
  k->rolling = m->rolling;
}

void tb_pairs_block(const tb_pairs *K, tb_grains *g, int b, uint32_t i0, uint32_t i1,
                    tb_block_diag *out) {
  const tb_nlist *nl = K->nl;
  tb_block_diag d = {0};
  chunk c;
  const uint32_t k1 = nl->start[i1];
  const int general = K->general; /* decided once per block, outside the pair loops */
  if (K->prefetch_layers && i0 == tb_cells_layer_begin(K->cells, b) &&
      i1 == tb_cells_layer_begin(K->cells, b + 1)) { /* a whole block */
    /* In a bed larger than the cache, the force lines of the block's two layers (b: the first
     * grains', b + 1: most partners') were last touched by the previous step's sweep and come
     * from memory; as the pass reaches them they are read-modify-writes that wait. Prefetched
     * for writing in one sequential sweep before the pairs (then of the six force arrays, now of
     * the records): big drum (556 920 grains) +6 % on 1 and 2 threads; in beds that fit the cache the prefetches only cost
     * (pulse-L60, pulse-L420: 0 to -3 %), so tb_sim turns it on from TB_PREFETCH_LAYERS_MIN
     * grains. Spreading the prefetches over the block's chunks instead gained less (+3.5 %), and
     * the layer's partner records (xr, pq) as well nothing more. A prefetch changes no value. */
    const uint32_t p1 = b + 2 <= K->cells->n[0] ? tb_cells_layer_begin(K->cells, b + 2) : i1;
    for (uint32_t i = i0; i < p1; i++) /* a grain's force record: one line */
      __builtin_prefetch(tb_grains_force(g, i), 1, 3);
  }
  for (uint32_t k = nl->start[i0]; k < k1; k += TB_CHUNK) {
    const int n = k1 - k < TB_CHUNK ? (int)(k1 - k) : TB_CHUNK;
    if (general) /* k1 - k: the block's pairs from this chunk on, for the prefetch */
      chunk_general(K, g, &c, nl->i + k, nl->j + k, nl->t + k, n, k, k1 - k, &d);
    else
      chunk_run(g, K, &c, nl->i + k, nl->j + k, nl->t + k, n, k1 - k, &d);
  }
  *out = d;
}
